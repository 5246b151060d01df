#include "geometry.hpp"

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/matrix.hpp>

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

void sphere_tangents(const Shape& s, Vec3 d, Vec3& dpdu, Vec3& dpdv) {
    Vec3 l = sphere_local(s, d);
    float rxy = std::sqrt(l.x * l.x + l.y * l.y), len = glm::length(l);
    float cos_phi = rxy > 0.f ? l.x / rxy : 1.f, sin_phi = rxy > 0.f ? l.y / rxy : 0.f;
    float sin_theta = len > 0.f ? rxy / len : 0.f;
    dpdu = s.rotation * Vec3(-l.y, l.x, 0.f) * (2.f * kPi);
    dpdv = s.rotation * Vec3(l.z * cos_phi, l.z * sin_phi, -s.radius * sin_theta) * kPi;
}

namespace {
glm::mat3 abs_matrix(const glm::mat3& m) {
    return {glm::abs(m[0]), glm::abs(m[1]), glm::abs(m[2])};
}
} // namespace

gl_point instance_point(const Shape& inst, const gl_point& local) {
    glm::mat3 m(inst.to_world), am = abs_matrix(m), ainv = abs_matrix(glm::mat3(inst.from_world));
    Vec3 t(inst.to_world[3]), p_local = to_vec(local.p);
    Vec3 p = m * p_local + t;
    // The local bound carried over, this product's rounding (three products and sums per
    // axis), and Embree's own transform of a spawned origin back into the group's space,
    // expressed in world units again.
    Vec3 err = am * to_vec(local.p_error) + gamma_n(4) * (am * glm::abs(p_local) + glm::abs(t));
    Vec3 back = gamma_n(4) * (ainv * glm::abs(p) + glm::abs(Vec3(inst.from_world[3])));
    err += am * back;
    return {to_gl(p), to_gl(instance_normal(inst, to_vec(local.n))), to_gl(err)};
}

Vec3 instance_vector(const Shape& inst, Vec3 v) { return glm::mat3(inst.to_world) * v; }

Vec3 instance_normal(const Shape& inst, Vec3 n) {
    Vec3 w = glm::transpose(glm::mat3(inst.from_world)) * n;
    float len = glm::length(w);
    return len > 0.f ? w / len : n;
}

void instance_bounds(const Shape& inst, const Shape& proto, Vec3& lo, Vec3& hi) {
    lo = Vec3(kInfinity);
    hi = Vec3(-kInfinity);
    for (int c = 0; c < 8; ++c) {
        Vec3 corner((c & 1) ? proto.bounds_hi.x : proto.bounds_lo.x,
                    (c & 2) ? proto.bounds_hi.y : proto.bounds_lo.y,
                    (c & 4) ? proto.bounds_hi.z : proto.bounds_lo.z);
        Vec3 w = Vec3(inst.to_world * glm::vec4(corner, 1.f));
        lo = glm::min(lo, w);
        hi = glm::max(hi, w);
    }
}

bool is_similarity(const glm::mat3& m, float* area_scale) {
    glm::mat3 g = glm::transpose(m) * m; // s^2 I for a similarity
    float s2 = (g[0][0] + g[1][1] + g[2][2]) / 3.f;
    *area_scale = s2;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            if (std::abs(g[i][j] - (i == j ? s2 : 0.f)) > 1e-5f * s2) return false;
    return true;
}

glm::mat3 rotation_of(const glm::mat3& m) {
    // Newton's iteration for the polar factor, q <- (q + q^-T) / 2, in double: quadratic
    // convergence from m scaled to unit size (a similarity is done after the first step).
    glm::dmat3 q = glm::dmat3(m) / std::cbrt(std::abs(glm::determinant(glm::dmat3(m))));
    for (int i = 0; i < 40; ++i)
        q = 0.5 * (q + glm::transpose(glm::inverse(q)));
    if (glm::determinant(q) < 0.0) q = -q;
    glm::mat3 r(q);
    for (int c = 0; c < 3; ++c)
        for (int k = 0; k < 3; ++k)
            if (!std::isfinite(r[c][k])) return glm::mat3(1.f);
    return r;
}

double instance_area(const Shape& inst, const Shape& proto) {
    float scale;
    if (instance_is_similarity(inst, &scale)) return proto.area * double(scale);
    // cross(M a, M b) = cof(M) cross(a, b), cof(M) = det(M) M^-T.
    glm::dmat3 m(glm::mat3(inst.to_world));
    glm::dmat3 cof = glm::determinant(m) * glm::transpose(glm::inverse(m));
    double area = 0;
    if (proto.kind == Shape::Kind::Sphere) {
        // An ellipsoid has no closed-form area: midpoint quadrature over the unit sphere's
        // (z, phi) parametrization, uniform in area; 256 x 512 cells are accurate to ~1e-6.
        constexpr int kZ = 256, kPhi = 512;
        double r2 = double(proto.radius) * proto.radius, cell = 4.0 * kPi / (kZ * kPhi);
        for (int i = 0; i < kZ; ++i) {
            double z = -1.0 + (i + 0.5) * 2.0 / kZ, rho = std::sqrt(1.0 - z * z);
            for (int j = 0; j < kPhi; ++j) {
                double phi = (j + 0.5) * 2.0 * kPi / kPhi;
                glm::dvec3 n(rho * std::cos(phi), rho * std::sin(phi), z);
                area += glm::length(cof * n) * cell * r2;
            }
        }
        return area;
    }
    for (const glm::uvec3& t : proto.mesh.tris) {
        glm::dvec3 p0(proto.mesh.p[t.x]), p1(proto.mesh.p[t.y]), p2(proto.mesh.p[t.z]);
        area += 0.5 * glm::length(cof * glm::cross(p1 - p0, p2 - p0));
    }
    return area;
}

} // namespace gilab
