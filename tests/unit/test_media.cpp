// Participating media against analytic answers: Beer-Lambert transmittance through a
// homogeneous slab, a grid's transmittance against quadrature of its optical depth, delta
// tracking's free-flight distribution, and the phase functions (densities that integrate to 1,
// sampled as they evaluate, by chi-square), and the lanes' Henyey-Greenstein kernels against them.
#include "model/medium/medium.hpp"
#include "model/shading.hpp"
#include "render/lanes_api.hpp"
#include "scene_helpers.hpp"
#include "stats.hpp"

#include <gilab/sampling.hpp>

#include <gtest/gtest.h>

#include <random>

using namespace gilab;
using namespace gilab::test;

namespace {

// One stream for a whole test, as MediumRng is drawn from by the renderer (one per query).
struct Rng {
    MediumRng stream{12345};
    MediumRng& medium() { return stream; }
};

Medium homogeneous(Color sigma_t, Color albedo, float scale = 1.f) {
    Medium m;
    m.sigma_t.constant = sigma_t;
    m.albedo.constant = albedo;
    m.scale = scale;
    m.phase = std::make_shared<PhaseFunction>();
    m.prepare();
    return m;
}

// sigma_t(x, y, z) on a 6x5x4 grid over the unit cube, Mitsuba 3's voxel centres.
Medium smoke(bool spectral) {
    auto g = std::make_shared<VoxelGrid>();
    g->res = {6, 5, 4};
    g->channels = spectral ? 3 : 1;
    for (int z = 0; z < 4; ++z)
        for (int y = 0; y < 5; ++y)
            for (int x = 0; x < 6; ++x) {
                float v = (x == 2 && y == 3) ? 6.f : 0.2f * float(x + y) * float(z % 2 + 1);
                g->values.push_back(v);
                if (spectral) {
                    g->values.push_back(0.5f * v);
                    g->values.push_back(v + 1.f);
                }
            }
    Medium m;
    m.kind = Medium::Kind::Heterogeneous;
    m.sigma_t.grid = g; // to_local: identity, the region is the unit cube
    m.albedo.constant = Color(0.8f);
    m.scale = 1.5f;
    m.phase = std::make_shared<PhaseFunction>();
    m.prepare();
    return m;
}

// exp(-optical depth) along o + t d, t in (0, len), by the midpoint rule.
Color quadrature(const Medium& m, Vec3 o, Vec3 d, float len) {
    const int n = 20000;
    Color depth(0.f);
    for (int i = 0; i < n; ++i) {
        float t = (float(i) + 0.5f) * len / float(n);
        Vec3 p = o + t * d;
        if (glm::all(glm::greaterThanEqual(p, Vec3(0.f))) &&
            glm::all(glm::lessThanEqual(p, Vec3(1.f))))
            depth += m.sigma_t_at(p) * (len / float(n));
    }
    return glm::exp(-depth);
}

} // namespace

TEST(Media, HomogeneousTransmittanceIsBeerLambert) {
    Rng rng;
    Medium m = homogeneous({0.5f, 1.f, 2.f}, Color(0.9f), 2.f);
    Color tr = m.transmittance(Vec3(0.f), Vec3(0, 0, 1), 0.25f, 1.25f, rng.medium());
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(tr[c], std::exp(-2.f * m.sigma_t.constant[c]), 1e-6f);
    Color far = m.transmittance(Vec3(0.f), Vec3(0, 0, 1), 0.f, kInfinity, rng.medium());
    EXPECT_EQ(far, Color(0.f));
}

// The distances delta tracking draws in a gray homogeneous medium are exponential: a
// chi-square over bins of the slab, and the escapes at exp(-sigma L).
TEST(Media, GrayDistancesFollowTheExponential) {
    Rng rng;
    const float sigma = 1.3f, len = 2.f;
    Medium m = homogeneous(Color(sigma), Color(0.7f));
    const int bins = 20, n = 200000;
    std::vector<double> observed(bins + 1, 0.0), expected(bins + 1, 0.0);
    for (int i = 0; i < n; ++i) {
        MediumEvent ev = m.sample(Vec3(0.f), Vec3(1, 0, 0), 0.f, len, rng.medium());
        if (!ev.scattered) {
            observed[bins] += 1;
            continue;
        }
        EXPECT_FLOAT_EQ(ev.weight.x, 0.7f); // the albedo
        observed[std::min(bins - 1, int(ev.t / len * bins))] += 1;
    }
    for (int b = 0; b < bins; ++b)
        expected[b] =
            n * (std::exp(-sigma * len * b / bins) - std::exp(-sigma * len * (b + 1) / bins));
    expected[bins] = n * std::exp(-sigma * len);
    Chi2Result r = chi2_test(observed, expected);
    EXPECT_GT(r.p_value, 1e-3) << "chi2 " << r.statistic << " dof " << r.dof;
}

