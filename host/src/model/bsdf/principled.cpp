// Mitsuba 3's `principled` (Disney's principled BSDF as Mitsuba states it): a diffuse base with
// retro-reflection, optional fake subsurface flattening and sheen; an anisotropic GGX specular
// lobe whose Fresnel blends the dielectric one with Schlick's for metals and tinted specular;
// rough transmission (spec_trans) through the same micro-normals; a GTR1 clearcoat. eval
// follows Mitsuba's formulas term by term, as its references are rendered with them. Sampling
// is gilab's own: the lobe is chosen with probabilities that depend on the macro normal only,
// so that pdf() is the exact density of sample() (Mitsuba's choice depends on the sampled
// micro-normal, which its pdf does not reproduce).
#include "model/bsdf/bsdfs.hpp"
#include "model/bsdf/principled_common.hpp"

#include <gilab/sampling.hpp>

namespace gilab {

namespace {

using namespace principled;

// Burley's GTR1 (gamma = 1) for the clearcoat, isotropic: D(m) integrates with cos to 1.
struct Gtr1 {
    float alpha;
    float D(Vec3 m) const {
        float a2 = alpha * alpha, c2 = m.z * m.z;
        float r = (a2 - 1.f) / (kPi * std::log(a2) * (1.f + (a2 - 1.f) * c2));
        return r * m.z > 1e-20f ? r : 0.f;
    }
    Vec3 sample(Vec2 u) const {
        float a2 = alpha * alpha;
        float c2 = (1.f - std::pow(a2, 1.f - u.y)) / (1.f - a2);
        float s = std::sqrt(std::max(0.f, 1.f - c2)), c = std::sqrt(std::max(0.f, c2));
        float phi = 2.f * kPi * u.x;
        return {std::cos(phi) * s, std::sin(phi) * s, c};
    }
};

// Isotropic GGX masking with Mitsuba's fixed clearcoat roughness.
float smith_ggx1(Vec3 v, Vec3 m, float alpha) {
    if (glm::dot(v, m) * v.z <= 0.f) return 0.f;
    float c2 = v.z * v.z;
    if (c2 >= 1.f) return 1.f;
    float t2 = (1.f - c2) / c2;
    return 2.f / (1.f + std::sqrt(1.f + alpha * alpha * t2));
}

class Principled final : public BsdfNode {
  public:
    explicit Principled(const PrincipledParams& p) : p_(p) {}
    uint32_t flags() const override {
        return GL_BSDF_DIFFUSE | GL_BSDF_GLOSSY |
               (p_.spec_trans ? uint32_t(GL_BSDF_TRANSMISSION) : 0u);
    }
    bool needs_tangents() const override { return p_.anisotropic != nullptr; }

    Color eval(const ShadingPoint& sp, Vec3 wo, Vec3 wi) const override {
        float cos_o = wo.z, cos_i = wi.z;
        if (cos_o == 0.f) return Color(0.f);
        Values v = values(sp);
        Color base = p_.base_color->eval(sp);
        bool reflect = cos_o * cos_i > 0.f, refract = cos_o * cos_i<0.f, front = cos_o> 0.f;
        float eta_path = front ? p_.eta : 1.f / p_.eta;
        Vec3 wh = glm::normalize(wo + wi * (reflect ? 1.f : eta_path));
        if (wh.z < 0.f) wh = -wh;
        float F = fresnel_dielectric(glm::dot(wo, wh), p_.eta);
        bool refl_ok = compatible(wh, wo, wi, cos_o, true),
             refr_ok = compatible(wh, wo, wi, cos_o, false);
        Microfacet mf = v.spec;
        float D = mf.D(wh), G = mf.G(wo, wi, wh);
        Color value(0.f);
        if (reflect && refl_ok && F > 0.f) {
            Color Fp = front ? fresnel_front(F, v, base, glm::dot(wo, wh)) : Color(v.bsdf * F);
            value += Fp * (D * G / (4.f * std::abs(cos_o)));
        }
        if (p_.spec_trans && v.bsdf > 0.f && refract && refr_ok && F < 1.f) {
            float scale = sp.mode == GL_MODE_RADIANCE ? 1.f / (eta_path * eta_path) : 1.f;
            float dot_o = glm::dot(wo, wh), dot_i = glm::dot(wi, wh);
            float denom = dot_o + eta_path * dot_i;
            float t = std::abs(scale * (1.f - F) * D * G * eta_path * eta_path * dot_o * dot_i /
                               (cos_o * denom * denom));
            value += glm::sqrt(base) * (v.bsdf * t);
        }
        if (!front || !reflect) return value;
        if (p_.clearcoat && v.clearcoat > 0.f && refl_ok) {
            float Fcc = schlick(0.04f, glm::dot(wo, wh), p_.eta);
            Gtr1 cc{clearcoat_alpha(sp)};
            float Gcc = smith_ggx1(wo, wh, 0.25f) * smith_ggx1(wi, wh, 0.25f);
            value += Color(v.clearcoat * 0.25f * Fcc * cc.D(wh) * Gcc * std::abs(cos_i));
        }
        if (v.brdf > 0.f) {
            float cos_d = glm::dot(wh, wi);
            float f =
                diffuse_term(v.roughness, cos_i, cos_o, cos_d,
                             p_.flatness ? p_.flatness->eval_1(sp) : 0.f, p_.flatness != nullptr);
            value += base * (v.brdf * std::abs(cos_i) * kInvPi * f);
            if (p_.sheen && v.sheen > 0.f && 1.f - v.metallic > 0.f)
                value += sheen_color(base, p_.sheen_tint, sp) *
                         (v.sheen * (1.f - v.metallic) * schlick_weight(std::abs(cos_d)) *
                          std::abs(cos_i));
        }
        return value;
    }

