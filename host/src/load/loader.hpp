// Phase 3: validated scene objects from the XML node tree. Objects are built when referenced:
// a texture or mesh that nothing uses is never read.
#pragma once

#include "load/xml.hpp"
#include "model/scene.hpp"

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace gilab {

struct LoadOptions {
    std::map<std::string, std::string> defines; // -D name=value
    bool allow_unused = false;                  // unused parameters warn instead of failing
    std::optional<std::string> integrator;      // --integrator TYPE[:k=v,...] replaces the scene's
    std::optional<int> spp;                     // --spp
    std::optional<uint64_t> seed;               // --seed
    bool approximate_unsupported = false;       // unmodelled BSDFs render as diffuse, warned
    std::vector<std::string> search_dirs;       // -a DIR: searched last for relative files
};

Scene load_scene(const std::string& path, const LoadOptions& options);
Scene load_scene_string(const std::string& xml, const std::string& virtual_path,
                        const LoadOptions& options);
// A scene from a node tree built in memory (the Python module's load_dict): phase 3 alone.
// `options.defines` do not apply: nothing is substituted in a tree.
Scene load_scene_tree(const XmlScene& tree, const std::string& name, const LoadOptions& options);

// What no integrator may do to a scene, checked where an integrator is chosen: by the scene,
// by --integrator, or by a render's override (a located SceneError).
void check_integrator_fits(const Scene& scene, const IntegratorDesc& integrator);

// -D name=value options as a map (the later of two equal names wins); throws Error naming a
// malformed one.
std::map<std::string, std::string> parse_defines(const std::vector<std::string>& defines);

// Parses "type:k=v,k=v" into an integrator description (values typed by their spelling:
// true/false, integers, floats, else strings). Sweeps (k=1,2,3) are the compare tool's business.
IntegratorDesc parse_integrator_spec(const std::string& spec);

} // namespace gilab
