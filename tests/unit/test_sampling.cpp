// Chi-square tests of every sampling routine against the density it claims: warps, the diffuse
// BSDF, area sampling of shapes and solid-angle sampling of emitters. Each test is at level 1%.
#include "io/image_io.hpp"
#include "model/shading.hpp"
#include "render/accel.hpp"
#include "render/sampler.hpp"
#include "scene_helpers.hpp"
#include "stats.hpp"

#include <gilab/sampling.hpp>

#include <functional>
#include <random>

using namespace gilab;
using namespace gilab::test;

namespace {

constexpr double kAlpha = 0.01;
constexpr int kSamples = 400000;

// Histogram of directions in (cos theta, phi) around frame.n against the integrated pdf.
Chi2Result direction_chi2(const std::function<bool(std::mt19937_64&, Vec3&)>& sample,
                          const std::function<double(Vec3)>& pdf, const Frame& frame, int nt = 16,
                          int np = 32) {
    std::vector<double> obs(size_t(nt) * np, 0.0), exp(size_t(nt) * np, 0.0);
    std::mt19937_64 rng(12345);
    for (int i = 0; i < kSamples; ++i) {
        Vec3 d;
        if (!sample(rng, d)) continue;
        Vec3 l = frame.to_local(d);
        float ct = std::clamp(l.z, -1.f, 1.f);
        float phi = std::atan2(l.y, l.x);
        if (phi < 0) phi += 2 * kPi;
        int bt = std::min(nt - 1, int((ct + 1) * 0.5f * nt)),
            bp = std::min(np - 1, int(phi / (2 * kPi) * np));
        obs[size_t(bt) * np + bp] += 1;
    }
    // Midpoint quadrature per bin, refined where the pdf jumps (the edge of a light or cone).
    auto integrate = [&](int bt, int bp, int sub, bool* jumps) {
        double sum = 0, lo = 1e300, hi = -1e300;
        for (int j = 0; j < sub; ++j)
            for (int k = 0; k < sub; ++k) {
                double ct = -1 + 2.0 * (bt + (j + 0.5) / sub) / nt;
                double phi = 2 * kPi * (bp + (k + 0.5) / sub) / np;
                double st = std::sqrt(std::max(0.0, 1 - ct * ct));
                Vec3 l(float(st * std::cos(phi)), float(st * std::sin(phi)), float(ct));
                double v = pdf(frame.to_world(l));
                sum += v;
                lo = std::min(lo, v);
                hi = std::max(hi, v);
            }
        if (jumps) *jumps = lo == 0.0 && hi > 0.0;
        return sum / (sub * sub) * (2.0 / nt) * (2 * kPi / np);
    };
    for (int bt = 0; bt < nt; ++bt)
        for (int bp = 0; bp < np; ++bp) {
            bool jumps = false;
            double mass = integrate(bt, bp, 10, &jumps);
            if (jumps) mass = integrate(bt, bp, 160, nullptr);
            exp[size_t(bt) * np + bp] = kSamples * mass;
        }
    return chi2_test(obs, exp);
}

gl_point point_of_hit(const gl_hit& h) { return {h.p, h.ng, h.p_error}; }

float uni(std::mt19937_64& r) {
    return std::uniform_real_distribution<float>(0.f, 0x1.fffffep-1f)(r);
}
Vec2 uni2(std::mt19937_64& r) { return {uni(r), uni(r)}; }

} // namespace

TEST(Chi2, CosineHemisphere) {
    Frame f(Vec3(0, 0, 1));
    auto r = direction_chi2(
        [](std::mt19937_64& g, Vec3& d) {
            d = square_to_cosine_hemisphere(uni2(g));
            return true;
        },
        [](Vec3 d) { return double(cosine_hemisphere_pdf(d)); }, f);
    EXPECT_GT(r.p_value, kAlpha) << r.summary();
}

