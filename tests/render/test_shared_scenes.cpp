// The external Mitsuba scenes in ../shared/scenes: those within gilab's feature set load and
// render; the others fail with a clear message that names the file, line and the feature.
#include "io/image_io.hpp"
#include "render_util.hpp"
#include "stats.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

using namespace gilab;
using namespace gilab::test;

namespace {

std::string scene(const std::string& rel) { return shared_dir() + "/scenes/" + rel; }

bool have_shared() { return std::filesystem::exists(shared_dir() + "/scenes"); }

#define REQUIRE_SHARED()                                                                           \
    if (!have_shared()) GTEST_SKIP() << "../shared/scenes is absent: external scenes not tested"

RenderResult quick(const std::string& rel, LoadOptions lo = {}) {
    lo.spp = 1;
    return render_file(scene(rel), lo);
}

void expect_renders(const std::string& rel, LoadOptions lo = {}) {
    RenderResult r = quick(rel, lo);
    double sum = 0;
    for (float v : r.image.data) {
        ASSERT_TRUE(std::isfinite(v));
        sum += v;
    }
    EXPECT_GT(sum, 0.0) << rel << " rendered black";
    EXPECT_EQ(r.nonfinite, 0u) << rel;
}

void expect_clear_error(const std::string& rel, const std::string& what, LoadOptions lo = {}) {
    try {
        quick(rel, lo);
        ADD_FAILURE() << rel << " rendered, expected an error about " << what;
    } catch (const SceneError& e) {
        std::string msg = e.what();
        EXPECT_NE(msg.find(what), std::string::npos) << msg;
        EXPECT_NE(msg.find(std::filesystem::path(rel).filename().string() + ":"), std::string::npos)
            << msg;
        EXPECT_GT(e.loc().line, 0) << msg;
    }
}

LoadOptions with_path() {
    LoadOptions lo;
    lo.integrator = "path";
    return lo;
}

} // namespace

TEST(SharedScenes, Mitsuba3CornellBoxes) {
    REQUIRE_SHARED();
    expect_renders("m3-cbox/scenes/cbox/cbox-rgb.xml");
    expect_renders("m3-cbox/scenes/cbox/cbox.xml");
    expect_renders("m3-cbox/scenes/cbox/cbox-spectral.xml");
}

TEST(SharedScenes, Mitsuba04CornellBox) {
    REQUIRE_SHARED();
    expect_renders("mts04-cbox/scenes/cbox/cbox.xml");
}

TEST(SharedScenes, BitterliBothFormats) {
    REQUIRE_SHARED();
    expect_renders("bitterli-cornell-box/scene_v3.xml");
    expect_clear_error("bitterli-cornell-box/scene_v0.5.xml",
                       "integrator \"restirpt\" is not provided");
    expect_renders("bitterli-cornell-box/scene_v0.5.xml", with_path());
}

// The 0.5 file, upgraded on load, is the same scene as the 3.0 file: images agree in 32x32 blocks.
TEST(SharedScenes, BitterliFormatsRenderAlike) {
    REQUIRE_SHARED();
    LoadOptions lo;
    lo.integrator = "path:max_depth=3";
    lo.spp = 2;
    RenderResult a = render_file(scene("bitterli-cornell-box/scene_v3.xml"), lo);
    RenderResult b = render_file(scene("bitterli-cornell-box/scene_v0.5.xml"), lo);
    ASSERT_EQ(a.image.width, b.image.width);
    const int block = 32, nb = a.image.width / block;
    std::vector<float> ma, va, mb, vb;
    for (int by = 0; by < nb; ++by)
        for (int bx = 0; bx < nb; ++bx)
            for (int c = 0; c < 3; ++c) {
                double sa = 0, sb = 0, qa = 0, qb = 0;
                for (int y = by * block; y < (by + 1) * block; ++y)
                    for (int x = bx * block; x < (bx + 1) * block; ++x) {
                        size_t i = (size_t(y) * a.image.width + x) * 3 + c;
                        sa += a.image.data[i];
                        sb += b.image.data[i];
                        qa += double(a.image.data[i]) * a.image.data[i];
                        qb += double(b.image.data[i]) * b.image.data[i];
                    }
                double n = block * block;
                // variance of a block mean from the spread of its pixels (neighbours are
                // independent)
                ma.push_back(float(sa / n));
                mb.push_back(float(sb / n));
                va.push_back(float(std::max(0.0, qa / n - (sa / n) * (sa / n)) / n));
                vb.push_back(float(std::max(0.0, qb / n - (sb / n) * (sb / n)) / n));
            }
    ZTestResult z = z_test(ma, va, mb, vb);
    EXPECT_GE(z.pass_fraction(), 0.9975) << z.summary();
    EXPECT_LT(std::abs(z.aggregate_z), 3.0) << z.summary();
}

TEST(SharedScenes, PracticalPathGuidingBoxWithOurPathTracer) {
    REQUIRE_SHARED();
    expect_clear_error("ppg-cbox/scenes/cbox/cbox.xml",
                       "integrator \"guided_path\" is not provided");
    expect_renders("ppg-cbox/scenes/cbox/cbox.xml", with_path());
    expect_renders("ppg-cbox/scenes/cbox/cbox-improved.xml", with_path());
}

