// Plastics: a diffuse base under a dielectric coat, smooth or rough, with the internal
// scattering of Mitsuba's model (the base's light reflected back down by the coat, summed as
// a geometric series: linear in the base's albedo, or `nonlinear` per channel).
#include "model/bsdf/bsdfs.hpp"
#include "util/parallel.hpp"

#include <gilab/sampling.hpp>

#include <map>
#include <mutex>
#include <tuple>
#include <vector>

namespace gilab {

namespace {

// A rough dielectric interface's total reflectance or transmittance seen under cos_theta,
// integrated over the visible micro-normals on a midpoint grid of the sampling domain.
// (Mitsuba's model loses the energy that single scattering on the microfacets does: the rough
// coat's internal reflectance is well below the smooth coat's.) A finer grid from inside,
// where total internal reflection makes the integrand jump.
float rough_interface(const Microfacet& mf, float cos_theta, float eta, bool transmit) {
    const int kGrid = eta > 1.f ? 64 : 128;
    cos_theta = std::max(cos_theta, 1e-6f);
    Vec3 wo(std::sqrt(std::max(0.f, 1.f - cos_theta * cos_theta)), 0.f, cos_theta);
    double sum = 0.0;
    for (int i = 0; i < kGrid; ++i)
        for (int j = 0; j < kGrid; ++j) {
            Vec3 m = mf.sample_visible(wo, {(i + 0.5f) / kGrid, (j + 0.5f) / kGrid});
            float cos_t, eta_ti;
            float F = fresnel_dielectric(glm::dot(wo, m), eta, cos_t, eta_ti);
            if (transmit) {
                if (cos_t == 0.f) continue;
                Vec3 wi = refract(wo, m, cos_t, eta_ti);
                if (wi.z < 0.f) sum += (1.f - F) * mf.G1(wi, m);
            } else {
                Vec3 wi = reflect(wo, m);
                if (wi.z > 0.f) sum += F * mf.G1(wi, m);
            }
        }
    return float(sum / (kGrid * kGrid));
}

// Mitsuba's table for a rough coat: its transmittance at kTable cosines, and its internal
// reflectance averaged over the cosine-weighted hemisphere. Computed once per distribution,
// roughness and IOR in a process (a scene's plastics share them; so do repeated loads).
constexpr int kTable = 64;
struct CoatTable {
    std::vector<float> transmittance;
    float internal = 0.f;
};
const CoatTable& coat_table(Microfacet::Type type, float alpha, float eta) {
    static std::mutex mutex;
    static std::map<std::tuple<int, float, float>, CoatTable> tables;
    auto key = std::make_tuple(int(type), alpha, eta);
    {
        std::lock_guard<std::mutex> lock(mutex);
        auto it = tables.find(key);
        if (it != tables.end()) return it->second;
    }
    // Computed without the lock: its parallel loop's thread may take up other work meanwhile,
    // which may want a table too. Two threads that compute the same table keep the first.
    Microfacet mf{type, alpha, alpha};
    CoatTable t;
    t.transmittance.resize(kTable);
    // A table is 1.3 million lookups (a fifth of a second): the cosines go to all cores, and
    // the internal reflectance is summed in order afterwards, the same on any number of them.
    std::vector<double> internal(kTable);
    parallel_for_chunks(kTable, 0, [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) {
            float mu = std::max(1e-6f, float(i) / (kTable - 1));
            t.transmittance[i] = rough_interface(mf, mu, eta, true);
            internal[i] = rough_interface(mf, mu, 1.f / eta, false) * mu;
        }
    });
    double sum = 0.0;
    for (double v : internal)
        sum += v;
    t.internal = float(2.0 * sum / kTable);
    std::lock_guard<std::mutex> lock(mutex);
    return tables.emplace(key, std::move(t)).first->second; // map nodes do not move
}

float mean(const Texture& t) { return (t.value.x + t.value.y + t.value.z) / 3.f; }

class Plastic final : public BsdfNode {
  public:
    Plastic(float eta, TexturePtr diffuse, TexturePtr specular, bool nonlinear, Roughness r)
        : eta_(eta), diffuse_(std::move(diffuse)), specular_(std::move(specular)),
          nonlinear_(nonlinear), r_(std::move(r)) {
        float s = specular_ ? mean(*specular_) : 1.f, d = mean(*diffuse_);
        spec_weight_ = s / (d + s);
        if (!r_.rough) {
            internal_ = fresnel_diffuse_reflectance(1.f / eta_);
            return;
        }
        const CoatTable& t = coat_table(r_.type, r_.alpha_u->value.x, eta_);
        transmittance_ = t.transmittance;
        internal_ = t.internal;
    }
    uint32_t flags() const override {
        return GL_BSDF_DIFFUSE | (r_.rough ? GL_BSDF_GLOSSY : GL_BSDF_DELTA);
    }

