// Opaque reflectors: diffuse, and conductors smooth and rough.
#include "model/bsdf/bsdfs.hpp"

#include <gilab/sampling.hpp>

namespace gilab {

namespace {

class Diffuse final : public BsdfNode {
  public:
    explicit Diffuse(TexturePtr r) : r_(std::move(r)) {
        if (!r_->reads_mesh()) lambert = r_.get(); // the fast path reads textures by uv alone
    }
    uint32_t flags() const override { return GL_BSDF_DIFFUSE; }
    Color eval(const ShadingPoint& sp, Vec3 wo, Vec3 wi) const override {
        if (wo.z <= 0.f || wi.z <= 0.f) return Color(0.f);
        return r_->eval(sp) * (kInvPi * wi.z);
    }
    float pdf(const ShadingPoint&, Vec3 wo, Vec3 wi) const override {
        return wo.z > 0.f && wi.z > 0.f ? wi.z * kInvPi : 0.f;
    }
    bool sample(const ShadingPoint& sp, Vec3 wo, float, Vec2 u, BsdfSample& out) const override {
        if (wo.z <= 0.f) return false;
        out.wi = square_to_cosine_hemisphere(u);
        if (out.wi.z <= 0.f) return false;
        out.pdf = out.wi.z * kInvPi;
        out.weight = r_->eval(sp);
        out.flags = GL_BSDF_DIFFUSE;
        return true;
    }
    float bound(const ShadingPoint& sp, Vec3 wo, Vec3 axis, float cb, float sb) const override {
        if (wo.z <= 0.f) return 0.f;
        return max_component(r_->eval(sp)) * kInvPi * cone_cos_max(Vec3(0, 0, 1), axis, cb, sb);
    }
    Color albedo(const ShadingPoint& sp) const override { return r_->eval(sp); }
    const Texture* diffuse_reflectance() const override { return r_.get(); }

  private:
    TexturePtr r_;
};

class Conductor final : public BsdfNode {
  public:
    Conductor(TexturePtr eta, TexturePtr k, TexturePtr spec, Roughness r)
        : eta_(std::move(eta)), k_(std::move(k)), spec_(std::move(spec)), r_(std::move(r)) {}
    uint32_t flags() const override { return r_.rough ? GL_BSDF_GLOSSY : GL_BSDF_DELTA; }
    bool needs_tangents() const override { return r_.rough && r_.anisotropic(); }

    Color eval(const ShadingPoint& sp, Vec3 wo, Vec3 wi) const override {
        if (!r_.rough || wo.z <= 0.f || wi.z <= 0.f) return Color(0.f);
        Microfacet mf = r_.at(sp);
        Vec3 m = glm::normalize(wo + wi);
        float d = mf.D(m);
        if (d == 0.f) return Color(0.f);
        return fresnel(sp, glm::dot(wo, m)) * (d * mf.G(wo, wi, m) / (4.f * wo.z));
    }
    float pdf(const ShadingPoint& sp, Vec3 wo, Vec3 wi) const override {
        if (!r_.rough || wo.z <= 0.f || wi.z <= 0.f) return 0.f;
        Microfacet mf = r_.at(sp);
        Vec3 m = glm::normalize(wo + wi);
        return mf.pdf_visible(wo, m) / (4.f * glm::dot(wi, m));
    }
    bool sample(const ShadingPoint& sp, Vec3 wo, float, Vec2 u, BsdfSample& out) const override {
        if (wo.z <= 0.f) return false;
        if (!r_.rough) {
            out.wi = reflect_z(wo);
            out.pdf = 1.f;
            out.weight = fresnel(sp, wo.z);
            out.flags = GL_BSDF_DELTA;
            return true;
        }
        Microfacet mf = r_.at(sp);
        Vec3 m = mf.sample_visible(wo, u);
        Vec3 wi = reflect(wo, m);
        float dot_wm = glm::dot(wo, m);
        if (wi.z <= 0.f || dot_wm <= 0.f) return false;
        out.wi = wi;
        out.pdf = mf.pdf_visible(wo, m) / (4.f * dot_wm);
        if (!(out.pdf > 0.f)) return false;
        out.weight = fresnel(sp, dot_wm) * mf.G1(wi, m); // D and G1(wo) cancel with the pdf
        out.flags = GL_BSDF_GLOSSY;
        return true;
    }
    float bound(const ShadingPoint& sp, Vec3 wo, Vec3 axis, float cb, float sb) const override {
        if (!r_.rough) return 0.f; // the delta lobe is not in eval
        // a conductor's Fresnel reflectance is at most 1, Smith's G at most 1
        return max_component(spec_->eval(sp)) * r_.at(sp).reflection_bound(wo, axis, cb, sb);
    }
    Color albedo(const ShadingPoint& sp) const override { return fresnel(sp, 1.f); }

  private:
    Color fresnel(const ShadingPoint& sp, float cos_i) const {
        return fresnel_conductor(cos_i, eta_->eval(sp), k_->eval(sp)) * spec_->eval(sp);
    }
    TexturePtr eta_, k_, spec_;
    Roughness r_;
};

} // namespace

std::unique_ptr<BsdfNode> make_diffuse(TexturePtr reflectance) {
    return std::make_unique<Diffuse>(std::move(reflectance));
}

std::unique_ptr<BsdfNode> make_conductor(TexturePtr eta, TexturePtr k, TexturePtr specular,
                                         Roughness r) {
    return std::make_unique<Conductor>(std::move(eta), std::move(k), std::move(specular),
                                       std::move(r));
}

} // namespace gilab
