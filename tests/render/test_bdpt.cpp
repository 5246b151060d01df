// bdpt against closed-form answers, against path, and strategy by strategy.
#include "analytic.hpp"
#include "compare/metrics.hpp"

#include <chrono>

using namespace gilab;
using namespace gilab::test;

namespace {
std::string scene_file(const std::string& name) {
    return std::string(GILAB_SOURCE_DIR) + "/scenes/" + name;
}
} // namespace

TEST(BdptAnalytic, WhiteFurnaceUnbounded) { check_furnace("bdpt", 0.5f, 1.f, -1, 256, 16); }
TEST(BdptAnalytic, WhiteFurnaceDepthLimited) { check_furnace("bdpt", 0.8f, 1.f, 3, 256, 16); }
TEST(BdptAnalytic, PointLitPlane) { check_point_lit_plane("bdpt", 256); }

// max_depth 100 at albedo 0.99: long subpaths, MIS ratios over 100 vertices; the finite series.
TEST(BdptAnalytic, DeepFurnaceStaysFinite) { check_furnace("bdpt", 0.99f, 0.02f, 100, 512, 8); }

// Same scene, same answer: bdpt against path, per pixel, with each render's own variance.
static void expect_bdpt_agrees_with_path(const std::string& scene, int max_depth, int path_spp,
                                         int bdpt_spp) {
    LoadOptions lo;
    lo.defines = {
        {"res", "24"}, {"spp", std::to_string(path_spp)}, {"max_depth", std::to_string(max_depth)}};
    RenderResult p = render_file(scene_file(scene), lo);
    lo.defines["integrator"] = "bdpt";
    lo.defines["spp"] = std::to_string(bdpt_spp);
    RenderResult b = render_file(scene_file(scene), lo);
    ZTestResult z = z_test(b.image.data, b.variance.data, p.image.data, p.variance.data);
    std::printf("bdpt against path on %s: %s\n", scene.c_str(), z.summary().c_str());
    EXPECT_GE(z.pass_fraction(), 0.9975) << z.summary();
    EXPECT_LT(std::abs(z.aggregate_z), 3.0) << z.summary();
    EXPECT_EQ(b.nonfinite + p.nonfinite, 0u);
}

// A smooth-shaded mesh, whose shading normals make the adjoint correction matter.
TEST(Bdpt, AgreesWithPathOnCornellBoxWithVertexNormals) {
    expect_bdpt_agrees_with_path("cornell-box-smooth.xml", 5, 1024, 512);
}

// Materials that are not diffuse: smooth glass (delta lobes, refraction scaled by the IOR in
// radiance mode only), a rough gold sphere, rough and smooth plastic walls, with the caustic
// under the glass that light tracing sees through delta vertices.
TEST(Bdpt, AgreesWithPathThroughGlassAndRoughMetal) {
    expect_bdpt_agrees_with_path("cornell-box-glass.xml", 6, 4096, 1024);
}

// Each strategy alone is an unbiased estimator of its path length's contribution: for lengths
// 2, 3 and 4 the unweighted strategy images agree with each other, and their MIS-weighted sum
// agrees with each of them. Means over the image, variances from 32 independent seeds (z below 4: t
// with 31 dof).
TEST(Bdpt, EveryStrategyIsUnbiased) {
    const int seeds = 32;
    std::map<std::string, std::vector<double>> means;
    for (int seed = 0; seed < seeds; ++seed) {
        LoadOptions lo;
        lo.defines = {{"res", "16"}, {"spp", "64"}, {"max_depth", "4"}};
        lo.integrator = "bdpt:max_depth=4,strategy_images=true";
        lo.seed = uint64_t(seed) + 1;
        RenderResult r = render_file(scene_file("cornell-box.xml"), lo);
        for (const auto& [name, img] : r.aux) {
            double sum = 0;
            for (float v : img.data)
                sum += v;
            means[name].push_back(sum / double(img.data.size()));
        }
    }
    auto stats = [&](const std::string& name, double& mean, double& var_of_mean) {
        const std::vector<double>& v = means.at(name);
        mean = 0;
        for (double x : v)
            mean += x;
        mean /= v.size();
        double ss = 0;
        for (double x : v)
            ss += (x - mean) * (x - mean);
        var_of_mean = ss / (v.size() - 1) / v.size();
    };
    for (int len = 2; len <= 4; ++len) {
        std::vector<std::string> names;
        for (int s = 0; s <= len + 1; ++s) {
            int t = len + 1 - s;
            if (t < 1 || (s == 1 && t == 1)) continue;
            names.push_back("s" + std::to_string(s) + "_t" + std::to_string(t));
        }
        double weighted_sum = 0, weighted_var = 0;
        for (const std::string& n : names) {
            double m, v;
            stats(n + "_weighted", m, v);
            weighted_sum += m;
            weighted_var +=
                v; // strategies' weighted parts are correlated; this only widens slightly
        }
        for (const std::string& n : names) {
            double m, v;
            stats(n + "_unweighted", m, v);
            double z = (m - weighted_sum) / std::sqrt(v + weighted_var);
            EXPECT_LT(std::abs(z), 4.0)
                << "length " << len << " " << n << ": " << m << " vs MIS " << weighted_sum;
            EXPECT_GT(m, 0.0) << n;
        }
    }
}

// Light that reaches the visible surfaces only through a bright patch (light turned toward the
// ceiling): light tracing and the s = 2 connections make bdpt far better at equal time.
TEST(Bdpt, BeatsPathAtEqualTimeWhenLightArrivesIndirectly) {
    LoadOptions lo;
    lo.defines = {{"res", "32"}, {"spp", "1024"}, {"integrator", "bdpt"}};
    RenderResult ref = render_file(scene_file("cornell-box-indirect.xml"), lo);
    auto rel_mse = [&](const Image& img) { return compare_images(img, ref.image).rel_mse; };
    double err[2];
    const char* names[2] = {"path", "bdpt"};
    for (int k = 0; k < 2; ++k) {
        lo.defines["integrator"] = names[k];
        lo.seed = 99; // independent of the reference
        Scene s = load_scene(scene_file("cornell-box-indirect.xml"), lo);
        RenderOptions ro;
        ro.time_budget = 0.5;
        RenderResult r = render(s, plugins(), ro);
        err[k] = rel_mse(r.image);
        std::printf("%s: %u spp in %.2f s, relMSE %.4g\n", names[k], r.spp_done, r.seconds, err[k]);
    }
    std::printf("relMSE path / bdpt at equal time: %.1f\n", err[0] / err[1]);
    EXPECT_LT(err[1], err[0]);
}
