// SPDX-License-Identifier: Apache-2.0
// Warping functions from the unit square to common domains, with their densities.
// Shared by the host (emitters, BSDFs) and by plugins (their own sampling decisions).
#pragma once

#include "math.hpp"

namespace gilab {

// sin and cos on [-pi/4, pi/4] by their Taylor polynomials (error below 2e-9): cheaper than
// sincosf, and loops over lanes vectorize them.
inline float sin_quarter(float a) {
    float a2 = a * a;
    return a *
           (1.f + a2 * (-1.f / 6 + a2 * (1.f / 120 + a2 * (-1.f / 5040 + a2 * (1.f / 362880)))));
}
inline float cos_quarter(float a) {
    float a2 = a * a;
    return 1.f + a2 * (-0.5f + a2 * (1.f / 24 + a2 * (-1.f / 720 + a2 * (1.f / 40320))));
}

// cos and sin of the angle 2 pi u, u in [0, 1], by the quarter polynomials: the quadrant k
// of u + 1/8 and the angle within it, in [-pi/4, pi/4], give them by a swap and signs.
inline void cos_sin_turn(float u, float& c, float& s) {
    float q = 4.f * u + 0.5f, k = std::floor(q);
    float a = (q - k - 0.5f) * (kPi / 2.f), ca = cos_quarter(a), sa = sin_quarter(a);
    int quadrant = int(k) & 3;
    bool odd = (quadrant & 1) != 0, neg_c = quadrant == 1 || quadrant == 2, neg_s = quadrant >= 2;
    float cc = odd ? sa : ca, ss = odd ? ca : sa;
    c = neg_c ? -cc : cc, s = neg_s ? -ss : ss;
}

// Shirley and Chiu's concentric map from the square to the unit disk, on plain floats with
// selects for its branches, so that loops over lanes vectorize it. The angle within the
// wedge is in [-pi/4, pi/4]; the other wedge pair swaps sin and cos.
inline void concentric_disk(float u1, float u2, float& x, float& y) {
    float dx = 2.f * u1 - 1.f, dy = 2.f * u2 - 1.f;
    bool wide = std::abs(dx) > std::abs(dy);
    float r = wide ? dx : dy, ratio = wide ? dy / dx : dx / dy;
    ratio = std::max(std::abs(dx), std::abs(dy)) == 0.f ? 0.f : ratio;
    float a = (kPi / 4.f) * ratio, sn = sin_quarter(a), cs = cos_quarter(a);
    x = r * (wide ? cs : sn), y = r * (wide ? sn : cs);
}
inline Vec2 square_to_uniform_disk_concentric(Vec2 u) {
    Vec2 d;
    concentric_disk(u.x, u.y, d.x, d.y);
    return d;
}

// Cosine-weighted hemisphere around +z: pdf = cos(theta) / pi.
inline void cosine_hemisphere_lanes(float u1, float u2, float& x, float& y, float& z) {
    concentric_disk(u1, u2, x, y);
    z = std::sqrt(std::max(0.f, 1.f - x * x - y * y));
}
inline Vec3 square_to_cosine_hemisphere(Vec2 u) {
    Vec3 w;
    cosine_hemisphere_lanes(u.x, u.y, w.x, w.y, w.z);
    return w;
}
inline float cosine_hemisphere_pdf(Vec3 local) { return local.z > 0.f ? local.z * kInvPi : 0.f; }

// Frame(n).to_world on plain floats, for loops over lanes.
inline void frame_to_world_lanes(float nx, float ny, float nz, float lx, float ly, float lz,
                                 float& wx, float& wy, float& wz) {
    float sign = std::copysign(1.f, nz), fa = -1.f / (sign + nz), fb = nx * ny * fa;
    float sx = 1.f + sign * nx * nx * fa, sy = sign * fb, sz = -sign * nx;
    float tx = fb, ty = sign + ny * ny * fa, tz = -ny;
    wx = sx * lx + tx * ly + nx * lz, wy = sy * lx + ty * ly + ny * lz;
    wz = sz * lx + tz * ly + nz * lz;
}

inline Vec3 square_to_uniform_sphere(Vec2 u) {
    float z = 1.f - 2.f * u.x;
    float r = std::sqrt(std::max(0.f, 1.f - z * z));
    float phi = 2.f * kPi * u.y;
    return {r * std::cos(phi), r * std::sin(phi), z};
}
inline float uniform_sphere_pdf() { return 1.f / (4.f * kPi); }

inline Vec3 square_to_uniform_hemisphere(Vec2 u) {
    float z = u.x;
    float r = std::sqrt(std::max(0.f, 1.f - z * z));
    float phi = 2.f * kPi * u.y;
    return {r * std::cos(phi), r * std::sin(phi), z};
}
inline float uniform_hemisphere_pdf() { return 1.f / (2.f * kPi); }

// Uniform point in the cone of directions within cos_max of +z.
inline Vec3 square_to_uniform_cone(Vec2 u, float cos_max) {
    float cos_t = (1.f - u.x) + u.x * cos_max;
    float sin_t = std::sqrt(std::max(0.f, 1.f - cos_t * cos_t));
    float phi = 2.f * kPi * u.y;
    return {sin_t * std::cos(phi), sin_t * std::sin(phi), cos_t};
}
inline float uniform_cone_pdf(float cos_max) { return 1.f / (2.f * kPi * (1.f - cos_max)); }

// Barycentric coordinates (b1, b2) uniformly distributed over a triangle.
inline Vec2 square_to_uniform_triangle(Vec2 u) {
    float su = std::sqrt(u.x);
    return {1.f - su, u.y * su};
}

// Solid-angle density from an area density at distance `dist` seen under |cos| at the target.
inline float area_to_solid_angle(float pdf_area, float dist, float abs_cos) {
    return abs_cos > 0.f ? pdf_area * dist * dist / abs_cos : 0.f;
}

} // namespace gilab
