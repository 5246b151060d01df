// Scenes written back as Mitsuba 3 files: a node tree (read from a file, or built in memory by
// the Python module's load_dict) as XML, its in-memory meshes as binary PLY files beside it.
// Loading the written file gives the scene the tree gives: the same numbers, bit for bit.
#pragma once

#include "load/xml.hpp"
#include "model/scene.hpp"

#include <functional>
#include <string>

namespace gilab {

// The tree as XML text; `mesh_file` names the PLY file written for a <shape type="mesh">.
std::string scene_xml(const XmlNode& root,
                      const std::function<std::string(const XmlNode&)>& mesh_file);

// Writes `path` and, for each in-memory mesh, PATHSTEM-meshes/NAME.ply. Every file is written
// under a temporary name first and renamed into place once all are whole, so that a failed
// export leaves no half-written file and the earlier export intact. Throws Error.
void export_scene(const XmlNode& root, const std::string& path);

// A mesh as binary little-endian PLY: positions, normals and uv where the mesh has them (uv as
// stored: Mitsuba's convention, which a PLY keeps), triangles. Throws Error.
void save_ply(const std::string& path, const Mesh& mesh);

} // namespace gilab
