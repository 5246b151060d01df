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
    // The same for a one-channel grid, as one value (inline: the tracking loops' lookup).
    float lookup_grey(Vec3 u) const;
    // The largest channel of every value trilinear interpolation can give inside the box
    // [lo, hi] of the unit cube: the largest voxel of those that weigh on it.
    float max_over(Vec3 lo, Vec3 hi) const;
    // Voxel coordinates (continuous, before clamping) of unit-cube point u.
    Vec3 to_voxel(Vec3 u) const {
        Vec3 r(res);
        return corner_aligned ? u * (r - 1.f) : u * r - 0.5f;
    }

    // The eight voxels around a point (clamped to the grid's edges) and the weights of
    // trilinear interpolation between them.
    struct Corners {
        size_t x0, x1, y0, y1, z0, z1; // offsets into the values
        Vec3 f;                        // the weights of the upper corners
        // The interpolation of at(offset), a voxel's value (a float or a colour).
        template <class At> auto mix(At&& at) const {
            auto along_x = [&](size_t yz) { return glm::mix(at(yz + x0), at(yz + x1), f.x); };
            auto c0 = glm::mix(along_x(y0 + z0), along_x(y1 + z0), f.y);
            auto c1 = glm::mix(along_x(y0 + z1), along_x(y1 + z1), f.y);
            return glm::mix(c0, c1, f.z);
        }
    };
    Corners corners(Vec3 u) const {
        Vec3 x = glm::clamp(to_voxel(u), Vec3(0.f), Vec3(res - 1));
        // x >= 0: truncation is the floor. The upper corners are clamped to the grid (where
        // their weight is zero anyway).
        glm::ivec3 i0 = glm::min(glm::ivec3(x), res - 1);
        glm::ivec3 i1 = glm::min(i0 + 1, res - 1);
        size_t c = size_t(channels), sy = size_t(res.x) * c, sz = sy * size_t(res.y);
        return {size_t(i0.x) * c,  size_t(i1.x) * c,  size_t(i0.y) * sy, size_t(i1.y) * sy,
                size_t(i0.z) * sz, size_t(i1.z) * sz, x - Vec3(i0)};
    }
};

inline float VoxelGrid::lookup_grey(Vec3 u) const {
    if (nearest) return lookup(u).x;
    return corners(u).mix([&](size_t o) { return values[o]; });
}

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
