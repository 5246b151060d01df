// Media rendered by every integrator that renders them. In a furnace, under a constant
// environment, albedo-1 media behind boundaries that absorb nothing (null, a thin dielectric)
// leave every pixel at the environment's radiance, however chromatic or heterogeneous the
// extinction: tested per pixel against the exact value, for volpath, bdpt and ptracer. In the
// foggy Cornell box, bdpt, ptracer and direct agree with volpath.
#include "render_util.hpp"
#include "stats.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <map>

using namespace gilab;
using namespace gilab::test;

namespace {

std::string furnace(const std::string& boundary, const std::string& medium) {
    return R"(<scene version="3.0.0">
        <default name="integrator" value="volpath"/><default name="spp" value="256"/>
        <integrator type="$integrator"/>
        <sensor type="perspective">
            <float name="fov" value="40"/>
            <transform name="to_world"><lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/></transform>
            <film type="hdrfilm"><integer name="width" value="12"/><integer name="height" value="12"/>
                <rfilter type="box"/></film>
            <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
        </sensor>
        <emitter type="constant"><rgb name="radiance" value="0.5, 0.7, 0.9"/></emitter>
        <shape type="cube">
            <transform name="to_world"><scale value="0.8"/><rotate y="1" angle="30"/></transform>
            )" +
           boundary + R"(
            )" +
           medium + R"(
        </shape>
    </scene>)";
}

// Means and variances of the image's 4x4-pixel blocks, per channel.
void block_means(const RenderResult& r, std::vector<float>& mean, std::vector<float>& var) {
    const uint32_t w = r.image.width, h = r.image.height, b = 4;
    mean.assign(size_t(w / b) * (h / b) * 3, 0.f);
    var.assign(mean.size(), 0.f);
    for (uint32_t y = 0; y < h / b * b; ++y)
        for (uint32_t x = 0; x < w / b * b; ++x)
            for (uint32_t c = 0; c < 3; ++c) {
                size_t px = (size_t(y) * w + x) * 3 + c;
                size_t k = ((size_t(y / b) * (w / b)) + x / b) * 3 + c;
                mean[k] += r.image.data[px] / float(b * b);
                var[k] += r.variance.data[px] / float(b * b * b * b);
            }
}

// The furnace for each of `integrators`. Delta-tracked estimators are skewed (long chains are
// rare and bright), so a single pixel's variance estimate can fall short of its tail: the
// test is on 4x4-pixel blocks, every one of them against the exact value, and on the image
// mean, whose z a bias of 0.3 % fails. With `heavy_tails` (chromatic extinction, whose
// per-event spectral MIS multiplies weights of up to 3 along a path) even a block's variance is
// unreliable, and the image mean alone is tested. (ptracer splats: its variance is the batch
// variance of 64 passes, hence its 4x samples.)
void expect_furnace(const std::string& xml,
                    std::initializer_list<const char*> integrators = {"volpath", "bdpt", "ptracer"},
                    bool heavy_tails = false) {
    for (const char* integrator : integrators) {
        SCOPED_TRACE(integrator);
        LoadOptions lo;
        lo.defines = {{"integrator", integrator}};
        if (std::string(integrator) == "ptracer") lo.defines["spp"] = "1024";
        RenderResult r = render_xml(xml, lo);
        std::vector<float> mean, var;
        block_means(r, mean, var);
        std::vector<float> exact;
        for (size_t i = 0; i < mean.size() / 3; ++i)
            exact.insert(exact.end(), {0.5f, 0.7f, 0.9f});
        std::vector<float> zero(exact.size(), 0.f);
        ZTestResult z = z_test(mean, var, exact, zero);
        if (!heavy_tails) {
            EXPECT_EQ(z.failed, 0u) << z.summary();
        }
        EXPECT_LT(std::abs(z.aggregate_z), 4.0) << z.summary();
        EXPECT_EQ(r.nonfinite, 0u);
    }
}

} // namespace

TEST(MediaRender, FurnaceChromaticHomogeneousBehindANullBoundary) {
    expect_furnace(furnace(R"(<bsdf type="null"/>)", R"(<medium type="homogeneous" name="interior">
        <rgb name="sigma_t" value="1.6, 0.8, 2.4"/><rgb name="albedo" value="1"/>
        <phase type="hg"><float name="g" value="0.6"/></phase></medium>)"),
                   {"volpath", "bdpt", "ptracer"}, true);
}

