#include "model/medium/volume.hpp"

namespace gilab {

Color VoxelGrid::voxel(int x, int y, int z) const {
    x = std::clamp(x, 0, res.x - 1);
    y = std::clamp(y, 0, res.y - 1);
    z = std::clamp(z, 0, res.z - 1);
    size_t i = (size_t(z) * size_t(res.y) + size_t(y)) * size_t(res.x) + size_t(x);
    const float* v = &values[i * size_t(channels)];
    return channels == 1 ? Color(v[0]) : Color(v[0], v[1], v[2]);
}

Vec3 VoxelGrid::to_voxel(Vec3 u) const {
    Vec3 r(res);
    return corner_aligned ? u * (r - 1.f) : u * r - 0.5f;
}

Color VoxelGrid::lookup(Vec3 u) const {
    Vec3 x = glm::clamp(to_voxel(u), Vec3(0.f), Vec3(res - 1));
    if (nearest) {
        glm::ivec3 i = glm::ivec3(glm::floor(x + 0.5f));
        return voxel(i.x, i.y, i.z);
    }
    // x >= 0: truncation is the floor. The eight corners by offsets from one index, the upper
    // ones clamped to the grid (where their weight is zero anyway).
    glm::ivec3 i0 = glm::min(glm::ivec3(x), res - 1);
    glm::ivec3 i1 = glm::min(i0 + 1, res - 1);
    Vec3 f = x - Vec3(i0);
    size_t c = size_t(channels), sy = size_t(res.x) * c, sz = sy * size_t(res.y);
    size_t x0 = size_t(i0.x) * c, x1 = size_t(i1.x) * c;
    size_t y0 = size_t(i0.y) * sy, y1 = size_t(i1.y) * sy;
    size_t z0 = size_t(i0.z) * sz, z1 = size_t(i1.z) * sz;
    const float* v = values.data();
    auto at = [&](size_t o) { return c == 1 ? Color(v[o]) : Color(v[o], v[o + 1], v[o + 2]); };
    auto along_x = [&](size_t yz) { return glm::mix(at(yz + x0), at(yz + x1), f.x); };
    Color c0 = glm::mix(along_x(y0 + z0), along_x(y1 + z0), f.y);
    Color c1 = glm::mix(along_x(y0 + z1), along_x(y1 + z1), f.y);
    return glm::mix(c0, c1, f.z);
}

float VoxelGrid::max_over(Vec3 lo, Vec3 hi) const {
    glm::ivec3 a = glm::clamp(glm::ivec3(glm::floor(to_voxel(lo))), glm::ivec3(0), res - 1);
    glm::ivec3 b = glm::clamp(glm::ivec3(glm::floor(to_voxel(hi))) + 1, glm::ivec3(0), res - 1);
    float m = 0.f;
    for (int z = a.z; z <= b.z; ++z)
        for (int y = a.y; y <= b.y; ++y)
            for (int x = a.x; x <= b.x; ++x)
                m = std::max(m, max_component(voxel(x, y, z)));
    return m;
}

float Volume::max_component_value() const {
    return grid ? grid->max_over(Vec3(0.f), Vec3(1.f)) : max_component(constant);
}

} // namespace gilab
