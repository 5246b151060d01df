// The VPL integrators: convergence to bdpt, clamping and its compensation, shadow-map
// visibility, the corner singularity, and Mitsuba 0.6 scenes.
#include "box_testing.hpp"

#include <filesystem>

using namespace gilab;
using namespace gilab::test;

namespace {

const RenderResult& reference() { // bdpt, max_depth 5, the VPL integrators' default
    static RenderResult r = box("bdpt:max_depth=5", 16, 4096);
    return r;
}

} // namespace

// Unclamped IR is a consistent estimator: its error against bdpt falls as VPLs are added
// (averaged over seeds), and its mean brightness agrees with bdpt's within statistics.
TEST(Ir, ConvergesToBdptAsVplsAreAdded) {
    const RenderResult& ref = reference();
    double prev = 1e30;
    for (int n : {16, 64, 256, 1024}) {
        double err = 0;
        const int seeds = 4;
        for (int s = 0; s < seeds; ++s) {
            RenderResult r =
                box("ir:max_depth=5,vpl_count=" + std::to_string(n) + ",seed=" + std::to_string(s),
                    16, 16, s);
            err += rel_mse(r.image, ref.image) / seeds;
        }
        std::printf("ir with %4d light paths: relMSE against bdpt %.4g\n", n, err);
        EXPECT_LT(err, prev) << n;
        prev = err;
    }
    SeedStats st = over_seeds("ir:max_depth=5,vpl_count=1024", 10, 16, 16);
    double z = (st.mean - mean(ref.image)) / std::sqrt(st.var_of_mean + mean_variance(ref));
    std::printf("ir mean over 10 seeds %.5f, bdpt %.5f: z %.2f\n", st.mean, mean(ref.image), z);
    EXPECT_LT(std::abs(z), 3.5); // t with 9 degrees of freedom: 0.7 % two-sided
}

// Clamping removes energy in a box with tight corners; bias compensation puts it back.
TEST(ClampedIr, RemovesEnergyAndCompensationRecoversIt) {
    RenderResult clamped = box("clamped_ir:max_depth=5,vpl_count=512,clamping=0.2", 16, 16);
    ASSERT_TRUE(clamped.stats.count("clamped_energy_fraction"));
    EXPECT_GT(clamped.stats.at("clamped_energy_fraction"), 0.0);
    std::printf("clamping 0.2 removes %.1f %% of the VPL energy\n",
                100 * clamped.stats.at("clamped_energy_fraction"));
    RenderResult unclamped = box("ir:max_depth=5,vpl_count=512", 16, 16);
    EXPECT_LT(mean(clamped.image), mean(unclamped.image));

    // Compensated: unbiased again, so its mean agrees with bdpt's (and the clamped one's does not).
    const RenderResult& ref = reference();
    SeedStats comp = over_seeds(
        "clamped_ir:max_depth=5,vpl_count=256,clamping=0.2,bias_compensation=true", 12, 16, 16);
    double z = (comp.mean - mean(ref.image)) / std::sqrt(comp.var_of_mean + mean_variance(ref));
    std::printf("compensated mean %.5f vs bdpt %.5f (z %.2f); clamped %.5f\n", comp.mean,
                mean(ref.image), z, mean(clamped.image));
    EXPECT_LT(std::abs(z), 3.3); // t with 11 degrees of freedom: 0.7 % two-sided
}

// Per-VPL paraboloid maps on the area-lit box; on the point-lit box the point light's depth
// cube joins them (its direct light then uses the cube as well).
TEST(Ir, ShadowMapVisibilityConvergesToRays) {
    for (const char* scene : {"cornell-box.xml", "cornell-box-point.xml"}) {
        RenderResult ray = box("ir:max_depth=5,vpl_count=128", 16, 4, 0, scene);
        double prev = 1e30;
        for (int res : {8, 32, 128}) {
            RenderResult sm =
                box("ir:max_depth=5,vpl_count=128,visibility=shadowmap,shadow_map_resolution=" +
                        std::to_string(res),
                    16, 4, 0, scene);
            double e = rel_mse(sm.image, ray.image);
            std::printf("%s, shadow maps %4d^2: relMSE against ray visibility %.4g\n", scene, res,
                        e);
            EXPECT_LT(e, prev) << scene << " " << res;
            prev = e;
        }
        EXPECT_LT(prev, 0.02) << scene;
    }
}

