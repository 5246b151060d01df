// Microfacet distributions (Beckmann and GGX, anisotropic), Smith masking, and sampling of
// the normals visible from a direction (Heitz and d'Eon 2014; Heitz 2018 for GGX). Local
// frame: z is the macro-surface normal.
#pragma once

#include <gilab/math.hpp>

namespace gilab {

struct Microfacet {
    enum class Type { Beckmann, GGX };
    Type type = Type::Beckmann;
    float alpha_u = 0.1f, alpha_v = 0.1f;

    // Density of micro-normals m, projected: integrates D(m) m.z to 1.
    float D(Vec3 m) const;
    // Smith's masking of direction v by micro-normal m (0 from the wrong side).
    float G1(Vec3 v, Vec3 m) const;
    float G(Vec3 a, Vec3 b, Vec3 m) const { return G1(a, m) * G1(b, m); }
    // A micro-normal visible from v (v.z > 0), distributed as pdf_visible.
    Vec3 sample_visible(Vec3 v, Vec2 u) const;
    // D_v(m) = G1(v, m) max(0, v.m) D(m) / v.z.
    float pdf_visible(Vec3 v, Vec3 m) const;
    // An upper bound on D(m) over the micro-normals at most acos(cos_min) from z.
    float D_max(float cos_min) const;
    // An upper bound on D(m) / (4 wo.z) over wi in the cone (axis, beta), m = wi + wo
    // normalised: a reflection lobe's f |cos wi| / (F G), for bounds on a cluster of lights.
    float reflection_bound(Vec3 wo, Vec3 axis, float cos_beta, float sin_beta) const;
};

// Fresnel reflectance of a dielectric interface seen under cos_i from the side it points to
// (cos_i < 0: from inside), eta = interior over exterior IOR. cos_t receives the signed cosine
// of the refracted direction (opposite to cos_i; 0 under total internal reflection) and
// eta_ti the IOR of the incident side over the transmitted side's.
float fresnel_dielectric(float cos_i, float eta, float& cos_t, float& eta_ti);
inline float fresnel_dielectric(float cos_i, float eta) {
    float c, e;
    return fresnel_dielectric(cos_i, eta, c, e);
}
// Unpolarized reflectance of a conductor with complex IOR eta + i k, per channel.
Color fresnel_conductor(float cos_i, Color eta, Color k);
// Hemispherical average of the dielectric Fresnel reflectance weighted by cosine (polynomial
// fits of Egan and Hilgeman 1973, as Mitsuba uses them).
float fresnel_diffuse_reflectance(float eta);

// Refraction of v (pointing away from the surface) through micro-normal m, given the cosine and
// relative IOR that fresnel_dielectric returned for v.m.
inline Vec3 refract(Vec3 v, Vec3 m, float cos_t, float eta_ti) {
    return m * (glm::dot(v, m) * eta_ti + cos_t) - v * eta_ti;
}
inline Vec3 reflect(Vec3 v, Vec3 m) { return 2.f * glm::dot(v, m) * m - v; }

} // namespace gilab