// What passes a chromatic or heterogeneous slab, weighted as medium_sample weighs it, and the
// weight of scatterings times their albedo, estimate transmittance and 1 - transmittance (an
// albedo-1 medium's scattered fraction): against Beer-Lambert and quadrature.
TEST(Media, TrackingIsUnbiasedInChromaticAndHeterogeneousMedia) {
    Medium chroma = homogeneous({0.3f, 1.f, 2.5f}, Color(1.f), 1.f);
    Medium grid = smoke(false), grid3 = smoke(true);
    struct Case {
        const Medium* m;
        Vec3 o, d;
        float len;
        const char* name;
    } cases[] = {
        {&chroma, Vec3(0.f), Vec3(0, 0, 1), 1.5f, "chromatic homogeneous"},
        {&grid, Vec3(-0.2f, 0.1f, 0.3f), glm::normalize(Vec3(1.f, 0.9f, 0.2f)), 1.8f, "gray grid"},
        {&grid3, Vec3(0.4f, -0.1f, 0.9f), glm::normalize(Vec3(0.1f, 1.f, -0.6f)), 1.6f,
         "chromatic grid"}};
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        Color exact = c.m->homogeneous() ? glm::exp(-c.m->scale * c.m->sigma_t.constant * c.len)
                                         : quadrature(*c.m, c.o, c.d, c.len);
        Rng rng;
        const int n = 200000;
        glm::dvec3 sum_pass(0.0), sq_pass(0.0), sum_tr(0.0), sq_tr(0.0); // double: no drift
        for (int i = 0; i < n; ++i) {
            MediumEvent ev = c.m->sample(c.o, c.d, 0.f, c.len, rng.medium());
            // an albedo-1 medium: what does not pass scatters, so both estimate transmittance
            glm::dvec3 pass = ev.scattered ? glm::dvec3(0.0) : glm::dvec3(ev.weight);
            sum_pass += pass;
            sq_pass += pass * pass;
            glm::dvec3 tr(c.m->transmittance(c.o, c.d, 0.f, c.len, rng.medium()));
            sum_tr += tr;
            sq_tr += tr * tr;
        }
        for (int ch = 0; ch < 3; ++ch) {
            for (auto [sum, sq, what] : {std::tuple{sum_pass[ch], sq_pass[ch], "delta tracking"},
                                         std::tuple{sum_tr[ch], sq_tr[ch], "ratio tracking"}}) {
                double mean = sum / n, var = (sq / n - mean * mean) / n;
                double z = (mean - exact[ch]) / std::sqrt(std::max(var, 1e-12));
                EXPECT_LT(std::abs(z), 4.5)
                    << what << " channel " << ch << ": " << mean << " vs " << exact[ch];
            }
        }
    }
}

