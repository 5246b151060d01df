// BSDFs made of others: twosided, mask (opacity), blendbsdf, null, and the frame changers
// normalmap and bumpmap, which evaluate their nested BSDF in a perturbed shading frame.
#include "model/bsdf/bsdfs.hpp"

namespace gilab {

namespace {

Vec3 flip_z(Vec3 w) { return {w.x, w.y, -w.z}; }

// Mitsuba's twosided: a one-sided BSDF on each face, the back one mirrored through the surface.
class TwoSided final : public BsdfNode {
  public:
    TwoSided(const BsdfNode* front, const BsdfNode* back) : front_(front), back_(back) {
        if (front == back) lambert_two_sided = front->lambert;
    }
    uint32_t flags() const override { return front_->flags() | back_->flags(); }
    bool needs_tangents() const override {
        return front_->needs_tangents() || back_->needs_tangents();
    }
    Color eval(const ShadingPoint& sp, Vec3 wo, Vec3 wi) const override {
        if (wo.z >= 0.f) return front_->eval(sp, wo, wi);
        return back_->eval(sp, flip_z(wo), flip_z(wi));
    }
    float pdf(const ShadingPoint& sp, Vec3 wo, Vec3 wi) const override {
        if (wo.z >= 0.f) return front_->pdf(sp, wo, wi);
        return back_->pdf(sp, flip_z(wo), flip_z(wi));
    }
    bool sample(const ShadingPoint& sp, Vec3 wo, float u_lobe, Vec2 u,
                BsdfSample& out) const override {
        if (wo.z >= 0.f) return front_->sample(sp, wo, u_lobe, u, out);
        if (!back_->sample(sp, flip_z(wo), u_lobe, u, out)) return false;
        out.wi = flip_z(out.wi);
        return true;
    }
    float bound(const ShadingPoint& sp, Vec3 wo, Vec3 axis, float cb, float sb) const override {
        if (wo.z >= 0.f) return front_->bound(sp, wo, axis, cb, sb);
        return back_->bound(sp, flip_z(wo), flip_z(axis), cb, sb);
    }
    Color albedo(const ShadingPoint& sp) const override { return front_->albedo(sp); }
    float eta(const ShadingPoint& sp, Vec3 wo, Vec3 wi) const override {
        if (wo.z >= 0.f) return front_->eta(sp, wo, wi);
        return back_->eta(sp, flip_z(wo), flip_z(wi));
    }
    Color null_transmission(const ShadingPoint& sp, Vec3 wo) const override {
        return wo.z >= 0.f ? front_->null_transmission(sp, wo)
                           : back_->null_transmission(sp, flip_z(wo));
    }

  private:
    const BsdfNode *front_, *back_;
};

// Light passes straight through: a delta lobe that does not change the direction.
class Null final : public BsdfNode {
  public:
    uint32_t flags() const override { return uint32_t(GL_BSDF_DELTA) | GL_BSDF_NULL; }
    Color null_transmission(const ShadingPoint&, Vec3) const override { return Color(1.f); }
    Color eval(const ShadingPoint&, Vec3, Vec3) const override { return Color(0.f); }
    float bound(const ShadingPoint&, Vec3, Vec3, float, float) const override { return 0.f; }
    float pdf(const ShadingPoint&, Vec3, Vec3) const override { return 0.f; }
    bool sample(const ShadingPoint&, Vec3 wo, float, Vec2, BsdfSample& out) const override {
        out.wi = -wo;
        out.weight = Color(1.f);
        out.pdf = 1.f;
        out.flags = uint32_t(GL_BSDF_DELTA) | GL_BSDF_NULL;
        return true;
    }
    Color albedo(const ShadingPoint&) const override { return Color(0.f); }
};

// weight w picks `second`, 1 - w `first`. A non-delta sample is weighed by the whole mixture
// (f and pdf of both), so that path tracing's MIS sees the density it samples with.
class Blend final : public BsdfNode {
  public:
    Blend(TexturePtr weight, const BsdfNode* a, const BsdfNode* b, Texture::AsNumber as_number)
        : w_(std::move(weight)), as_number_(as_number), a_(a), b_(b) {}
    uint32_t flags() const override { return a_->flags() | b_->flags(); }
    bool needs_tangents() const override { return a_->needs_tangents() || b_->needs_tangents(); }
    Color eval(const ShadingPoint& sp, Vec3 wo, Vec3 wi) const override {
        float w = weight(sp);
        return (1.f - w) * a_->eval(sp, wo, wi) + w * b_->eval(sp, wo, wi);
    }
    float pdf(const ShadingPoint& sp, Vec3 wo, Vec3 wi) const override {
        float w = weight(sp);
        return (1.f - w) * a_->pdf(sp, wo, wi) + w * b_->pdf(sp, wo, wi);
    }
    bool sample(const ShadingPoint& sp, Vec3 wo, float u_lobe, Vec2 u,
                BsdfSample& out) const override {
        float w = weight(sp);
        bool second = u_lobe < w;
        float p = second ? w : 1.f - w;
        if (!(p > 0.f)) return false;
        float u_nested = std::min(second ? u_lobe / w : (u_lobe - w) / (1.f - w), 0x1.fffffep-1f);
        if (!(second ? b_ : a_)->sample(sp, wo, u_nested, u, out)) return false;
        if (out.flags & GL_BSDF_DELTA) { // a lobe the other cannot produce
            out.pdf *= p;
            return out.pdf > 0.f;
        }
        out.pdf = pdf(sp, wo, out.wi);
        if (!(out.pdf > 0.f)) return false;
        out.weight = eval(sp, wo, out.wi) / out.pdf;
        return true;
    }
    float bound(const ShadingPoint& sp, Vec3 wo, Vec3 axis, float cb, float sb) const override {
        float ba = a_->bound(sp, wo, axis, cb, sb), bb = b_->bound(sp, wo, axis, cb, sb);
        if (ba < 0.f || bb < 0.f) return -1.f;
        float w = weight(sp);
        return (1.f - w) * ba + w * bb;
    }
    Color albedo(const ShadingPoint& sp) const override {
        float w = weight(sp);
        return (1.f - w) * a_->albedo(sp) + w * b_->albedo(sp);
    }
    // the member that refracts (a mask's nested BSDF; of two that refract, the first)
    float eta(const ShadingPoint& sp, Vec3 wo, Vec3 wi) const override {
        float a = a_->eta(sp, wo, wi);
        return a != 1.f ? a : b_->eta(sp, wo, wi);
    }
    Color null_transmission(const ShadingPoint& sp, Vec3 wo) const override {
        float w = weight(sp);
        return (1.f - w) * a_->null_transmission(sp, wo) + w * b_->null_transmission(sp, wo);
    }

