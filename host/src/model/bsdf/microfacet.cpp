#include "model/bsdf/microfacet.hpp"

#include <cmath>

namespace gilab {

namespace {

// Inverse error function (Giles 2010, single precision).
float erfinv(float x) {
    float w = -std::log(std::max(1e-30f, (1.f - x) * (1.f + x))), p;
    if (w < 5.f) {
        w -= 2.5f;
        p = 2.81022636e-08f;
        p = 3.43273939e-07f + p * w;
        p = -3.5233877e-06f + p * w;
        p = -4.39150654e-06f + p * w;
        p = 0.00021858087f + p * w;
        p = -0.00125372503f + p * w;
        p = -0.00417768164f + p * w;
        p = 0.246640727f + p * w;
        p = 1.50140941f + p * w;
    } else {
        w = std::sqrt(w) - 3.f;
        p = -0.000200214257f;
        p = 0.000100950558f + p * w;
        p = 0.00134934322f + p * w;
        p = -0.00367342844f + p * w;
        p = 0.00573950773f + p * w;
        p = -0.0076224613f + p * w;
        p = 0.00943887047f + p * w;
        p = 1.00167406f + p * w;
        p = 2.83297682f + p * w;
    }
    return p * x;
}

// Slopes (x, y) of a micro-normal visible from a direction at cos_t to the normal of the
// unit-roughness Beckmann surface, azimuth along +x. The x slope inverts the marginal CDF
// C(x) = (c (1 + erf x) + e^{-x^2} / sqrt(pi)) / (c (1 + erf c) + e^{-c^2} / sqrt(pi)),
// c = cot(theta), by safeguarded Newton steps; y is an independent normal variate.
Vec2 beckmann_visible_slopes(float cos_t, Vec2 u) {
    constexpr double kInvSqrtPi = 0.56418958354775628695;
    float y = erfinv(2.f * u.y - 1.f);
    if (cos_t > 0.99999f) { // normal incidence: the plain Gaussian
        float r = std::sqrt(-std::log(std::max(1e-30f, 1.f - u.x)));
        return {r * std::cos(2.f * kPi * u.y), r * std::sin(2.f * kPi * u.y)};
    }
    double sin_t = std::sqrt(std::max(0.0, 1.0 - double(cos_t) * cos_t));
    double c = cos_t / sin_t;
    auto unnorm = [&](double x) { return c * (1.0 + std::erf(x)) + std::exp(-x * x) * kInvSqrtPi; };
    double norm = unnorm(c), target = double(u.x) * norm;
    double lo = -8.0, hi = c, x = std::min(c - 1e-3, 0.0);
    for (int i = 0; i < 60; ++i) {
        double f = unnorm(x) - target;
        if (std::abs(f) < 1e-9 * norm) break;
        if (f > 0)
            hi = x;
        else
            lo = x;
        double df = 2.0 * (c - x) * std::exp(-x * x) * kInvSqrtPi; // derivative of unnorm
        double next = df > 0 ? x - f / df : 0.5 * (lo + hi);
        x = (next > lo && next < hi) ? next : 0.5 * (lo + hi);
        if (hi - lo < 1e-9) break;
    }
    return {float(x), y};
}

} // namespace

float Microfacet::D(Vec3 m) const {
    if (m.z <= 0.f) return 0.f;
    float x = m.x / alpha_u, y = m.y / alpha_v, z2 = m.z * m.z;
    if (type == Type::Beckmann) {
        float e = std::exp(-(x * x + y * y) / z2);
        return e / (kPi * alpha_u * alpha_v * z2 * z2);
    }
    float d = x * x + y * y + z2;
    return 1.f / (kPi * alpha_u * alpha_v * d * d);
}

float Microfacet::D_max(float cos_min) const {
    // D is at most (a_max / a_min) times the isotropic D of roughness a_max (each slope
    // divided by the larger alpha is smaller), a function of the angle alone: GGX's falls with
    // it for a < 1 and rises for a > 1; Beckmann's, of t = tan^2, peaks at t = 2 a^2 - 1.
    float lo = std::min(alpha_u, alpha_v), a = std::max(alpha_u, alpha_v), a2 = a * a;
    float c2 = std::clamp(cos_min, 0.f, 1.f);
    c2 *= c2;
    float t_min = c2 > 0.f ? (1.f - c2) / c2 : kInfinity;
    float d;
    if (type == Type::GGX) {
        if (a >= 1.f) return (a / lo) * a2 * kInvPi; // at the horizon: 1 / (pi a^2 (1/a^2)^2)
        float k = 1.f + t_min / a2;
        d = c2 > 0.f ? 1.f / (kPi * a2 * c2 * c2 * k * k) : 0.f;
    } else {
        float t = std::max(t_min, 2.f * a2 - 1.f);
        d = std::isfinite(t) ? std::exp(-t / a2) * (1.f + t) * (1.f + t) / (kPi * a2) : 0.f;
    }
    return (a / lo) * d;
}

float Microfacet::reflection_bound(Vec3 wo, Vec3 axis, float cos_beta, float sin_beta) const {
    if (wo.z <= 0.f || cone_cos_max(Vec3(0.f, 0.f, 1.f), axis, cos_beta, sin_beta) <= 0.f)
        return 0.f;
    // wi is wo mirrored about m, and r = reflect_z(wo) wo mirrored about z: the two mirrorings
    // differ by a rotation of twice the angle between m and z, so wi is at most that far from
    // r, and m at least half wi's smallest angle to r from z (a right angle at most: fewer).
    Vec3 r(-wo.x, -wo.y, wo.z);
    float cos_phi = cone_cos_max(r, axis, cos_beta, sin_beta);
    return D_max(std::sqrt(0.5f * (1.f + cos_phi))) / (4.f * wo.z);
}

float Microfacet::G1(Vec3 v, Vec3 m) const {
    if (glm::dot(v, m) * v.z <= 0.f) return 0.f;
    float xy_alpha_2 = (alpha_u * v.x) * (alpha_u * v.x) + (alpha_v * v.y) * (alpha_v * v.y);
    float tan_alpha_2 = xy_alpha_2 / (v.z * v.z); // (alpha tan theta)^2
    if (!(tan_alpha_2 > 0.f)) return 1.f;
    if (type == Type::Beckmann) { // Smith's exact Lambda, consistent with sample_visible
        double a = 1.0 / std::sqrt(double(tan_alpha_2));
        if (a > 6.0) return 1.f;
        double lambda =
            0.5 * (std::erf(a) - 1.0) + std::exp(-a * a) / (2.0 * a * 1.7724538509055160);
        return float(1.0 / (1.0 + lambda));
    }
    return 2.f / (1.f + std::sqrt(1.f + tan_alpha_2));
}

Vec3 Microfacet::sample_visible(Vec3 v, Vec2 u) const {
    // stretch to the unit-roughness configuration
    Vec3 vs = glm::normalize(Vec3(alpha_u * v.x, alpha_v * v.y, v.z));
    Vec3 m;
    if (type == Type::GGX) { // Heitz 2018: a point on the projected hemisphere
        float lensq = vs.x * vs.x + vs.y * vs.y;
        Vec3 t1 = lensq > 0.f ? Vec3(-vs.y, vs.x, 0.f) / std::sqrt(lensq) : Vec3(1.f, 0.f, 0.f);
        Vec3 t2 = glm::cross(vs, t1);
        float r = std::sqrt(u.x), phi = 2.f * kPi * u.y;
        float p1 = r * std::cos(phi), p2 = r * std::sin(phi);
        float s = 0.5f * (1.f + vs.z);
        p2 = (1.f - s) * std::sqrt(std::max(0.f, 1.f - p1 * p1)) + s * p2;
        m = p1 * t1 + p2 * t2 + std::sqrt(std::max(0.f, 1.f - p1 * p1 - p2 * p2)) * vs;
        m = Vec3(alpha_u * m.x, alpha_v * m.y, std::max(1e-6f, m.z));
    } else { // Heitz and d'Eon 2014: slopes, rotated to the direction's azimuth
        float cos_t = std::clamp(vs.z, -1.f, 1.f);
        Vec2 sl = beckmann_visible_slopes(cos_t, u);
        float rxy = std::sqrt(vs.x * vs.x + vs.y * vs.y);
        float cphi = rxy > 0.f ? vs.x / rxy : 1.f, sphi = rxy > 0.f ? vs.y / rxy : 0.f;
        float sx = cphi * sl.x - sphi * sl.y, sy = sphi * sl.x + cphi * sl.y;
        m = Vec3(-sx * alpha_u, -sy * alpha_v, 1.f);
    }
    return glm::normalize(m);
}

float Microfacet::pdf_visible(Vec3 v, Vec3 m) const {
    if (v.z == 0.f) return 0.f;
    return G1(v, m) * std::max(0.f, glm::dot(v, m)) * D(m) / std::abs(v.z);
}

float fresnel_dielectric(float cos_i, float eta, float& cos_t, float& eta_ti) {
    bool outside = cos_i >= 0.f;
    float eta_it = outside ? eta : 1.f / eta;
    eta_ti = 1.f / eta_it;
    float sin2_t = eta_ti * eta_ti * std::max(0.f, 1.f - cos_i * cos_i);
    if (sin2_t >= 1.f) {
        cos_t = 0.f;
        return 1.f;
    }
    float ci = std::abs(cos_i), ct = std::sqrt(1.f - sin2_t);
    float rs = (ci - eta_it * ct) / (ci + eta_it * ct);
    float rp = (eta_it * ci - ct) / (eta_it * ci + ct);
    cos_t = outside ? -ct : ct;
    return 0.5f * (rs * rs + rp * rp);
}

Color fresnel_conductor(float cos_i, Color eta, Color k) {
    float c2 = cos_i * cos_i, s2 = 1.f - c2, s4 = s2 * s2;
    Color out;
    for (int ch = 0; ch < 3; ++ch) {
        float e2 = eta[ch] * eta[ch], k2 = k[ch] * k[ch];
        float t0 = e2 - k2 - s2;
        float a2b2 = std::sqrt(std::max(0.f, t0 * t0 + 4.f * e2 * k2));
        float a = std::sqrt(std::max(0.f, 0.5f * (a2b2 + t0)));
        float t1 = a2b2 + c2, t2 = 2.f * a * cos_i;
        float rs = (t1 - t2) / (t1 + t2);
        float t3 = c2 * a2b2 + s4, t4 = t2 * s2;
        float rp = rs * (t3 - t4) / (t3 + t4);
        out[ch] = 0.5f * (rs + rp);
    }
    return out;
}

float fresnel_diffuse_reflectance(float eta) {
    if (eta < 1.f) return -1.4399f * eta * eta + 0.7099f * eta + 0.6681f + 0.0636f / eta;
    float i = 1.f / eta, i2 = i * i, i3 = i2 * i, i4 = i3 * i, i5 = i4 * i;
    return 0.919317f - 3.4793f * i + 6.75335f * i2 - 7.80989f * i3 + 4.98554f * i4 - 1.36881f * i5;
}

} // namespace gilab