TEST(MediaRender, FurnaceHeterogeneousGridBehindAThinDielectric) {
    expect_furnace(furnace(R"(<bsdf type="thindielectric"/>)",
                           R"(<medium type="heterogeneous" name="interior">
        <volume type="gridvolume" name="sigma_t">
            <string name="filename" value=")" +
                               std::string(GILAB_SOURCE_DIR) +
                               R"(/tests/data/density_5x4x4.vol"/>
            <transform name="to_world"><translate value="-0.5, -0.5, -0.5"/><scale value="1.6"/>
                <rotate y="1" angle="30"/></transform>
        </volume>
        <float name="scale" value="3"/>
        <rgb name="albedo" value="1"/><phase type="rayleigh"/></medium>)"),
                   {"volpath", "bdpt"}); // ptracer leaves out the sheet's mirror image
}

// The medium can also be where the camera is: a sensor inside a fog that fills a closed room.
TEST(MediaRender, FurnaceWithTheSensorInsideTheMedium) {
    std::string xml = furnace(R"(<bsdf type="null"/>)", "");
    std::string fog = R"(<medium type="homogeneous" id="fog"><rgb name="sigma_t" value="0.7"/>
        <rgb name="albedo" value="1"/></medium>)";
    xml.replace(xml.find("<sensor"), 0, fog);
    xml.replace(xml.find("</sensor>"), 0, R"(<ref id="fog"/>)");
    // the cube is the fog's outer boundary here: vacuum beyond it
    xml.replace(xml.find(R"(<bsdf type="null"/>)"), 0, R"(<ref name="interior" id="fog"/>)");
    const std::string outside = R"(origin="0, 0, 4")";
    xml.replace(xml.find(outside), outside.size(), R"(origin="0, 0, 0.3")");
    // not ptracer: its connections to a lens inside a scattering medium have infinite variance
    // (a 1/d^2 weight over vertices spread in volume)
    expect_furnace(xml, {"volpath", "bdpt"});
}

namespace {
std::string fog_box() { return std::string(GILAB_SOURCE_DIR) + "/scenes/cornell-box-fog.xml"; }

std::string liquid_box() {
    return std::string(GILAB_SOURCE_DIR) + "/scenes/cornell-box-liquid.xml";
}

// `integrator` against volpath (with `reference`'s parameters) on the foggy Cornell box (or
// `scene`), per pixel and in the image's mean, each render with its own variance.
void expect_agrees_with_volpath(const std::string& integrator, const std::string& reference,
                                int spp, int reference_spp,
                                const std::map<std::string, std::string>& defines = {},
                                const std::string& scene = fog_box()) {
    LoadOptions lo;
    lo.defines = {{"res", "20"}, {"spp", std::to_string(reference_spp)}};
    for (const auto& [k, v] : defines)
        lo.defines[k] = v;
    lo.integrator = reference;
    RenderResult ref = render_file(scene, lo);
    lo.integrator = integrator;
    lo.defines["spp"] = std::to_string(spp);
    RenderResult r = render_file(scene, lo);
    ZTestResult z = z_test(r.image.data, r.variance.data, ref.image.data, ref.variance.data);
    std::printf("%s against %s in %s: %s\n", integrator.c_str(), reference.c_str(),
                scene.substr(scene.rfind('/') + 1).c_str(), z.summary().c_str());
    EXPECT_GE(z.pass_fraction(), 0.99) << z.summary(); // skewed tails, as in the furnaces
    EXPECT_LT(std::abs(z.aggregate_z), 3.5) << z.summary();
    EXPECT_EQ(r.nonfinite + ref.nonfinite, 0u);
}
} // namespace

// bdpt's medium vertices in every strategy; a denser, forward-scattering fog than the default.
TEST(MediaRender, BdptAgreesWithVolpathInFog) {
    expect_agrees_with_volpath("bdpt:max_depth=6", "volpath:max_depth=6", 512, 1024,
                               {{"sigma_t", "1"}, {"albedo", "0.9"}});
}

// Smooth dielectric boundaries around an absorbing, faintly scattering liquid: delta vertices
// at the boundaries, media between them, and the coloured caustic under the glass.
TEST(MediaRender, BdptAgreesWithVolpathThroughAGlassOfLiquid) {
    expect_agrees_with_volpath("bdpt:max_depth=8", "volpath:max_depth=8", 512, 1024, {},
                               liquid_box());
}

