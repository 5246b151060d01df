// Warping functions from the unit square to common domains, with their densities.
// Shared by the host (emitters, BSDFs) and by plugins (their own sampling decisions).
#pragma once

#include "math.hpp"

namespace gilab {

inline Vec2 square_to_uniform_disk_concentric(Vec2 u) {
    float x = 2.f * u.x - 1.f, y = 2.f * u.y - 1.f;
    if (x == 0.f && y == 0.f) return {0.f, 0.f};
    float r, phi;
    if (std::abs(x) > std::abs(y)) {
        r = x;
        phi = (kPi / 4.f) * (y / x);
    } else {
        r = y;
        phi = (kPi / 2.f) - (kPi / 4.f) * (x / y);
    }
    return {r * std::cos(phi), r * std::sin(phi)};
}

// Cosine-weighted hemisphere around +z: pdf = cos(theta) / pi.
inline Vec3 square_to_cosine_hemisphere(Vec2 u) {
    Vec2 d = square_to_uniform_disk_concentric(u);
    float z = std::sqrt(std::max(0.f, 1.f - d.x * d.x - d.y * d.y));
    return {d.x, d.y, z};
}
inline float cosine_hemisphere_pdf(Vec3 local) { return local.z > 0.f ? local.z * kInvPi : 0.f; }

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
