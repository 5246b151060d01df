// The host's BSDFs on their own, in the local shading frame: each one's sampling against its
// density (chi-square, per lobe, at normal and grazing incidence, rough and nearly smooth, in
// both transport modes), sample weights equal to eval / pdf, reciprocity where the BSDF is
// reciprocal (and the adjoint relation of refraction), and energy (white furnaces).
#include "model/bsdf/bsdfs.hpp"
#include "stats.hpp"

#include <gtest/gtest.h>

#include <array>
#include <functional>
#include <random>

using namespace gilab;
using namespace gilab::test;

namespace {

constexpr double kAlpha = 0.01;
constexpr int kSamples = 300000;

TexturePtr value(float v) { return Texture::constant(Color(v)); }
TexturePtr rgb(float r, float g, float b) { return Texture::constant(Color(r, g, b)); }

Roughness rough(Microfacet::Type t, float au, float av = -1.f) {
    Roughness r;
    r.rough = true;
    r.type = t;
    r.alpha_u = value(au);
    r.alpha_v = av < 0.f ? r.alpha_u : value(av);
    return r;
}

struct Case {
    std::string name;
    std::shared_ptr<BsdfNode> bsdf;
};

// Nested BSDFs must outlive their wrappers: kept here for the whole test binary.
std::vector<std::shared_ptr<BsdfNode>>& keep() {
    static std::vector<std::shared_ptr<BsdfNode>> k;
    return k;
}
const BsdfNode* kept(std::unique_ptr<BsdfNode> b) {
    keep().push_back(std::move(b));
    return keep().back().get();
}

std::vector<Case> cases() {
    using T = Microfacet::Type;
    std::vector<Case> c;
    auto add = [&](std::string n, std::unique_ptr<BsdfNode> b) { c.push_back({n, std::move(b)}); };
    Color gold_eta(0.1456f, 0.3729f, 1.4413f), gold_k(3.9565f, 2.3955f, 1.6006f);
    auto eta = Texture::constant(gold_eta), k = Texture::constant(gold_k);
    add("diffuse", make_diffuse(rgb(0.2f, 0.5f, 0.8f)));
    add("roughconductor beckmann 0.3",
        make_conductor(eta, k, value(1.f), rough(T::Beckmann, 0.3f)));
    add("roughconductor ggx 0.5", make_conductor(eta, k, value(1.f), rough(T::GGX, 0.5f)));
    add("roughconductor ggx 0.1", make_conductor(eta, k, value(1.f), rough(T::GGX, 0.1f)));
    add("roughconductor beckmann anisotropic",
        make_conductor(eta, k, value(1.f), rough(T::Beckmann, 0.4f, 0.1f)));
    add("roughconductor ggx anisotropic",
        make_conductor(eta, k, value(1.f), rough(T::GGX, 0.1f, 0.5f)));
    add("roughdielectric beckmann 0.3",
        make_dielectric(1.5f, value(1.f), value(1.f), rough(T::Beckmann, 0.3f), false));
    add("roughdielectric ggx 0.2",
        make_dielectric(1.33f, value(1.f), value(1.f), rough(T::GGX, 0.2f), false));
    add("roughdielectric ggx anisotropic",
        make_dielectric(1.5f, value(1.f), value(1.f), rough(T::GGX, 0.4f, 0.15f), false));
    add("plastic", make_plastic(1.5f, rgb(0.3f, 0.6f, 0.2f), nullptr, false, Roughness{}));
    add("roughplastic beckmann 0.2",
        make_plastic(1.5f, rgb(0.3f, 0.6f, 0.2f), nullptr, false, rough(T::Beckmann, 0.2f)));
    add("roughplastic ggx 0.4 nonlinear",
        make_plastic(1.9f, rgb(0.5f, 0.1f, 0.9f), nullptr, true, rough(T::GGX, 0.4f)));
    add("dielectric (delta only)",
        make_dielectric(1.5f, value(1.f), value(1.f), Roughness{}, false));
    add("mask over diffuse", make_mask(value(0.4f), kept(make_diffuse(value(0.7f)))));
    add("blend of diffuse and rough conductor",
        make_blend(value(0.3f), kept(make_diffuse(value(0.7f))),
                   kept(make_conductor(eta, k, value(1.f), rough(T::GGX, 0.3f))),
                   Texture::AsNumber::Luminance));
    add("twosided rough conductor",
        make_twosided(kept(make_conductor(eta, k, value(1.f), rough(T::GGX, 0.3f))),
                      kept(make_conductor(eta, k, value(1.f), rough(T::GGX, 0.3f)))));
    add("normalmap over rough conductor",
        make_normalmap(Texture::constant(Color(0.6f, 0.45f, 0.9f)),
                       kept(make_conductor(eta, k, value(1.f), rough(T::GGX, 0.3f)))));
    PrincipledParams pp;
    pp.base_color = rgb(0.3f, 0.6f, 0.8f);
    pp.roughness = value(0.4f);
    pp.metallic = value(0.3f);
    pp.sheen = value(0.5f);
    pp.clearcoat = value(0.7f);
    pp.clearcoat_gloss = value(0.2f);
    pp.spec_tint = value(0.4f);
    add("principled opaque", make_principled(pp));
    pp.spec_trans = value(0.6f);
    pp.anisotropic = value(0.5f);
    pp.flatness = value(0.3f);
    pp.sheen_tint = value(0.5f);
    add("principled with transmission, anisotropic", make_principled(pp));
    pp.diff_trans = value(0.8f);
    pp.eta_texture = value(1.33f);
    add("principledthin", make_principled_thin(pp));
    add("hair", make_hair(HairParams{}));
    HairParams light;
    light.eumelanin = 0.2f;
    light.pheomelanin = 0.4f;
    light.longitudinal_roughness = 0.5f;
    light.azimuthal_roughness = 0.7f;
    light.scale_tilt = 5.f;
    add("hair light, rough, tilted", make_hair(light));
    HairParams absorbing;
    absorbing.sigma_a = rgb(0.2f, 0.25f, 0.7f);
    absorbing.scale = 2.f;
    absorbing.longitudinal_roughness = 0.2f;
    absorbing.azimuthal_roughness = 0.2f;
    add("hair sigma_a, smooth", make_hair(absorbing));
    return c;
}

float uni(std::mt19937_64& r) {
    return std::uniform_real_distribution<float>(0.f, 0x1.fffffep-1f)(r);
}

Vec3 direction(float cos_theta, float phi = 0.7f) {
    float s = std::sqrt(std::max(0.f, 1.f - cos_theta * cos_theta));
    return {s * std::cos(phi), s * std::sin(phi), cos_theta};
}

// Non-delta samples binned over the sphere in (cos theta, phi) against the integrated pdf.
Chi2Result sampling_chi2(const BsdfNode& b, const ShadingPoint& sp, Vec3 wo) {
    constexpr int nt = 24, np = 48;
    std::vector<double> obs(size_t(nt) * np, 0.0), exp(size_t(nt) * np, 0.0);
    std::mt19937_64 rng(777);
    for (int i = 0; i < kSamples; ++i) {
        BsdfSample s;
        float ul = uni(rng);
        Vec2 u(uni(rng), uni(rng));
        if (!b.sample(sp, wo, ul, u, s) || (s.flags & GL_BSDF_DELTA)) continue;
        float ct = std::clamp(s.wi.z, -1.f, 1.f);
        float phi = std::atan2(s.wi.y, s.wi.x);
        if (phi < 0) phi += 2 * kPi;
        int bt = std::min(nt - 1, int((ct + 1) * 0.5f * nt)),
            bp = std::min(np - 1, int(phi / (2 * kPi) * np));
        obs[size_t(bt) * np + bp] += 1;
    }
    constexpr int sub = 32;
    for (int bt = 0; bt < nt; ++bt)
        for (int bp = 0; bp < np; ++bp) {
            double sum = 0;
            for (int j = 0; j < sub; ++j)
                for (int k = 0; k < sub; ++k) {
                    double ct = -1 + 2.0 * (bt + (j + 0.5) / sub) / nt;
                    double phi = 2 * kPi * (bp + (k + 0.5) / sub) / np;
                    double st = std::sqrt(std::max(0.0, 1 - ct * ct));
                    Vec3 wi(float(st * std::cos(phi)), float(st * std::sin(phi)), float(ct));
                    sum += b.pdf(sp, wo, wi);
                }
            exp[size_t(bt) * np + bp] = kSamples * sum / (sub * sub) * (2.0 / nt) * (2 * kPi / np);
        }
    return chi2_test(obs, exp);
}

ShadingPoint point(int mode) {
    ShadingPoint sp;
    sp.mode = mode;
    sp.uv = {0.3f, 0.6f};
    return sp;
}

} // namespace

