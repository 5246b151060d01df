// Mitsuba 3's `principledthin`: the principled model for a sheet with no inside (leaves,
// paper, cloth), two-sided. Its specular lobes (weighted by spec_trans) reflect off GGX
// micro-normals and pass straight through the sheet on a narrower lobe whose roughness
// scales with eta; the diffuse part reflects (with retro-reflection, flatness and sheen) or is
// transmitted diffusely by diff_trans. eval follows Mitsuba's terms, and so does the lobe
// choice; pdf is the exact density of sample.
#include "model/bsdf/bsdfs.hpp"
#include "model/bsdf/principled_common.hpp"

#include <gilab/sampling.hpp>

namespace gilab {

namespace {

using namespace principled;

Vec3 mirror_z(Vec3 w) { return {w.x, w.y, -w.z}; }

class PrincipledThin final : public BsdfNode {
  public:
    explicit PrincipledThin(const PrincipledParams& p) : p_(p) {}
    uint32_t flags() const override {
        bool transmits = p_.spec_trans || p_.diff_trans;
        return GL_BSDF_DIFFUSE | GL_BSDF_GLOSSY | (transmits ? uint32_t(GL_BSDF_TRANSMISSION) : 0u);
    }
    bool needs_tangents() const override { return p_.anisotropic != nullptr; }

    Color eval(const ShadingPoint& sp, Vec3 wo_in, Vec3 wi_in) const override {
        if (wo_in.z == 0.f) return Color(0.f);
        float side = wo_in.z > 0.f ? 1.f : -1.f; // the sheet seen from the viewer's side
        Vec3 wo = wo_in * side, wi = wi_in * side;
        float cos_o = wo.z, cos_i = wi.z;
        bool reflect = cos_i > 0.f, refract = cos_i < 0.f;
        Values v = values(sp);
        Color base = p_.base_color->eval(sp);
        Vec3 wi_r(wi.x, wi.y, std::abs(wi.z));
        Vec3 wh = glm::normalize(wo + wi_r);
        Color value(0.f);
        if (p_.spec_trans && v.spec_trans > 0.f) {
            float F = fresnel_dielectric(glm::dot(wo, wh), v.eta);
            if (reflect && compatible(wh, wo, wi, cos_o, true)) {
                Microfacet mf = v.spec;
                Color F_thin(F);
                if (p_.spec_tint) {
                    float lum = luminance(base);
                    Color c_tint = lum > 0.f ? base / lum : Color(1.f);
                    Color Fs = schlick<Color>(c_tint * r0_of(v.eta), glm::dot(wo, wh), v.eta);
                    F_thin = Color(F) + (Fs - Color(F)) * v.spec_tint;
                }
                value += F_thin * (v.spec_trans * mf.D(wh) * mf.G(wo, wi, wh) / (4.f * cos_o));
            }
            if (refract && compatible(wh, wo, wi, cos_o, false)) {
                Microfacet mf = v.trans;
                value +=
                    base * (v.spec_trans * (1.f - F) * mf.D(wh) * mf.G(wo, wi, wh) / (4.f * cos_o));
            }
        }
        if (reflect && v.spec_trans < 1.f && v.diff_trans < 1.f) {
            float cos_d = glm::dot(wh, wi);
            float f =
                diffuse_term(v.roughness, cos_i, cos_o, cos_d,
                             p_.flatness ? p_.flatness->eval_1(sp) : 0.f, p_.flatness != nullptr);
            float kept = (1.f - v.spec_trans) * (1.f - v.diff_trans);
            value += base * (kept * cos_i * kInvPi * f);
            if (p_.sheen && v.sheen > 0.f)
                value += sheen_color(base, p_.sheen_tint, sp) *
                         (v.sheen * kept * schlick_weight(std::abs(cos_d)) * std::abs(cos_i));
        }
        if (refract && p_.diff_trans && v.spec_trans < 1.f && v.diff_trans > 0.f)
            value += base * ((1.f - v.spec_trans) * v.diff_trans * kInvPi * std::abs(cos_i));
        return value;
    }

    float pdf(const ShadingPoint& sp, Vec3 wo_in, Vec3 wi_in) const override {
        if (wo_in.z == 0.f || wi_in.z == 0.f) return 0.f;
        float side = wo_in.z > 0.f ? 1.f : -1.f;
        Vec3 wo = wo_in * side, wi = wi_in * side;
        Values v = values(sp);
        Lobes l = lobes(v);
        Vec3 wi_r(wi.x, wi.y, std::abs(wi.z));
        Vec3 wh = glm::normalize(wo + wi_r);
        float jac = 1.f / (4.f * glm::dot(wi_r, wh));
        if (wi.z > 0.f) {
            float p = l.diff_reflect * wi.z * kInvPi;
            if (l.spec_reflect > 0.f && compatible(wh, wo, wi, wo.z, true))
                p += l.spec_reflect * v.spec.pdf_visible(wo, wh) * jac;
            return p;
        }
        float p = l.diff_trans * -wi.z * kInvPi;
        if (l.spec_trans > 0.f && compatible(wh, wo, wi, wo.z, false))
            p += l.spec_trans * v.trans.pdf_visible(wo, wh) * jac;
        return p;
    }