TEST(Chi2, UniformSphereAndCone) {
    Frame f(Vec3(0, 0, 1));
    auto r = direction_chi2(
        [](std::mt19937_64& g, Vec3& d) {
            d = square_to_uniform_sphere(uni2(g));
            return true;
        },
        [](Vec3) { return double(uniform_sphere_pdf()); }, f);
    EXPECT_GT(r.p_value, kAlpha) << r.summary();
    float cm = 0.75f; // on a bin edge: the cone's discontinuity is not inside a bin
    auto c = direction_chi2(
        [&](std::mt19937_64& g, Vec3& d) {
            d = square_to_uniform_cone(uni2(g), cm);
            return true;
        },
        [&](Vec3 d) { return d.z > cm ? double(uniform_cone_pdf(cm)) : 0.0; }, f, 32, 16);
    EXPECT_GT(c.p_value, kAlpha) << c.summary();
}

// A chi-square test must be able to fail: a warp that is off by a little is caught.
TEST(Chi2, DetectsAWrongDensity) {
    Frame f(Vec3(0, 0, 1));
    auto r = direction_chi2(
        [](std::mt19937_64& g, Vec3& d) {
            Vec2 u = uni2(g);
            u.x = std::pow(u.x, 1.05f);
            d = square_to_cosine_hemisphere(u);
            return true;
        },
        [](Vec3 d) { return double(cosine_hemisphere_pdf(d)); }, f);
    EXPECT_LT(r.p_value, 1e-6) << r.summary();
}

TEST(Chi2, DiffuseBsdfWithBentShadingNormal) {
    Scene s = load_str(scene3(
        R"(<shape type="sphere"><bsdf type="diffuse"><rgb name="reflectance" value="0.7"/></bsdf></shape>)"));
    gl_hit h{};
    h.bsdf = 0;
    h.ng = {0, 0, 1};
    h.ns = to_gl(glm::normalize(Vec3(0.4f, 0.f, 1.f)));
    Vec3 wo = glm::normalize(Vec3(-0.3f, 0.2f, 0.9f));
    Frame f(Vec3(0, 0, 1));
    for (int mode : {GL_MODE_RADIANCE, GL_MODE_IMPORTANCE}) {
        auto r = direction_chi2(
            [&](std::mt19937_64& g, Vec3& d) {
                gl_bsdf_sample bs;
                if (!bsdf_sample(s, h, wo, uni(g), uni2(g), mode, bs)) return false;
                d = to_vec(bs.wi);
                return true;
            },
            [&](Vec3 d) { return double(bsdf_pdf(s, h, wo, d)); }, f);
        EXPECT_GT(r.p_value, kAlpha) << "mode " << mode << ": " << r.summary();
    }
    // eval / pdf equals the sample weight (the estimator is consistent with its density).
    gl_bsdf_sample bs;
    ASSERT_TRUE(bsdf_sample(s, h, wo, 0.5f, {0.3f, 0.6f}, GL_MODE_RADIANCE, bs));
    Color f_cos = bsdf_eval(s, h, wo, to_vec(bs.wi), GL_MODE_RADIANCE);
    EXPECT_NEAR(f_cos.x / bsdf_pdf(s, h, wo, to_vec(bs.wi)), bs.weight.r, 1e-5f);
}