TEST(BsdfSampling, ChiSquareAgainstPdfPerBsdfIncidenceAndMode) {
    for (const Case& c : cases())
        for (int mode : {GL_MODE_RADIANCE, GL_MODE_IMPORTANCE})
            for (float cos_o : {0.95f, 0.5f, 0.15f, -0.6f}) { // normal, oblique, grazing, below
                ShadingPoint sp = point(mode);
                Vec3 wo = direction(cos_o);
                Chi2Result r = sampling_chi2(*c.bsdf, sp, wo);
                EXPECT_GT(r.p_value, kAlpha)
                    << c.name << ", mode " << mode << ", cos " << cos_o << ": " << r.summary();
            }
}

// The chi-square test above can fail: a pdf that forgets the Fresnel lobe choice is caught.
TEST(BsdfSampling, ChiSquareCatchesAWrongLobeProbability) {
    using T = Microfacet::Type;
    class Skewed final : public BsdfNode {
      public:
        explicit Skewed(std::unique_ptr<BsdfNode> b) : b_(std::move(b)) {}
        uint32_t flags() const override { return b_->flags(); }
        Color eval(const ShadingPoint& sp, Vec3 wo, Vec3 wi) const override {
            return b_->eval(sp, wo, wi);
        }
        float pdf(const ShadingPoint& sp, Vec3 wo, Vec3 wi) const override {
            return b_->pdf(sp, wo, wi) * (wi.z > 0.f ? 1.1f : 0.9f);
        }
        bool sample(const ShadingPoint& sp, Vec3 wo, float ul, Vec2 u,
                    BsdfSample& s) const override {
            return b_->sample(sp, wo, ul, u, s);
        }
        Color albedo(const ShadingPoint& sp) const override { return b_->albedo(sp); }
        std::unique_ptr<BsdfNode> b_;
    };
    Skewed s(make_dielectric(1.5f, value(1.f), value(1.f), rough(T::GGX, 0.3f), false));
    Chi2Result r = sampling_chi2(s, point(GL_MODE_RADIANCE), direction(0.7f));
    EXPECT_LT(r.p_value, 1e-6) << r.summary();
}

