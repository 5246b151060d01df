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
    glm::ivec3 i0 = glm::min(glm::ivec3(glm::floor(x)), res - 1);
    Vec3 f = x - Vec3(i0);
    Color c(0.f);
    for (int k = 0; k < 8; ++k) {
        glm::ivec3 o((k & 1), (k >> 1) & 1, (k >> 2) & 1);
        float w = (o.x ? f.x : 1.f - f.x) * (o.y ? f.y : 1.f - f.y) * (o.z ? f.z : 1.f - f.z);
        if (w > 0.f) c += w * voxel(i0.x + o.x, i0.y + o.y, i0.z + o.z);
    }
    return c;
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