// bsdf_eval_pdf (interface v5) answers what bsdf_eval, bsdf_pdf(wo, wi) and bsdf_pdf(wi, wo)
// answer, for one- and two-sided BSDFs, bent shading normals and directions on either side.
TEST(Bsdf, EvalPdfAgreesWithTheSeparateQueries) {
    Scene s = load_str(scene3(
        R"(<shape type="sphere"><bsdf type="diffuse"><rgb name="reflectance" value="0.7"/></bsdf></shape>
           <shape type="sphere"><bsdf type="twosided"><bsdf type="diffuse"/></bsdf></shape>)"));
    std::mt19937_64 g(5);
    std::uniform_real_distribution<float> u(-1.f, 1.f);
    auto dir = [&] { return glm::normalize(Vec3(u(g), u(g), u(g))); };
    int nonzero = 0;
    for (int bsdf : {0, 1})
        for (int i = 0; i < 2000; ++i) {
            gl_hit h{};
            h.bsdf = s.shapes[bsdf].bsdf;
            h.ng = {0, 0, 1};
            h.ns = to_gl(glm::normalize(Vec3(0.5f * u(g), 0.5f * u(g), 1.f)));
            Vec3 wo = dir(), wi = dir();
            int mode = i % 2 ? GL_MODE_IMPORTANCE : GL_MODE_RADIANCE;
            float pdf = -1.f, pdf_rev = -1.f, pdf_only = -1.f;
            Color f = bsdf_eval_pdf(s, h, wo, wi, mode, pdf, &pdf_rev);
            Color f_only = bsdf_eval_pdf(s, h, wo, wi, mode, pdf_only, nullptr);
            Color f_sep = bsdf_eval(s, h, wo, wi, mode);
            EXPECT_EQ(f, f_sep);
            EXPECT_EQ(f_only, f_sep);
            EXPECT_EQ(pdf, bsdf_pdf(s, h, wo, wi));
            EXPECT_EQ(pdf_only, pdf);
            EXPECT_FLOAT_EQ(pdf_rev, bsdf_pdf(s, h, wi, wo));
            nonzero += pdf > 0.f;
        }
    EXPECT_GT(nonzero, 500); // the directions do reach the cases where all three are non-zero
}

// Direct sampling of area emitters: the directions from a reference point follow the
// solid-angle pdf that emitter_pdf_direct reports for the point a ray in that direction hits.
void emitter_solid_angle_chi2(const std::string& shapes, Vec3 ref_p, Vec3 ref_n) {
    Scene s = load_str(scene3(shapes));
    Accel accel(s);
    gl_point ref{to_gl(ref_p), to_gl(ref_n), {0, 0, 0}};
    Frame f(ref_n);
    auto r = direction_chi2(
        [&](std::mt19937_64& g, Vec3& d) {
            gl_emitter_sample es;
            if (!emitter_sample_direct(s, ref, uni(g), uni2(g), es)) return false;
            d = to_vec(es.wi);
            return true;
        },
        [&](Vec3 d) {
            gl_ray ray{to_gl(ref_p), to_gl(d), 0.f, kInfinity};
            gl_hit h;
            if (!accel.intersect(ray, h) || h.emitter < 0) return 0.0;
            double pdf = 0;
            pdf += emitter_pdf_direct(s, h.emitter, ref, point_of_hit(h));
            return pdf;
        },
        f);
    EXPECT_GT(r.p_value, kAlpha) << r.summary();
}

TEST(Chi2, AreaEmitterRectangleSolidAngle) {
    emitter_solid_angle_chi2(
        R"(<shape type="rectangle"><transform name="to_world"><rotate x="1" angle="180"/>
        <translate z="0.7"/></transform><emitter type="area"><rgb name="radiance" value="1"/></emitter></shape>)",
        Vec3(0.2f, -0.1f, 0.f), Vec3(0, 0, 1));
}

TEST(Chi2, AreaEmitterSphereAndTwoLightsSolidAngle) {
    // A sphere light plus a disk: tests the emitter pick pmf as well.
    emitter_solid_angle_chi2(
        R"(<shape type="sphere"><point name="center" value="0, 0, 1.5"/><float name="radius" value="0.8"/>
        <emitter type="area"><rgb name="radiance" value="2"/></emitter></shape>
        <shape type="disk"><transform name="to_world"><rotate x="1" angle="90"/><translate y="1.2"/></transform>
        <emitter type="area"><rgb name="radiance" value="1"/></emitter></shape>)",
        Vec3(0.f, 0.f, 0.f), Vec3(0, 0, 1));
}

TEST(Chi2, AreaEmitterSphereSolidAngle) {
    emitter_solid_angle_chi2(
        R"(<shape type="sphere"><point name="center" value="0, 0, 1.5"/><float name="radius" value="0.8"/>
        <emitter type="area"><rgb name="radiance" value="2"/></emitter></shape>)",
        Vec3(0.f, 0.f, 0.f), Vec3(0, 0, 1));
}