TEST(BsdfSampling, WeightIsEvalOverPdf) {
    std::mt19937_64 rng(99);
    for (const Case& c : cases())
        for (int mode : {GL_MODE_RADIANCE, GL_MODE_IMPORTANCE})
            for (float cos_o : {0.9f, 0.3f, -0.5f}) {
                ShadingPoint sp = point(mode);
                Vec3 wo = direction(cos_o, 1.3f);
                int checked = 0;
                for (int i = 0; i < 2000; ++i) {
                    BsdfSample s;
                    if (!c.bsdf->sample(sp, wo, uni(rng), {uni(rng), uni(rng)}, s)) continue;
                    ASSERT_TRUE(is_finite(s.weight) && std::isfinite(s.pdf) && s.pdf > 0.f)
                        << c.name;
                    if (s.flags & GL_BSDF_DELTA) continue;
                    Color expect = c.bsdf->eval(sp, wo, s.wi) / c.bsdf->pdf(sp, wo, s.wi);
                    for (int ch = 0; ch < 3; ++ch)
                        ASSERT_NEAR(s.weight[ch], expect[ch], 2e-3f * std::max(1.f, expect[ch]))
                            << c.name << " mode " << mode << " cos " << cos_o;
                    EXPECT_NEAR(s.pdf, c.bsdf->pdf(sp, wo, s.wi), 1e-3f * s.pdf) << c.name;
                    ++checked;
                }
                bool two_sided = c.name.find("dielectric") != std::string::npos ||
                                 c.name.find("twosided") != std::string::npos;
                if (!(c.bsdf->flags() & GL_BSDF_DELTA) && (cos_o > 0.f || two_sided)) {
                    EXPECT_GT(checked, 100) << c.name << " cos " << cos_o;
                }
            }
}