  private:
    float weight(const ShadingPoint& sp) const {
        return std::clamp(w_->eval_1(sp, as_number_), 0.f, 1.f);
    }
    TexturePtr w_;
    Texture::AsNumber as_number_;
    const BsdfNode *a_, *b_;
};

// Estevez et al. 2019: the shadowing a perturbed normal's microfacet model gives direction w
// (local to the unperturbed frame), which hides the terminator artefact of bent normals.
float shadow_terminator(Vec3 n, Vec3 w) {
    auto tan2 = [](Vec3 v) { return std::max(0.f, 1.f - v.z * v.z) / std::max(v.z * v.z, 1e-12f); };
    float alpha2 = std::min(0.125f * tan2(n), 1.f);
    return 2.f / (1.f + std::sqrt(1.f + alpha2 * tan2(w)));
}

// A nested BSDF evaluated in a perturbed frame, given in the coordinates of the unperturbed
// one (Mitsuba's normalmap and bumpmap, with their flip of invalid normals and shadowing).
class Perturbed : public BsdfNode {
  public:
    explicit Perturbed(const BsdfNode* nested) : nested_(nested) {}
    uint32_t flags() const override { return nested_->flags(); }
    bool needs_tangents() const override { return true; }
    Color eval(const ShadingPoint& sp, Vec3 wo, Vec3 wi) const override {
        ShadingPoint psp;
        Frame f = frame(sp, wo, psp);
        Vec3 pwo = f.to_local(wo), pwi = f.to_local(wi);
        if (wi.z * pwi.z <= 0.f) return Color(0.f);
        Color v = nested_->eval(psp, pwo, pwi) * shadow_terminator(f.n, wi);
        if (sp.mode == GL_MODE_IMPORTANCE) v *= adjoint(wo, wi, f.n);
        return v;
    }
    float pdf(const ShadingPoint& sp, Vec3 wo, Vec3 wi) const override {
        ShadingPoint psp;
        Frame f = frame(sp, wo, psp);
        Vec3 pwi = f.to_local(wi);
        if (wi.z * pwi.z <= 0.f) return 0.f;
        return nested_->pdf(psp, f.to_local(wo), pwi);
    }
    bool sample(const ShadingPoint& sp, Vec3 wo, float u_lobe, Vec2 u,
                BsdfSample& out) const override {
        ShadingPoint psp;
        Frame f = frame(sp, wo, psp);
        if (!nested_->sample(psp, f.to_local(wo), u_lobe, u, out)) return false;
        Vec3 pwi = out.wi;
        out.wi = f.to_world(pwi);
        if (out.wi.z * pwi.z <= 0.f) return false;
        out.weight *= shadow_terminator(f.n, out.wi);
        if (sp.mode == GL_MODE_IMPORTANCE) out.weight *= adjoint(wo, out.wi, f.n);
        return true;
    }
    Color albedo(const ShadingPoint& sp) const override { return nested_->albedo(sp); }
    float eta(const ShadingPoint& sp, Vec3 wo, Vec3 wi) const override {
        ShadingPoint psp;
        Frame f = frame(sp, wo, psp);
        return nested_->eta(psp, f.to_local(wo), f.to_local(wi));
    }

