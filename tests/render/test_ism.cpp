// Imperfect shadow maps (visibility=ism) against exact ray visibility, with the same VPLs:
// the error falls as each VPL's map gets more points, and stays within the measured bound.
#include "compare/metrics.hpp"
#include "render_util.hpp"

#include <gtest/gtest.h>

using namespace gilab;
using namespace gilab::test;

namespace {

RenderResult render_box(const std::string& spec) {
    LoadOptions lo;
    lo.integrator = spec;
    lo.defines = {{"res", "64"}, {"spp", "16"}};
    return render_file(std::string(GILAB_SOURCE_DIR) + "/scenes/cornell-box.xml", lo);
}

} // namespace

TEST(Ism, ApproachesRayVisibilityAsPointsGrow) {
    for (const char* flavor : {"ir", "clamped_ir"}) {
        std::string base = std::string(flavor) + ":vpl_count=256,max_depth=5";
        RenderResult ray = render_box(base);
        double prev = 1e30;
        for (int per_vpl : {250, 1000, 4000}) {
            RenderResult ism = render_box(base + ",visibility=ism,ism_points=200000," +
                                          "ism_points_per_vpl=" + std::to_string(per_vpl));
            ImageError e = compare_images(ism.image, ray.image);
            std::printf("%s ism %5d points per VPL: relMSE %.3g, bias %+.2f%% against rays\n",
                        flavor, per_vpl, e.rel_mse, 100 * e.bias);
            EXPECT_LT(e.rel_mse, prev) << flavor << " " << per_vpl;
            prev = e.rel_mse;
            EXPECT_EQ(ism.nonfinite, 0u);
        }
        // measured 2.4e-4 (ir) with 4000 points per VPL; a map without its holes filled, or
        // without the slope bias, is above 1e-2
        EXPECT_LT(prev, 1e-3) << flavor;
    }
}

TEST(Ism, EveryVplFlavorAcceptsIt) {
    RenderResult r = render_box("vpl:vpl_count=64,visibility=ism,ism_resolution=16");
    EXPECT_EQ(r.nonfinite, 0u);
    EXPECT_GT(r.stats.at("ism_points"), 0.0);
    EXPECT_THROW(render_box("ir:vpl_count=8,visibility=ism,ism_resolution=24"), Error);
}
