#include "model/curves.hpp"

#include <cmath>
#include <limits>

namespace gilab {

namespace {

Vec3 xyz(const glm::vec4& q) { return {q.x, q.y, q.z}; }

// Mitsuba's frame about the tangent, from which u is measured: `rot` is the projection of +z
// onto the normal plane (+y where the tangent is along z), `rad` = rot x tangent.
void normal_plane(Vec3 t, Vec3& rot, Vec3& rad) {
    Vec3 g = Vec3(0.f, 0.f, 1.f) - t * t.z;
    float len = glm::length(g);
    rot = std::abs(t.z) < 1.f && len > 0.f ? g / len : Vec3(0.f, 1.f, 0.f);
    rad = glm::cross(rot, t);
}

// The third derivative of a B-spline segment's centre (constant over the segment).
Vec3 bspline_dddc(const Curves& cv, uint32_t seg) {
    const glm::vec4* q = cv.control.data() + cv.segments[seg];
    return -xyz(q[0]) + 3.f * xyz(q[1]) - 3.f * xyz(q[2]) + xyz(q[3]);
}

// d(rad)/dv of the unit radial direction `rad` carried along the centre line by its
// Frenet-Serret frame (Mitsuba's parameterization of the tube); zero where the line is straight.
Vec3 radial_derivative(const CurveFrame& f, Vec3 dddc, Vec3 rad) {
    float speed = glm::length(f.dc);
    Vec3 b = glm::cross(f.dc, f.ddc);
    float blen = glm::length(b);
    float kappa = blen / (speed * speed * speed);
    if (!(kappa > 1e-7f) || !(speed > 0.f)) return Vec3(0.f);
    float tau = blen < 1e-6f || glm::length(dddc) < 1e-6f ? 0.f : glm::dot(dddc, b) / (blen * blen);
    Vec3 t = f.dc / speed, n = glm::normalize(glm::cross(b, f.dc)), bn = glm::cross(t, n);
    float cos_t = glm::dot(n, rad), sin_t = glm::dot(bn, rad);
    return speed * cos_t * (-kappa * t + tau * bn) - speed * sin_t * tau * n;
}

constexpr float gamma_32 = 32.f * 0.5f * std::numeric_limits<float>::epsilon();

} // namespace

CurveFrame curve_at(const Curves& cv, uint32_t seg, float v) {
    const glm::vec4* q = cv.control.data() + cv.segments[seg];
    CurveFrame f;
    if (cv.basis == Curves::Basis::Linear) {
        f.c = glm::mix(xyz(q[0]), xyz(q[1]), v);
        f.dc = xyz(q[1]) - xyz(q[0]);
        f.ddc = Vec3(0.f);
        f.r = q[0].w + (q[1].w - q[0].w) * v;
        f.dr = q[1].w - q[0].w;
        return f;
    }
    // The uniform cubic B-spline basis and its first two derivatives.
    float w = 1.f - v, v2 = v * v, v3 = v2 * v;
    float b[4] = {w * w * w / 6.f, (3.f * v3 - 6.f * v2 + 4.f) / 6.f,
                  (-3.f * v3 + 3.f * v2 + 3.f * v + 1.f) / 6.f, v3 / 6.f};
    float d[4] = {-0.5f * w * w, 0.5f * (3.f * v2 - 4.f * v), 0.5f * (-3.f * v2 + 2.f * v + 1.f),
                  0.5f * v2};
    float dd[4] = {w, 3.f * v - 2.f, 1.f - 3.f * v, v};
    f.c = f.dc = f.ddc = Vec3(0.f);
    f.r = f.dr = 0.f;
    for (int i = 0; i < 4; ++i) {
        f.c += b[i] * xyz(q[i]);
        f.dc += d[i] * xyz(q[i]);
        f.ddc += dd[i] * xyz(q[i]);
        f.r += b[i] * q[i].w;
        f.dr += d[i] * q[i].w;
    }
    return f;
}

CurveSurface curve_surface(const Curves& cv, uint32_t seg, float v, Vec3 p) {
    CurveFrame f = curve_at(cv, seg, v);
    float speed = glm::length(f.dc);
    Vec3 t = speed > 0.f ? f.dc / speed : Vec3(0.f, 0.f, 1.f);
    Vec3 rot, rad_axis;
    normal_plane(t, rot, rad_axis);
    Vec3 off = p - f.c;
    CurveSurface s;
    s.err = gamma_32 * (glm::abs(p) + Vec3(f.r)) + Vec3(1e-4f * f.r);
    // Embree's parameter on a linear curve is the touching sphere's, whose centre the normal
    // passes through; on a B-spline the normal is Mitsuba's, of its tube about the centre line.
    Vec3 n = cv.basis == Curves::Basis::Linear
                 ? off
                 : (speed * speed - glm::dot(off, f.ddc)) * off - (f.dr * f.r) * f.dc;
    float nlen = glm::length(n);
    s.n = nlen > 0.f ? n / nlen : rad_axis;
    float olen = glm::length(off);
    Vec3 offn = olen > 0.f ? off / olen : rad_axis;
    float phi = std::atan2(glm::dot(rot, offn), glm::dot(rad_axis, offn));
    if (phi < 0.f) phi += 2.f * kPi;
    float nseg = float(cv.segment_count());
    s.uv = Vec2(phi * (0.5f * kInvPi), (v + float(seg)) / nseg);
    if (cv.basis == Curves::Basis::Linear) {
        s.dpdu = 2.f * kPi * glm::cross(t, off);
        s.dpdv = nseg * (f.dc + f.dr * offn);
    } else {
        Vec3 rad = std::cos(phi) * rad_axis + std::sin(phi) * rot;
        s.dpdu = (2.f * kPi * f.r) * glm::cross(t, rad);
        s.dpdv =
            nseg * (f.dc + f.dr * rad + f.r * radial_derivative(f, bspline_dddc(cv, seg), rad));
    }
    return s;
}

double build_curve_area(Curves& cv) {
    std::vector<double> areas;
    areas.reserve(cv.segment_count() * Curves::kCells);
    for (uint32_t seg = 0; seg < cv.segment_count(); ++seg)
        for (int k = 0; k < Curves::kCells; ++k) {
            CurveFrame f = curve_at(cv, seg, (float(k) + 0.5f) / Curves::kCells);
            double dl = std::sqrt(double(glm::dot(f.dc, f.dc)) + double(f.dr) * f.dr);
            areas.push_back(2.0 * kPi * std::max(0.f, f.r) * dl / Curves::kCells);
        }
    cv.cells.build(areas);
    return cv.cells.total;
}

gl_point sample_curve_point(const Curves& cv, Vec2 u, float u_cell) {
    float pmf;
    size_t cell = cv.cells.sample(u_cell, &pmf);
    uint32_t seg = uint32_t(cell / Curves::kCells);
    float v = (float(cell % Curves::kCells) + u.x) / Curves::kCells;
    CurveFrame f = curve_at(cv, seg, v);
    Vec3 t = glm::normalize(f.dc), rot, rad_axis;
    normal_plane(t, rot, rad_axis);
    float phi = 2.f * kPi * u.y;
    Vec3 p = f.c + f.r * (std::cos(phi) * rad_axis + std::sin(phi) * rot);
    CurveSurface s = curve_surface(cv, seg, v, p);
    return {to_gl(p), to_gl(s.n), to_gl(s.err)};
}

void curve_bounds(const Curves& cv, Vec3& lo, Vec3& hi) {
    lo = Vec3(kInfinity);
    hi = Vec3(-kInfinity);
    for (const glm::vec4& q : cv.control) {
        lo = glm::min(lo, xyz(q) - Vec3(q.w));
        hi = glm::max(hi, xyz(q) + Vec3(q.w));
    }
}

} // namespace gilab
