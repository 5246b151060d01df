// The host's BSDF model. A BSDF works in the local shading frame (z along the shading normal),
// with gilab's direction names: wo toward where light goes (the viewer, or the next vertex of
// a light path), wi toward where it comes from; both point away from the surface. eval returns
// f * |cos(wi)|. Wrappers (twosided, mask, blend, normal and bump maps) hold their nested
// BSDFs; the host-facing functions in render/bsdf.cpp build the frame from the hit and keep
// the rules every BSDF shares (no leaks through bent shading normals, the adjoint factor).
#pragma once

#include "model/texture.hpp"

#include <gilab/gilab_api.h>
#include <gilab/math.hpp>

#include <memory>
#include <string>

namespace gilab {

// What a BSDF sees of the point it scatters at.
struct ShadingPoint : TexturePoint {  // uv: Mitsuba's texture coordinates
    Frame frame{Vec3(0.f, 0.f, 1.f)}; // world shading frame; s along dp/du where it matters
    Vec3 dpdu{0.f}, dpdv{0.f};        // world, against Mitsuba's uv (bump maps)
    int mode = GL_MODE_RADIANCE;
};

struct BsdfSample {
    Vec3 wi{0.f};       // local
    Color weight{0.f};  // f * |cos| / pdf (lobe choice included)
    float pdf = 0.f;    // solid-angle density; for a delta lobe the probability of choosing it
    uint32_t flags = 0; // gl_bsdf_flags of the lobe
};

class BsdfNode {
  public:
    virtual ~BsdfNode() = default;
    // gl_bsdf_flags of every lobe the BSDF may have.
    virtual uint32_t flags() const = 0;
    virtual Color eval(const ShadingPoint& sp, Vec3 wo, Vec3 wi) const = 0;
    // Solid-angle density of sample() choosing wi (non-delta lobes only).
    virtual float pdf(const ShadingPoint& sp, Vec3 wo, Vec3 wi) const = 0;
    virtual bool sample(const ShadingPoint& sp, Vec3 wo, float u_lobe, Vec2 u,
                        BsdfSample& out) const = 0;
    // An upper bound on the largest channel of eval(wo, wi) over the directions wi of the cone
    // about `axis` (local, unit) with half-angle beta; negative when the BSDF has none to give
    // (a light tree's bounds then do without it). Delta lobes are not in eval and not here.
    virtual float bound(const ShadingPoint&, Vec3 /*wo*/, Vec3 /*axis*/, float /*cos_beta*/,
                        float /*sin_beta*/) const {
        return -1.f;
    }
    // What passes straight through the surface, as Mitsuba's eval_null_transmission: 1 for
    // null, the transmitted fraction of a thin dielectric, 1 - opacity for a mask. Shadow rays
    // in media cross such surfaces (index-matched boundaries) weighted by it.
    virtual Color null_transmission(const ShadingPoint&, Vec3 /*wo*/) const { return Color(0.f); }
    // The IOR on wi's side over the IOR on wo's side where the pair refracts (Mitsuba's
    // BSDFSample::eta); 1 for reflections and where nothing refracts.
    virtual float eta(const ShadingPoint&, Vec3 /*wo*/, Vec3 /*wi*/) const { return 1.f; }
    // A diffuse-equivalent reflectance, for integrators that need one (rsm's senders).
    virtual Color albedo(const ShadingPoint& sp) const = 0;
    // The reflectance texture of a diffuse BSDF (null for others): what a scene asked for.
    virtual const Texture* diffuse_reflectance() const { return nullptr; }
    // True when the BSDF reads the tangent frame (anisotropy, normal and bump maps).
    virtual bool needs_tangents() const { return false; }

    // Set for the plain one-sided diffuse BSDF, by far the most common: the host's queries
    // (bsdf/queries.cpp) answer it in world space without building a shading frame or calling
    // through the vtable. lambert_two_sided: the same for a twosided wrapper of one such BSDF
    // on both sides (0.x scenes wrap nearly every diffuse BSDF so), answered on wo's side.
    const Texture* lambert = nullptr;
    const Texture* lambert_two_sided = nullptr;
    std::string name;      // id or type, for messages
    std::string signature; // the parameters as written, to tell two scenes' BSDFs apart
};

inline float cos_theta(Vec3 w) { return w.z; }
inline bool same_hemisphere(Vec3 a, Vec3 b) { return a.z * b.z > 0.f; }
inline Vec3 reflect_z(Vec3 w) { return {-w.x, -w.y, w.z}; }

} // namespace gilab
