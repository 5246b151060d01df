// What Mitsuba's principled and principledthin share: Schlick's Fresnel and its weight, the
// lobes' texture parameters, and the agreement of micro- and macro-surface sides.
#pragma once

#include "model/bsdf/bsdfs.hpp"

namespace gilab::principled {

inline float schlick_weight(float c) {
    float m = std::clamp(1.f - c, 0.f, 1.f);
    return m * m * m * m * m;
}

// Schlick's approximation with Mitsuba's handling of the inside: the transmitted cosine
// decides where the interior is the denser medium seen from.
template <class T> inline T schlick(T r0, float cos_i, float eta) {
    bool outside = cos_i >= 0.f;
    float eta_it = outside ? eta : 1.f / eta, eta_ti = 1.f / eta_it;
    float cos_t = std::sqrt(std::max(0.f, 1.f - (1.f - cos_i * cos_i) * eta_ti * eta_ti));
    float w = eta_it > 1.f ? schlick_weight(std::abs(cos_i)) : schlick_weight(cos_t);
    return r0 + (T(1.f) - r0) * w;
}

inline float r0_of(float eta) { return (eta - 1.f) * (eta - 1.f) / ((eta + 1.f) * (eta + 1.f)); }

// Both directions on the sides of micro-normal m (on the +z side) that reflection or
// refraction needs, seen from wo's side of the macro surface.
inline bool compatible(Vec3 m, Vec3 wo, Vec3 wi, float cos_o, bool reflection) {
    Vec3 ms = cos_o >= 0.f ? m : -m;
    return glm::dot(wo, ms) > 0.f && (reflection ? glm::dot(wi, ms) > 0.f : glm::dot(wi, ms) < 0.f);
}

// GGX roughness from Mitsuba's roughness and anisotropy (alpha = roughness^2, stretched).
inline Microfacet ggx(float roughness, const TexturePtr& anisotropic, const TexturePoint& uv) {
    float r2 = roughness * roughness, ax = std::max(0.001f, r2), ay = ax;
    if (anisotropic) {
        float aspect = std::sqrt(1.f - 0.9f * anisotropic->eval_1(uv));
        ax = std::max(0.001f, r2 / aspect);
        ay = std::max(0.001f, r2 * aspect);
    }
    return Microfacet{Microfacet::Type::GGX, ax, ay};
}

// The retro-reflective diffuse term (f_diff + f_retro, optionally flattened toward the fake
// subsurface term) for cosines cos_a, cos_b of the two directions and cos_d to the half vector.
inline float diffuse_term(float roughness, float cos_a, float cos_b, float cos_d, float flatness,
                          bool has_flatness) {
    float Fa = schlick_weight(std::abs(cos_a)), Fb = schlick_weight(std::abs(cos_b));
    float f_diff = (1.f - 0.5f * Fa) * (1.f - 0.5f * Fb);
    float Rr = 2.f * roughness * cos_d * cos_d;
    float f = f_diff + Rr * (Fa + Fb + Fa * Fb * (Rr - 1.f));
    if (!has_flatness) return f;
    float Fss90 = Rr / 2.f;
    float Fss = (1.f + (Fss90 - 1.f) * Fa) * (1.f + (Fss90 - 1.f) * Fb);
    float f_ss = 1.25f * (Fss * (1.f / (std::abs(cos_a) + std::abs(cos_b)) - 0.5f) + 0.5f);
    return f + (f_ss - f) * flatness;
}

// The sheen colour: white, or tinted toward the base colour's hue.
inline Color sheen_color(Color base, const TexturePtr& tint, const TexturePoint& uv) {
    if (!tint) return Color(1.f);
    float lum = luminance(base);
    Color c_tint = lum > 0.f ? base / lum : Color(1.f);
    return Color(1.f) + (c_tint - Color(1.f)) * tint->eval_1(uv);
}

} // namespace gilab::principled