// A light 1e-6 from a wall makes VPLs within 1e-6 of it: G -> infinity, output finite.
TEST(Vpl, CornerSingularityStaysFinite) {
    std::string xml = R"(<scene version="3.0.0">
      <integrator type="path"/>
      <sensor type="perspective"><float name="fov" value="60"/>
        <transform name="to_world"><lookat origin="0, 1, 3" target="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="4"/></sampler>
        <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="16"/></film></sensor>
      <shape type="rectangle"><transform name="to_world"><rotate x="1" angle="-90"/><scale value="3"/></transform></shape>
      <shape type="rectangle"><transform name="to_world"><translate y="1" z="-1"/><scale value="3"/></transform></shape>
      <emitter type="point"><point name="position" value="0, 0.5, -0.999999"/><rgb name="intensity" value="5"/></emitter>
    </scene>)";
    for (const char* integrator : {"ir", "clamped_ir", "clamped_ir:bias_compensation=true", "vpl",
                                   "ir:visibility=shadowmap", "rsm"}) {
        LoadOptions lo;
        lo.integrator = std::string(integrator) +
                        (std::string(integrator).find(':') == std::string::npos ? ":" : ",") +
                        "vpl_count=256";
        if (std::string(integrator) == "rsm")
            lo.integrator = "rsm:gather=full,indirect_visibility=true";
        Scene s =
            load_scene_string(xml, std::string(GILAB_SOURCE_DIR) + "/tests/data/inline.xml", lo);
        RenderResult r = render(s, plugins(), {});
        for (float v : r.image.data)
            ASSERT_TRUE(std::isfinite(v)) << integrator;
        EXPECT_GT(mean(r.image), 0.0) << integrator;
        EXPECT_EQ(r.nonfinite, 0u) << integrator;
    }
}

// Mitsuba 0.6's own many-lights scene parameters: `vpl` with maxDepth, shadowMapResolution,
// clamping.
TEST(Vpl, MitsubaSceneWithVplParametersRenders) {
    std::string peer = shared_dir() + "/scenes/peer-cbox/cbox.xml";
    if (!std::filesystem::exists(peer)) GTEST_SKIP() << "../shared/scenes is absent";
    LoadOptions lo;
    lo.defines = {{"integrator", "vpl"}, {"spp", "64"}, {"res", "32"}};
    RenderResult r = render_file(peer, lo);
    EXPECT_EQ(r.integrator, "vpl");
    EXPECT_GT(mean(r.image), 0.0);
    EXPECT_TRUE(r.stats.count("clamped_energy_fraction"));
    std::printf("peer-cbox with vpl: clamped energy %.1f %%\n",
                100 * r.stats.at("clamped_energy_fraction"));
}

// Reflective shadow maps: with every texel and indirect visibility, RSM is one-bounce transport,
// so it agrees with bdpt at max_depth 3 on a one-light scene, better as the maps grow.
TEST(Rsm, FullGatherIsOneBounceTransport) {
    static RenderResult ref = box("bdpt:max_depth=3", 16, 2048, 0, "cornell-box-point.xml");
    double prev = 1e30;
    for (int res : {8, 16, 64}) {
        RenderResult r =
            box("rsm:gather=full,indirect_visibility=true,resolution=" + std::to_string(res), 16,
                16, 0, "cornell-box-point.xml");
        double e = rel_mse(r.image, ref.image), ratio = mean(r.image) / mean(ref.image);
        std::printf("rsm full gather, %2d^2 per face: relMSE against bdpt %.4g, mean ratio %.4f\n",
                    res, e, ratio);
        EXPECT_LT(e, prev) << res;
        prev = e;
        if (res == 64) { // within 3 sigma of both renders plus 1 % for the maps' discretization
            double sigma = std::sqrt(mean_variance(ref) + mean_variance(r));
            EXPECT_LT(std::abs(mean(r.image) - mean(ref.image)),
                      3 * sigma + 0.01 * mean(ref.image));
        }
    }
    // Without indirect visibility (the classic RSM) light leaks through the boxes: brighter.
    RenderResult leak = box("rsm:gather=full,resolution=64", 16, 16, 0, "cornell-box-point.xml");
    EXPECT_GT(mean(leak.image), 1.01 * mean(ref.image));
}