    float pdf(const ShadingPoint& sp, Vec3 wo, Vec3 wi) const override {
        float cos_o = wo.z, cos_i = wi.z;
        if (cos_o == 0.f || cos_i == 0.f) return 0.f;
        Values v = values(sp);
        Lobes pr = lobes(v, cos_o);
        bool reflect = cos_o * cos_i > 0.f, front = cos_o > 0.f;
        float eta_path = front ? p_.eta : 1.f / p_.eta;
        Vec3 wh = glm::normalize(wo + wi * (reflect ? 1.f : eta_path));
        if (wh.z < 0.f) wh = -wh;
        float dot_o = glm::dot(wo, wh), dot_i = glm::dot(wi, wh);
        float jac = reflect ? 1.f / (4.f * std::abs(dot_i))
                            : eta_path * eta_path * std::abs(dot_i) /
                                  ((dot_o + eta_path * dot_i) * (dot_o + eta_path * dot_i));
        Vec3 wo_up = front ? wo : -wo;
        float vis = v.spec.pdf_visible(wo_up, wh);
        float p = 0.f;
        if (reflect) {
            if (compatible(wh, wo, wi, cos_o, true)) {
                float F = fresnel_dielectric(dot_o, p_.eta);
                p += pr.spec * F_share(pr, F, true) * vis * jac;
                if (pr.clearcoat > 0.f) {
                    Gtr1 cc{clearcoat_alpha(sp)};
                    p += pr.clearcoat * cc.D(wh) * wh.z * jac;
                }
            }
            if (front) p += pr.diffuse * cos_i * kInvPi;
        } else if (pr.spec > 0.f && compatible(wh, wo, wi, cos_o, false)) {
            float F = fresnel_dielectric(dot_o, p_.eta);
            p += pr.spec * F_share(pr, F, false) * vis * jac;
        }
        return p;
    }

    bool sample(const ShadingPoint& sp, Vec3 wo, float u_lobe, Vec2 u,
                BsdfSample& out) const override {
        float cos_o = wo.z;
        if (cos_o == 0.f) return false;
        Values v = values(sp);
        Lobes pr = lobes(v, cos_o);
        bool front = cos_o > 0.f;
        Vec3 wi;
        // A direction the micro-normal cannot produce on this side is a failed sample: pdf()
        // then stays the exact density of what is returned.
        if (u_lobe < pr.diffuse) {
            wi = square_to_cosine_hemisphere(u);
        } else if (u_lobe < pr.diffuse + pr.clearcoat) {
            Vec3 m = Gtr1{clearcoat_alpha(sp)}.sample(u);
            wi = reflect(wo, m);
            if (!compatible(m, wo, wi, cos_o, true) || wi.z * cos_o <= 0.f) return false;
        } else {
            // the specular micro-normal, then reflection or refraction by its Fresnel share
            float u_spec = (u_lobe - pr.diffuse - pr.clearcoat) / std::max(pr.spec, 1e-12f);
            Vec3 m = v.spec.sample_visible(front ? wo : -wo, u);
            float cos_t, eta_ti;
            float F = fresnel_dielectric(glm::dot(wo, m), p_.eta, cos_t, eta_ti);
            bool refl = u_spec < F_share(pr, F, true) || cos_t == 0.f;
            wi = refl ? reflect(wo, m) : refract(wo, m, cos_t, eta_ti);
            if (!compatible(m, wo, wi, cos_o, refl) || (wi.z * cos_o > 0.f) != refl) return false;
        }
        if (wi.z == 0.f) return false;
        out.wi = wi;
        out.pdf = pdf(sp, wo, wi);
        if (!(out.pdf > 0.f)) return false;
        out.weight = eval(sp, wo, wi) / out.pdf;
        out.flags = u_lobe < pr.diffuse ? GL_BSDF_DIFFUSE : GL_BSDF_GLOSSY;
        return true;
    }

