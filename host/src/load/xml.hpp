// Phase 1 of scene loading: XML text -> a tree of nodes that remember file, line and column.
// Includes are expanded, 0.x files are upgraded to 3.x names, defaults and $name substituted.
#pragma once

#include "util/error.hpp"

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace gilab {

struct Mesh;

struct XmlNode {
    std::string tag;
    std::vector<std::pair<std::string, std::string>> attrs;
    std::vector<XmlNode> children;
    SourceLoc loc;
    mutable std::vector<bool> attr_used; // whitelisting: every attribute must be read
    bool legacy = false; // written in a 0.x file (upgraded on load): 0.6's own defaults apply
    // The geometry of a <shape type="mesh">, which only a scene built in memory has (the
    // Python module's load_dict); a file names its meshes' files instead.
    std::shared_ptr<const Mesh> mesh;

    const std::string* find_attr(const std::string& name) const;
    // Attribute that must be present; marks it used.
    const std::string& attr(const std::string& name) const;
    // Optional attribute; marks it used when present.
    std::string attr_or(const std::string& name, const std::string& fallback) const;
    // Error for the first attribute nobody read.
    void check_attrs_used() const;
};

struct XmlOptions {
    std::map<std::string, std::string> defines; // -D name=value, override <default>
    bool drop_integrator = false; // --integrator replaces the scene's: its $names need no value
    std::vector<std::string> search_dirs; // -a DIR: searched last for relative file names
};

struct XmlScene {
    XmlNode root; // <scene> with includes merged
    // where relative file names are looked up after the including file's folder: the main
    // scene's folder, each <path> in order, then the -a folders
    std::vector<std::string> search_dirs;
    std::string version;            // of the top file
    std::vector<std::string> files; // the scene file and its includes
};

XmlScene load_xml_scene(const std::string& path, const XmlOptions& options);

// Mitsuba's lookup of a file name written in `including_file`: absolute as it is; relative in
// the including file's folder, then in each of `dirs`. Returns the first that exists; throws a
// SceneError at `loc` that names every folder searched.
std::string find_scene_file(const std::string& name, const std::string& including_file,
                            const std::vector<std::string>& dirs, const SourceLoc& loc);
// Same, from a string (tests); `virtual_path` names it in messages and resolves relative files.
XmlScene load_xml_scene_string(const std::string& text, const std::string& virtual_path,
                               const XmlOptions& options);

// camelCase -> snake_case as Mitsuba 3 upgrades 0.x names (toWorld -> to_world).
std::string camel_to_snake(const std::string& name);

} // namespace gilab