// f(wo, wi) = f(wi, wo) for reflection; for refraction, importance transport's BSDF is the
// adjoint of radiance transport's: f_importance(wo, wi) = f_radiance(wi, wo).
TEST(BsdfProperties, ReciprocityAndTheAdjointOfRefraction) {
    std::mt19937_64 rng(5);
    for (const Case& c : cases()) {
        if (c.name.find("normalmap") != std::string::npos) continue; // its frame follows wo
        // Mitsuba's thin principled model, whose terms gilab follows, is not reciprocal: its
        // specular transmission asks wo and wi different questions about their side of the
        // mirrored half vector, so near grazing one order has the lobe and the other not
        // (measured: 0.01528 against 0.01583). Sampling and eval/pdf are checked above.
        if (c.name == "principledthin") continue;
        // The hair model reads the fibre offset h from wo alone (as Mitsuba's does): not
        // reciprocal, by construction.
        if (c.name.rfind("hair", 0) == 0) continue;
        for (int i = 0; i < 500; ++i) {
            Vec3 a = direction(uni(rng) * 2.f - 1.f, uni(rng) * 2 * kPi);
            Vec3 b = direction(uni(rng) * 2.f - 1.f, uni(rng) * 2 * kPi);
            if (std::abs(a.z) < 0.05f || std::abs(b.z) < 0.05f) continue;
            Color f_ab = c.bsdf->eval(point(GL_MODE_IMPORTANCE), a, b) / std::abs(b.z);
            Color f_ba = c.bsdf->eval(point(GL_MODE_RADIANCE), b, a) / std::abs(a.z);
            for (int ch = 0; ch < 3; ++ch)
                ASSERT_NEAR(f_ab[ch], f_ba[ch], 1e-3f * std::max(1.f, f_ab[ch])) << c.name;
        }
    }
}

// Mean sample weight in importance mode: the fraction of light scattered, never above 1.
double albedo(const BsdfNode& b, Vec3 wo, int n, double* stderr_out) {
    std::mt19937_64 rng(2024);
    ShadingPoint sp = point(GL_MODE_IMPORTANCE);
    double sum = 0, sum2 = 0;
    for (int i = 0; i < n; ++i) {
        BsdfSample s;
        double w = 0;
        if (b.sample(sp, wo, uni(rng), {uni(rng), uni(rng)}, s)) w = luminance(s.weight);
        sum += w;
        sum2 += w * w;
    }
    double m = sum / n;
    *stderr_out = std::sqrt(std::max(0.0, sum2 / n - m * m) / n);
    return m;
}

