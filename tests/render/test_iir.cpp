// Incremental instant radiosity over a light orbit: the VPL budget holds, coverage stays even,
// and the incremental frames agree with instant radiosity recomputed for the same frame.
#include "render_util.hpp"
#include "stats.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace gilab;
using namespace gilab::test;

namespace {

const char* kBox = GILAB_SOURCE_DIR "/scenes/cornell-box.xml";

Scene box_with_light_at(double angle, const std::string& integrator, int res, int spp) {
    LoadOptions lo;
    lo.integrator = integrator;
    lo.defines = {{"res", std::to_string(res)},
                  {"spp", std::to_string(spp)},
                  {"light_x", std::to_string(0.4 * std::cos(angle))},
                  {"light_z", std::to_string(0.4 * std::sin(angle))}};
    return load_scene(kBox, lo);
}

// Means of 8x8-pixel blocks, per channel.
std::vector<double> blocks(const Image& img) {
    std::vector<double> b;
    for (int by = 0; by < img.height; by += 8)
        for (int bx = 0; bx < img.width; bx += 8)
            for (int c = 0; c < 3; ++c) {
                double s = 0;
                for (int y = by; y < by + 8; ++y)
                    for (int x = bx; x < bx + 8; ++x)
                        s += img.at(x, y)[c];
                b.push_back(s / 64);
            }
    return b;
}

} // namespace

TEST(Iir, SixtyFrameOrbitKeepsBudgetCoverageAndAgreesWithRecomputedIr) {
    const int frames = 60, budget = 256, res = 32;
    RenderSession session(plugins(), {});
    std::unique_ptr<Scene> previous;
    double worst_spread = 0;
    for (int f = 0; f < frames; ++f) {
        double angle = 2 * 3.14159265358979 * f / frames;
        auto scene = std::make_unique<Scene>(
            box_with_light_at(angle, "iir:vpl_count=" + std::to_string(budget), res, 4));
        SceneChange change;
        change.frame = uint32_t(f);
        change.moved_emitters = {0};
        RenderResult r = session.render_frame(*scene, previous ? &change : nullptr);
        EXPECT_EQ(session.kept_instance(), f > 0);
        EXPECT_LE(r.stats.at("vpl_count"), budget) << "frame " << f;
        EXPECT_GE(r.stats.at("vpl_count"), 0.9 * budget) << "frame " << f;
        worst_spread = std::max(worst_spread, r.stats.at("coverage_nn_spread"));
        EXPECT_EQ(r.nonfinite, 0u);
        if (f % 10 == 0) { // every tenth frame (the first is a fresh instance)
            // clamped instant radiosity from scratch (one bounce, the same clamping and budget of
            // light paths) over 12 seeds: the spread of its block means is the statistics the
            // frame is held to
            std::vector<std::vector<double>> runs;
            for (int seed = 0; seed < 12; ++seed) {
                Scene s = box_with_light_at(
                    angle,
                    "clamped_ir:max_depth=3,clamping=0.1,vpl_count=" + std::to_string(budget) +
                        ",seed=" + std::to_string(seed),
                    res, 4);
                runs.push_back(blocks(render(s, plugins(), {}).image));
            }
            std::vector<double> inc = blocks(r.image);
            std::vector<float> a(inc.size()), va(inc.size(), 0.f), m(inc.size()), vm(inc.size());
            for (size_t i = 0; i < inc.size(); ++i) {
                double mean = 0, var = 0;
                for (const auto& run : runs)
                    mean += run[i] / double(runs.size());
                for (const auto& run : runs)
                    var += (run[i] - mean) * (run[i] - mean) / double(runs.size() - 1);
                a[i] = float(inc[i]);
                m[i] = float(mean);
                vm[i] = float(var); // one ir render's variance: iir is one VPL set too
            }
            ZTestResult z = z_test(a, vm, m, va, 0.01, 1e-3);
            std::printf("frame %d: incremental iir against 12 clamped_ir recomputes: %s\n", f,
                        z.summary().c_str());
            EXPECT_GE(z.pass_fraction(), 0.99) << "frame " << f << ": " << z.summary();
            EXPECT_LT(std::abs(z.mean_a / z.mean_b - 1), 0.03) << "frame " << f;
        }
        previous = std::move(scene);
    }
    std::printf("coverage: worst nearest-neighbour spread over %d frames %.3f (uniform random "
                "points: about 0.52)\n",
                frames, worst_spread);
    EXPECT_LT(worst_spread, 0.35);
}

TEST(Iir, NeedsExactlyOneAreaLight) {
    LoadOptions lo;
    lo.integrator = "iir";
    lo.defines = {{"res", "8"}, {"spp", "1"}};
    Scene s = load_scene(GILAB_SOURCE_DIR "/scenes/cornell-box-point.xml", lo);
    EXPECT_THROW(render(s, plugins(), {}), Error);
}