// Indirect visibility by a shadow map per gathered texel converges to shadow rays, for the
// subsample and the full gather. (The relevant gather reads texels next to x's projection,
// which are rarely hidden from x: it hardly depends on visibility.)
TEST(Rsm, ShadowMapVisibilityConvergesToRays) {
    for (const char* gather : {"subsample,vpl_count=128,resolution=16", "full,resolution=8"}) {
        std::string base = std::string("rsm:indirect_visibility=true,gather=") + gather;
        RenderResult ray = box(base, 16, 4, 0, "cornell-box-point.xml");
        double prev = 1e30;
        for (int res : {8, 32, 128}) {
            RenderResult sm =
                box(base + ",visibility=shadowmap,shadow_map_resolution=" + std::to_string(res), 16,
                    4, 0, "cornell-box-point.xml");
            double e = rel_mse(sm.image, ray.image);
            std::printf("rsm %s, shadow maps %4d^2: relMSE against ray visibility %.4g\n", gather,
                        res, e);
            EXPECT_LT(e, prev) << gather << " " << res;
            prev = e;
        }
        EXPECT_LT(prev, 0.02) << gather;
    }
}

TEST(Rsm, SubsampleAndRelevantGathersApproachTheFullGather) {
    RenderResult full = box("rsm:gather=full,resolution=32", 16, 16, 0, "cornell-box-point.xml");
    double e_few = rel_mse(
        box("rsm:gather=subsample,vpl_count=32,resolution=32", 16, 16, 0, "cornell-box-point.xml")
            .image,
        full.image);
    double e_many = rel_mse(
        box("rsm:gather=subsample,vpl_count=2048,resolution=32", 16, 16, 0, "cornell-box-point.xml")
            .image,
        full.image);
    std::printf("subsample gather: relMSE against the full gather %.4g (32 VPLs), %.4g (2048)\n",
                e_few, e_many);
    EXPECT_LT(e_many, e_few);
    double prev = 1e30;
    for (const char* p :
         {"radius=0.05,samples=16", "radius=0.2,samples=64", "radius=1,samples=512"}) {
        RenderResult r = box(std::string("rsm:gather=relevant,resolution=32,") + p, 16, 16, 0,
                             "cornell-box-point.xml");
        double e = rel_mse(r.image, full.image);
        std::printf("relevant gather %s: relMSE against the full gather %.4g\n", p, e);
        for (float v : r.image.data)
            ASSERT_TRUE(std::isfinite(v));
        EXPECT_LT(e, prev) << p;
        prev = e;
    }
}

// The many-lights research scene (Mitsuba 0.6 fork, integrator `manylights` with open $params):
// replacing its integrator by `vpl` makes it render, the replaced element's $names unneeded.
TEST(Vpl, ManyLightsSceneRendersWithVpl) {
    std::string file = shared_dir() + "/scenes/mts06-manylights-cbox/scenes/cbox/cbox.xml";
    if (!std::filesystem::exists(file)) GTEST_SKIP() << "../shared/scenes is absent";
    LoadOptions lo;
    lo.integrator = "vpl";
    lo.defines = {{"spp", "8"}};
    RenderResult r = render_file(file, lo);
    EXPECT_GT(mean(r.image), 0.0);
    EXPECT_EQ(r.nonfinite, 0u);
}

// A mirror sends light on in one direction only: light paths go on through delta surfaces and
// leave no VPL there. A point light inside a two-sided mirror sphere: every path bounces on
// the mirror until max_depth, and no VPL is made; with a diffuse sphere, VPLs are.
TEST(Vpl, NoVplOnADeltaSurface) {
    auto vpls = [](const std::string& bsdf) {
        std::string xml = R"(<scene version="3.0.0">
            <integrator type="ir"><integer name="max_depth" value="6"/>
                <integer name="vpl_count" value="256"/></integrator>
            <sensor type="perspective"><float name="fov" value="60"/>
                <film type="hdrfilm"><integer name="width" value="4"/><integer name="height" value="4"/></film>
                <sampler type="independent"><integer name="sample_count" value="1"/></sampler></sensor>
            <emitter type="point"><point name="position" x="0.3" y="0.1" z="0.2"/></emitter>
            <shape type="sphere"><float name="radius" value="5"/>
                <bsdf type="twosided">)" +
                          bsdf + R"(</bsdf></shape></scene>)";
        RenderResult r = render_xml(xml);
        EXPECT_TRUE(r.stats.count("vpl_count"));
        return r.stats.count("vpl_count") ? r.stats.at("vpl_count") : -1.0;
    };
    EXPECT_EQ(vpls(R"(<bsdf type="conductor"/>)"), 0.0);
    EXPECT_GT(vpls(R"(<bsdf type="diffuse"/>)"), 100.0);
}