TEST(BsdfProperties, WhiteFurnaces) {
    using T = Microfacet::Type;
    auto mirror_eta = value(0.f), mirror_k = value(1.f); // Mitsuba's material "none"
    struct F {
        std::string name;
        std::unique_ptr<BsdfNode> b;
        double lo, hi; // the albedo's range at cos 0.8
    };
    std::vector<F> fs;
    fs.push_back(
        {"smooth mirror", make_conductor(mirror_eta, mirror_k, value(1.f), Roughness{}), 1.0, 1.0});
    // single-scattering microfacets lose a little energy, more when rough
    fs.push_back({"rough mirror ggx 0.05",
                  make_conductor(mirror_eta, mirror_k, value(1.f), rough(T::GGX, 0.05f)), 0.99,
                  1.0});
    fs.push_back({"rough mirror beckmann 0.5",
                  make_conductor(mirror_eta, mirror_k, value(1.f), rough(T::Beckmann, 0.5f)), 0.85,
                  1.0});
    fs.push_back({"dielectric R + T",
                  make_dielectric(1.5f, value(1.f), value(1.f), Roughness{}, false), 1.0, 1.0});
    fs.push_back({"thin dielectric",
                  make_dielectric(1.5f, value(1.f), value(1.f), Roughness{}, true), 1.0, 1.0});
    fs.push_back({"rough dielectric ggx 0.05",
                  make_dielectric(1.5f, value(1.f), value(1.f), rough(T::GGX, 0.05f), false), 0.99,
                  1.0});
    fs.push_back({"rough dielectric beckmann 0.4",
                  make_dielectric(1.5f, value(1.f), value(1.f), rough(T::Beckmann, 0.4f), false),
                  0.85, 1.0});
    fs.push_back({"white diffuse", make_diffuse(value(1.f)), 1.0, 1.0});
    fs.push_back(
        {"white plastic", make_plastic(1.5f, value(1.f), nullptr, false, Roughness{}), 0.9, 1.0});
    // Mitsuba's rough plastic loses the single-scattering energy of its coat, inside too
    fs.push_back({"white rough plastic",
                  make_plastic(1.5f, value(1.f), nullptr, true, rough(T::GGX, 0.3f)), 0.6, 0.8});
    // a fibre that absorbs nothing scatters everything, from every direction: its lobes' A_p
    // sum to one and each M_p and N_p is normalized
    HairParams clear;
    clear.eumelanin = clear.pheomelanin = 0.f;
    fs.push_back({"clear hair", make_hair(clear), 1.0, 1.0});
    clear.longitudinal_roughness = 0.1f;
    clear.azimuthal_roughness = 0.9f;
    clear.scale_tilt = -3.f;
    fs.push_back({"clear hair, smooth and tilted", make_hair(clear), 1.0, 1.0});
    for (const F& f : fs)
        for (float cos_o : {0.8f, 0.2f}) {
            double se;
            double a = albedo(*f.b, direction(cos_o), 200000, &se);
            EXPECT_LE(a, 1.0 + 4 * se + 1e-4) << f.name << " cos " << cos_o;
            if (cos_o == 0.8f) {
                EXPECT_GE(a, f.lo - 4 * se - 1e-4) << f.name;
                EXPECT_LE(a, f.hi + 4 * se + 1e-4) << f.name;
            }
        }
    // and from inside the glass: total internal reflection keeps all of it
    double se;
    auto glass = make_dielectric(1.5f, value(1.f), value(1.f), Roughness{}, false);
    EXPECT_NEAR(albedo(*glass, direction(-0.3f), 10000, &se), 1.0, 1e-6);
}

TEST(BsdfProperties, DielectricFresnelMatchesTheClosedForm) {
    // normal incidence: ((n - 1) / (n + 1))^2; beyond the critical angle: 1
    EXPECT_NEAR(fresnel_dielectric(1.f, 1.5f), 0.04f, 1e-6f);
    EXPECT_NEAR(fresnel_dielectric(-1.f, 1.5f), 0.04f, 1e-6f);
    EXPECT_EQ(fresnel_dielectric(-0.5f, 1.5f), 1.f); // sin > 1/1.5 inside
    Color f = fresnel_conductor(1.f, Color(0.2f), Color(3.f));
    float expect = (0.8f * 0.8f + 9.f) / (1.2f * 1.2f + 9.f); // ((n-1)^2 + k^2) / ((n+1)^2 + k^2)
    EXPECT_NEAR(f.x, expect, 1e-5f);
}

