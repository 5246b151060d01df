// The VPL family on materials that are not diffuse: glossy senders and receivers, camera paths
// through delta lobes with the caustics they bring, clamping and its compensation on glossy
// G fr, and rsm's and iir's non-diffuse senders. Each against bdpt, block by block of the image
// over independent renders (box_testing.hpp).
#include "box_testing.hpp"

#include <fstream>
#include <map>
#include <sstream>

using namespace gilab;
using namespace gilab::test;

namespace {

constexpr int kRes = 16, kBlocks = 4;

// Šidák over the blocks and channels at alpha 0.01, for Student's t with `seeds` - 1 degrees of
// freedom (the seeds' spread is estimated): 48 values, two-sided 2.1e-4 each.
double critical_t(int seeds) { return seeds >= 16 ? 4.6 : 5.5; }

const RenderResult& bdpt_reference(const std::string& scene, int max_depth) {
    static std::map<std::string, RenderResult> cache;
    std::string key = scene + std::to_string(max_depth);
    auto it = cache.find(key);
    if (it == cache.end())
        it = cache
                 .emplace(key,
                          box("bdpt:max_depth=" + std::to_string(max_depth), kRes, 8192, 7, scene))
                 .first;
    return it->second;
}

void expect_agrees_with_bdpt(const std::string& integrator, const std::string& scene, int max_depth,
                             int seeds, int spp) {
    const RenderResult& ref = bdpt_reference(scene, max_depth);
    BlockZ bz = block_z_test(integrator, scene, seeds, kRes, spp, ref, kBlocks);
    std::printf("%s on %s: worst block |z| %.2f over %d seeds\n", integrator.c_str(), scene.c_str(),
                bz.worst, seeds);
    EXPECT_LT(bz.worst, critical_t(seeds)) << integrator << " on " << scene;
}

} // namespace

// Glossy senders (rough aluminium, gold, plastics) keep their incident direction and send by
// their BSDF; glossy receivers gather by theirs. Unclamped ir converges to bdpt: its error falls
// as light paths are added, and no block of the image is off.
TEST(IrMaterials, ConvergesToBdptOnTheGlossyBox) {
    const std::string scene = "cornell-box-glossy.xml";
    const RenderResult& ref = bdpt_reference(scene, 5);
    double prev = 1e30;
    for (int n : {16, 128, 1024}) {
        double err = 0;
        for (int s = 0; s < 3; ++s)
            err += rel_mse(box("ir:max_depth=5,vpl_count=" + std::to_string(n) +
                                   ",seed=" + std::to_string(s),
                               kRes, 16, uint64_t(s), scene)
                               .image,
                           ref.image) /
                   3;
        std::printf("ir on the glossy box, %4d light paths: relMSE against bdpt %.4g\n", n, err);
        EXPECT_LT(err, prev) << n;
        prev = err;
    }
    expect_agrees_with_bdpt("ir:max_depth=5,vpl_count=512", scene, 5, 16, 16);
}

// Clamping bounds the glossy G fr too (a glossy lobe's peak counts against a Lambertian sender
// of the same albedo): it removes energy, reported; bias compensation puts it back, unbiased
// again, block by block.
TEST(ClampedIrMaterials, CompensationIsUnbiasedOnTheGlossyBox) {
    const std::string scene = "cornell-box-glossy.xml";
    const std::string clamped = "clamped_ir:max_depth=5,vpl_count=256,clamping=0.2";
    RenderResult c = box(clamped, kRes, 16, 0, scene);
    ASSERT_TRUE(c.stats.count("clamped_energy_fraction"));
    double fraction = c.stats.at("clamped_energy_fraction");
    std::printf("clamping 0.2 on the glossy box removes %.1f %% of the VPL energy\n",
                100 * fraction);
    EXPECT_GT(fraction, 0.01);
    EXPECT_LT(mean(c.image), mean(box("ir:max_depth=5,vpl_count=256", kRes, 16, 0, scene).image));
    // absolute clamping of G fr, which the glossy lobes' peaks reach
    RenderResult a = box("clamped_ir:max_depth=5,vpl_count=256,clamp=2", kRes, 16, 0, scene);
    EXPECT_GT(a.stats.at("clamped_energy_fraction"), 0.0);
    expect_agrees_with_bdpt(clamped + ",bias_compensation=true", scene, 5, 16, 8);
    // the test sees the bias that compensation removes
    BlockZ biased = block_z_test(clamped, scene, 16, kRes, 8, bdpt_reference(scene, 5), kBlocks);
    std::printf("clamped without compensation: worst block |z| %.2f\n", biased.worst);
    EXPECT_GT(biased.worst, critical_t(16));
    expect_agrees_with_bdpt("clamped_ir:max_depth=5,vpl_count=256,clamp=2,bias_compensation=true",
                            scene, 5, 16, 8);
}

