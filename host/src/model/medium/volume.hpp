// A field of colours over space, as Mitsuba's <volume>s give a medium's sigma_t and albedo:
// constant, or a grid of voxels interpolated trilinearly. A volume covers its region, the
// unit cube [0, 1]^3 of its own space placed by to_world (Mitsuba 3's bounding box, which
// clips a heterogeneous medium), or the grid's own box where the file's bounds are used.
#pragma once

#include <gilab/math.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include <memory>
#include <vector>

namespace gilab {

struct VoxelGrid {
    glm::ivec3 res{1};
    int channels = 1;          // 1 (the same value in every colour channel) or 3
    std::vector<float> values; // ((z * ny + y) * nx + x) * channels + c
    // Where voxel values sit in the unit cube: Mitsuba 3 puts voxel i's value at its centre,
    // (i + 0.5) / res; Mitsuba 0.6 at the corners, i / (res - 1).
    bool corner_aligned = false;
    bool nearest = false; // the nearest voxel's value instead of trilinear interpolation

    Color voxel(int x, int y, int z) const;
    // The trilinear value at unit-cube point u, clamped to the grid's edges.
    Color lookup(Vec3 u) const;
    // The largest channel of every value trilinear interpolation can give inside the box
    // [lo, hi] of the unit cube: the largest voxel of those that weigh on it.
    float max_over(Vec3 lo, Vec3 hi) const;
    // Voxel coordinates (continuous, before clamping) of unit-cube point u.
    Vec3 to_voxel(Vec3 u) const;
};

// The first three rows of m (v, w), written out: glm's mat4 product stayed a call in the
// tracking queries, two a query, and took 9 % of volpath in the peer smoke.
inline Vec3 transformed(const glm::mat4& m, Vec3 v, float w) {
    return {m[0][0] * v.x + m[1][0] * v.y + m[2][0] * v.z + m[3][0] * w,
            m[0][1] * v.x + m[1][1] * v.y + m[2][1] * v.z + m[3][1] * w,
            m[0][2] * v.x + m[1][2] * v.y + m[2][2] * v.z + m[3][2] * w};
}

struct Volume {
    Color constant{0.f};                   // where there is no grid
    std::shared_ptr<const VoxelGrid> grid; // may be null
    glm::mat4 to_local{1.f};               // world -> the unit cube of the region
    Vec3 lo{0.f}, hi{1.f};                 // world box around the region

    Color eval(Vec3 p) const {
        if (!grid) return constant;
        return grid->lookup(transformed(to_local, p, 1.f));
    }
    float max_component_value() const; // over the whole region
};

} // namespace gilab
