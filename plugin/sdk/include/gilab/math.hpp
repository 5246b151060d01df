// SPDX-License-Identifier: Apache-2.0
// Vector math shared by the host and the plugins: GLM types plus the conversions to the C ABI.
#pragma once

#include "gilab_api.h"

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace gilab {

using Vec2 = glm::vec2;
using Vec3 = glm::vec3;
using Color = glm::vec3;

constexpr float kPi = 3.14159265358979323846f;
constexpr float kInvPi = 0.31830988618379067154f;
constexpr float kInvFourPi = 0.07957747154594766788f;
constexpr float kInfinity = std::numeric_limits<float>::infinity();

inline Vec3 to_vec(gl_vec3 v) { return {v.x, v.y, v.z}; }
inline gl_vec3 to_gl(Vec3 v) { return {v.x, v.y, v.z}; }
inline Color to_color(gl_color c) { return {c.r, c.g, c.b}; }
inline gl_color to_gl_color(Color c) { return {c.x, c.y, c.z}; }

inline float luminance(Color c) { return 0.212671f * c.x + 0.715160f * c.y + 0.072169f * c.z; }
inline float max_component(Color c) { return std::max(c.x, std::max(c.y, c.z)); }
inline bool is_black(Color c) { return c.x == 0.f && c.y == 0.f && c.z == 0.f; }
inline bool is_finite(Color c) {
    return std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z);
}

// max(0, cos(max(0, theta - beta))) for theta, beta in [0, pi], from their cosines and sines
// (no inverse trigonometry: bounds over cones are evaluated per light-tree node).
inline float cos_bound(float cos_theta, float sin_theta, float cos_beta, float sin_beta) {
    if (cos_theta >= cos_beta) return 1.f; // theta <= beta
    return std::max(0.f, cos_theta * cos_beta + sin_theta * sin_beta);
}
inline float sin_of(float cos_v) { return std::sqrt(std::max(0.f, 1.f - cos_v * cos_v)); }

// The largest cosine between unit vector v and the directions of the cone about unit `axis`
// with half-angle beta (0 when none is within pi/2 of v).
inline float cone_cos_max(Vec3 v, Vec3 axis, float cos_beta, float sin_beta) {
    float c = std::clamp(glm::dot(v, axis), -1.f, 1.f);
    return cos_bound(c, sin_of(c), cos_beta, sin_beta);
}

// Orthonormal basis around a unit normal (Duff et al. 2017, branchless).
struct Frame {
    Vec3 s, t, n;
    explicit Frame(Vec3 normal) : n(normal) {
        float sign = std::copysign(1.f, n.z);
        float a = -1.f / (sign + n.z);
        float b = n.x * n.y * a;
        s = Vec3(1.f + sign * n.x * n.x * a, sign * b, -sign * n.x);
        t = Vec3(b, sign + n.y * n.y * a, -n.y);
    }
    Frame(Vec3 s_axis, Vec3 t_axis, Vec3 normal) : s(s_axis), t(t_axis), n(normal) {}
    Vec3 to_local(Vec3 v) const { return {glm::dot(v, s), glm::dot(v, t), glm::dot(v, n)}; }
    Vec3 to_world(Vec3 v) const { return s * v.x + t * v.y + n * v.z; }
};

// p + offset moved one float step further in the offset's direction (std::nextafter), by
// selects on the bits rather than branches, so that loops over lanes vectorize; unchanged where
// the offset is 0 or the value infinite.
inline float step_past(float po, float offset) {
    uint32_t u;
    std::memcpy(&u, &po, 4);
    uint32_t down = offset < 0.f ? 1u : 0u;
    uint32_t zero = (u << 1) == 0 ? 1u : 0u;               // either zero: to the smallest step
    uint32_t grows = zero | ((u >> 31) == down ? 1u : 0u); // away from zero
    uint32_t v = u + (grows + grows - 1u);                 // one step: +1 or -1 on the bits
    v = zero ? (down << 31) | 1u : v;
    uint32_t keep = (offset == 0.f ? 1u : 0u) | (grows & ((u << 1) == 0xff000000u ? 1u : 0u));
    v = keep ? u : v;
    std::memcpy(&po, &v, 4);
    return po;
}

// Ray origin offset past the error bound of p, on the side of n that w points to
// (pbr-book 4th ed., 6.8.6). Works at any scene scale because the bound scales with p.
inline Vec3 offset_ray_origin(Vec3 p, Vec3 p_error, Vec3 n, Vec3 w) {
    float d = glm::dot(glm::abs(n), p_error);
    d = glm::dot(w, n) < 0.f ? -d : d;
    // Rounded away from p, so that the offset point is never rounded back onto the surface.
    float ox = d * n.x, oy = d * n.y, oz = d * n.z;
    return {step_past(p.x + ox, ox), step_past(p.y + oy, oy), step_past(p.z + oz, oz)};
}

} // namespace gilab
