// `ptracer`, Mitsuba 3's particle tracer: light paths splatted through the sensor. On the
// diffuse box (nothing the camera sees through a delta lobe) it agrees with path pixel by pixel,
// at every max_depth, including 1 (the emitters seen directly) and unbounded.
#include "box_testing.hpp"

using namespace gilab;
using namespace gilab::test;

namespace {

RenderResult diffuse_box(const std::string& integrator, int spp) {
    return box(integrator, 24, spp, 0, "cornell-box.xml");
}

} // namespace

TEST(Ptracer, AgreesWithPathOnTheDiffuseBox) {
    for (int depth : {1, 2, 3, 5, -1}) {
        std::string d = ":max_depth=" + std::to_string(depth);
        RenderResult path = diffuse_box("path" + d, 1024);
        RenderResult pt = diffuse_box("ptracer" + d, 1024);
        ZTestResult z =
            z_test(pt.image.data, pt.variance.data, path.image.data, path.variance.data);
        std::printf("ptracer%s against path: %s\n", d.c_str(), z.summary().c_str());
        EXPECT_GE(z.pass_fraction(), 0.9975) << d << ": " << z.summary();
        EXPECT_LT(std::abs(z.aggregate_z), 3.0) << d << ": " << z.summary();
        EXPECT_EQ(pt.nonfinite, 0u);
    }
}

TEST(Ptracer, HiddenEmittersAreNotSeen) {
    RenderResult shown = diffuse_box("ptracer", 16),
                 hidden = diffuse_box("ptracer:hide_emitters=true", 16);
    size_t light = brightest(shown.image); // a pixel of the light
    EXPECT_GT(shown.image.data[light], 1.f);
    EXPECT_LT(hidden.image.data[light], 0.5f);
}