// Glass, a smooth plastic wall, rough gold: camera paths go on through the delta lobes and
// gather behind them; light reaching a gathering point through glass (the caustic under the
// sphere) is found by one BSDF sample there; no VPL is left on the glass.
TEST(IrMaterials, AgreesWithBdptThroughGlass) {
    expect_agrees_with_bdpt("ir:max_depth=5,vpl_count=256", "cornell-box-glass.xml", 5, 16, 32);
}

// Shadow-map visibility with glossy senders and receivers (the general term beside the
// vectorized Lambertian kernel) converges to shadow rays.
TEST(IrMaterials, ShadowMapsConvergeToRaysOnTheGlossyBox) {
    const std::string scene = "cornell-box-glossy.xml";
    RenderResult ray = box("ir:max_depth=5,vpl_count=64", kRes, 4, 0, scene);
    double prev = 1e30;
    for (int res : {8, 32, 128}) {
        RenderResult sm = box("ir:max_depth=5,vpl_count=64,visibility=shadowmap,"
                              "shadow_map_resolution=" +
                                  std::to_string(res),
                              kRes, 4, 0, scene);
        double e = rel_mse(sm.image, ray.image);
        std::printf("glossy box, shadow maps %4d^2: relMSE against ray visibility %.4g\n", res, e);
        EXPECT_LT(e, prev) << res;
        prev = e;
    }
    EXPECT_LT(prev, 0.02);
}

// rsm's texels on glossy surfaces are glossy VPLs (lit from the light's position, sending by
// their BSDF); on a delta surface a texel holds none. With every texel and indirect visibility
// it is one-bounce transport, so it agrees with bdpt at max_depth 3 on the glossy box lit by a
// point light (with an area light, rsm treats the light as a point at its centre).
TEST(RsmMaterials, GlossySendersAreOneBounceTransport) {
    std::ifstream in(scene_file("cornell-box-glossy.xml"));
    std::stringstream ss;
    ss << in.rdbuf();
    std::string xml = ss.str();
    size_t a = xml.find("<!-- light:"), b = xml.find("</shape>", a);
    ASSERT_NE(b, std::string::npos);
    xml.replace(a, b + 8 - a,
                R"(<emitter type="point"><point name="position" value="0, 1.7, 0"/>
                   <rgb name="intensity" value="3"/></emitter>)");
    auto render = [&](const std::string& integrator, int spp) {
        LoadOptions lo;
        lo.defines = {{"res", std::to_string(kRes)}, {"spp", std::to_string(spp)}};
        lo.integrator = integrator;
        return render_xml(xml, lo);
    };
    RenderResult ref = render("bdpt:max_depth=3", 8192);
    RenderResult r = render("rsm:gather=full,indirect_visibility=true,resolution=48", 16);
    double sigma = std::sqrt(mean_variance(ref) + mean_variance(r));
    std::printf("rsm on the point-lit glossy box: mean %.5f, bdpt %.5f (sigma %.2g)\n",
                mean(r.image), mean(ref.image), sigma);
    // 1 % for the maps' discretization, as on the diffuse box
    EXPECT_LT(std::abs(mean(r.image) - mean(ref.image)), 3 * sigma + 0.01 * mean(ref.image));
    EXPECT_EQ(r.nonfinite, 0u);
}