// BsdfNode::bound, which lightcuts use at glossy receivers: over cones of directions of every
// width, at normal, oblique and grazing wo (and from the back for twosided), no eval inside the
// cone exceeds it (random directions in the cone, its axis, and the mirror direction when it is
// inside). It must also be worth having: a narrow cone away from a rough conductor's lobe is
// bounded far below the lobe's peak. BSDFs without a bound say so (negative).
TEST(BsdfProperties, BoundHoldsOverEveryConeAndIsTight) {
    std::mt19937_64 rng(31);
    const std::vector<std::string> bounded = {
        "diffuse", "roughconductor", "plastic", "roughplastic", "mask", "blend", "twosided"};
    int checked = 0;
    for (const Case& c : cases()) {
        ShadingPoint sp = point(GL_MODE_RADIANCE);
        float whole = c.bsdf->bound(sp, direction(0.8f), Vec3(0, 0, 1), -1.f, 0.f);
        bool expect = false;
        for (const std::string& b : bounded)
            expect |= c.name.rfind(b, 0) == 0;
        EXPECT_EQ(whole >= 0.f, expect) << c.name;
        if (whole < 0.f) continue;
        for (float cos_o : {1.f, 0.5f, 0.08f, -0.6f}) {
            Vec3 wo = direction(cos_o, 0.3f);
            for (int cone = 0; cone < 40; ++cone) {
                Vec3 axis = direction(uni(rng) * 2.f - 1.f, uni(rng) * 2 * kPi);
                float half = std::array<float, 5>{0.002f, 0.05f, 0.3f, 1.2f, 3.1f}[cone % 5];
                float cb = std::cos(half), sb = std::sin(half);
                float bound = c.bsdf->bound(sp, wo, axis, cb, sb);
                ASSERT_GE(bound, 0.f) << c.name;
                Frame f(axis);
                Vec3 mirror(-wo.x, -wo.y, wo.z);
                for (int i = 0; i < 2000; ++i) {
                    Vec3 wi; // spread over the cone; then its axis and the mirror direction
                    if (i == 0) {
                        wi = axis;
                    } else if (i == 1) {
                        if (glm::dot(mirror, axis) < std::cos(0.9999f * half)) continue;
                        wi = mirror;
                    } else { // by angle: cos-then-sqrt loses a narrow cone's edge in floats
                        float t = 0.9999f * half * std::sqrt(uni(rng)), phi = uni(rng) * 2 * kPi;
                        wi = f.to_world(Vec3(std::sin(t) * std::cos(phi),
                                             std::sin(t) * std::sin(phi), std::cos(t)));
                    }
                    float e = max_component(c.bsdf->eval(sp, wo, wi));
                    ASSERT_LE(e, bound * 1.0001f + 1e-6f)
                        << c.name << ": cos_o " << cos_o << ", half-angle " << half;
                    ++checked;
                }
            }
        }
    }
    EXPECT_GT(checked, 100000);
    // A rough conductor seen from above: a 3-degree cone 60 degrees off its mirror direction
    // is bounded by less than a tenth of what a cone on the mirror direction is.
    Color eta(0.2f), k(3.9f);
    auto mf = make_conductor(Texture::constant(eta), Texture::constant(k), value(1.f),
                             rough(Microfacet::Type::GGX, 0.1f));
    ShadingPoint sp = point(GL_MODE_RADIANCE);
    float cb = std::cos(0.05f), sb = std::sin(0.05f);
    float on = mf->bound(sp, Vec3(0, 0, 1), Vec3(0, 0, 1), cb, sb);
    float off = mf->bound(sp, Vec3(0, 0, 1), direction(0.5f), cb, sb);
    float peak = max_component(mf->eval(sp, Vec3(0, 0, 1), Vec3(0, 0, 1)));
    EXPECT_GE(on, peak);
    EXPECT_LT(off, 0.1f * on);
    EXPECT_LT(on, 1.5f * peak); // the cone is narrow: the bound is near the peak
}

// Energy of the hair model itself, not of its sampler (whose weights are eval / pdf): a clear
// fibre's eval integrates to one over the sphere, from every direction of view, and an
// absorbing one's to less.
TEST(BsdfProperties, ClearHairScattersAllTheEnergyItReceives) {
    HairParams clear;
    clear.eumelanin = clear.pheomelanin = 0.f;
    auto integral = [](const BsdfNode& b, Vec3 wo) {
        constexpr int nt = 400, np = 800; // midpoint rule in (sin theta along the fibre, phi)
        double sum = 0;
        ShadingPoint sp = point(GL_MODE_RADIANCE);
        for (int i = 0; i < nt; ++i)
            for (int j = 0; j < np; ++j) {
                double y = -1 + 2.0 * (i + 0.5) / nt, phi = 2 * kPi * (j + 0.5) / np;
                double c = std::sqrt(1 - y * y);
                Vec3 wi(float(c * std::cos(phi)), float(y), float(c * std::sin(phi)));
                sum += luminance(b.eval(sp, wo, wi));
            }
        return sum * (2.0 / nt) * (2 * kPi / np);
    };
    auto hair = make_hair(clear);
    for (Vec3 wo : {direction(0.9f), direction(0.3f, 2.f), direction(0.5f, -1.f)})
        EXPECT_NEAR(integral(*hair, wo), 1.0, 5e-3) << wo.x << " " << wo.y << " " << wo.z;
    auto brown = make_hair(HairParams{});
    double a = integral(*brown, direction(0.9f));
    EXPECT_GT(a, 0.05);
    EXPECT_LT(a, 0.5); // dark hair keeps most of what enters it
}
