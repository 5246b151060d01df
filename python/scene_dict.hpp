// Scenes built from Python values, in the form of Mitsuba 3's load_dict: a dict of objects,
// each a dict with a "type", turned into the node tree a scene file gives, so that the loader,
// its checks and its error messages are the file's. Meshes come as arrays ({"type": "mesh"}).
#pragma once

#include "load/xml.hpp"

#include <pybind11/pybind11.h>

#include <set>
#include <string>
#include <vector>

namespace gilab {

struct DictContext {
    std::vector<std::string> search_dirs; // for relative file names, after the working folder
    std::set<std::string> integrators;    // the types the plugins found provide
};

// The tree of `scene` ({"type": "scene", ...}). Errors are SceneErrors located as
// dict['key']['key'].
XmlScene scene_tree_from_dict(const pybind11::dict& scene, const DictContext& context);

// The inverse, for importers: a scene file's tree (includes merged, 0.x upgraded, defaults
// substituted) as such a dict. Colours become {"type": "rgb"} (sRGB and spectra converted),
// transforms 4x4 arrays, points lists; with `meshes`, each ply, obj and serialized shape becomes
// a {"type": "mesh"} of the file's geometry (uv in Mitsuba's convention, the normals the file
// has), its to_world and other parameters kept.
pybind11::dict dict_from_scene_tree(const XmlScene& tree, bool meshes);

} // namespace gilab