    bool sample(const ShadingPoint& sp, Vec3 wo_in, float u_lobe, Vec2 u,
                BsdfSample& out) const override {
        if (wo_in.z == 0.f) return false;
        float side = wo_in.z > 0.f ? 1.f : -1.f;
        Vec3 wo = wo_in * side;
        Values v = values(sp);
        Lobes l = lobes(v);
        Vec3 wi;
        bool diffuse = false;
        if (u_lobe < l.spec_reflect) {
            Vec3 m = v.spec.sample_visible(wo, u);
            wi = reflect(wo, m);
            if (wi.z <= 0.f || !compatible(m, wo, wi, wo.z, true)) return false;
        } else if (u_lobe < l.spec_reflect + l.spec_trans) {
            // straight through the sheet: the reflection off the narrower lobe, mirrored
            Vec3 m = v.trans.sample_visible(wo, u);
            Vec3 r = reflect(wo, m);
            wi = mirror_z(r);
            if (r.z <= 0.f || !compatible(m, wo, wi, wo.z, false)) return false;
        } else {
            diffuse = true;
            wi = square_to_cosine_hemisphere(u);
            if (u_lobe >= 1.f - l.diff_trans) wi = mirror_z(wi);
        }
        if (wi.z == 0.f) return false;
        out.wi = wi * side;
        out.pdf = pdf(sp, wo_in, out.wi);
        if (!(out.pdf > 0.f)) return false;
        out.weight = eval(sp, wo_in, out.wi) / out.pdf;
        out.flags = diffuse ? GL_BSDF_DIFFUSE : GL_BSDF_GLOSSY;
        return true;
    }

    Color albedo(const ShadingPoint& sp) const override { return p_.base_color->eval(sp); }

  private:
    struct Values {
        float roughness, spec_trans, diff_trans, sheen, spec_tint, eta;
        Microfacet spec, trans;
    };
    Values values(const ShadingPoint& sp) const {
        Values v;
        auto get = [&](const TexturePtr& t) { return t ? t->eval_1(sp) : 0.f; };
        v.roughness = p_.roughness->eval_1(sp);
        v.spec_trans = get(p_.spec_trans);
        v.diff_trans = get(p_.diff_trans) / 2.f; // Mitsuba halves it
        v.sheen = get(p_.sheen);
        v.spec_tint = get(p_.spec_tint);
        v.eta = p_.eta_texture ? p_.eta_texture->eval_1(sp) : p_.eta;
        v.spec = ggx(v.roughness, p_.anisotropic, sp);
        v.trans = ggx((0.65f * v.eta - 0.35f) * v.roughness, p_.anisotropic, sp);
        return v;
    }
    struct Lobes {
        float spec_reflect = 0.f, spec_trans = 0.f, diff_reflect = 0.f, diff_trans = 0.f;
    };
    // As Mitsuba 3 chooses: spec_trans split evenly into reflection and transmission, the rest
    // into diffuse reflection and transmission by diff_trans. (A split by the macro normal's
    // Fresnel, floored at 5 %, had 1.005 [1.002-1.007] of Mitsuba's variance per sample on
    // its textured sheet; this one has 1.000 [0.998-1.002].)
    Lobes lobes(const Values& v) const {
        Lobes l;
        float s = p_.spec_trans ? v.spec_trans : 0.f;
        l.spec_reflect = s * 0.5f;
        l.spec_trans = s * 0.5f;
        float d = 1.f - s;
        l.diff_reflect = d * (1.f - v.diff_trans);
        l.diff_trans = p_.diff_trans ? d * v.diff_trans : 0.f;
        float total = l.spec_reflect + l.spec_trans + l.diff_reflect + l.diff_trans;
        if (total > 0.f) {
            l.spec_reflect /= total;
            l.spec_trans /= total;
            l.diff_reflect /= total;
            l.diff_trans /= total;
        }
        return l;
    }
    PrincipledParams p_;
};

} // namespace

std::unique_ptr<BsdfNode> make_principled_thin(const PrincipledParams& p) {
    return std::make_unique<PrincipledThin>(p);
}

} // namespace gilab
