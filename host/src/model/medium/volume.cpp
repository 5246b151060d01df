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

Color VoxelGrid::lookup(Vec3 u) const {
    if (nearest) {
        Vec3 x = glm::clamp(to_voxel(u), Vec3(0.f), Vec3(res - 1));
        glm::ivec3 i = glm::ivec3(glm::floor(x + 0.5f));
        return voxel(i.x, i.y, i.z);
    }
    Corners k = corners(u);
    if (channels == 1) return Color(k.mix([&](size_t o) { return values[o]; }));
    return k.mix([&](size_t o) { return Color(values[o], values[o + 1], values[o + 2]); });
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
