#include "geometry.hpp"

#include <cmath>
#include <limits>

namespace gilab {

namespace {
// pbrt's gamma(n): bound on the relative error of n floating-point operations.
constexpr float gamma_n(int n) {
    constexpr float eps = std::numeric_limits<float>::epsilon() * 0.5f;
    return (n * eps) / (1 - n * eps);
}
} // namespace

TriangleRecord triangle_record(const Shape& s, uint32_t prim) {
    const glm::uvec3& t = s.mesh.tris[prim];
    Vec3 p0 = s.mesh.p[t.x], p1 = s.mesh.p[t.y], p2 = s.mesh.p[t.z];
    TriangleRecord r;
    r.p0 = p0;
    r.e1 = p1 - p0;
    r.e2 = p2 - p0;
    Vec3 n = glm::cross(r.e1, r.e2);
    float len2 = glm::dot(n, n);
    n = len2 > 0.f ? n * (1.f / std::sqrt(len2)) : Vec3(0.f, 0.f, 1.f);
    r.ng = s.flip_normals ? -n : n;
    // With every coordinate at most m in magnitude, p0 + b1 e1 + b2 e2 (edges rounded once,
    // then two products and two sums) is within 3 gamma(5) m of the exact interpolation.
    // Embree's own ray-triangle test rounds relative to the same m on every axis, which is
    // another gamma(7) m: without it a point on an axis-aligned plane through 0 would get no
    // offset at all. 4 gamma(7) m covers both.
    Vec3 a = glm::max(glm::abs(p0), glm::max(glm::abs(p1), glm::abs(p2)));
    r.err = 4.f * gamma_n(7) * std::max(a.x, std::max(a.y, a.z));
    r.v = t;
    return r;
}

gl_point shape_point(const Shape& s, uint32_t prim, float b1, float b2) {
    return triangle_point(triangle_record(s, prim), b1, b2);
}

gl_point sphere_point(const Shape& s, Vec3 d) {
    Vec3 n = glm::normalize(d);
    Vec3 p = s.center + s.radius * n;
    Vec3 err = gamma_n(5) * (glm::abs(p) + glm::abs(s.center) + Vec3(s.radius));
    if (s.flip_normals) n = -n;
    return {to_gl(p), to_gl(n), to_gl(err)};
}

} // namespace gilab
