// Mitsuba 3's hair: the near-field fibre model of Chiang et al. 2016 (after d'Eon et al. 2011
// and Marschner et al. 2003). One scattering event stands for the whole walk through the fibre:
// reflection (p = 0), transmission (p = 1), one internal bounce (p = 2) and the rest summed
// (p = 3), each a longitudinal lobe M_p (tilted by the cuticle scales) times an azimuthal lobe
// N_p (a trimmed logistic about the specular azimuth) times its attenuation A_p.
//
// The local frame is Mitsuba's on its curves: x runs around the fibre (dp/du), y along it, z
// is the normal. The offset h across the fibre is read from the direction toward the viewer
// (wo, Mitsuba's si.wi), in every transport mode, so that path and light tracing agree.
#include "model/bsdf/bsdfs.hpp"

#include <cmath>

namespace gilab {

namespace {

constexpr int kP = 3; // lobes 0..kP-1 modelled one by one, kP the sum of the rest

// The modified Bessel function I0 by its series (converged to float precision below 12), and
// log I0 with its asymptotic expansion above.
float bessel_i0(float x) {
    float sum = 1.f, term = 1.f, x2 = 0.25f * x * x;
    for (int k = 1; k <= 20; ++k) {
        term *= x2 / float(k * k);
        sum += term;
    }
    return sum;
}
float log_bessel_i0(float x) {
    if (x > 12.f) return x + 0.5f * (-std::log(2.f * kPi * x) + 1.f / (8.f * x));
    return std::log(bessel_i0(x));
}

// d'Eon's longitudinal lobe with variance v, as a density over directions for a uniform
// azimuth (the 1 / 2 pi included), in the stable form for small v.
float longitudinal(float v, float sin_i, float cos_i, float sin_o, float cos_o) {
    float kappa = 1.f / v, a = cos_i * cos_o * kappa, b = sin_i * sin_o * kappa;
    float m = kappa > 10.f
                  ? std::exp(log_bessel_i0(a) - b - kappa + std::log(kappa)) // 2 sinh ~ e^kappa
                  : std::exp(-b) * bessel_i0(a) * kappa / (2.f * std::sinh(kappa));
    return m * (0.5f * kInvPi);
}

float logistic(float x, float s) {
    float e = std::exp(-std::abs(x) / s);
    return e / (s * (1.f + e) * (1.f + e));
}
float logistic_cdf(float x, float s) { return 1.f / (1.f + std::exp(-x / s)); }

// The logistic on [-pi, pi], normalized there.
float trimmed_logistic(float x, float s) {
    return logistic(x, s) / (logistic_cdf(kPi, s) - logistic_cdf(-kPi, s));
}
float sample_trimmed_logistic(float u, float s) {
    float lo = logistic_cdf(-kPi, s), k = logistic_cdf(kPi, s) - lo;
    float x = -s * std::log(1.f / (u * k + lo) - 1.f);
    return std::clamp(x, -kPi, kPi);
}

// What eval, pdf and sample share about the viewer's direction.
struct Incidence {
    float sin_i, cos_i, phi_i, h, gamma_i, gamma_t, cos_gamma_t, cos_theta_t;
    bool valid;
};

struct Lobes {
    Color a[kP + 1]; // attenuations A_p
    float pdf[kP + 1];
};

class Hair final : public BsdfNode {
  public:
    explicit Hair(const HairParams& hp) : hp_(hp) {
        float sin_a = std::sin(glm::radians(hp.scale_tilt));
        sin2k_[0] = sin_a;
        cos2k_[0] = std::sqrt(std::max(0.f, 1.f - sin_a * sin_a));
        for (int i = 1; i < 3; ++i) { // the angles 2 alpha and 4 alpha
            sin2k_[i] = 2.f * cos2k_[i - 1] * sin2k_[i - 1];
            cos2k_[i] = cos2k_[i - 1] * cos2k_[i - 1] - sin2k_[i - 1] * sin2k_[i - 1];
        }
        float bn = hp.azimuthal_roughness, bm = hp.longitudinal_roughness;
        s_ = std::sqrt(kPi / 8.f) * (0.265f * bn + 1.194f * bn * bn + 5.372f * std::pow(bn, 22.f));
        float r = 0.726f * bm + 0.812f * bm * bm + 3.7f * std::pow(bm, 20.f);
        v_[0] = r * r;
        v_[1] = 0.25f * v_[0];
        v_[2] = v_[3] = 4.f * v_[0];
    }
    uint32_t flags() const override { return GL_BSDF_GLOSSY | GL_BSDF_TRANSMISSION; }
    bool needs_tangents() const override { return true; }

