// Vertex normals for meshes whose files give none, and 0.6's maxSmoothAngle, with Mitsuba's
// semantics (Mitsuba 0.6's TriMesh::computeNormals and rebuildTopology).
#include "load/mesh_io.hpp"

#include <glm/trigonometric.hpp>

#include <array>
#include <cmath>
#include <map>

namespace gilab {

namespace {
// The unit normal of triangle t, or zero when it is degenerate.
Vec3 face_normal(const Mesh& m, const glm::uvec3& t) {
    Vec3 n = glm::cross(m.p[t.y] - m.p[t.x], m.p[t.z] - m.p[t.x]);
    float len = glm::length(n);
    return len > 0.f ? n / len : Vec3(0.f);
}

// The angle between two unit vectors, accurate near 0 and pi as well.
float unit_angle(Vec3 a, Vec3 b) {
    float d = glm::dot(a, b);
    return d < 0.f ? kPi - 2.f * std::asin(0.5f * glm::length(a + b))
                   : 2.f * std::asin(0.5f * glm::length(a - b));
}
} // namespace

void compute_vertex_normals(Mesh& m) {
    m.n.assign(m.p.size(), Vec3(0.f));
    for (const glm::uvec3& t : m.tris) {
        Vec3 n = face_normal(m, t);
        if (n == Vec3(0.f)) continue;
        for (int k = 0; k < 3; ++k) {
            Vec3 p0 = m.p[t[k]], a = m.p[t[(k + 1) % 3]] - p0, b = m.p[t[(k + 2) % 3]] - p0;
            float la = glm::length(a), lb = glm::length(b);
            if (la > 0.f && lb > 0.f) m.n[t[k]] += n * unit_angle(a / la, b / lb);
        }
    }
    for (Vec3& n : m.n) {
        float len = glm::length(n);
        n = len > 0.f ? n / len : Vec3(1.f, 0.f, 0.f); // Mitsuba's stand-in for no normal
    }
}

void split_sharp_edges(Mesh& m, float max_angle_degrees) {
    const float cos_max = std::cos(glm::radians(max_angle_degrees));
    std::vector<Vec3> fn(m.tris.size());
    for (size_t i = 0; i < m.tris.size(); ++i)
        fn[i] = face_normal(m, m.tris[i]);
    // The corners that share a vertex's position, uv and colour, in triangle order.
    using Key = std::array<float, 8>;
    auto key_of = [&](uint32_t v) {
        Key k{m.p[v].x, m.p[v].y, m.p[v].z, 0.f, 0.f, 0.f, 0.f, 0.f};
        if (!m.uv.empty()) k[3] = m.uv[v].x, k[4] = m.uv[v].y;
        if (!m.vertex_color.empty())
            k[5] = m.vertex_color[v].x, k[6] = m.vertex_color[v].y, k[7] = m.vertex_color[v].z;
        return k;
    };
    std::map<Key, std::vector<std::pair<uint32_t, bool>>> corners; // triangle, clustered
    for (size_t i = 0; i < m.tris.size(); ++i)
        for (int j = 0; j < 3; ++j)
            corners[key_of(m.tris[i][j])].push_back({uint32_t(i), false});
    Mesh out;
    out.tris.assign(m.tris.size(), glm::uvec3(0));
    out.face_color = m.face_color;
    out.face_attributes = m.face_attributes;
    out.vertex_attributes = m.vertex_attributes;
    for (MeshAttributeArray& a : out.vertex_attributes)
        a.values.clear();
    // Greedy clusters, as 0.6 makes them: each unclustered corner starts a vertex that every
    // later corner whose face turns from the first one's by at most the angle joins.
    for (auto& [key, list] : corners) {
        Vec3 pos(key[0], key[1], key[2]);
        for (size_t a = 0; a < list.size(); ++a) {
            if (list[a].second) continue;
            uint32_t t1 = list[a].first;
            uint32_t v = uint32_t(out.p.size());
            out.p.push_back(pos);
            if (!m.uv.empty()) out.uv.push_back({key[3], key[4]});
            if (!m.vertex_color.empty()) out.vertex_color.push_back({key[5], key[6], key[7]});
            for (int j = 0; j < 3; ++j) // other attributes: those of the first corner's vertex
                if (m.p[m.tris[t1][j]] == pos) {
                    for (size_t k = 0; k < out.vertex_attributes.size(); ++k) {
                        const MeshAttributeArray& from = m.vertex_attributes[k];
                        const float* src = &from.values[size_t(m.tris[t1][j]) * size_t(from.dim)];
                        out.vertex_attributes[k].values.insert(
                            out.vertex_attributes[k].values.end(), src, src + from.dim);
                    }
                    break;
                }
            for (size_t b = a; b < list.size(); ++b) {
                uint32_t t2 = list[b].first;
                if (list[b].second || !(fn[t1] == fn[t2] || glm::dot(fn[t1], fn[t2]) > cos_max))
                    continue;
                for (int j = 0; j < 3; ++j)
                    if (m.p[m.tris[t2][j]] == pos) out.tris[t2][j] = v;
                list[b].second = true;
            }
        }
    }
    compute_vertex_normals(out);
    m = std::move(out);
}

} // namespace gilab