TEST(Chi2, AreaEmitterDiskSolidAngle) {
    emitter_solid_angle_chi2(
        R"(<shape type="disk"><transform name="to_world"><rotate x="1" angle="90"/><translate y="1.2"/></transform>
        <emitter type="area"><rgb name="radiance" value="1"/></emitter></shape>)",
        Vec3(0.f, 0.f, 0.f), Vec3(0, 0, 1));
}

// The envmap's importance sampling: directions from emitter_sample_direct follow the solid-angle
// density emitter_pdf_direct reports (the pdf path's MIS and bdpt use), for a map rotated by
// its to_world.
void envmap_chi2(const Image& img, const std::string& name) {
    std::string file = ::testing::TempDir() + "/gilab_envmap_chi2_" + name + ".exr";
    ExrOptions eo;
    eo.half = false;
    write_exr(file, img, eo);
    Scene s = load_str(
        scene3(R"(<emitter type="envmap"><string name="filename" value=")" + file +
               R"("/><transform name="to_world"><rotate x="1" angle="30"/></transform></emitter>
        <shape type="sphere"><float name="radius" value="0.01"/></shape>)"));
    gl_point ref{{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    Frame f(Vec3(0, 0, 1));
    // The query's density is the sample's, but where the direction's float rounding moves a
    // sample drawn at a patch's very edge into its neighbour: that must stay rare.
    size_t drawn = 0, other_cell = 0;
    auto r = direction_chi2(
        [&](std::mt19937_64& g, Vec3& d) {
            gl_emitter_sample es;
            if (!emitter_sample_direct(s, ref, uni(g), uni2(g), es)) return false;
            d = to_vec(es.wi);
            ++drawn;
            float q = emitter_pdf_direct(s, es.emitter, ref, es.at);
            if (std::abs(es.pdf - q) > 5e-3f * es.pdf) ++other_cell;
            return true;
        },
        [&](Vec3 d) {
            gl_point at{to_gl(d * 100.f), {0, 0, 0}, {0, 0, 0}};
            return double(emitter_pdf_direct(s, 0, ref, at));
        },
        f, 32, 64);
    EXPECT_GT(r.p_value, kAlpha) << name << ": " << r.summary();
    EXPECT_LT(double(other_cell), 1e-4 * double(drawn)) << other_cell << " of " << drawn;
    std::remove(file.c_str());
}

Image envmap_image(int w, int h) {
    Image img;
    img.width = w;
    img.height = h;
    img.data.assign(size_t(w) * h * 3, 0.f);
    return img;
}

// A map with a bright spot, a dark band and black texels.
TEST(Chi2, EnvmapDirections) {
    Image img = envmap_image(32, 16);
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            float v = 0.2f + 0.1f * float(x % 5);
            if (x >= 5 && x < 8 && y >= 3 && y < 6) v = 40.f; // the sun
            if (y == 11) v = 0.f;                             // a black row
            float* p = img.at(x, y);
            p[0] = v;
            p[1] = 0.5f * v;
            p[2] = 0.25f * v;
        }
    envmap_chi2(img, "spot");
}

// Maps of one texel, one row and three by two: the bilinear density's grid at its smallest
// (one column wraps onto itself; one row is both poles).
TEST(Chi2, TinyEnvmapDirections) {
    for (auto [w, h] : {std::pair{1, 1}, std::pair{4, 1}, std::pair{3, 2}}) {
        Image img = envmap_image(w, h);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                img.at(x, y)[0] = img.at(x, y)[1] = img.at(x, y)[2] = 1.f + float(3 * x + 5 * y);
        envmap_chi2(img, std::to_string(w) + "x" + std::to_string(h));
    }
}

TEST(Chi2, UniformAreaSamplingOfAMesh) {
    // Points on a disk made of 256 triangles, binned in (r^2, phi): uniform by area.
    Scene s = load_str(scene3(
        R"(<shape type="disk"><emitter type="area"><rgb name="radiance" value="1"/></emitter></shape>)"));
    const int nr = 16, np = 32;
    std::vector<double> obs(nr * np, 0), exp(nr * np, 0);
    std::mt19937_64 g(7);
    for (int i = 0; i < kSamples; ++i) {
        gl_point p = sample_shape_point(s.shapes[0], uni2(g), uni(g), nullptr);
        float r2 = p.p.x * p.p.x + p.p.y * p.p.y;
        float phi = std::atan2(p.p.y, p.p.x) + kPi;
        obs[std::min(nr - 1, int(r2 * nr)) * np + std::min(np - 1, int(phi / (2 * kPi) * np))] += 1;
    }
    // The 256-gon's area in each bin differs from the circle's by < 1e-4 relative: negligible.
    for (double& e : exp)
        e = double(kSamples) / (nr * np);
    auto r = chi2_test(obs, exp);
    EXPECT_GT(r.p_value, kAlpha) << r.summary();
}

// cos(41.4096221 deg) = 0.75 lies on a bin edge for 48 bins in cos(theta).
TEST(Chi2, SpotEmitterRays) {
    Scene s =
        load_str(scene3(R"(<emitter type="spot"><float name="cutoff_angle" value="41.4096221"/>
        <transform name="to_world"><lookat origin="0,0,0" target="1,1,0" up="0,0,1"/></transform></emitter>)"));
    Frame f(glm::normalize(Vec3(1, 1, 0)));
    auto r = direction_chi2(
        [&](std::mt19937_64& g, Vec3& d) {
            gl_emitter_ray er;
            if (!emitter_sample_ray(s, uni(g), uni2(g), uni2(g), er)) return false;
            d = to_vec(er.dir);
            return true;
        },
        [&](Vec3 d) {
            float pp, pd;
            gl_point at{{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
            emitter_pdf_ray(s, 0, at, d, pp, pd);
            return double(pd);
        },
        f, 48, 16);
    EXPECT_GT(r.p_value, kAlpha) << r.summary();
}

TEST(Sampler, DeterministicAndStratified) {
    SamplerDesc d;
    d.type = "stratified";
    d.pattern = SamplerDesc::Pattern::Stratified;
    d.sample_count = 16;
    Sampler s(d);
    std::vector<int> strata(16, 0);
    for (uint32_t i = 0; i < 16; ++i) {
        gl_sampler st, again;
        s.start(st, 3, 4, i);
        s.start(again, 3, 4, i);
        float u = s.next_1d(st);
        EXPECT_EQ(u, s.next_1d(again));
        ++strata[int(u * 16)];
    }
    for (int c : strata)
        EXPECT_EQ(c, 1); // one sample per stratum in each dimension
}

// The independent sampler draws a 2D sample from one hash: its two halves must be jointly
// uniform (a 32 x 32 histogram), and independent of the next draw of the same stream.
TEST(Sampler, IndependentPairsAreJointlyUniform) {
    SamplerDesc d;
    d.type = "independent";
    d.sample_count = 1;
    Sampler s(d);
    constexpr int kBins = 32;
    std::vector<double> joint(kBins * kBins, 0.0), next(kBins * kBins, 0.0);
    int n = 0;
    for (uint32_t y = 0; y < 250; ++y)
        for (uint32_t x = 0; x < 400; ++x, ++n) {
            gl_sampler st;
            s.start(st, x, y, 0);
            float u1, u2;
            s.next_2d(st, u1, u2);
            float u3 = s.next_1d(st);
            ASSERT_TRUE(u1 >= 0.f && u1 < 1.f && u2 >= 0.f && u2 < 1.f);
            joint[size_t(u1 * kBins) * kBins + size_t(u2 * kBins)] += 1;
            next[size_t(u2 * kBins) * kBins + size_t(u3 * kBins)] += 1;
        }
    std::vector<double> expected(kBins * kBins, double(n) / (kBins * kBins));
    Chi2Result a = chi2_test(joint, expected), b = chi2_test(next, expected);
    EXPECT_GT(a.p_value, kAlpha) << a.summary();
    EXPECT_GT(b.p_value, kAlpha) << b.summary();
}
