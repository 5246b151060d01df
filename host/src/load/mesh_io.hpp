// Mesh and curve files: Wavefront OBJ (through tinyobjloader), PLY (ASCII and binary, read here
// since Debian packages no C++ PLY library) and Mitsuba's .serialized (through zlib). Every index
// and count is checked before it is used.
#pragma once

#include "model/scene.hpp"

#include <string>

namespace gilab {

// Errors are SceneErrors at `loc` (the <shape> element) that name the mesh file.
Mesh load_obj(const std::string& path, const SourceLoc& loc);
Mesh load_ply(const std::string& path, const SourceLoc& loc);
// Mesh `shape_index` of a Mitsuba .serialized file; `face_normals`: the file asks for them.
Mesh load_serialized(const std::string& path, int shape_index, const SourceLoc& loc,
                     bool* face_normals);

// Mitsuba 3's curve files: one control point "x y z radius" per line, curves separated by empty
// lines; positions mapped by to_world, radii kept. Errors name the curve file and its line.
Curves load_curves(const std::string& path, Curves::Basis basis, const glm::mat4& to_world,
                   const SourceLoc& loc);

// Smooth vertex normals where a file gives none: the unit normals of the triangles around a
// vertex, weighted by their corners' angles (Thuermer and Wuethrich 1998), as Mitsuba does.
void compute_vertex_normals(Mesh& m);
// 0.6's maxSmoothAngle: a vertex is split where its faces turn by more than the angle, and the
// normals are computed anew (smooth across the edges below the angle, creased above).
void split_sharp_edges(Mesh& m, float max_angle_degrees);

} // namespace gilab
