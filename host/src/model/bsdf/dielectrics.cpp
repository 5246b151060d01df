// Dielectric interfaces: smooth, thin sheets and rough (Walter et al. 2007). In radiance mode
// transmitted radiance is scaled by the squared ratio of the IORs (radiance is compressed into
// the narrower cone on the denser side); importance is not.
#include "model/bsdf/bsdfs.hpp"

namespace gilab {

namespace {

class Dielectric final : public BsdfNode {
  public:
    Dielectric(float eta, TexturePtr sr, TexturePtr st, Roughness r, bool thin)
        : eta_(eta), sr_(std::move(sr)), st_(std::move(st)), r_(std::move(r)), thin_(thin) {}
    uint32_t flags() const override {
        if (thin_) return uint32_t(GL_BSDF_DELTA) | GL_BSDF_NULL;
        return r_.rough ? GL_BSDF_GLOSSY | GL_BSDF_TRANSMISSION : GL_BSDF_DELTA;
    }
    // a thin sheet's transmission leaves the direction alone: media see an index-matched
    // boundary, crossed by shadow rays with what the sheet transmits (as Mitsuba 3's)
    Color null_transmission(const ShadingPoint& sp, Vec3 wo) const override {
        if (!thin_) return Color(0.f);
        return (1.f - thin_reflectance(wo)) * st_->eval(sp);
    }
    bool needs_tangents() const override { return r_.rough && r_.anisotropic(); }

    Color eval(const ShadingPoint& sp, Vec3 wo, Vec3 wi) const override {
        if (!r_.rough || wo.z == 0.f || wi.z == 0.f) return Color(0.f);
        Microfacet mf = r_.at(sp);
        Lobe l = lobe(wo, wi);
        if (!l.valid) return Color(0.f);
        float d = mf.D(l.m);
        if (d == 0.f) return Color(0.f);
        float G = mf.G(wo, wi, l.m);
        float F = fresnel_dielectric(glm::dot(wo, l.m), eta_);
        float dot_o = glm::dot(wo, l.m), dot_i = glm::dot(wi, l.m);
        if (l.reflect) return sr_->eval(sp) * (F * d * G / (4.f * std::abs(wo.z)));
        float denom = dot_o + l.eta * dot_i; // eta: wi's side over wo's side
        float value =
            (1.f - F) * d * G * std::abs(dot_o * dot_i) / (std::abs(wo.z) * denom * denom);
        if (sp.mode == GL_MODE_IMPORTANCE) value *= l.eta * l.eta;
        return st_->eval(sp) * value;
    }

    float pdf(const ShadingPoint& sp, Vec3 wo, Vec3 wi) const override {
        if (!r_.rough || wo.z == 0.f || wi.z == 0.f) return 0.f;
        Microfacet mf = r_.at(sp);
        Lobe l = lobe(wo, wi);
        if (!l.valid) return 0.f;
        // sample() draws the micro-normal on the +z side, seen from wo mirrored upward
        float vis = mf.pdf_visible(wo.z > 0.f ? wo : -wo, l.m);
        float F = fresnel_dielectric(glm::dot(wo, l.m), eta_);
        float dot_o = glm::dot(wo, l.m), dot_i = glm::dot(wi, l.m);
        if (l.reflect) return F * vis / (4.f * std::abs(dot_i));
        float denom = dot_o + l.eta * dot_i;
        return (1.f - F) * vis * l.eta * l.eta * std::abs(dot_i) / (denom * denom);
    }