// Light paths that scatter in the fog, connected to the lens through it.
TEST(MediaRender, PtracerAgreesWithVolpathInFog) {
    expect_agrees_with_volpath("ptracer:max_depth=5", "volpath:max_depth=5", 1024, 1024);
}

// direct is volpath with max_depth 2: the camera ray's first event, in the fog or on a wall.
TEST(MediaRender, DirectIsVolpathsDirectLightInFog) {
    expect_agrees_with_volpath("direct", "volpath:max_depth=2", 512, 512,
                               {{"sigma_t", "1"}, {"albedo", "0.9"}});
}

namespace {
LoadOptions small_fog(const std::string& integrator) {
    LoadOptions lo;
    // max_depth 3 is in rsm's range; the integrators without it take it as unused
    lo.defines = {{"integrator", integrator}, {"res", "4"}, {"spp", "1"}, {"max_depth", "3"}};
    lo.allow_unused = true;
    return lo;
}
} // namespace

// The integrators that do not render media refuse them at the scene's <integrator>, instead of
// rendering the fog as vacuum (Mitsuba 3's path would).
TEST(MediaRender, IntegratorsWithoutMediaRefuseThemAtTheirElement) {
    for (const char* name : {"path", "rsm", "iir"}) {
        SCOPED_TRACE(name);
        try {
            render_file(fog_box(), small_fog(name));
            ADD_FAILURE() << "rendered a medium";
        } catch (const SceneError& e) {
            EXPECT_NE(std::string(e.what()).find("does not render participating media"),
                      std::string::npos)
                << e.what();
            EXPECT_NE(e.loc().file.find("cornell-box.xml"), std::string::npos) << e.what();
            EXPECT_GT(e.loc().line, 0);
        }
    }
    EXPECT_NO_THROW(render_file(fog_box(), small_fog("volpathmis")));
}

// A plugin built before interface 12 cannot see media: the host refuses it such a scene.
TEST(MediaRender, PluginsBeforeInterface12AreRefusedAScenesMedia) {
    PluginRegistry reg;
    reg.load_all({std::string(GILAB_BAD_PLUGIN_DIR) + "/interface_11"});
    ASSERT_NE(reg.find("interface_11"), nullptr);
    Scene s = load_scene(fog_box(), small_fog("interface_11"));
    RenderOptions ro;
    ro.allow_unused = true; // its schema has no max_depth
    try {
        render(s, reg, ro);
        ADD_FAILURE() << "rendered a medium";
    } catch (const SceneError& e) {
        EXPECT_NE(std::string(e.what()).find("built for host interface 11, which knows no "
                                             "participating media"),
                  std::string::npos)
            << e.what();
    }
    // the same plugin renders a scene without one
    Scene vacuum = load_scene(std::string(GILAB_SOURCE_DIR) + "/scenes/cornell-box.xml",
                              small_fog("interface_11"));
    EXPECT_NO_THROW(render(vacuum, reg, ro));
}