    Color albedo(const ShadingPoint& sp) const override { return p_.base_color->eval(sp); }
    float eta(const ShadingPoint&, Vec3 wo, Vec3 wi) const override {
        if (wo.z * wi.z >= 0.f) return 1.f;
        return wo.z > 0.f ? p_.eta : 1.f / p_.eta;
    }

  private:
    struct Values {
        float roughness, metallic, spec_trans, clearcoat, sheen, spec_tint, brdf, bsdf;
        Microfacet spec;
    };
    Values values(const ShadingPoint& sp) const {
        Values v;
        auto get = [&](const TexturePtr& t) { return t ? t->eval_1(sp) : 0.f; };
        v.roughness = p_.roughness->eval_1(sp);
        v.metallic = get(p_.metallic);
        v.spec_trans = get(p_.spec_trans);
        v.clearcoat = get(p_.clearcoat);
        v.sheen = get(p_.sheen);
        v.spec_tint = get(p_.spec_tint);
        v.brdf = (1.f - v.metallic) * (1.f - v.spec_trans);
        v.bsdf = (1.f - v.metallic) * v.spec_trans;
        v.spec = ggx(v.roughness, p_.anisotropic, sp);
        return v;
    }
    // Lobe probabilities from the macro normal: diffuse, clearcoat, and the specular pair
    // (reflection and transmission share one micro-normal, split by its Fresnel term).
    struct Lobes {
        float diffuse = 0.f, clearcoat = 0.f, spec = 0.f, trans_weight = 0.f;
    };
    Lobes lobes(const Values& v, float cos_o) const {
        Lobes l;
        bool front = cos_o > 0.f;
        l.trans_weight = p_.spec_trans ? (front ? v.bsdf : 1.f) : 0.f;
        float spec = front ? p_.spec_rate : 1.f; // reflection and transmission together
        float cc = front && p_.clearcoat ? 0.25f * v.clearcoat * p_.clearcoat_rate : 0.f;
        float diff = front ? v.brdf * p_.diffuse_rate : 0.f;
        float total = spec + cc + diff;
        if (!(total > 0.f)) return l;
        l.diffuse = diff / total;
        l.clearcoat = cc / total;
        l.spec = spec / total;
        return l;
    }
    // Of the specular pair, the share of reflection (or of transmission) at micro-normal F.
    static float F_share(const Lobes& l, float F, bool reflection) {
        float r = F + (1.f - F) * (1.f - l.trans_weight), t = (1.f - F) * l.trans_weight;
        float s = reflection ? r : t;
        return r + t > 0.f ? s / (r + t) : 0.f;
    }
    float clearcoat_alpha(const ShadingPoint& sp) const {
        float g = p_.clearcoat_gloss ? p_.clearcoat_gloss->eval_1(sp) : 0.f;
        return 0.1f + (0.001f - 0.1f) * g;
    }
    Color fresnel_front(float F, const Values& v, Color base, float cos_i) const {
        Color Fs(0.f);
        float tint = v.spec_tint;
        if (p_.metallic) Fs += v.metallic * schlick<Color>(base, cos_i, p_.eta);
        if (p_.spec_tint) {
            float lum = luminance(base);
            Color c_tint = lum > 0.f ? base / lum : Color(1.f);
            float eta_it = cos_i >= 0.f ? p_.eta : 1.f / p_.eta;
            Fs += (1.f - v.metallic) * tint * schlick<Color>(c_tint * r0_of(eta_it), cos_i, p_.eta);
        }
        return Color((1.f - v.metallic) * (1.f - tint) * F) + Fs;
    }

    PrincipledParams p_;
};

} // namespace

std::unique_ptr<BsdfNode> make_principled(const PrincipledParams& p) {
    return std::make_unique<Principled>(p);
}

} // namespace gilab