    bool sample(const ShadingPoint& sp, Vec3 wo, float u_lobe, Vec2 u,
                BsdfSample& out) const override {
        if (wo.z == 0.f) return false;
        if (thin_) return sample_thin(sp, wo, u_lobe, out);
        Vec3 m(0.f, 0.f, 1.f);
        Microfacet mf;
        if (r_.rough) {
            mf = r_.at(sp);
            m = mf.sample_visible(wo.z > 0.f ? wo : -wo, u); // drawn on the +z side
        }
        Vec3 m_up = m;
        if (wo.z < 0.f) m = -m; // the micro-normal on wo's side
        float cos_t, eta_ti;
        float dot_o = glm::dot(wo, m);
        if (dot_o <= 0.f) return false;
        // fresnel_dielectric measures against the macro normal's orientation
        float F = fresnel_dielectric(wo.z > 0.f ? dot_o : -dot_o, eta_, cos_t, eta_ti);
        bool reflect_lobe = u_lobe < F;
        if (reflect_lobe) {
            out.wi = reflect(wo, m);
            if (out.wi.z * wo.z <= 0.f) return false;
        } else {
            out.wi = refract(wo, m_up, cos_t, eta_ti); // refract() wants the +z side normal
            if (out.wi.z * wo.z >= 0.f) return false;
        }
        Color spec = reflect_lobe ? sr_->eval(sp) : st_->eval(sp);
        float scale = !reflect_lobe && sp.mode == GL_MODE_RADIANCE ? eta_ti * eta_ti : 1.f;
        if (!r_.rough) {
            out.pdf = reflect_lobe ? F : 1.f - F;
            out.weight = spec * scale;
            out.flags = GL_BSDF_DELTA;
            return out.pdf > 0.f;
        }
        out.pdf = pdf(sp, wo, out.wi);
        if (!(out.pdf > 0.f)) return false;
        // visible-normal sampling: what remains of f |cos| / pdf is the masking of wi
        out.weight = spec * (scale * mf.G1(out.wi, m_up));
        out.flags = GL_BSDF_GLOSSY;
        return true;
    }

    Color albedo(const ShadingPoint& sp) const override { return sr_->eval(sp); }
    float eta(const ShadingPoint&, Vec3 wo, Vec3 wi) const override {
        if (thin_ || wo.z * wi.z >= 0.f) return 1.f;
        return wo.z > 0.f ? eta_ : 1.f / eta_;
    }

  private:
    struct Lobe {
        bool valid = false, reflect = false;
        Vec3 m{0.f};     // half vector, on the +z side
        float eta = 1.f; // IOR of wi's side over wo's side
    };
    Lobe lobe(Vec3 wo, Vec3 wi) const {
        Lobe l;
        l.reflect = wo.z * wi.z > 0.f;
        l.eta = l.reflect ? 1.f : (wo.z > 0.f ? eta_ : 1.f / eta_);
        Vec3 m = wo + wi * l.eta;
        float len = glm::length(m);
        if (!(len > 0.f)) return l;
        m /= len;
        if (m.z < 0.f) m = -m;
        // both directions must lie on the sides of m that the lobe requires
        float a = glm::dot(wo, m) * wo.z, b = glm::dot(wi, m) * wi.z;
        if (a <= 0.f || b <= 0.f) return l;
        l.m = m;
        l.valid = true;
        return l;
    }

    // The sheet's reflectance, inter-reflections inside it included.
    float thin_reflectance(Vec3 wo) const {
        float R = fresnel_dielectric(std::abs(wo.z), eta_), T = 1.f - R;
        if (R < 1.f) R += T * T * R / (1.f - R * R);
        return R;
    }

    bool sample_thin(const ShadingPoint& sp, Vec3 wo, float u_lobe, BsdfSample& out) const {
        float R = thin_reflectance(wo);
        if (u_lobe < R) {
            out.wi = reflect_z(wo);
            out.pdf = R;
            out.weight = sr_->eval(sp);
            out.flags = GL_BSDF_DELTA;
        } else {
            out.wi = -wo;
            out.pdf = 1.f - R;
            out.weight = st_->eval(sp);
            out.flags = uint32_t(GL_BSDF_DELTA) | GL_BSDF_NULL;
        }
        return out.pdf > 0.f;
    }

    float eta_;
    TexturePtr sr_, st_;
    Roughness r_;
    bool thin_;
};

} // namespace

std::unique_ptr<BsdfNode> make_dielectric(float eta, TexturePtr specular_reflectance,
                                          TexturePtr specular_transmittance, Roughness r,
                                          bool thin) {
    return std::make_unique<Dielectric>(eta, std::move(specular_reflectance),
                                        std::move(specular_transmittance), std::move(r), thin);
}

} // namespace gilab
