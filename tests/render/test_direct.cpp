// `direct`, Mitsuba 3's direct illumination: with any mix of emitter and BSDF samples it is an
// unbiased estimate of the light that arrives after at most one bounce, so it agrees with path
// at max_depth 2, pixel by pixel, on the glass box (delta lobes, rough gold, glossy plastic).
#include "box_testing.hpp"

using namespace gilab;
using namespace gilab::test;

namespace {

RenderResult glass_box(const std::string& integrator, int spp) {
    return box(integrator, 24, spp, 0, "cornell-box-glass.xml");
}

} // namespace

TEST(Direct, AgreesWithPathAtMaxDepthTwo) {
    RenderResult path = glass_box("path:max_depth=2", 1024);
    // BSDF samples alone find the small light rarely (about 2 % of them), and from the pixels
    // that see a wall only at its edge almost never: there a pixel's mean is far from normal
    // (0 in 16,384 samples against path's 4e-4), so that variant gets the image's aggregate z
    // and 99 % of the pixels, with 32 times the samples
    for (auto [d, spp] : {std::pair<const char*, int>{"direct", 256},
                          {"direct:emitter_samples=3,bsdf_samples=1", 256},
                          {"direct:emitter_samples=0,bsdf_samples=2", 8192},
                          {"direct:emitter_samples=2,bsdf_samples=0", 256}}) {
        RenderResult r = glass_box(d, spp);
        ZTestResult z = z_test(r.image.data, r.variance.data, path.image.data, path.variance.data);
        std::printf("%s against path:max_depth=2: %s\n", d, z.summary().c_str());
        EXPECT_GE(z.pass_fraction(), spp > 256 ? 0.99 : 0.9975) << d << ": " << z.summary();
        EXPECT_LT(std::abs(z.aggregate_z), 3.0) << d << ": " << z.summary();
        EXPECT_EQ(r.nonfinite, 0u) << d;
    }
}

// Hidden emitters are looked through, as in Mitsuba: the light's own pixels show the ceiling
// behind it, lit by nothing (black) rather than the light.
TEST(Direct, HiddenEmittersAreLookedThrough) {
    RenderResult shown = glass_box("direct", 16),
                 hidden = glass_box("direct:hide_emitters=true", 16);
    size_t light = brightest(shown.image); // a pixel of the light
    EXPECT_GT(shown.image.data[light], 1.f);
    EXPECT_LT(hidden.image.data[light], 0.5f);
}

TEST(Direct, NeedsASample) {
    EXPECT_THROW(glass_box("direct:emitter_samples=0,bsdf_samples=0", 1), Error);
}