TEST(SharedScenes, PeerBoxPassesVplParametersToPath) {
    REQUIRE_SHARED();
    expect_clear_error("peer-cbox/cbox.xml", "has no parameter 'clamping'");
    LoadOptions lo;
    lo.allow_unused = true; // as Mitsuba 0.6 does, with a warning
    expect_renders("peer-cbox/cbox.xml", lo);
}

TEST(SharedScenes, UnsupportedScenesFailClearly) {
    REQUIRE_SHARED();
    expect_clear_error("mts06-manylights-cbox/scenes/cbox/cbox.xml", "'$cstrat' has no value");
}

// External truth: Mitsuba 0.6's own path tracer rendered this file at 16,384 spp.
TEST(SharedScenes, PeerBoxPathMatchesMitsubaReference) {
    REQUIRE_SHARED();
    Image ref = read_image(scene("peer-cbox/refs/path_maxdepth5_16384spp.exr"));
    LoadOptions lo;
    lo.allow_unused = true;
    lo.spp = 128;
    RenderResult r = render_file(scene("peer-cbox/cbox.xml"), lo);
    ASSERT_EQ(r.image.width, ref.width);
    std::vector<float> zero(ref.data.size(), 0.f);
    ZTestResult z = z_test(r.image.data, r.variance.data, ref.data, zero);
    EXPECT_GE(z.pass_fraction(), 0.9975) << z.summary();
    EXPECT_LT(std::abs(z.aggregate_z), 3.0) << z.summary();
    EXPECT_NEAR(z.mean_a / z.mean_b, 1.0, 0.005) << z.summary();
}

// External truth with variance: Mitsuba 3's reference mean and per-sample variance for planes
// under rectangle, mesh and sphere area lights (bitmap radiance), spots (one textured), a
// projector and a point light. Mitsuba's criterion: per-pixel z with Sidak correction at
// alpha = 0.01, at least 99.75 % passing, the variance of a pixel being Mitsuba's per-sample
// variance (floored at 1e-4) over our spp. gilab picks emitters by power where Mitsuba picks them
// uniformly, so where our estimator is the noisier one its own variance is used instead.
void various_emitters(const std::string& integrator, int spp) {
    REQUIRE_SHARED();
    std::string dir = scene("m3-test-various-emitters/tests/scenes/various_emitters/");
    Image ref = read_image(dir + "refs/test_various_emitters_ref_rgb.exr");
    Image ref_var = read_image(dir + "refs/test_various_emitters_ref_rgb_var.exr");
    LoadOptions lo;
    if (!integrator.empty()) lo.integrator = integrator + ":max_depth=4"; // else the file's
    lo.spp = spp;
    RenderResult r = render_file(dir + "test_various_emitters_ptracer.xml", lo);
    ASSERT_EQ(r.image.width, ref.width);
    std::vector<float> var(ref_var.data.size()), zero(ref_var.data.size(), 0.f);
    for (size_t i = 0; i < var.size(); ++i)
        var[i] = std::max(r.variance.data[i], std::max(ref_var.data[i], 1e-4f) / float(r.spp_done));
    ZTestResult z = z_test(r.image.data, var, ref.data, zero);
    std::printf("%s on various_emitters: %s\n",
                integrator.empty() ? "the file's ptracer" : integrator.c_str(),
                z.summary().c_str());
    EXPECT_GE(z.pass_fraction(), 0.9975) << z.summary();
    EXPECT_LT(std::abs(z.aggregate_z), 3.0) << z.summary();
    EXPECT_EQ(r.nonfinite, 0u);
}

TEST(SharedScenes, VariousEmittersPathMatchesMitsubaReference) { various_emitters("path", 128); }
TEST(SharedScenes, VariousEmittersBdptMatchesMitsubaReference) { various_emitters("bdpt", 64); }
// The file's own integrator: ptracer at its max_depth 4.
TEST(SharedScenes, VariousEmittersPtracerMatchesMitsubaReference) { various_emitters("", 128); }

// Every scene file in ../shared/scenes (not its fragments, common includes or references)
// renders with the
// integrator it names, finite, or is refused with an error located in a scene file. Which is
// which is listed in the README; here a file that starts failing, or a refusal without a
// location, fails the test.
TEST(SharedScenes, EveryFileRendersOrIsRefusedWithItsLocation) {
    REQUIRE_SHARED();
    namespace fs = std::filesystem;
    std::vector<std::string> files = scene_files_under(shared_dir() + "/scenes");
    ASSERT_GE(files.size(), 20u);
    int rendered = 0, refused = 0;
    for (const std::string& f : files) {
        std::optional<std::string> refused_by = refusal_of(f);
        if (!refused_by) {
            ++rendered;
            continue;
        }
        const std::string& m = *refused_by;
        std::string name = fs::path(f).filename().string();
        EXPECT_NE(m.find(name + ":"), std::string::npos) << "refused without a location: " << m;
        std::printf("refused: %s\n", m.substr(0, 160).c_str());
        ++refused;
    }
    std::printf("%d scene files render with their own integrator, %d are refused\n", rendered,
                refused);
    EXPECT_GE(rendered, 20);
}