// Every phase function integrates to 1 over the sphere and samples the density it evaluates.
TEST(Media, PhaseFunctionsAreNormalizedAndSampledAsTheyEvaluate) {
    auto iso = std::make_shared<PhaseFunction>();
    auto hg = std::make_shared<PhaseFunction>();
    hg->kind = PhaseFunction::Kind::HenyeyGreenstein;
    hg->g = 0.7f;
    auto back = std::make_shared<PhaseFunction>(*hg);
    back->g = -0.4f;
    auto ray = std::make_shared<PhaseFunction>();
    ray->kind = PhaseFunction::Kind::Rayleigh;
    PhaseFunction blend;
    blend.kind = PhaseFunction::Kind::Blend;
    blend.weight = 0.3f;
    blend.first = hg;
    blend.second = back;
    const PhaseFunction* all[] = {iso.get(), hg.get(), back.get(), ray.get(), &blend};
    Vec3 wo = glm::normalize(Vec3(0.3f, -0.5f, 0.8f));
    Frame f(-wo); // bins over the direction light arrives in, about the straight-on one
    const int n_theta = 24, n_phi = 12;
    for (const PhaseFunction* p : all) {
        SCOPED_TRACE(int(p->kind));
        // the integral, by the midpoint rule in (cos theta, phi)
        double integral = 0;
        const int q = 400;
        for (int i = 0; i < q; ++i)
            for (int j = 0; j < q; ++j) {
                float mu = -1.f + 2.f * (i + 0.5f) / q, phi = 2.f * kPi * (j + 0.5f) / q;
                float s = sin_of(mu);
                Vec3 wi = f.to_world(Vec3(s * std::cos(phi), s * std::sin(phi), mu));
                integral += p->eval(wo, wi) * (2.0 / q) * (2.0 * kPi / q);
            }
        EXPECT_NEAR(integral, 1.0, 2e-3);
        // chi-square of samples against the density over bins of cos theta and phi
        std::mt19937_64 gen(7);
        std::uniform_real_distribution<float> u(0.f, 1.f);
        const int n = 200000;
        std::vector<double> observed(n_theta * n_phi, 0.0), expected(n_theta * n_phi, 0.0);
        for (int k = 0; k < n; ++k) {
            Vec3 wi;
            float pdf;
            ASSERT_TRUE(p->sample(wo, u(gen), {u(gen), u(gen)}, wi, pdf));
            EXPECT_NEAR(pdf, p->eval(wo, wi), 1e-4f * std::max(1.f, pdf));
            Vec3 l = f.to_local(wi);
            int bt = std::min(n_theta - 1, int((l.z + 1.f) * 0.5f * n_theta));
            float phi = std::atan2(l.y, l.x);
            if (phi < 0.f) phi += 2.f * kPi;
            int bp = std::min(n_phi - 1, int(phi / (2.f * kPi) * n_phi));
            observed[bt * n_phi + bp] += 1;
        }
        for (int bt = 0; bt < n_theta; ++bt)
            for (int bp = 0; bp < n_phi; ++bp) {
                double sum = 0;
                const int s = 16;
                for (int i = 0; i < s; ++i)
                    for (int j = 0; j < s; ++j) {
                        float mu = -1.f + 2.f * (bt + (i + 0.5f) / s) / n_theta;
                        float phi = 2.f * kPi * (bp + (j + 0.5f) / s) / n_phi;
                        float sn = sin_of(mu);
                        sum += p->eval(
                            wo, f.to_world(Vec3(sn * std::cos(phi), sn * std::sin(phi), mu)));
                    }
                double area = (2.0 / n_theta) * (2.0 * kPi / n_phi);
                expected[bt * n_phi + bp] = n * sum / (s * s) * area;
            }
        Chi2Result r = chi2_test(observed, expected);
        EXPECT_GT(r.p_value, 1e-3) << "chi2 " << r.statistic << " dof " << r.dof;
    }
}

// Henyey-Greenstein with g > 0 sends light on: most arriving directions are behind wo.
TEST(Media, ForwardScatteringKeepsLightGoing) {
    PhaseFunction hg;
    hg.kind = PhaseFunction::Kind::HenyeyGreenstein;
    hg.g = 0.8f;
    Vec3 wo(0, 0, 1);
    EXPECT_GT(hg.eval(wo, Vec3(0, 0, -1)), 10.f * hg.eval(wo, Vec3(0, 0, 1)));
}

// Where media go: a shape's sides, the sensor, a point light; an area light starts in its
// shape's exterior; one medium referenced twice is one; a medium nobody holds is said.
TEST(Media, LoaderPlacesMediaWhereTheSceneSays) {
    WarningCapture wc;
    Scene s = load_str(scene3(R"(
        <medium type="homogeneous" id="fog"><rgb name="sigma_t" value="0.5"/></medium>
        <medium type="homogeneous" id="water"><rgb name="sigma_t" value="1, 2, 3"/></medium>
        <medium type="homogeneous" id="lost"/>
        <sensor type="perspective"><ref id="fog"/>
            <film type="hdrfilm"><integer name="width" value="4"/><integer name="height" value="4"/></film></sensor>
        <shape type="sphere"><bsdf type="null"/>
            <ref name="interior" id="water"/><ref name="exterior" id="fog"/>
            <emitter type="area"/></shape>
        <shape type="cube"><bsdf type="null"/><ref name="interior" id="fog"/></shape>
        <emitter type="point"><ref id="water"/></emitter>)"));
    ASSERT_EQ(s.media.size(), 2u);
    EXPECT_EQ(s.sensor_medium, 0);
    EXPECT_EQ(s.shapes[0].interior, 1);
    EXPECT_EQ(s.shapes[0].exterior, 0);
    EXPECT_EQ(s.shapes[1].interior, 0);
    EXPECT_EQ(s.shapes[1].exterior, -1);
    EXPECT_EQ(s.emitters[0].medium, 0); // the sphere's area light: its exterior
    EXPECT_EQ(s.emitters[1].medium, 1);
    EXPECT_TRUE(s.media[1]->spectral());
    EXPECT_FALSE(s.media[0]->spectral());
    EXPECT_EQ(s.media[0]->albedo.constant, Color(0.75f)); // Mitsuba's default
    EXPECT_EQ(wc.count("this <medium> fills nothing"), 1u);
}

// A shape without a <bsdf> takes Mitsuba's default: in a 0.x file a medium boundary is
// index-matched (0.6's null BSDF), in a 3.x file it is diffuse as every other shape (Mitsuba 3);
// an emitting shape reflects nothing in either.
TEST(Media, ShapesWithoutABsdfTakeMitsubasDefault) {
    const std::string body = R"(
        <medium type="homogeneous" id="fog"/>
        <shape type="cube"><ref name="interior" id="fog"/></shape>
        <shape type="sphere"><emitter type="area"/></shape>
        <shape type="sphere"/>)";
    for (const char* version : {"0.6.0", "3.0.0"}) {
        SCOPED_TRACE(version);
        Scene s = load_str(scene3(body, version));
        ASSERT_EQ(s.shapes.size(), 3u);
        bool legacy = std::string(version) == "0.6.0";
        if (legacy) {
            ASSERT_GE(s.shapes[0].bsdf, 0);
            EXPECT_EQ(s.bsdfs[size_t(s.shapes[0].bsdf)]->flags(),
                      uint32_t(GL_BSDF_DELTA) | uint32_t(GL_BSDF_NULL));
        } else {
            EXPECT_EQ(s.shapes[0].bsdf, -1); // the diffuse default
        }
        ASSERT_GE(s.shapes[1].bsdf, 0);
        EXPECT_EQ(s.bsdfs[size_t(s.shapes[1].bsdf)]->flags(), uint32_t(GL_BSDF_DIFFUSE));
        gl_hit h{};
        h.shape = 1;
        h.bsdf = s.shapes[1].bsdf;
        h.ng = h.ns = {0.f, 0.f, 1.f};
        EXPECT_EQ(bsdf_albedo(s, h), Color(0.f));
        EXPECT_EQ(s.shapes[2].bsdf, -1);
    }
}