    Color eval(const ShadingPoint& sp, Vec3 wo, Vec3 wi) const override {
        Incidence in = incidence(wo);
        if (!in.valid) return Color(0.f);
        Lobes l = lobes(sp, in);
        Color f = sum(in, l.a, wi, [](const Color& a) { return a; });
        return is_finite(f) ? f : Color(0.f);
    }
    float pdf(const ShadingPoint& sp, Vec3 wo, Vec3 wi) const override {
        Incidence in = incidence(wo);
        if (!in.valid) return 0.f;
        Lobes l = lobes(sp, in);
        float p = sum(in, l.pdf, wi, [](float a) { return a; });
        return std::isfinite(p) ? p : 0.f;
    }
    bool sample(const ShadingPoint& sp, Vec3 wo, float u_lobe, Vec2 u,
                BsdfSample& out) const override {
        Incidence in = incidence(wo);
        if (!in.valid) return false;
        Lobes l = lobes(sp, in);
        int p = 0;
        for (; p < kP && !(u_lobe < l.pdf[p]); ++p)
            u_lobe -= l.pdf[p];
        if (!(l.pdf[p] > 0.f)) return false;
        float u_az = std::clamp(u_lobe / l.pdf[p], 0.f, 0x1.fffffep-1f);
        float sin_ip, cos_ip;
        tilt(in, p, sin_ip, cos_ip);
        // The longitudinal angle about the tilted cone, then the azimuth about its lobe.
        // (exp(-2 / v) underflows for smooth fibres: log(0) is -inf, clamped to -1)
        float cos_t = 1.f + v_[p] * std::log(u.x + (1.f - u.x) * std::exp(-2.f / v_[p]));
        cos_t = std::clamp(cos_t, -1.f, 1.f);
        float sin_t = std::sqrt(std::max(0.f, 1.f - cos_t * cos_t));
        float sin_o = -cos_t * sin_ip + sin_t * std::cos(2.f * kPi * u.y) * cos_ip;
        float cos_o = std::sqrt(std::max(0.f, 1.f - sin_o * sin_o));
        float dphi =
            p < kP ? specular_azimuth(in, p) + sample_trimmed_logistic(u_az, s_) : 2.f * kPi * u_az;
        float phi_o = in.phi_i + dphi;
        out.wi = Vec3(cos_o * std::cos(phi_o), sin_o, cos_o * std::sin(phi_o));
        out.pdf = sum(in, l.pdf, out.wi, [](float a) { return a; });
        if (!(out.pdf > 0.f) || !std::isfinite(out.pdf)) return false;
        out.weight = sum(in, l.a, out.wi, [](const Color& a) { return a; }) / out.pdf;
        out.flags = GL_BSDF_GLOSSY;
        return is_finite(out.weight);
    }
    // The fraction a fibre scatters seen head-on through its axis (h = 0): the sum of A_p.
    Color albedo(const ShadingPoint& sp) const override {
        Incidence in = incidence(Vec3(0.f, 0.f, 1.f));
        Lobes l = lobes(sp, in);
        Color a(0.f);
        for (const Color& c : l.a)
            a += c;
        return a;
    }

