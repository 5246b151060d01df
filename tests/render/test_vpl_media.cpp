// The VPL family in participating media: VPLs on medium points, gathered at medium points with
// the phase functions and every connection's transmittance. Unclamped and compensated, it is
// volpath's answer (means over independent renders, as a VPL set is shared by every pixel of
// one); clamping removes energy from medium pairs too; what does not model media is refused.
#include "box_testing.hpp"

#include <cmath>

using namespace gilab;
using namespace gilab::test;

namespace {

// The bundled box with a dense, forward-scattering fog that stops just below the light (with
// the light inside it, the direct light of nearby medium points has a tail that needs many more
// renders to average).
const char* kFogBox = R"(<scene version="3.0.0">
    <include filename="../../scenes/cornell-box.xml"/>
    <shape type="cube">
        <transform name="to_world"><scale x="0.999" y="0.97" z="0.999"/><translate y="0.971"/></transform>
        <bsdf type="null"/>
        <medium type="homogeneous" name="interior">
            <rgb name="sigma_t" value="1"/><rgb name="albedo" value="0.9"/>
            <phase type="hg"><float name="g" value="0.3"/></phase>
        </medium>
    </shape>
</scene>)";

RenderResult fog(const std::string& integrator, int spp, uint64_t seed) {
    LoadOptions lo;
    lo.defines = {{"res", "8"}, {"spp", std::to_string(spp)}};
    lo.integrator = integrator;
    lo.seed = seed;
    return render_xml(kFogBox, lo);
}

const RenderResult& reference() {
    static RenderResult r = fog("volpath:max_depth=4", 4096, 1234);
    return r;
}

// The image mean over `seeds` independent renders (each its own VPL set) against volpath's.
double z_against_volpath(const std::string& integrator, int seeds) {
    std::vector<double> m;
    for (int s = 0; s < seeds; ++s) {
        RenderResult r = fog(integrator + ",seed=" + std::to_string(s), 64, uint64_t(s));
        EXPECT_EQ(r.nonfinite, 0u);
        m.push_back(mean(r.image));
    }
    SeedStats st = seed_stats(m);
    double mu = st.mean;
    const RenderResult& ref = reference();
    double z = (mu - mean(ref.image)) / std::sqrt(st.var_of_mean + mean_variance(ref));
    std::printf("%s in fog: mean %.5f over %d renders, volpath %.5f: z %.2f\n", integrator.c_str(),
                mu, seeds, mean(ref.image), z);
    return z;
}

} // namespace

TEST(IrInMedia, UnclampedAgreesWithVolpath) {
    EXPECT_LT(std::abs(z_against_volpath("ir:max_depth=4,vpl_count=128", 16)), 3.6); // t, 15 dof
}

TEST(IrInMedia, ClampedAndCompensatedAgreesWithVolpath) {
    double z = z_against_volpath(
        "clamped_ir:max_depth=4,vpl_count=128,clamping=0.2,bias_compensation=true", 16);
    EXPECT_LT(std::abs(z), 3.6);
}

// In fog, most VPL pairs have a medium point at one end at least: clamping bites there, and
// takes light away (the compensated mean, above, puts it back).
TEST(IrInMedia, ClampingRemovesEnergyFromMediumPairs) {
    RenderResult clamped = fog("clamped_ir:max_depth=4,vpl_count=256,clamping=0.2", 64, 1);
    RenderResult unclamped = fog("ir:max_depth=4,vpl_count=256", 64, 1);
    ASSERT_TRUE(clamped.stats.count("clamped_energy_fraction"));
    double removed = clamped.stats.at("clamped_energy_fraction");
    std::printf("clamping 0.2 removes %.1f %% of the VPL energy in fog\n", 100 * removed);
    EXPECT_GT(removed, 0.02);
    EXPECT_LT(mean(clamped.image), mean(unclamped.image)); // the same VPLs, less of their light
}

// Mitsuba 0.6's vpl: per-VPL clamping distances, medium VPLs measuring theirs over the sphere.
TEST(IrInMedia, MitsubaVplRendersFogFinite) {
    RenderResult r = fog("vpl:max_depth=4,vpl_count=64,pixel_samples=4", 1, 1);
    EXPECT_EQ(r.nonfinite, 0u);
    EXPECT_GT(mean(r.image), 0.5 * mean(reference().image));
    EXPECT_LT(mean(r.image), 1.05 * mean(reference().image)); // clamped: never brighter
}

// Shadow maps and lightcuts do not carry transmittance: refused at the scene's <integrator>
// rather than rendering the fog as clear air.
TEST(IrInMedia, ShadowMapsAndLightcutsAreRefused) {
    for (const char* spec : {"ir:visibility=shadowmap", "ir:visibility=ism",
                             "clamped_ir:gather=lightcuts", "vpl:visibility=shadowmap"}) {
        SCOPED_TRACE(spec);
        try {
            fog(spec, 1, 0);
            ADD_FAILURE() << "rendered";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("does not carry the transmittance"),
                      std::string::npos)
                << e.what();
        }
    }
}

// The glass of liquid: camera paths through the water's delta boundaries, and the caustic under
// it, which VPLs cannot carry and camera_path.hpp's caustic sample finds through the absorbing
// liquid. The mean over renders agrees with volpath's.
TEST(IrInMedia, GlassOfLiquidAgreesWithVolpath) {
    LoadOptions lo;
    lo.defines = {{"res", "8"}, {"spp", "2048"}};
    lo.integrator = "volpath:max_depth=5";
    lo.seed = 77;
    std::string scene = scene_file("cornell-box-liquid.xml");
    RenderResult ref = render_file(scene, lo);
    std::vector<double> m;
    const int seeds = 12;
    for (int s = 0; s < seeds; ++s) {
        lo.defines["spp"] = "32";
        lo.integrator = "ir:max_depth=5,vpl_count=128,seed=" + std::to_string(s);
        lo.seed = uint64_t(s);
        RenderResult r = render_file(scene, lo);
        EXPECT_EQ(r.nonfinite, 0u);
        m.push_back(mean(r.image));
    }
    SeedStats st = seed_stats(m);
    double mu = st.mean;
    double z = (mu - mean(ref.image)) / std::sqrt(st.var_of_mean + mean_variance(ref));
    std::printf("ir through the glass of liquid: %.5f, volpath %.5f: z %.2f\n", mu, mean(ref.image),
                z);
    EXPECT_LT(std::abs(z), 3.8); // t with 11 degrees of freedom
}
