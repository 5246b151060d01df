// External truth for materials: Mitsuba 3's BSDF reference scenes (../shared/scenes/
// m3-test-bsdf-spheres), each with Mitsuba's mean and per-sample variance images. Mitsuba's
// criterion: spp = 2e6 / pixels, per-pixel z with Sidak correction at alpha = 0.01, at least
// 99.75 % of the values passing; the variance of a value is Mitsuba's per-sample variance
// (floored at 1e-4) over our spp, or our own estimate where that is the larger. Mitsuba's file
// holds its XYZ variances put through the XYZ-to-RGB matrix, not per-channel RGB variances
// (bench/variance-vs-mitsuba3.py compares them as they are); our own RGB variance in the
// maximum keeps each value's z honest where the file's channel falls short.
// The scenes' integrator is path (max_depth 2, inside Mitsuba's `moment` wrapper); bdpt
// renders the same light transport and passes the same test.
#include "io/image_io.hpp"
#include "render_util.hpp"
#include "stats.hpp"

#include <gtest/gtest.h>

#include <filesystem>

using namespace gilab;
using namespace gilab::test;

namespace {

std::string dir() {
    return shared_dir() + "/scenes/m3-test-bsdf-spheres/tests/scenes/bsdf_spheres/";
}

void bsdf_sphere(const std::string& name, const std::string& integrator) {
    if (!std::filesystem::exists(dir()))
        GTEST_SKIP() << "../shared/scenes is absent: Mitsuba's BSDF references not tested";
    Image ref = read_image(dir() + "refs/test_" + name + "_ref_rgb.exr");
    Image ref_var = read_image(dir() + "refs/test_" + name + "_ref_rgb_var.exr");
    LoadOptions lo;
    lo.integrator = integrator + ":max_depth=2";
    lo.spp = int(2e6 / (double(ref.width) * ref.height));
    RenderResult r = render_file(dir() + "test_" + name + "_path.xml", lo);
    ASSERT_EQ(r.image.width, ref.width);
    ASSERT_EQ(r.image.data.size(), ref.data.size());
    std::vector<float> var(ref_var.data.size()), zero(ref_var.data.size(), 0.f);
    for (size_t i = 0; i < var.size(); ++i)
        var[i] = std::max(r.variance.data[i], std::max(ref_var.data[i], 1e-4f) / float(r.spp_done));
    ZTestResult z = z_test(r.image.data, var, ref.data, zero);
    std::printf("%s, %s: %s\n", name.c_str(), integrator.c_str(), z.summary().c_str());
    EXPECT_GE(z.pass_fraction(), 0.9975) << z.summary();
    EXPECT_EQ(r.nonfinite, 0u);
}

const std::vector<std::string> kScenes = {"arealight",
                                          "pointlight",
                                          "constant",
                                          "envmap",
                                          "textured_diffuse",
                                          "textured_roughconductor",
                                          "roughdielectric",
                                          "roughplastic_linear",
                                          "roughplastic_nonlinear",
                                          "bumpmap",
                                          "normalmap",
                                          "normalmap_roughconductor",
                                          "normalmap_identity_roughconductor",
                                          "texturedprincipled1",
                                          "texturedprincipled2",
                                          "texturedprincipledthin"};

} // namespace

class MitsubaBsdfSpheres : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

TEST_P(MitsubaBsdfSpheres, MatchesMitsubaReference) {
    bsdf_sphere(std::get<0>(GetParam()), std::get<1>(GetParam()));
}

INSTANTIATE_TEST_SUITE_P(
    Scenes, MitsubaBsdfSpheres,
    ::testing::Combine(::testing::ValuesIn(kScenes),
                       ::testing::Values(std::string("path"), std::string("bdpt"))),
    [](const auto& info) { return std::get<0>(info.param) + "_" + std::get<1>(info.param); });