  private:
    Incidence incidence(Vec3 w) const {
        Incidence in{};
        in.sin_i = std::clamp(w.y, -1.f, 1.f);
        in.cos_i = std::sqrt(std::max(0.f, 1.f - in.sin_i * in.sin_i));
        in.valid = in.cos_i > 1e-6f; // along the fibre there is no cross-section to scatter in
        if (!in.valid) return in;
        in.phi_i = std::atan2(w.z, w.x);
        float proj = std::sqrt(w.x * w.x + w.z * w.z);
        float g = proj > 0.f ? std::acos(std::clamp(w.z / proj, -1.f, 1.f)) : 0.f;
        in.gamma_i = w.x < 0.f ? g : -g;
        in.h = std::sin(in.gamma_i);
        float eta = hp_.eta, sin_t = in.sin_i / eta;
        in.cos_theta_t = std::sqrt(std::max(0.f, 1.f - sin_t * sin_t));
        // Bravais' index for the projection onto the fibre's cross-section.
        float eta_p = std::sqrt(std::max(0.f, eta * eta - in.sin_i * in.sin_i)) / in.cos_i;
        float sin_gt = std::clamp(in.h / eta_p, -1.f, 1.f);
        in.gamma_t = std::asin(sin_gt);
        in.cos_gamma_t = std::sqrt(std::max(0.f, 1.f - sin_gt * sin_gt));
        return in;
    }
    Color sigma_a(const ShadingPoint& sp) const {
        if (hp_.sigma_a) return hp_.scale * hp_.sigma_a->eval(sp);
        // d'Eon et al.'s absorption of the two melanins, per unit radius
        return hp_.eumelanin * Color(0.419f, 0.697f, 1.37f) +
               hp_.pheomelanin * Color(0.187f, 0.4f, 1.05f);
    }
    Lobes lobes(const ShadingPoint& sp, const Incidence& in) const {
        Lobes l;
        Color tr = glm::exp(-sigma_a(sp) * (2.f * in.cos_gamma_t / in.cos_theta_t));
        float cos_gi = std::sqrt(std::max(0.f, 1.f - in.h * in.h));
        float f = fresnel_dielectric(in.cos_i * cos_gi, hp_.eta);
        l.a[0] = Color(f);
        l.a[1] = (1.f - f) * (1.f - f) * tr;
        for (int p = 2; p < kP; ++p)
            l.a[p] = l.a[p - 1] * tr * f;
        l.a[kP] = l.a[kP - 1] * f * tr / (Color(1.f) - tr * f);
        float total = 0.f;
        for (int p = 0; p <= kP; ++p)
            total += l.pdf[p] = luminance(l.a[p]);
        for (float& p : l.pdf)
            p = total > 0.f ? p / total : 0.f;
        return l;
    }
    // The viewer's longitudinal angle turned by the scales: -2 alpha for R, alpha for TT, 4
    // alpha for TRT, none for the rest.
    void tilt(const Incidence& in, int p, float& sin_ip, float& cos_ip) const {
        static constexpr int kAngle[kP] = {1, 0, 2};
        float sign = p == 0 ? -1.f : 1.f;
        if (p >= kP) {
            sin_ip = in.sin_i, cos_ip = in.cos_i;
            return;
        }
        float s = sin2k_[kAngle[p]], c = cos2k_[kAngle[p]];
        sin_ip = in.sin_i * c + sign * in.cos_i * s;
        cos_ip = std::abs(in.cos_i * c - sign * in.sin_i * s);
    }
    static float specular_azimuth(const Incidence& in, int p) {
        return 2.f * float(p) * in.gamma_t - 2.f * in.gamma_i + float(p) * kPi;
    }
    // Sum over the lobes of weight_p M_p N_p (2 pi for the modelled lobes' azimuthal density;
    // the rest is uniform in azimuth, its 1 / 2 pi already in M).
    template <class T, class Weight>
    T sum(const Incidence& in, const T* w, Vec3 wi, Weight weight) const {
        float sin_o = std::clamp(wi.y, -1.f, 1.f);
        float cos_o = std::sqrt(std::max(0.f, 1.f - sin_o * sin_o));
        float dphi = std::atan2(wi.z, wi.x) - in.phi_i;
        T total = weight(w[kP]) * longitudinal(v_[kP], in.sin_i, in.cos_i, sin_o, cos_o);
        for (int p = 0; p < kP; ++p) {
            float sin_ip, cos_ip;
            tilt(in, p, sin_ip, cos_ip);
            float phi = std::remainder(dphi - specular_azimuth(in, p), 2.f * kPi);
            total += weight(w[p]) * (longitudinal(v_[p], sin_ip, cos_ip, sin_o, cos_o) * 2.f * kPi *
                                     trimmed_logistic(phi, s_));
        }
        return total;
    }

    HairParams hp_;
    float v_[kP + 1]; // longitudinal variances
    float s_;         // the azimuthal logistic's scale
    float sin2k_[3], cos2k_[3];
};

} // namespace

std::unique_ptr<BsdfNode> make_hair(const HairParams& p) { return std::make_unique<Hair>(p); }

} // namespace gilab