  protected:
    // The perturbed normal in the unperturbed frame's coordinates, before any flip.
    virtual Vec3 normal(const ShadingPoint& sp) const = 0;
    // Mitsuba's normalmap takes the perturbed frame's s from the local x axis, bumpmap from dp/du.
    virtual Vec3 tangent(const ShadingPoint& sp, Vec3 n) const = 0;

  private:
    // The frame (local to sp's), and in psp the shading point the nested BSDF sees.
    Frame frame(const ShadingPoint& sp, Vec3 wo, ShadingPoint& psp) const {
        Vec3 n = normal(sp);
        if (wo.z * glm::dot(wo, n) <= 0.f) n = Vec3(-n.x, -n.y, n.z); // face the viewer
        n = glm::normalize(n);
        Vec3 s = tangent(sp, n), t = glm::cross(n, s);
        Frame f(s, t, n);
        psp = sp;
        psp.frame = Frame(sp.frame.to_world(s), sp.frame.to_world(t), sp.frame.to_world(n));
        return f;
    }
    // The shading-normal correction of importance transport, for the perturbed normal n
    // against the unperturbed one (the host applies the geometric normal's part).
    static float adjoint(Vec3 wo, Vec3 wi, Vec3 n) {
        float num = std::abs(glm::dot(wo, n)) * std::abs(wi.z);
        float den = std::abs(wo.z) * std::abs(glm::dot(wi, n));
        return den > 0.f ? num / den : 0.f;
    }
    const BsdfNode* nested_;
};

class NormalMap final : public Perturbed {
  public:
    NormalMap(TexturePtr normals, const BsdfNode* nested)
        : Perturbed(nested), normals_(std::move(normals)) {}

  protected:
    Vec3 normal(const ShadingPoint& sp) const override {
        return normals_->eval(sp) * 2.f - Vec3(1.f);
    }
    Vec3 tangent(const ShadingPoint&, Vec3 n) const override {
        return glm::normalize(Vec3(1.f, 0.f, 0.f) - n * n.x);
    }

  private:
    TexturePtr normals_;
};

class BumpMap final : public Perturbed {
  public:
    BumpMap(TexturePtr height, float scale, const BsdfNode* nested)
        : Perturbed(nested), height_(std::move(height)), scale_(scale) {}

  protected:
    Vec3 normal(const ShadingPoint& sp) const override {
        Vec2 g = scale_ * height_->grad_1(sp.uv);
        Vec3 n = sp.frame.n;
        Vec3 dpdu = sp.dpdu + n * (g.x - glm::dot(n, sp.dpdu));
        Vec3 dpdv = sp.dpdv + n * (g.y - glm::dot(n, sp.dpdv));
        Vec3 pn = glm::cross(dpdu, dpdv);
        float len = glm::length(pn);
        if (!(len > 0.f)) return Vec3(0.f, 0.f, 1.f);
        Vec3 local = sp.frame.to_local(pn / len);
        return local.z < 0.f ? -local : local; // Mitsuba flips it toward the normal
    }
    Vec3 tangent(const ShadingPoint& sp, Vec3 n) const override {
        Vec3 du = sp.frame.to_local(sp.dpdu);
        Vec3 s = du - n * glm::dot(n, du);
        float len = glm::length(s);
        return len > 0.f ? s / len : Frame(n).s;
    }

  private:
    TexturePtr height_;
    float scale_;
};

} // namespace

std::unique_ptr<BsdfNode> make_twosided(const BsdfNode* front, const BsdfNode* back) {
    return std::make_unique<TwoSided>(front, back);
}
std::unique_ptr<BsdfNode> make_null() { return std::make_unique<Null>(); }
std::unique_ptr<BsdfNode> make_mask(TexturePtr opacity, const BsdfNode* nested) {
    static const Null kNull;
    return std::make_unique<Blend>(std::move(opacity), &kNull, nested,
                                   Texture::AsNumber::Luminance);
}
std::unique_ptr<BsdfNode> make_blend(TexturePtr weight, const BsdfNode* first,
                                     const BsdfNode* second, Texture::AsNumber as_number) {
    return std::make_unique<Blend>(std::move(weight), first, second, as_number);
}
std::unique_ptr<BsdfNode> make_normalmap(TexturePtr normals, const BsdfNode* nested) {
    return std::make_unique<NormalMap>(std::move(normals), nested);
}
std::unique_ptr<BsdfNode> make_bumpmap(TexturePtr height, float scale, const BsdfNode* nested) {
    return std::make_unique<BumpMap>(std::move(height), scale, nested);
}

} // namespace gilab
