// Mesh files: Wavefront OBJ (through tinyobjloader) and PLY (ASCII and binary, read here since
// Debian packages no C++ PLY library). Every index and count is checked before it is used.
#pragma once

#include "render/scene.hpp"

#include <string>

namespace gilab {

// Errors are SceneErrors at `loc` (the <shape> element) that name the mesh file.
Mesh load_obj(const std::string& path, const SourceLoc& loc);
Mesh load_ply(const std::string& path, const SourceLoc& loc);

} // namespace gilab
