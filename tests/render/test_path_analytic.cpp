// The path integrator against closed-form answers (analytic.hpp).
#include "analytic.hpp"

using namespace gilab;
using namespace gilab::test;

TEST(PathAnalytic, WhiteFurnaceUnbounded) { check_furnace("path", 0.5f, 1.f, -1); }
TEST(PathAnalytic, WhiteFurnaceHighAlbedo) { check_furnace("path", 0.9f, 0.25f, -1); }
TEST(PathAnalytic, WhiteFurnaceDepthLimited) { check_furnace("path", 0.8f, 1.f, 3); }
TEST(PathAnalytic, PointLitPlane) { check_point_lit_plane("path"); }

// Russian roulette starts on the way out of the vertex after rr_depth, once the emitter that
// the BSDF sample from vertex rr_depth found is counted (Mitsuba 0.6's order, which leaves that
// light, often most of what is left, free of the roulette's noise). With max_depth one past
// rr_depth the roulette then never acts: the image is bit for bit the one without roulette, in
// the per-path walk and over lanes.
TEST(PathAnalytic, RouletteSparesTheLightTheLastBsdfSampleFound) {
    const std::string xml = R"(<scene version="3.0.0"><integrator type="path"/>
      <sensor type="perspective"><float name="fov" value="90"/>
        <sampler type="independent"><integer name="sample_count" value="16"/></sampler>
        <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="16"/>
          <rfilter type="box"/></film></sensor>
      <shape type="sphere"><float name="radius" value="2"/><boolean name="flip_normals" value="true"/>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.3, 0.5, 0.7"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="1"/></emitter></shape>
      <emitter type="point"><point name="position" value="0.5, 0.2, -0.3"/>
        <rgb name="intensity" value="2"/></emitter></scene>)";
    for (const char* lanes : {"true", "false"}) {
        auto image = [&](int rr_depth) {
            LoadOptions lo;
            lo.integrator = "path:max_depth=4,lanes=" + std::string(lanes) +
                            ",rr_depth=" + std::to_string(rr_depth);
            return render_xml(xml, lo).image.data;
        };
        std::vector<float> with = image(3), without = image(100);
        ASSERT_EQ(with.size(), without.size());
        size_t differ = 0;
        for (size_t i = 0; i < with.size(); ++i)
            differ += with[i] != without[i];
        EXPECT_EQ(differ, 0u) << "lanes=" << lanes;
        // and the roulette does act one vertex deeper
        LoadOptions deeper;
        deeper.integrator = "path:max_depth=5,rr_depth=3,lanes=" + std::string(lanes);
        std::vector<float> five = render_xml(xml, deeper).image.data;
        deeper.integrator = "path:max_depth=5,rr_depth=100,lanes=" + std::string(lanes);
        EXPECT_NE(five, render_xml(xml, deeper).image.data) << "lanes=" << lanes;
    }
}

// The roulette rolls on throughput x eta^2 (interface 14's bsdf_eta), as Mitsuba does. A glass
// cube under a uniform sky is a furnace: every path returns the sky's radiance 1, so the
// per-sample variance is the roulette's alone. Inside the glass the radiance throughput is
// 1/1.5^2; rolled on it, (1 - q)/q would be 1.25 per roll, rolled on throughput x eta^2 it is
// 0.05 (q = 0.95). Per path and over lanes, with the mean still 1.
TEST(PathAnalytic, RouletteInsideGlassRollsOnThroughputTimesEtaSquared) {
    const std::string xml = R"(<scene version="3.0.0"><integrator type="path"/>
      <sensor type="perspective"><float name="fov" value="20"/>
        <transform name="to_world"><lookat origin="0.1, 0.2, -4" target="0, 0, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="256"/></sampler>
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/>
          <rfilter type="box"/></film></sensor>
      <shape type="cube"><bsdf type="dielectric"><float name="int_ior" value="1.5"/>
        <float name="ext_ior" value="1"/></bsdf></shape>
      <emitter type="constant"><rgb name="radiance" value="1"/></emitter></scene>)";
    for (const char* lanes : {"true", "false"}) {
        LoadOptions lo;
        lo.integrator = std::string("path:max_depth=64,rr_depth=1,lanes=") + lanes;
        RenderResult r = render_xml(xml, lo);
        double mean = 0, rel_var = 0;
        size_t n = r.image.data.size();
        for (size_t i = 0; i < n; ++i) {
            mean += r.image.data[i];
            rel_var += r.variance.data[i] * 256.0 /
                       std::max(1e-6, double(r.image.data[i]) * r.image.data[i]);
        }
        mean /= double(n);
        rel_var /= double(n);
        EXPECT_NEAR(mean, 1.0, 0.02) << "lanes=" << lanes;
        EXPECT_LT(rel_var, 0.3) << "lanes=" << lanes << ": per-sample relative variance";
    }
}
