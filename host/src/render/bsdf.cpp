// Diffuse (one-sided, as Mitsuba's) and twosided BSDFs. A direction counts as above the surface
// only when it is above both the geometric and the shading normal: no light leaks through
// surfaces whose shading normals bend across the geometric one.
#include "render/shading.hpp"

#include <gilab/sampling.hpp>

namespace gilab {

namespace {

const Texture& default_reflectance() {
    static const Texture t{Color(0.5f), 0, 0, {}};
    return t;
}

struct Local {
    const Texture* reflectance;
    Vec3 ng, ns;
};

// Resolves twosided wrappers: the child BSDF, with normals turned toward wo.
Local resolve(const Scene& sc, const gl_hit& h, Vec3 wo) {
    Local l{&default_reflectance(), to_vec(h.ng), to_vec(h.ns)};
    int b = h.bsdf;
    bool flip = false;
    while (b >= 0 && sc.bsdfs[b].kind == Bsdf::Kind::TwoSided) {
        if (glm::dot(wo, l.ng) < 0.f) flip = true;
        b = sc.bsdfs[b].child;
    }
    if (flip) {
        l.ng = -l.ng;
        l.ns = -l.ns;
    }
    if (b >= 0 && sc.bsdfs[b].reflectance) l.reflectance = sc.bsdfs[b].reflectance.get();
    return l;
}

bool above(Vec3 w, const Local& l) { return glm::dot(w, l.ng) > 0.f && glm::dot(w, l.ns) > 0.f; }

// Adjoint BSDF correction for shading normals (Veach 1997, eq. 5.19), importance transport.
float adjoint_factor(Vec3 wo, Vec3 wi, const Local& l) {
    float num = std::abs(glm::dot(wo, l.ns)) * std::abs(glm::dot(wi, l.ng));
    float den = std::abs(glm::dot(wo, l.ng)) * std::abs(glm::dot(wi, l.ns));
    return den > 0.f ? num / den : 0.f;
}

} // namespace

Color bsdf_eval(const Scene& sc, const gl_hit& h, Vec3 wo, Vec3 wi, int mode) {
    Local l = resolve(sc, h, wo);
    if (!above(wo, l) || !above(wi, l)) return Color(0.f);
    Color f = l.reflectance->eval(h.u, h.v) * (kInvPi * glm::dot(wi, l.ns));
    if (mode == GL_MODE_IMPORTANCE) f *= adjoint_factor(wo, wi, l);
    return f;
}

bool bsdf_sample(const Scene& sc, const gl_hit& h, Vec3 wo, Vec2 u, int mode, gl_bsdf_sample& out) {
    Local l = resolve(sc, h, wo);
    if (!above(wo, l)) return false;
    Vec3 local = square_to_cosine_hemisphere(u);
    Vec3 wi = Frame(l.ns).to_world(local);
    if (!above(wi, l) || local.z <= 0.f) return false;
    out.wi = to_gl(wi);
    out.pdf = local.z * kInvPi;
    Color w = l.reflectance->eval(h.u, h.v);
    if (mode == GL_MODE_IMPORTANCE) w *= adjoint_factor(wo, wi, l);
    out.weight = to_gl_color(w);
    out.flags = GL_BSDF_DIFFUSE;
    return true;
}

float bsdf_pdf(const Scene& sc, const gl_hit& h, Vec3 wo, Vec3 wi) {
    Local l = resolve(sc, h, wo);
    if (!above(wo, l) || !above(wi, l)) return 0.f;
    return glm::dot(wi, l.ns) * kInvPi;
}

Color bsdf_eval_pdf(const Scene& sc, const gl_hit& h, Vec3 wo, Vec3 wi, int mode, float& pdf,
                    float* pdf_rev) {
    // Both directions must be above the surface for any of the three to be non-zero, so the
    // twosided flip, decided by wo, is the one bsdf_pdf(wi, wo) would take too.
    Local l = resolve(sc, h, wo);
    pdf = 0.f;
    if (pdf_rev) *pdf_rev = 0.f;
    if (!above(wo, l) || !above(wi, l)) return Color(0.f);
    float cos_i = glm::dot(wi, l.ns);
    pdf = cos_i * kInvPi;
    if (pdf_rev) *pdf_rev = glm::dot(wo, l.ns) * kInvPi;
    Color f = l.reflectance->eval(h.u, h.v) * (kInvPi * cos_i);
    if (mode == GL_MODE_IMPORTANCE) f *= adjoint_factor(wo, wi, l);
    return f;
}

Color bsdf_albedo(const Scene& sc, const gl_hit& h) {
    Local l = resolve(sc, h, to_vec(h.ng));
    return l.reflectance->eval(h.u, h.v);
}

bool bsdf_is_diffuse(const Scene&, int32_t) { return true; } // diffuse is all the host models

} // namespace gilab