    Color eval(const ShadingPoint& sp, Vec3 wo, Vec3 wi) const override {
        if (wo.z <= 0.f || wi.z <= 0.f) return Color(0.f);
        Color value(0.f);
        if (r_.rough) {
            Microfacet mf = r_.at(sp);
            Vec3 m = glm::normalize(wo + wi);
            float F = fresnel_dielectric(glm::dot(wo, m), eta_);
            value = specular(sp) * (F * mf.D(m) * mf.G(wo, wi, m) / (4.f * wo.z));
        }
        return value + base(sp) * (kInvPi * wi.z * coat_in(wo.z) * coat_in(wi.z) / (eta_ * eta_));
    }

    float pdf(const ShadingPoint& sp, Vec3 wo, Vec3 wi) const override {
        if (wo.z <= 0.f || wi.z <= 0.f) return 0.f;
        float p_spec = prob_specular(wo.z);
        float p = (1.f - p_spec) * wi.z * kInvPi;
        if (r_.rough) {
            Microfacet mf = r_.at(sp);
            Vec3 m = glm::normalize(wo + wi);
            p += p_spec * mf.pdf_visible(wo, m) / (4.f * glm::dot(wi, m));
        }
        return p;
    }

    bool sample(const ShadingPoint& sp, Vec3 wo, float u_lobe, Vec2 u,
                BsdfSample& out) const override {
        if (wo.z <= 0.f) return false;
        float p_spec = prob_specular(wo.z);
        bool spec = u_lobe < p_spec;
        if (spec && !r_.rough) {
            out.wi = reflect_z(wo);
            out.pdf = p_spec;
            out.weight = specular(sp) * (fresnel_dielectric(wo.z, eta_) / p_spec);
            out.flags = GL_BSDF_DELTA;
            return true;
        }
        if (spec) {
            Vec3 m = r_.at(sp).sample_visible(wo, u);
            out.wi = reflect(wo, m);
            out.flags = GL_BSDF_GLOSSY;
        } else {
            out.wi = square_to_cosine_hemisphere(u);
            out.flags = GL_BSDF_DIFFUSE;
        }
        if (out.wi.z <= 0.f) return false;
        out.pdf = pdf(sp, wo, out.wi);
        if (!(out.pdf > 0.f)) return false;
        // The smooth coat's delta lobe is not in eval: the diffuse sample weighs the base alone.
        out.weight = eval(sp, wo, out.wi) / out.pdf;
        return true;
    }

    float bound(const ShadingPoint& sp, Vec3 wo, Vec3 axis, float cb, float sb) const override {
        if (wo.z <= 0.f) return 0.f;
        // the coat's Fresnel, G and transmittance at wi are at most 1
        float spec =
            r_.rough ? max_component(specular(sp)) * r_.at(sp).reflection_bound(wo, axis, cb, sb)
                     : 0.f;
        float cos_max = cone_cos_max(Vec3(0.f, 0.f, 1.f), axis, cb, sb);
        return spec + max_component(base(sp)) * kInvPi * cos_max * coat_in(wo.z) / (eta_ * eta_);
    }
    Color albedo(const ShadingPoint& sp) const override { return diffuse_->eval(sp); }

  private:
    // Light through the coat at cos_theta: 1 - F for the smooth coat, the table for a rough one.
    float coat_in(float cos_theta) const {
        if (!r_.rough) return 1.f - fresnel_dielectric(cos_theta, eta_);
        float x = std::clamp(cos_theta, 0.f, 1.f) * (kTable - 1);
        int i = std::min(int(x), kTable - 2);
        return transmittance_[i] + (x - i) * (transmittance_[i + 1] - transmittance_[i]);
    }
    float prob_specular(float cos_o) const {
        float t = coat_in(cos_o);
        float s = (1.f - t) * spec_weight_, d = t * (1.f - spec_weight_);
        return s + d > 0.f ? s / (s + d) : 0.f;
    }
    Color base(const ShadingPoint& sp) const {
        Color d = diffuse_->eval(sp);
        Color denom = nonlinear_ ? Color(1.f) - d * internal_ : Color(1.f - internal_);
        return d / denom;
    }
    Color specular(const ShadingPoint& sp) const {
        return specular_ ? specular_->eval(sp) : Color(1.f);
    }

    float eta_;
    TexturePtr diffuse_, specular_;
    bool nonlinear_;
    Roughness r_;
    float spec_weight_ = 0.5f, internal_ = 0.f;
    std::vector<float> transmittance_;
};

} // namespace

std::unique_ptr<BsdfNode> make_plastic(float eta, TexturePtr diffuse, TexturePtr specular,
                                       bool nonlinear, Roughness r) {
    return std::make_unique<Plastic>(eta, std::move(diffuse), std::move(specular), nonlinear,
                                     std::move(r));
}

} // namespace gilab
