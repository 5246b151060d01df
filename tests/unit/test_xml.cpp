// Scene XML: every supported construct, and every class of error with its location.
#include "scene_helpers.hpp"

#include "util/log.hpp"

#include <glm/gtc/matrix_transform.hpp>

using namespace gilab;
using namespace gilab::test;

namespace {
const char* kSensor = R"(<sensor type="perspective"><float name="fov" value="45"/>
  <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film></sensor>)";

const Shape& only_shape(const Scene& s) {
    EXPECT_EQ(s.shapes.size(), 1u);
    return s.shapes.at(0);
}

} // namespace

TEST(Xml, DefaultsSubstituteEverywhereIncludingType) {
    Scene s = load_str(scene3(R"(<default name="kind" value="path"/><default name="d" value="7"/>
        <default name="w" value="12"/>
        <integrator type="$kind"><integer name="max_depth" value="$d"/></integrator>
        <sensor type="perspective"><film type="hdrfilm"><integer name="width" value="$w"/></film></sensor>)"));
    EXPECT_EQ(s.integrator.type, "path");
    ASSERT_EQ(s.integrator.params.size(), 1u);
    EXPECT_EQ(s.integrator.params[0].second.i, 7);
    EXPECT_EQ(s.film.width, 12);
}

TEST(Xml, CommandLineDefineOverridesDefault) {
    LoadOptions lo;
    lo.defines["w"] = "20";
    Scene s = load_str(scene3(R"(<default name="w" value="12"/>
        <sensor type="perspective"><film type="hdrfilm"><integer name="width" value="$w"/></film></sensor>)"),
                       lo);
    EXPECT_EQ(s.film.width, 20);
}

TEST(Xml, MissingParameterValueNamesIt) {
    expect_scene_error(
        scene3(
            R"(<integrator type="path"><integer name="max_depth" value="$depth"/></integrator>)"),
        "'$depth' has no value", 2);
}

TEST(Xml, IncludeIsRelativeToIncludingFileAndMerged) {
    write_temp("inc_dir_marker", "");
    std::string dir = ::testing::TempDir() + "/incl";
    std::filesystem::create_directories(dir + "/sub");
    write_temp(
        "incl/sub/bsdfs.xml",
        scene3(R"(<bsdf type="diffuse" id="grey"><rgb name="reflectance" value="0.25"/></bsdf>
        <include filename="more.xml"/>)"));
    write_temp("incl/sub/more.xml", scene3(R"(<default name="r" value="0.5"/>)"));
    std::string main = write_temp("incl/main.xml", scene3(std::string(kSensor) + R"(
        <include filename="sub/bsdfs.xml"/>
        <shape type="sphere"><float name="radius" value="$r"/><ref id="grey"/></shape>)"));
    Scene s = load_scene(main, {});
    ASSERT_EQ(s.bsdfs.size(), 1u);
    EXPECT_FLOAT_EQ(s.bsdfs[0]->diffuse_reflectance()->value.x, 0.25f);
    EXPECT_FLOAT_EQ(only_shape(s).radius, 0.5f);
}

TEST(Xml, RecursiveIncludeIsAnError) {
    std::string a = write_temp("rec_a.xml", scene3(R"(<include filename="rec_b.xml"/>)"));
    write_temp("rec_b.xml", scene3(R"(<include filename="rec_a.xml"/>)"));
    try {
        load_scene(a, {});
        ADD_FAILURE() << "recursive include accepted";
    } catch (const SceneError& e) {
        EXPECT_NE(std::string(e.what()).find("recursive include"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("rec_b.xml:2"), std::string::npos) << e.what();
    }
}

TEST(Xml, IncludeOfDirectoryAndMissingFile) {
    std::filesystem::create_directories(::testing::TempDir() + "/adir");
    std::string main = write_temp("incdir.xml", scene3(R"(<include filename="adir"/>)"));
    EXPECT_THROW(load_scene(main, {}), SceneError);
    expect_scene_error(scene3(R"(<include filename="does-not-exist.xml"/>)"),
                       "does not exist in any folder searched", 2);
}

TEST(Xml, ForwardReferencesAndNamedRefs) {
    // The emitter is defined after the shape that references it, as in Mitsuba's cbox-rgb.xml.
    Scene s = load_str(scene3(std::string(kSensor) + R"(
        <shape type="rectangle"><ref id="mat"/><ref id="light"/></shape>
        <bsdf type="diffuse" id="mat"><ref name="reflectance" id="tex"/></bsdf>
        <texture type="bitmap" id="tex"><string name="filename" value="checker.png"/></texture>
        <emitter type="area" id="light"><rgb name="radiance" value="2, 3, 4"/></emitter>)"));
    const Shape& sh = only_shape(s);
    ASSERT_GE(sh.bsdf, 0);
    ASSERT_GE(sh.emitter, 0);
    EXPECT_EQ(s.emitters[sh.emitter].radiance, Color(2, 3, 4));
    EXPECT_FALSE(s.bsdfs[sh.bsdf]->diffuse_reflectance()->is_constant());
}

TEST(Xml, RefToMissingIdAndWrongKind) {
    expect_scene_error(scene3(R"(<shape type="sphere"><ref id="nope"/></shape>)"),
                       "names no object", 2);
    expect_scene_error(scene3(R"(<emitter type="point" id="p"/>
        <bsdf type="diffuse" id="b"><ref name="reflectance" id="p"/></bsdf>
        <shape type="sphere"><ref id="b"/></shape>)"),
                       "expected a <texture>", 0);
}

TEST(Xml, DuplicateIdIsAnError) {
    expect_scene_error(scene3(R"(<bsdf type="diffuse" id="a"/>
<bsdf type="diffuse" id="a"/>)"),
                       "used twice", 3);
}

TEST(Xml, ValueTypes) {
    Scene s = load_str(scene3(std::string(kSensor) + R"(
        <emitter type="point"><point name="position" x="1" y="2" z="3"/><rgb name="intensity" value="0.5 0.25 2"/></emitter>
        <emitter type="point"><point name="position" value="4,5,6"/><rgb name="intensity" value="3"/></emitter>
        <emitter type="directional"><vector name="direction" value="0, 0, -2"/><spectrum name="irradiance" value="1.5"/></emitter>)"));
    ASSERT_EQ(s.emitters.size(), 3u);
    EXPECT_EQ(s.emitters[0].position, Vec3(1, 2, 3));
    EXPECT_EQ(s.emitters[0].intensity, Color(0.5f, 0.25f, 2.f));
    EXPECT_EQ(s.emitters[1].position, Vec3(4, 5, 6));
    EXPECT_EQ(s.emitters[1].intensity, Color(3.f));
    EXPECT_EQ(s.emitters[2].direction, Vec3(0, 0, -1));
    EXPECT_EQ(s.emitters[2].irradiance, Color(1.5f));
}

TEST(Xml, SpectrumListsBecomeRgbLikeMitsuba) {
    // Mitsuba's cbox.xml and cbox-rgb.xml describe the same reflectances as a spectrum and as
    // RGB; the conversion must reproduce Mitsuba's RGB values.
    Scene s = load_str(scene3(std::string(kSensor) + R"(
        <shape type="sphere"><bsdf type="diffuse">
          <spectrum name="reflectance" value="400:0.78, 500:0.78, 600:0.78, 700:0.78"/></bsdf></shape>)"));
    Color c = s.bsdfs[0]->diffuse_reflectance()->value;
    EXPECT_NEAR(c.x, 0.936461f, 0.004f);
    EXPECT_NEAR(c.y, 0.740433f, 0.004f);
    EXPECT_NEAR(c.z, 0.705267f, 0.004f);
}

TEST(Xml, BooleanAndIntegerStrictness) {
    expect_scene_error(
        scene3(R"(<integrator type="path"><integer name="max_depth" value="3.5"/></integrator>)"),
        "expected an integer", 2);
    expect_scene_error(
        scene3(R"(<shape type="sphere"><boolean name="flip_normals" value="yes"/></shape>)"),
        "expected true or false", 2);
    expect_scene_error(
        scene3(R"(<shape type="sphere"><float name="radius" value="1e999"/></shape>)"),
        "not finite or overflows", 2);
    expect_scene_error(scene3(R"(<shape type="sphere"><float name="radius" value="nan"/></shape>)"),
                       "not finite", 2);
    expect_scene_error(
        scene3(
            R"(<integrator type="path"><integer name="max_depth" value="99999999999999999999"/></integrator>)"),
        "overflows", 2);
}

TEST(Xml, WrongValueTypeForParameter) {
    expect_scene_error(scene3(std::string(kSensor) + R"(
<shape type="sphere"><string name="radius" value="big"/></shape>)"),
                       "must be a float, got string", 4);
}

TEST(Xml, UnusedParameterIsAnErrorUnlessAllowed) {
    std::string xml = scene3(std::string(kSensor) + R"(
<shape type="sphere"><float name="radius" value="1"/><float name="radiuss" value="2"/></shape>)");
    expect_scene_error(xml, "parameter 'radiuss' is not used by <shape type=\"sphere\">", 4);
    LoadOptions lo;
    lo.allow_unused = true;
    WarningCapture w;
    Scene s = load_str(xml, lo);
    EXPECT_EQ(w.count("radiuss"), 1u);
    EXPECT_FLOAT_EQ(only_shape(s).radius, 1.f);
}

TEST(Xml, UnexpectedAttributeIsAnError) {
    expect_scene_error(scene3(R"(<shape type="sphere" colour="red"/>)"),
                       "unexpected attribute 'colour'", 2);
}

TEST(Xml, MalformedXmlNamesLine) {
    expect_scene_error("<scene version=\"3.0.0\">\n<shape type=\"sphere\">\n</scene>\n",
                       "malformed XML", 0);
    expect_scene_error("<scene>\n</scene>\n", "needs the attribute 'version'", 1);
    expect_scene_error("<notascene version=\"3.0.0\"/>\n", "expected <scene>", 1);
}

TEST(Xml, UnknownTagsAndPlugins) {
    expect_scene_error(scene3(R"(<camera type="perspective"/>)"), "unknown element <camera>", 2);
    expect_scene_error(scene3(R"(<shape type="sphere"><colour name="x" value="1"/></shape>)"),
                       "unknown element <colour>", 2);
    expect_scene_error(scene3(R"(<shape type="teapot"/>)"),
                       "shape type \"teapot\" is not supported", 2);
    expect_scene_error(
        scene3(R"(<emitter type="sunsky"/>)"),
        "emitter type \"sunsky\" is not modelled by gilab (Mitsuba's sun and sky model)", 2);
    expect_scene_error(scene3(R"(<sensor type="radiancemeter"/>)"), "sensor type \"radiancemeter\"",
                       2);
    expect_scene_error(scene3(R"(<shape type="sphere"><bsdf type="velvetine"/></shape>)"),
                       "BSDF type \"velvetine\" is not supported", 2);
}

// A BSDF gilab does not model is an error at its element; --approximate-unsupported renders it
// as diffuse with its diffuse reflectance, one warning per type.
TEST(Xml, UnmodelledBsdfIsAnErrorUnlessApproximated) {
    std::string shapes = std::string(kSensor) + R"(
        <shape type="sphere"><bsdf type="phong"><rgb name="diffuse_reflectance" value="0.3"/>
          <float name="exponent" value="30"/></bsdf></shape>
        <shape type="sphere"><bsdf type="phong"/></shape>)";
    try {
        load_str(scene3(shapes));
        ADD_FAILURE() << "phong loaded without --approximate-unsupported";
    } catch (const SceneError& e) {
        EXPECT_NE(std::string(e.what()).find("is not modelled"), std::string::npos) << e.what();
        EXPECT_GT(e.loc().line, 0);
    }
    WarningCapture w;
    LoadOptions lo;
    lo.approximate_unsupported = true;
    Scene s = load_str(scene3(shapes), lo);
    EXPECT_EQ(w.count("phong"), 1u);
    EXPECT_FLOAT_EQ(s.bsdfs[0]->diffuse_reflectance()->value.x, 0.3f);
    EXPECT_FLOAT_EQ(s.bsdfs[1]->diffuse_reflectance()->value.x, 0.5f);
}

// Mitsuba's names and defaults: roughplastic and conductors are modelled, not stand-ins.
TEST(Xml, MitsubaMaterialsLoadWithTheirDefaults) {
    Scene s = load_str(scene3(std::string(kSensor) + R"(
        <shape type="sphere"><bsdf type="roughplastic"/></shape>
        <shape type="sphere"><bsdf type="conductor"><string name="material" value="Au"/></bsdf></shape>
        <shape type="sphere"><bsdf type="dielectric"><string name="int_ior" value="diamond"/></bsdf></shape>
        <shape type="sphere"><bsdf type="mask"><bsdf type="diffuse"/></bsdf></shape>)"));
    ASSERT_EQ(s.bsdfs.size(), 5u); // the mask's nested diffuse is one of them
    EXPECT_EQ(s.bsdfs[0]->flags(), uint32_t(GL_BSDF_DIFFUSE | GL_BSDF_GLOSSY));
    EXPECT_EQ(s.bsdfs[1]->flags(), uint32_t(GL_BSDF_DELTA));
    EXPECT_EQ(s.bsdfs[2]->flags(), uint32_t(GL_BSDF_DELTA));
    // a mask's transparency is a null lobe: light passes on unchanged
    EXPECT_EQ(s.bsdfs[4]->flags(), uint32_t(GL_BSDF_DIFFUSE | GL_BSDF_DELTA) | GL_BSDF_NULL);
    EXPECT_EQ(s.bsdfs[1]->diffuse_reflectance(), nullptr);
}

TEST(Xml, MomentAndAovWrappersRenderTheirNestedIntegratorWithOneWarning) {
    WarningCapture wc;
    Scene s = load_str(scene3(R"(<integrator type="moment"><integrator type="path">
        <integer name="max_depth" value="4"/></integrator></integrator>)"));
    EXPECT_EQ(s.integrator.type, "path");
    ASSERT_EQ(s.integrator.params.size(), 1u);
    EXPECT_EQ(s.integrator.params[0].first, "max_depth");
    EXPECT_EQ(wc.count("\"moment\"> is not rendered"), 1u);
    Scene a = load_str(scene3(R"(<integrator type="aov"><string name="aovs" value="dd.y:depth"/>
        <integrator type="bdpt" name="image"/><integrator type="path" name="other"/></integrator>)"));
    EXPECT_EQ(a.integrator.type, "bdpt"); // the first nested one
    EXPECT_EQ(wc.count("AOV channels are not written"), 1u);
    expect_scene_error(scene3(R"(<integrator type="aov"><string name="aovs" value="dd.y:depth"/>
        </integrator>)"),
                       "needs a nested integrator", 2);
}

TEST(Xml, IntegratorOverrideFromCommandLine) {
    LoadOptions lo;
    lo.integrator = "path:max_depth=3,hide_emitters=true,clamp=0.5,name=x";
    Scene s = load_str(
        scene3(
            R"(<integrator type="guided_path"><string name="budget_type" value="spp"/></integrator>)"),
        lo);
    EXPECT_EQ(s.integrator.type, "path");
    ASSERT_EQ(s.integrator.params.size(), 4u);
    EXPECT_EQ(s.integrator.params[0].second.kind, ParamValue::Kind::Int);
    EXPECT_EQ(s.integrator.params[1].second.kind, ParamValue::Kind::Bool);
    EXPECT_EQ(s.integrator.params[2].second.kind, ParamValue::Kind::Float);
    EXPECT_EQ(s.integrator.params[3].second.kind, ParamValue::Kind::String);
}

TEST(Xml, Version05UpgradeCamelCaseAndTags) {
    Scene s = load_str(scene3(R"(
        <integrator type="path"><integer name="maxDepth" value="5"/></integrator>
        <sensor type="perspective"><string name="fovAxis" value="y"/><float name="fov" value="30"/>
          <float name="nearClip" value="0.5"/>
          <transform name="toWorld"><lookAt origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/></transform>
          <sampler type="independent"><integer name="sampleCount" value="9"/></sampler>
          <film type="ldrfilm"><integer name="width" value="10"/><integer name="height" value="20"/>
            <float name="gamma" value="2.2"/><boolean name="banner" value="false"/>
            <string name="pixelFormat" value="rgb"/></film></sensor>
        <shape type="sphere"><bsdf type="diffuse"><srgb name="reflectance" value="0.5, 0.5, 0.5"/></bsdf></shape>)",
                              "0.5.0"));
    EXPECT_EQ(s.integrator.params.at(0).first, "max_depth");
    EXPECT_EQ(s.sampler.sample_count, 9);
    EXPECT_EQ(s.film.width, 10);
    EXPECT_FLOAT_EQ(s.camera.near_clip, 0.5f);
    EXPECT_NEAR(s.camera.tan_half_y, std::tan(glm::radians(15.f)), 1e-6f);
    EXPECT_NEAR(s.camera.origin.z, 5.f, 1e-6f);
    EXPECT_NEAR(s.bsdfs[0]->diffuse_reflectance()->value.x, 0.214041f, 1e-5f); // sRGB 0.5 decoded
    EXPECT_EQ(camel_to_snake("shadowMapResolution"), "shadow_map_resolution");
}

// 0.6's Texture2D maps uv to uv * (uscale, vscale) + (uoffset, voffset); the upgrade gives
// Mitsuba 3's to_uv in their place (checked against Mitsuba 0.6 renders of a sphere: relMSE
// 2.6e-4 to 2.8e-4, the noise). In a 3.0 file they mean nothing and are refused.
TEST(Xml, Version06TextureScaleAndOffsetBecomeToUv) {
    const char* body = R"(<default name="vs" value="2"/>
        <shape type="sphere"><bsdf type="diffuse"><texture type="checkerboard" name="reflectance">
          <float name="uscale" value="3"/><float name="vscale" value="$vs"/>
          <float name="voffset" value="0.25"/></texture></bsdf></shape>)";
    Scene s = load_str(scene3(body, "0.6.0"));
    const Texture& t = *s.bsdfs[0]->diffuse_reflectance();
    ASSERT_TRUE(t.transformed);
    glm::vec3 uv = t.to_uv * glm::vec3(0.5f, 0.5f, 1.f);
    EXPECT_FLOAT_EQ(uv.x, 1.5f);
    EXPECT_FLOAT_EQ(uv.y, 1.25f);
    expect_scene_error(scene3(body), "'uscale' is not used", 4);
    // uvscale: both scales, where uscale or vscale does not say otherwise
    Scene both = load_str(scene3(R"(<shape type="sphere"><bsdf type="diffuse">
        <texture type="checkerboard" name="reflectance"><float name="uvscale" value="4"/>
          <float name="vscale" value="2"/></texture></bsdf></shape>)",
                                 "0.6.0"));
    glm::vec3 uv2 = both.bsdfs[0]->diffuse_reflectance()->to_uv * glm::vec3(0.5f, 0.5f, 1.f);
    EXPECT_FLOAT_EQ(uv2.x, 2.f);
    EXPECT_FLOAT_EQ(uv2.y, 1.f);
}

TEST(Xml, SamplersAndFilters) {
    WarningCapture w;
    Scene s = load_str(scene3(
        R"(<sensor type="perspective"><sampler type="ldsampler"><integer name="sample_count" value="16"/>
        <integer name="seed" value="7"/></sampler>
        <film type="hdrfilm"><rfilter type="gaussian"><float name="stddev" value="0.25"/></rfilter>
        <string name="pixel_format" value="luminance"/><string name="component_format" value="float32"/></film></sensor>)"));
    EXPECT_EQ(s.sampler.type, "ldsampler");
    EXPECT_EQ(s.sampler.seed, 7u);
    EXPECT_EQ(s.film.filter.kind, FilterDesc::Kind::Gaussian);
    EXPECT_FLOAT_EQ(s.film.filter.radius, 1.f);
    EXPECT_EQ(s.film.pixel_format, "luminance");
    expect_scene_error(
        scene3(
            R"(<sensor type="perspective"><film type="hdrfilm"><rfilter type="mitchell"/></film></sensor>)"),
        "rfilter type \"mitchell\"", 2);
    expect_scene_error(scene3(R"(<sensor type="perspective"><sampler type="magic"/></sensor>)"),
                       "sampler type \"magic\"", 2);
    expect_scene_error(
        scene3(
            R"(<sensor type="perspective"><film type="hdrfilm"><integer name="width" value="0"/></film></sensor>)"),
        "width and height", 2);
}

TEST(Xml, EmittersOfEveryKind) {
    Scene s = load_str(scene3(std::string(kSensor) + R"(
        <emitter type="spot"><rgb name="intensity" value="10"/><float name="cutoff_angle" value="30"/>
          <transform name="to_world"><lookat origin="0, 5, 0" target="0, 0, 0" up="0, 0, 1"/></transform></emitter>
        <emitter type="constant"><rgb name="radiance" value="0.1"/></emitter>
        <shape type="disk"><emitter type="area"><rgb name="radiance" value="4"/></emitter></shape>)"));
    ASSERT_EQ(s.emitters.size(), 3u);
    EXPECT_EQ(s.emitters[0].kind, Emitter::Kind::Spot);
    EXPECT_NEAR(s.emitters[0].direction.y, -1.f, 1e-6f);
    EXPECT_NEAR(s.emitters[0].beam_width, glm::radians(22.5f), 1e-6f);
    EXPECT_EQ(s.emitters[1].kind, Emitter::Kind::Constant);
    EXPECT_EQ(s.emitters[2].kind, Emitter::Kind::Area);
    EXPECT_NEAR(s.shapes[0].area, kPi, 1e-3);
    expect_scene_error(scene3(R"(<shape type="sphere"><emitter type="point"/></shape>)"),
                       "must be type=\"area\"", 2);
    expect_scene_error(scene3(R"(<emitter type="area"/>)"), "must be nested", 2);
}

TEST(Xml, ModelOnlyWhatTheSceneUses) {
    // An unreferenced texture naming a missing file and an unreferenced mesh are never read.
    Scene s = load_str(scene3(std::string(kSensor) + R"(
        <texture type="bitmap" id="unused"><string name="filename" value="missing.png"/></texture>
        <bsdf type="diffuse" id="unused_bsdf"><ref name="reflectance" id="unused"/></bsdf>
        <shape type="sphere"/>)"));
    EXPECT_TRUE(s.bsdfs.empty());
    EXPECT_EQ(s.shapes.size(), 1u);
}

TEST(Xml, MissingAndCorruptFilesAreNamed) {
    expect_scene_error(
        scene3(R"(<shape type="obj"><string name="filename" value="nope.obj"/></shape>)"),
        "nope.obj", 2);
    expect_scene_error(
        scene3(
            R"(<shape type="sphere"><bsdf type="diffuse"><texture type="bitmap" name="reflectance">
        <string name="filename" value="nope.png"/></texture></bsdf></shape>)"),
        "nope.png", 0);
    write_temp("corrupt.png", "this is not a png");
    std::string xml = scene3(
        R"(<shape type="sphere"><bsdf type="diffuse"><texture type="bitmap" name="reflectance">
        <string name="filename" value=")" +
        ::testing::TempDir() + R"(/corrupt.png"/></texture></bsdf></shape>)");
    expect_scene_error(xml, "cannot read texture", 0);
}