// iir's one-bounce VPLs on glossy surfaces follow the light: their incident direction is the
// light's, frame by frame. On the static glossy box its first frame is one-bounce transport.
TEST(IirMaterials, GlossySendersAreOneBounceTransport) {
    const std::string scene = "cornell-box-glossy.xml";
    const RenderResult& ref = bdpt_reference(scene, 3);
    SeedStats st =
        over_seeds("iir:vpl_count=512,shadow_map_resolution=128,clamping=0", 8, kRes, 16, scene);
    double z = (st.mean - mean(ref.image)) / std::sqrt(st.var_of_mean + mean_variance(ref));
    std::printf("iir on the glossy box: mean %.5f over 8 seeds, bdpt %.5f: z %.2f\n", st.mean,
                mean(ref.image), z);
    // t with 7 degrees of freedom at 0.5 %, and 1 % for the shadow maps' bias
    EXPECT_LT(std::abs(st.mean - mean(ref.image)),
              4.0 * std::sqrt(st.var_of_mean + mean_variance(ref)) + 0.01 * mean(ref.image));
}

// Every VPL variant on both material boxes, small and quick (the sanitizer build runs this
// where it leaves the z-tests out): finite, not black, no non-finite value dropped.
TEST(VplMaterials, EveryVariantRendersBothBoxesFinite) {
    for (const char* scene : {"cornell-box-glass.xml", "cornell-box-glossy.xml"})
        for (const char* integrator :
             {"ir:vpl_count=32", "clamped_ir:vpl_count=32,bias_compensation=true,clamp=1",
              "clamped_ir:vpl_count=32,bias_compensation=true",
              "ir:vpl_count=32,visibility=shadowmap,shadow_map_resolution=16",
              "clamped_ir:vpl_count=32,visibility=ism,ism_points=2000", "vpl:vpl_count=32",
              "rsm:gather=full,indirect_visibility=true,resolution=8",
              "rsm:gather=relevant,resolution=8", "iir:vpl_count=32,shadow_map_resolution=16"}) {
            RenderResult r = box(integrator, 8, 4, 0, scene);
            EXPECT_EQ(r.nonfinite, 0u) << integrator << " on " << scene;
            EXPECT_GT(mean(r.image), 0.01) << integrator << " on " << scene;
        }
}

// iir keeps one VPL per slot, lighting the side the light is on: a slot on rough glass, which
// would need one per side, is an error that says so rather than half its light.
TEST(IirMaterials, RoughGlassUnderTheLightIsAnError) {
    std::string xml = R"(<scene version="3.0.0">
        <integrator type="iir"><integer name="vpl_count" value="16"/></integrator>
        <sensor type="perspective"><float name="fov" value="60"/>
            <transform name="to_world"><lookat origin="0, 1, 3" target="0, 0, 0" up="0, 1, 0"/></transform>
            <film type="hdrfilm"><integer name="width" value="4"/><integer name="height" value="4"/></film>
            <sampler type="independent"><integer name="sample_count" value="1"/></sampler></sensor>
        <shape type="rectangle"><transform name="to_world"><rotate x="1" angle="-90"/><scale value="5"/></transform>
            <bsdf type="roughdielectric"><float name="alpha" value="0.3"/></bsdf></shape>
        <shape type="rectangle"><transform name="to_world"><rotate x="1" angle="90"/><translate y="2"/></transform>
            <emitter type="area"><rgb name="radiance" value="1"/></emitter></shape></scene>)";
    try {
        render_xml(xml);
        ADD_FAILURE() << "iir rendered VPLs on rough glass";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("transmits"), std::string::npos) << e.what();
    }
}
