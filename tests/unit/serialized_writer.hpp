// Mitsuba's .serialized format written for tests: meshes in versions 3 and 4, single and double
// precision, several per file.
#pragma once

#include <gilab/math.hpp>
#include <glm/vec3.hpp>
#include <zlib.h>

#include <string>
#include <vector>

namespace gilab::test {

// A small mesh with normals and uv: a bent strip of quads.
struct TestMesh {
    std::vector<Vec3> p, n;
    std::vector<Vec2> uv;
    std::vector<glm::uvec3> tris;
};
inline TestMesh strip(float bend) {
    TestMesh m;
    for (int i = 0; i <= 6; ++i)
        for (int j = 0; j <= 1; ++j) {
            float x = float(i) / 6.f, y = float(j);
            m.p.push_back({x, y, bend * x * x});
            m.n.push_back(glm::normalize(Vec3(-2.f * bend * x, 0.f, 1.f)));
            m.uv.push_back({x, y});
        }
    for (uint32_t i = 0; i < 6; ++i) {
        uint32_t v = 2 * i;
        m.tris.push_back({v, v + 2, v + 3});
        m.tris.push_back({v, v + 3, v + 1});
    }
    return m;
}

template <class T> inline void put(std::string& s, T v) {
    s.append(reinterpret_cast<const char*>(&v), sizeof v);
}

// One mesh's stream: header, then the zlib-compressed body.
inline std::string serialized_mesh(const TestMesh& m, int version, bool dbl,
                                   uint32_t extra_flags = 0) {
    std::string body;
    uint32_t flags = 0x0001 | 0x0002 | (dbl ? 0x2000 : 0x1000) | extra_flags;
    put(body, flags);
    if (version == 4) body += std::string("strip") + '\0';
    put(body, uint64_t(m.p.size()));
    put(body, uint64_t(m.tris.size()));
    auto reals = [&](const float* v, size_t count) {
        for (size_t i = 0; i < count; ++i)
            dbl ? put(body, double(v[i])) : put(body, v[i]);
    };
    reals(&m.p[0].x, 3 * m.p.size());
    reals(&m.n[0].x, 3 * m.n.size());
    reals(&m.uv[0].x, 2 * m.uv.size());
    if (extra_flags & 0x0008) reals(&m.p[0].x, 3 * m.p.size()); // vertex colours
    for (const glm::uvec3& t : m.tris)
        put(body, t);
    uLongf len = compressBound(uLong(body.size()));
    std::string z(len, '\0');
    compress(reinterpret_cast<Bytef*>(z.data()), &len, reinterpret_cast<const Bytef*>(body.data()),
             uLong(body.size()));
    z.resize(len);
    std::string out;
    put(out, uint16_t(0x041C));
    put(out, uint16_t(version));
    return out + z;
}

// Several meshes and the table of their offsets.
inline std::string serialized_file(const std::vector<TestMesh>& meshes, int version, bool dbl) {
    std::string out;
    std::vector<uint64_t> offsets;
    for (const TestMesh& m : meshes) {
        offsets.push_back(out.size());
        out += serialized_mesh(m, version, dbl);
    }
    for (uint64_t o : offsets)
        version >= 4 ? put(out, o) : put(out, uint32_t(o));
    put(out, uint32_t(meshes.size()));
    return out;
}

} // namespace gilab::test