// Where no surface has a null lobe, the host answers transmittance with one occlusion ray and
// the medium's own transmittance instead of its loop of closest hits through null boundaries.
// The two must give the same numbers: a box in fog, rendered with and without a null-BSDF
// sphere outside it, which no ray reaches but which makes the host install the general loop.
TEST(MediaRender, OcclusionTransmittanceIsTheGeneralLoopsWithoutNullLobes) {
    auto box = [](const std::string& extra) {
        return R"(<scene version="3.0.0">
            <medium type="homogeneous" id="fog"><rgb name="sigma_t" value="0.8"/>
                <rgb name="albedo" value="0.7"/><phase type="hg"><float name="g" value="0.3"/></phase></medium>
            <sensor type="perspective"><float name="fov" value="60"/>
                <transform name="to_world"><lookat origin="0, 0, 0.8" target="0, 0, 0" up="0, 1, 0"/></transform>
                <film type="hdrfilm"><integer name="width" value="12"/><integer name="height" value="12"/>
                    <rfilter type="box"/></film>
                <sampler type="independent"><integer name="sample_count" value="16"/></sampler>
                <ref id="fog"/></sensor>
            <integrator type="volpath"><integer name="max_depth" value="6"/></integrator>
            <emitter type="point"><point name="position" x="0.3" y="0.5" z="0"/><rgb name="intensity" value="3"/></emitter>
            <shape type="cube"><bsdf type="twosided"><bsdf type="diffuse"/></bsdf></shape>
            <shape type="sphere"><point name="center" x="0.4" y="0.2" z="-0.3"/><float name="radius" value="0.2"/>
                <bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.3, 0.2"/></bsdf></shape>)" +
               extra + "</scene>";
    };
    RenderResult occlusion = render_xml(box(""));
    RenderResult loop =
        render_xml(box(R"(<shape type="sphere"><point name="center" x="5" y="0" z="0"/>
        <float name="radius" value="0.5"/><bsdf type="null"/></shape>)"));
    ASSERT_EQ(occlusion.image.data.size(), loop.image.data.size());
    EXPECT_EQ(occlusion.image.data, loop.image.data);
    double sum = 0.0;
    for (float v : occlusion.image.data)
        sum += v;
    EXPECT_GT(sum, 0.0); // the fog and the walls are lit: the comparison is not of black images
}

// volpath over lanes (interface 13: a batch's medium, phase-function and transmittance queries
// answered together) renders the per-path image to float rounding: the lanes draw the same
// numbers in the same order. Homogeneous fog (the host's streamed transmittance), a glass of
// liquid (dielectric and null boundaries: the general loop), a chromatic medium behind a null
// boundary, a heterogeneous grid, and a camera inside a medium with hide_emitters; unbounded
// paths (Russian roulette, and lanes packed as they end) and bounded ones.
TEST(MediaRender, LanesRenderThePerPathImage) {
    std::string sensor_in_fog = furnace(R"(<bsdf type="null"/>)", "");
    sensor_in_fog.replace(sensor_in_fog.find("<sensor"), 0,
                          R"(<medium type="homogeneous" id="fog"><rgb name="sigma_t" value="0.7"/>
        <rgb name="albedo" value="0.8"/></medium>)");
    sensor_in_fog.replace(sensor_in_fog.find("</sensor>"), 0, R"(<ref id="fog"/>)");
    sensor_in_fog.replace(sensor_in_fog.find(R"(<bsdf type="null"/>)"), 0,
                          R"(<ref name="interior" id="fog"/>)");
    sensor_in_fog.replace(sensor_in_fog.find(R"(origin="0, 0, 4")"), 16, R"(origin="0, 0, 0.3")");
    struct Case {
        const char* name;
        std::string file, xml;
    };
    const Case cases[] = {
        {"fog box", fog_box(), ""},
        {"liquid", liquid_box(), ""},
        {"chromatic furnace", "",
         furnace(R"(<bsdf type="null"/>)", R"(<medium type="homogeneous" name="interior">
            <rgb name="sigma_t" value="1.6, 0.8, 2.4"/><rgb name="albedo" value="0.9"/>
            <phase type="hg"><float name="g" value="0.6"/></phase></medium>)")},
        {"grid", "",
         furnace(R"(<bsdf type="thindielectric"/>)",
                 R"(<medium type="heterogeneous" name="interior">
            <volume type="gridvolume" name="sigma_t"><string name="filename" value=")" +
                     std::string(GILAB_SOURCE_DIR) + R"(/tests/data/density_5x4x4.vol"/>
                <transform name="to_world"><translate value="-0.5, -0.5, -0.5"/><scale value="1.6"/></transform>
            </volume><float name="scale" value="3"/><rgb name="albedo" value="0.95"/>
            <phase type="rayleigh"/></medium>)")},
        {"camera in fog, emitters hidden", "", sensor_in_fog},
    };
    for (const Case& c : cases)
        for (const char* depth : {"max_depth=-1,rr_depth=2", "max_depth=6,rr_depth=3"}) {
            SCOPED_TRACE(std::string(c.name) + ", " + depth);
            Image img[2];
            for (int lanes = 0; lanes < 2; ++lanes) {
                LoadOptions lo;
                lo.defines = {{"res", "24"}, {"spp", "8"}};
                lo.allow_unused = true;
                lo.integrator = std::string("volpath:") + depth +
                                ",lanes=" + (lanes ? "true" : "false") +
                                (c.xml.empty() ? "" : ",hide_emitters=true");
                img[lanes] =
                    (c.xml.empty() ? render_file(c.file, lo) : render_xml(c.xml, lo)).image;
            }
            double worst = 0, sum = 0;
            for (size_t i = 0; i < img[0].data.size(); ++i) {
                worst = std::max(worst, std::abs(double(img[0].data[i]) - img[1].data[i]) /
                                            std::max(1e-3, std::abs(double(img[0].data[i]))));
                sum += img[0].data[i];
            }
            EXPECT_GT(sum, 0.0); // something was rendered
            EXPECT_LE(worst, 1e-4);
        }
}
