#include "load/mesh_io.hpp"

#include <tiny_obj_loader.h>

#include <filesystem>
#include <map>
#include <tuple>

namespace gilab {

Mesh load_obj(const std::string& path, const SourceLoc& loc) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        throw SceneError(loc, "mesh file '" + path + "' does not exist or is not a file");
    tinyobj::ObjReaderConfig cfg;
    cfg.triangulate = true;
    cfg.vertex_color = false;
    cfg.mtl_search_path = "";
    tinyobj::ObjReader reader;
    if (!reader.ParseFromFile(path, cfg))
        throw SceneError(loc, "cannot read OBJ '" + path + "': " + reader.Error());
    const tinyobj::attrib_t& a = reader.GetAttrib();
    Mesh m;
    std::map<std::tuple<int, int, int>, uint32_t> unique;
    size_t nv = a.vertices.size() / 3, nn = a.normals.size() / 3, nt = a.texcoords.size() / 2;
    bool has_n = true, has_uv = true;
    for (const auto& s : reader.GetShapes())
        for (const auto& idx : s.mesh.indices) {
            has_n = has_n && idx.normal_index >= 0;
            has_uv = has_uv && idx.texcoord_index >= 0;
        }
    for (const auto& s : reader.GetShapes()) {
        const auto& ind = s.mesh.indices;
        size_t offset = 0;
        for (auto fv : s.mesh.num_face_vertices) {
            if (fv != 3)
                throw SceneError(loc, "OBJ '" + path + "': a face has " + std::to_string(int(fv)) +
                                          " vertices after triangulation");
            uint32_t tri[3];
            for (int k = 0; k < 3; ++k) {
                const tinyobj::index_t& i = ind[offset + k];
                if (i.vertex_index < 0 || size_t(i.vertex_index) >= nv ||
                    (has_n && size_t(i.normal_index) >= nn) ||
                    (has_uv && size_t(i.texcoord_index) >= nt))
                    throw SceneError(loc, "OBJ '" + path + "': face index out of range");
                auto key = std::make_tuple(i.vertex_index, has_n ? i.normal_index : -1,
                                           has_uv ? i.texcoord_index : -1);
                auto [it, inserted] = unique.emplace(key, uint32_t(m.p.size()));
                if (inserted) {
                    const float* v = &a.vertices[3 * size_t(i.vertex_index)];
                    m.p.emplace_back(v[0], v[1], v[2]);
                    if (has_n) {
                        const float* n = &a.normals[3 * size_t(i.normal_index)];
                        m.n.emplace_back(n[0], n[1], n[2]);
                    }
                    if (has_uv) {
                        const float* t = &a.texcoords[2 * size_t(i.texcoord_index)];
                        m.uv.emplace_back(t[0], t[1]);
                    }
                }
                tri[k] = it->second;
            }
            m.tris.emplace_back(tri[0], tri[1], tri[2]);
            offset += 3;
        }
    }
    if (m.tris.empty()) throw SceneError(loc, "OBJ '" + path + "' contains no faces");
    return m;
}

} // namespace gilab