// The lanes' kernels for Henyey-Greenstein (and isotropic, g = 0) phase functions answer as
// PhaseFunction::sample and eval do: the same directions and densities to float rounding (their
// azimuth's sine and cosine are polynomials).
TEST(Media, HenyeyGreensteinLaneKernelsAnswerAsThePhaseFunction) {
    std::mt19937 gen(7);
    std::uniform_real_distribution<float> uni(0.f, 1.f);
    for (float g : {0.f, 0.4f, -0.7f, 0.95f}) {
        SCOPED_TRACE(g);
        PhaseFunction ph;
        ph.kind = g == 0.f ? PhaseFunction::Kind::Isotropic : PhaseFunction::Kind::HenyeyGreenstein;
        ph.g = g;
        auto l = std::make_unique<gl_lanes>();
        auto out = std::make_unique<gl_bsdf_lanes>();
        float u1[GL_LANES], u2[GL_LANES], value[GL_LANES];
        l->n = GL_LANES;
        for (uint32_t i = 0; i < GL_LANES; ++i) {
            Vec3 d = square_to_uniform_sphere({uni(gen), uni(gen)});
            l->dx[i] = d.x, l->dy[i] = d.y, l->dz[i] = d.z, l->active[i] = 1;
            u1[i] = uni(gen), u2[i] = i == 0 ? 0.f : i == 1 ? 0x1.fffffep-1f : uni(gen);
        }
        hg_phase_sample_lanes(g, *l, u1, u2, *out);
        hg_phase_eval_lanes(g, *l, out->wix, out->wiy, out->wiz, value);
        for (uint32_t i = 0; i < GL_LANES; ++i) {
            Vec3 wo(-l->dx[i], -l->dy[i], -l->dz[i]), wi;
            float pdf = 0.f;
            ASSERT_TRUE(ph.sample(wo, 0.5f, {u1[i], u2[i]}, wi, pdf));
            ASSERT_TRUE(out->ok[i]);
            Vec3 lane(out->wix[i], out->wiy[i], out->wiz[i]);
            // (the inversion for mu cancels digits at large g, and FMA contractions differ)
            EXPECT_LT(glm::length(lane - wi), 2e-5f) << i;
            // HG's relative slope in mu is 3 g / d: near a sharp peak (g = 0.95, d down to
            // (1 - g)^2) a rounding of mu by 3e-6 moves the density by up to 0.3 %
            float mu = glm::dot(-wi, wo), d = 1.f + g * g - 2.f * g * mu;
            float tol = 1e-5f + 3.f * std::abs(g) / d * 3e-6f;
            EXPECT_NEAR(out->pdf[i], pdf, tol * pdf) << i;
            EXPECT_NEAR(value[i], ph.eval(wo, lane), tol * value[i]) << i;
        }
    }
}
