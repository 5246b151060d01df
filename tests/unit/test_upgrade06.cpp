// Mitsuba 0.x scenes as Mitsuba 0.6 wrote them: names upgraded by Mitsuba 3's rule, 0.6's own
// parameters and defaults where they differ from 3's, and meshes' normals as Mitsuba makes them.
#include "scene_helpers.hpp"

#include "load/mesh_io.hpp"
#include "load/xml.hpp"
#include "model/bsdf/bsdf_node.hpp"

#include <cmath>

using namespace gilab;
using namespace gilab::test;

namespace {
// Every camelCase parameter name that Mitsuba 0.6's plugins read (from its source: props.get*,
// lookupIOR and the addChild names), with the name Mitsuba 3's upgrade gives it.
const std::pair<const char*, const char*> kNames06[] = {
    {"B", "B"},
    {"C", "C"},
    {"alphaU", "alpha_u"},
    {"alphaV", "alpha_v"},
    {"angleThreshold", "angle_threshold"},
    {"apertureRadius", "aperture_radius"},
    {"attachLog", "attach_log"},
    {"autoCancelGathering", "auto_cancel_gathering"},
    {"avgAngleChangeMedium", "avg_angle_change_medium"},
    {"avgAngleChangeSurface", "avg_angle_change_surface"},
    {"beamWidth", "beam_width"},
    {"bidirectionalMutation", "bidirectional_mutation"},
    {"blockSize", "block_size"},
    {"bruteForce", "brute_force"},
    {"bsdfSamples", "bsdf_samples"},
    {"causticLookupRadius", "caustic_lookup_radius"},
    {"causticLookupSize", "caustic_lookup_size"},
    {"causticPerturbation", "caustic_perturbation"},
    {"causticPhotons", "caustic_photons"},
    {"chainLength", "chain_length"},
    {"channelNames", "channel_names"},
    {"clampNeighbor", "clamp_neighbor"},
    {"clampScreen", "clamp_screen"},
    {"componentFormat", "component_format"},
    {"cropHeight", "crop_height"},
    {"cropOffsetX", "crop_offset_x"},
    {"cropOffsetY", "crop_offset_y"},
    {"cropWidth", "crop_width"},
    {"cutoffAngle", "cutoff_angle"},
    {"densityMultiplier", "density_multiplier"},
    {"derivativesOnly", "derivatives_only"},
    {"diffuseReflectance", "diffuse_reflectance"},
    {"diffuseTransmittance", "diffuse_transmittance"},
    {"directSamples", "direct_samples"},
    {"edgeColor", "edge_color"},
    {"emitterSamples", "emitter_samples"},
    {"extEta", "ext_eta"},
    {"extIOR", "ext_ior"},
    {"faceNormals", "face_normals"},
    {"farClip", "far_clip"},
    {"fastSingleScatter", "fast_single_scatter"},
    {"fileFormat", "file_format"},
    {"filterType", "filter_type"},
    {"firstStage", "first_stage"},
    {"firstStageSizeReduction", "first_stage_size_reduction"},
    {"flipNormals", "flip_normals"},
    {"flipTexCoords", "flip_tex_coords"},
    {"focalLength", "focal_length"},
    {"focusDistance", "focus_distance"},
    {"fovAxis", "fov_axis"},
    {"fssSamples", "fss_samples"},
    {"gatherLocally", "gather_locally"},
    {"globalLookupRadius", "global_lookup_radius"},
    {"globalLookupSize", "global_lookup_size"},
    {"globalPhotons", "global_photons"},
    {"glossySamples", "glossy_samples"},
    {"glossyThreshold", "glossy_threshold"},
    {"hideEmitters", "hide_emitters"},
    {"highQualityEdges", "high_quality_edges"},
    {"indirectOnly", "indirect_only"},
    {"initialRadius", "initial_radius"},
    {"intIOR", "int_ior"},
    {"intensityScale", "intensity_scale"},
    {"interiorColor", "interior_color"},
    {"irrIndirect", "irr_indirect"},
    {"irrSamples", "irr_samples"},
    {"kdClip", "kd_clip"},
    {"kdEmptySpaceBonus", "kd_empty_space_bonus"},
    {"kdExactPrimitiveThreshold", "kd_exact_primitive_threshold"},
    {"kdIntersectionCost", "kd_intersection_cost"},
    {"kdMaxBadRefines", "kd_max_bad_refines"},
    {"kdMaxDepth", "kd_max_depth"},
    {"kdMultiplier", "kd_multiplier"},
    {"kdParallelBuild", "kd_parallel_build"},
    {"kdRetract", "kd_retract"},
    {"kdStopPrims", "kd_stop_prims"},
    {"kdTraversalCost", "kd_traversal_cost"},
    {"kelemenStyleWeights", "kelemen_style_weights"},
    {"ksMultiplier", "ks_multiplier"},
    {"lensPerturbation", "lens_perturbation"},
    {"lightImage", "light_image"},
    {"lineWidth", "line_width"},
    {"loadMaterials", "load_materials"},
    {"lookupSize", "lookup_size"},
    {"luminanceSamples", "luminance_samples"},
    {"manifoldPerturbation", "manifold_perturbation"},
    {"maxAnisotropy", "max_anisotropy"},
    {"maxChains", "max_chains"},
    {"maxDepth", "max_depth"},
    {"maxError", "max_error"},
    {"maxPasses", "max_passes"},
    {"maxSampleFactor", "max_sample_factor"},
    {"maxSmoothAngle", "max_smooth_angle"},
    {"maxSpaceSteps", "max_space_steps"},
    {"maxSpecularDepth", "max_specular_depth"},
    {"maxTimeSteps", "max_time_steps"},
    {"mediumSamplingWeight", "medium_sampling_weight"},
    {"memoryLimit", "memory_limit"},
    {"multiChainPerturbation", "multi_chain_perturbation"},
    {"mutationSizeHigh", "mutation_size_high"},
    {"mutationSizeLow", "mutation_size_low"},
    {"nearClip", "near_clip"},
    {"numChains", "num_chains"},
    {"pLarge", "p_large"},
    {"pValue", "p_value"},
    {"photonCount", "photon_count"},
    {"pixelFormat", "pixel_format"},
    {"probFactor", "prob_factor"},
    {"qualityAdjustment", "quality_adjustment"},
    {"rayLength", "ray_length"},
    {"repeatU", "repeat_u"},
    {"repeatV", "repeat_v"},
    {"rrDepth", "rr_depth"},
    {"sampleCount", "sample_count"},
    {"sampleDirect", "sample_direct"},
    {"sampleMultiplier", "sample_multiplier"},
    {"sampleVisible", "sample_visible"},
    {"samplingDensity", "sampling_density"},
    {"samplingWeight", "sampling_weight"},
    {"sendData", "send_data"},
    {"shadingNormals", "shading_normals"},
    {"shadingSamples", "shading_samples"},
    {"shadowMapResolution", "shadow_map_resolution"},
    {"shapeIndex", "shape_index"},
    {"showWeighted", "show_weighted"},
    {"shutterClose", "shutter_close"},
    {"shutterOpen", "shutter_open"},
    {"sigmaA", "sigma_a"},
    {"sigmaS", "sigma_s"},
    {"sigmaT", "sigma_t"},
    {"singleScatterDepth", "single_scatter_depth"},
    {"singleScatterShadowRays", "single_scatter_shadow_rays"},
    {"singleScatterTransmittance", "single_scatter_transmittance"},
    {"sizeMultiplier", "size_multiplier"},
    {"skyScale", "sky_scale"},
    {"specularReflectance", "specular_reflectance"},
    {"specularTransmittance", "specular_transmittance"},
    {"stepSize", "step_size"},
    {"stepSizeMultiplier", "step_size_multiplier"},
    {"stepWidth", "step_width"},
    {"strictNormals", "strict_normals"},
    {"subSteps", "sub_steps"},
    {"sunDirection", "sun_direction"},
    {"sunRadiusScale", "sun_radius_scale"},
    {"sunScale", "sun_scale"},
    {"toWorld", "to_world"},
    {"tonemapMethod", "tonemap_method"},
    {"twoStage", "two_stage"},
    {"useFastApprox", "use_fast_approx"},
    {"volumeLookupSize", "volume_lookup_size"},
    {"volumePhotons", "volume_photons"},
    {"voxelWidth", "voxel_width"},
    {"workUnits", "work_units"},
    {"wrapMode", "wrap_mode"},
    {"wrapModeU", "wrap_mode_u"},
    {"wrapModeV", "wrap_mode_v"}};

std::string cube_obj() { // a unit cube without normals: 8 positions, 12 triangles
    return "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
           "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 4 8 7\nf 4 7 3\n"
           "f 1 5 8\nf 1 8 4\nf 2 3 7\nf 2 7 6\n";
}

const Mesh& mesh_of(const Scene& s) { return s.shapes.at(0).mesh; }

// The rough conductor's reflection at one pair of directions, enough to tell indices apart.
Color reflect(const Scene& s) {
    ShadingPoint sp;
    Vec3 wo = glm::normalize(Vec3(0.3f, 0.1f, 1.f)), wi = glm::normalize(Vec3(-0.2f, 0.f, 1.f));
    return s.bsdfs.at(0)->eval(sp, wo, wi);
}
} // namespace

TEST(Upgrade06, EveryParameterNameFollowsMitsuba3sRule) {
    ASSERT_GE(std::size(kNames06), 150u);
    for (const auto& [old_name, new_name] : kNames06)
        EXPECT_EQ(camel_to_snake(old_name), new_name) << old_name;
    // and names that are already snake_case, or start with a capital, stay as written
    for (const char* same : {"diffuse_red", "texture_u", "color0", "p0", "Kd", "uvscale"})
        EXPECT_EQ(camel_to_snake(same), same);
}

TEST(Upgrade06, IndicesOfRefractionAreReadUnderTheirUpgradedNames) {
    Scene s = load_str(scene3(R"(<shape type="sphere"><bsdf type="roughdielectric">
        <float name="intIOR" value="1.7"/><float name="extIOR" value="1.2"/>
        <float name="alpha" value="0.2"/></bsdf></shape>)",
                              "0.6.0"));
    Scene t = load_str(scene3(R"(<shape type="sphere"><bsdf type="roughdielectric">
        <float name="int_ior" value="1.7"/><float name="ext_ior" value="1.2"/>
        <float name="alpha" value="0.2"/></bsdf></shape>)"));
    ShadingPoint sp;
    Vec3 wo = glm::normalize(Vec3(0.3f, 0.1f, 1.f)), wi = glm::normalize(Vec3(-0.2f, 0.f, -1.f));
    Color a = s.bsdfs[0]->eval(sp, wo, wi), b = t.bsdfs[0]->eval(sp, wo, wi);
    EXPECT_GT(a.x, 0.f);
    EXPECT_EQ(a, b);
}

TEST(Upgrade06, DiffuseReflectanceOfADiffuseIsItsReflectance) { // as Mitsuba 3 upgrades it
    Scene s = load_str(scene3(R"(<shape type="sphere"><bsdf type="diffuse">
        <rgb name="diffuseReflectance" value="0.1, 0.2, 0.3"/></bsdf></shape>)",
                              "0.6.0"));
    EXPECT_FLOAT_EQ(s.bsdfs[0]->diffuse_reflectance()->value.y, 0.2f);
    expect_scene_error(scene3(R"(<shape type="sphere"><bsdf type="diffuse">
        <rgb name="diffuse_reflectance" value="0.1, 0.2, 0.3"/></bsdf></shape>)"),
                       "'diffuse_reflectance' is not used", 3);
}

// A bitmap without uscale and the like, nested or declared with an id, loads as it is (the
// upgrade once emptied its children and then failed at "<command line>").
TEST(Upgrade06, BitmapsWithoutScalesLoad) {
    std::string png = data_dir() + "/checker.png";
    Scene s = load_str(
        scene3(R"(<texture type="bitmap" id="tiles"><string name="filename" value=")" + png +
                   R"("/></texture>
        <shape type="sphere"><bsdf type="diffuse"><texture type="bitmap" name="reflectance">
          <string name="filename" value=")" +
                   png + R"("/><string name="wrapMode" value="clamp"/></texture></bsdf></shape>
        <shape type="sphere"><bsdf type="diffuse"><ref name="reflectance" id="tiles"/></bsdf></shape>)",
               "0.6.0"));
    ASSERT_EQ(s.bsdfs.size(), 2u);
    EXPECT_EQ(s.bsdfs[0]->diffuse_reflectance()->kind, Texture::Kind::Bitmap);
    EXPECT_EQ(s.bsdfs[0]->diffuse_reflectance()->wrap_u, Texture::Wrap::Clamp);
    EXPECT_FALSE(s.bsdfs[1]->diffuse_reflectance()->transformed);
    // a mistake inside such a bitmap is located at its own line
    expect_scene_error(scene3(R"(<shape type="sphere"><bsdf type="diffuse">
        <texture type="bitmap" name="reflectance">
          <string name="filename" value=")" +
                                  png + R"("/>
          <string name="wrapMode" value="sideways"/></texture></bsdf></shape>)",
                              "0.6.0"),
                       "wrap_mode must be", 5);
}

// A 0.6 bitmap's own parameters (its source: src/textures/bitmap.cpp), on a 4 x 2 RGBA image
// whose texel (x, y) is (40 + 50 x, 200 - 40 x, 100 + 100 y, 255 - 60 x) / 255.
namespace {
const Texture& bitmap06(const std::string& params, const char* version = "0.6.0") {
    static std::vector<Scene> keep; // the textures live as long as the test
    keep.push_back(load_str(scene3(
        R"(<shape type="sphere"><bsdf type="diffuse"><texture type="bitmap" name="reflectance">
           <string name="filename" value=")" +
            data_dir() + R"(/rgba_ramp.png"/>)" + params + "</texture></bsdf></shape>",
        version)));
    return *keep.back().bsdfs[0]->diffuse_reflectance();
}
// A bitmap of checker.png with one more parameter, refused with `what` at `line`.
void expect_bitmap_error(const std::string& param, const char* version, const std::string& what,
                         int line) {
    expect_scene_error(scene3(R"(<shape type="sphere"><bsdf type="diffuse">
        <texture type="bitmap" name="reflectance"><string name="filename" value=")" +
                                  data_dir() + R"(/checker.png"/>
          )" + param + "</texture></bsdf></shape>",
                              version),
                       what, line);
}
Vec2 texel_centre(int x, int y) { return {(x + 0.5f) / 4.f, (y + 0.5f) / 2.f}; }
float srgb(float v8) { // 0.6's and gilab's sRGB decoding of an 8-bit value
    float v = v8 / 255.f;
    return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}
} // namespace

TEST(Upgrade06, BitmapGammaAndChannelAreRead) {
    const Texture& file = bitmap06("");
    EXPECT_NEAR(file.eval_uv(texel_centre(1, 0)).x, srgb(90), 1e-5f); // the PNG's sRGB
    const Texture& linear = bitmap06(R"(<float name="gamma" value="1"/>)");
    EXPECT_NEAR(linear.eval_uv(texel_centre(1, 0)).x, 90 / 255.f, 1e-5f);
    const Texture& power = bitmap06(R"(<float name="gamma" value="2.2"/>)");
    EXPECT_NEAR(power.eval_uv(texel_centre(2, 1)).z, std::pow(200 / 255.f, 2.2f), 1e-5f);
    const Texture& green = bitmap06(R"(<string name="channel" value="g"/>)");
    EXPECT_NEAR(green.eval_uv(texel_centre(3, 0)).x, srgb(80), 1e-5f);
    EXPECT_EQ(green.eval_uv(texel_centre(3, 0)).x, green.eval_uv(texel_centre(3, 0)).z);
    // y is a colour image's green (0.6 finds channels by name, in either case)
    const Texture& y = bitmap06(R"(<string name="channel" value="Y"/>)");
    EXPECT_EQ(y.eval_uv(texel_centre(3, 0)), green.eval_uv(texel_centre(3, 0)));
    const Texture& alpha = bitmap06(R"(<string name="channel" value="a"/>)");
    EXPECT_NEAR(alpha.eval_uv(texel_centre(2, 0)).y, 135 / 255.f, 1e-5f); // alpha is linear
    expect_bitmap_error(R"(<string name="channel" value="a"/>)", "0.6.0", "has no channel a",
                        3); // the file lacks it
    expect_bitmap_error(R"(<float name="gamma" value="-3"/>)", "0.6.0", "gamma must be", 4);
    // gamma is 0.6's alone: Mitsuba 3 refuses it, and so does gilab in a 3.x file
    expect_bitmap_error(R"(<float name="gamma" value="1"/>)", "3.0.0", "'gamma' is not used", 4);
}

TEST(Upgrade06, BitmapWrapModesPerAxisWithZeroAndOne) {
    const Texture& t = bitmap06(R"(<string name="filterType" value="nearest"/>
        <string name="wrapModeU" value="zero"/><string name="wrapModeV" value="one"/>
        <float name="gamma" value="1"/>)");
    EXPECT_TRUE(t.nearest);
    EXPECT_EQ(t.wrap_u, Texture::Wrap::Zero);
    EXPECT_EQ(t.wrap_v, Texture::Wrap::One);
    EXPECT_NEAR(t.eval_uv({0.9f, 0.2f}).y, 80 / 255.f, 1e-5f); // inside: the texel
    EXPECT_EQ(t.eval_uv({1.1f, 0.2f}), Color(0.f));            // u outside: zero
    EXPECT_EQ(t.eval_uv({0.6f, -0.3f}), Color(1.f));           // v outside: one
    // 0.6's other names for them
    EXPECT_EQ(bitmap06(R"(<string name="wrapMode" value="black"/>)").wrap_u, Texture::Wrap::Zero);
    EXPECT_EQ(bitmap06(R"(<string name="wrapMode" value="white"/>)").wrap_v, Texture::Wrap::One);
    // wrapMode sets both axes, and each axis's own name overrides it
    const Texture& m = bitmap06(R"(<string name="wrapMode" value="mirror"/>
        <string name="wrapModeV" value="clamp"/>)");
    EXPECT_EQ(m.wrap_u, Texture::Wrap::Mirror);
    EXPECT_EQ(m.wrap_v, Texture::Wrap::Clamp);
    EXPECT_EQ(m.eval_uv(texel_centre(1, 0) + Vec2(1.f, 0.f)), m.eval_uv(texel_centre(2, 0)));
    EXPECT_EQ(m.eval_uv(texel_centre(1, 1) + Vec2(0.f, 3.f)), m.eval_uv(texel_centre(1, 1)));
}

// EWA (0.6's default) and trilinear prefilter the texture over the pixel's footprint; gilab's
// pixel samples integrate the footprint instead, from bilinear lookups (README, Differences).
TEST(Upgrade06, BitmapFiltersOf06) {
    EXPECT_FALSE(bitmap06("").nearest);
    EXPECT_FALSE(bitmap06(R"(<string name="filterType" value="trilinear"/>)").nearest);
    EXPECT_FALSE(bitmap06(R"(<string name="filterType" value="ewa"/>
        <float name="maxAnisotropy" value="8"/><boolean name="cache" value="false"/>)")
                     .nearest);
    // 0.6 also takes bilinear (its message leaves it out), in either case
    EXPECT_FALSE(bitmap06(R"(<string name="filterType" value="Bilinear"/>)").nearest);
    EXPECT_TRUE(bitmap06(R"(<string name="filterType" value="NEAREST"/>)").nearest);
    expect_bitmap_error(R"(<string name="filterType" value="cubic"/>)", "0.6.0",
                        "filterType must be ewa, trilinear, bilinear or nearest", 4);
    expect_bitmap_error(R"(<float name="maxAnisotropy" value="0"/>)", "0.6.0",
                        "maxAnisotropy must be positive", 4);
}

// 0.6 reads a colour roughness or blend weight as the mean of its channels (roughconductor.cpp,
// blendbsdf.cpp: average()), Mitsuba 3 as its luminance.
TEST(Upgrade06, ColourRoughnessAndWeightsAreTheirChannelMean) {
    const char* colour = R"(<texture type="checkerboard" name="%s">
        <rgb name="color0" value="0.05, 0.3, 0.6"/><rgb name="color1" value="0.05, 0.3, 0.6"/>
        </texture>)";
    auto with = [&](const char* name) {
        char buf[512];
        std::snprintf(buf, sizeof buf, colour, name);
        return std::string(buf);
    };
    const float mean = (0.05f + 0.3f + 0.6f) / 3.f;
    const float lum = luminance(Color(0.05f, 0.3f, 0.6f));
    auto rough = [&](const std::string& alpha, const char* version) {
        return reflect(load_str(scene3(R"(<shape type="sphere"><bsdf type="roughconductor">)" +
                                           alpha + "</bsdf></shape>",
                                       version)));
    };
    auto number = [](float a) {
        return "<float name=\"alpha\" value=\"" + std::to_string(a) + "\"/>";
    };
    Color legacy = rough(with("alpha"), "0.6.0"), modern = rough(with("alpha"), "3.0.0");
    EXPECT_NEAR(legacy.x, rough(number(mean), "0.6.0").x, 1e-4f * legacy.x);
    EXPECT_NEAR(modern.x, rough(number(lum), "3.0.0").x, 1e-4f * modern.x);
    EXPECT_GT(std::abs(legacy.x - modern.x), 0.05f * modern.x); // the two readings differ
    auto blend = [&](const std::string& weight, const char* version) {
        return reflect(load_str(scene3(R"(<shape type="sphere"><bsdf type="blendbsdf">)" + weight +
                                           R"(<bsdf type="diffuse"/>
            <bsdf type="diffuse"><rgb name="reflectance" value="0.9"/></bsdf></bsdf></shape>)",
                                       version)));
    };
    auto w = [](float v) { return "<float name=\"weight\" value=\"" + std::to_string(v) + "\"/>"; };
    EXPECT_NEAR(blend(with("weight"), "0.6.0").x, blend(w(mean), "0.6.0").x, 1e-5f);
    EXPECT_NEAR(blend(with("weight"), "3.0.0").x, blend(w(lum), "3.0.0").x, 1e-5f);
    // 0.6's rough plastic takes a texture as its roughness; gilab says it does not model one
    expect_scene_error(scene3(R"(<shape type="sphere"><bsdf type="roughplastic">
        )" + with("alpha") + "</bsdf></shape>",
                              "0.6.0"),
                       "a rough plastic whose roughness varies is not modelled yet", 3);
}

// 0.6's scale texture (a colour or number times a nested texture or a value) and vertexcolors.
TEST(Upgrade06, ScaleAndVertexColourTextures) {
    auto diffuse = [](const std::string& tex, const char* version = "0.6.0") {
        return load_str(scene3(
            R"(<shape type="sphere"><bsdf type="diffuse">)" + tex + "</bsdf></shape>", version));
    };
    Scene a = diffuse(R"(<texture type="scale" name="reflectance">
        <rgb name="scale" value="0.5, 1, 2"/><texture type="checkerboard">
        <rgb name="color0" value="0.4"/><rgb name="color1" value="0.1"/></texture></texture>)");
    const Texture& t = *a.bsdfs[0]->diffuse_reflectance();
    Color c0 = t.eval_uv({0.25f, 0.25f}), c1 = t.eval_uv({0.75f, 0.25f});
    EXPECT_NEAR(c0.x, 0.2f, 1e-6f); // 0.4 x 0.5
    EXPECT_NEAR(c0.z, 0.8f, 1e-6f);
    EXPECT_NEAR(c1.y, 0.1f, 1e-6f);
    Scene b = diffuse(R"(<texture type="scale" name="reflectance"><float name="scale" value="0.5"/>
        <rgb name="value" value="0.2, 0.4, 0.6"/></texture>)");
    EXPECT_NEAR(b.bsdfs[0]->diffuse_reflectance()->eval_uv({0.f, 0.f}).z, 0.3f, 1e-6f);
    expect_scene_error(scene3(R"(<shape type="sphere"><bsdf type="diffuse">
        <texture type="scale" name="reflectance"><float name="scale" value="2"/></texture>
        </bsdf></shape>)",
                              "0.6.0"),
                       "needs one nested texture or a value", 3);
    Scene v = diffuse(R"(<texture type="vertexcolors" name="reflectance"/>)");
    EXPECT_EQ(v.bsdfs[0]->diffuse_reflectance()->kind, Texture::Kind::MeshAttribute);
    EXPECT_EQ(v.bsdfs[0]->diffuse_reflectance()->attribute, "vertex_color");
    // both are 0.6's alone
    expect_scene_error(scene3(R"(<shape type="sphere"><bsdf type="diffuse">
        <texture type="vertexcolors" name="reflectance"/></bsdf></shape>)"),
                       "texture type \"vertexcolors\" is not supported", 3);
}

// 0.6 scales a reflectance above 1 down to a maximum of 0.99 (BSDF::ensureEnergyConservation)
// unless told not to; Mitsuba 3 keeps it.
TEST(Upgrade06, ReflectancesAboveOneAreScaledAs06Does) {
    auto reflectance = [](const std::string& params, const char* version) {
        Scene s = load_str(scene3(R"(<shape type="sphere"><bsdf type="diffuse">
            <rgb name="reflectance" value="0.6, 1.8, 0.9"/>)" +
                                      params + "</bsdf></shape>",
                                  version));
        return s.bsdfs[0]->diffuse_reflectance()->eval_uv({0.f, 0.f});
    };
    Color legacy = reflectance("", "0.6.0");
    EXPECT_NEAR(legacy.y, 0.99f, 1e-6f);
    EXPECT_NEAR(legacy.x, 0.6f * 0.99f / 1.8f, 1e-6f);
    EXPECT_NEAR(
        reflectance(R"(<boolean name="ensureEnergyConservation" value="false"/>)", "0.6.0").y, 1.8f,
        1e-6f);
    EXPECT_NEAR(reflectance("", "3.0.0").y, 1.8f, 1e-6f);
    // textures too, by their largest texel: a plastic's diffuse reflectance
    auto plastic = [](const char* c0, const char* c1, const char* version) {
        std::string name = version[0] == '0' ? "diffuseReflectance" : "diffuse_reflectance";
        return reflect(load_str(scene3(R"(<shape type="sphere"><bsdf type="plastic">
            <texture type="checkerboard" name=")" +
                                           name + R"("><rgb name="color0" value=")" + c0 +
                                           R"("/><rgb name="color1" value=")" + c1 +
                                           R"("/></texture></bsdf></shape>)",
                                       version)));
    };
    Color scaled06 = plastic("2", "0.5", "0.6.0"), written = plastic("0.99", "0.2475", "0.6.0");
    EXPECT_NEAR(scaled06.x, written.x, 1e-6f);
    EXPECT_GT(plastic("2", "0.5", "3.0.0").x, 1.5f * written.x);
}

// An RGBA image's colours are read as stored, as both Mitsubas read them; OIIO would have
// multiplied them by the alpha (texels with alpha 195/255 were 24 % darker).
TEST(Textures, RgbaColoursAreReadAsStoredNotMultipliedByAlpha) {
    const Texture& t = bitmap06(R"(<boolean name="raw" value="true"/>
        <string name="filter_type" value="nearest"/>)",
                                "3.0.0");
    for (int x = 0; x < 4; ++x)
        for (int y = 0; y < 2; ++y) {
            Color c = t.eval_uv(texel_centre(x, y));
            EXPECT_NEAR(c.x, (40 + 50 * x) / 255.f, 1e-6f);
            EXPECT_NEAR(c.y, (200 - 40 * x) / 255.f, 1e-6f);
            EXPECT_NEAR(c.z, (100 + 100 * y) / 255.f, 1e-6f);
        }
}

// 0.6's conductors: copper by default, and eta and k relative to extEta (air by default).
TEST(Upgrade06, ConductorsTakeExtEtaAndCopperAsIn06) {
    auto rough = [](const std::string& params, const char* version) {
        return load_str(scene3(R"(<shape type="sphere"><bsdf type="roughconductor">
            <float name="alpha" value="0.3"/>)" +
                                   params + "</bsdf></shape>",
                               version));
    };
    Color with_ext = reflect(rough(R"(<rgb name="eta" value="0.2, 0.9, 1.1"/>
        <rgb name="k" value="3.9, 2.5, 2.1"/><float name="extEta" value="1.5"/>)",
                                   "0.6.0"));
    Color divided = reflect(rough(R"(<rgb name="eta" value="0.1333333, 0.6, 0.7333333"/>
        <rgb name="k" value="2.6, 1.6666667, 1.4"/>)",
                                  "3.0.0"));
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(with_ext[c], divided[c], 1e-5f * divided[c]);
    Color in_air = reflect(rough(R"(<rgb name="eta" value="0.2, 0.9, 1.1"/>
        <rgb name="k" value="3.9, 2.5, 2.1"/>)",
                                 "0.6.0"));
    EXPECT_GT(std::abs(in_air.x - with_ext.x), 0.01f * in_air.x);
    EXPECT_EQ(reflect(rough("", "0.6.0")),
              reflect(rough(R"(<string name="material" value="Cu"/>)", "0.6.0")));
    Color copper = reflect(rough("", "0.6.0")), mirror = reflect(rough("", "3.0.0"));
    EXPECT_GT(copper.x, 1.5f * copper.z); // reddish, where Mitsuba 3's default is white
    EXPECT_NEAR(mirror.x, mirror.z, 1e-6f);
    // Mitsuba 3 has no ext_eta
    expect_scene_error(scene3(R"(<shape type="sphere"><bsdf type="conductor">
        <float name="ext_eta" value="1.5"/></bsdf></shape>)"),
                       "'ext_eta' is not used", 3);
}

// Mitsuba 0.6 and 3 give a mesh without normals smooth vertex normals unless face_normals.
TEST(MeshNormals, AMeshWithoutNormalsIsSmoothUnlessFaceNormals) {
    std::string obj = write_temp("cube_no_normals.obj", cube_obj());
    auto cube = [&](const std::string& extra, const char* version) {
        return load_str(scene3(R"(<shape type="obj"><string name="filename" value=")" + obj +
                                   "\"/>" + extra + "</shape>",
                               version));
    };
    Scene smooth = cube("", "3.0.0");
    ASSERT_EQ(mesh_of(smooth).n.size(), 8u);
    for (size_t i = 0; i < 8; ++i) { // each corner's normal points away from the centre
        Vec3 out = glm::normalize(mesh_of(smooth).p[i] - Vec3(0.5f));
        EXPECT_NEAR(glm::dot(mesh_of(smooth).n[i], out), 1.f, 1e-5f) << i;
    }
    EXPECT_TRUE(mesh_of(cube(R"(<boolean name="face_normals" value="true"/>)", "3.0.0")).n.empty());

    // 0.6's maxSmoothAngle: the cube's edges turn by 90 degrees
    Scene split = cube(R"(<float name="maxSmoothAngle" value="30"/>)", "0.6.0");
    const Mesh& m = mesh_of(split);
    ASSERT_EQ(m.p.size(), 24u); // each corner once per face
    for (const glm::uvec3& t : m.tris) {
        Vec3 face = glm::normalize(glm::cross(m.p[t.y] - m.p[t.x], m.p[t.z] - m.p[t.x]));
        for (int k = 0; k < 3; ++k)
            EXPECT_NEAR(glm::dot(m.n[t[k]], face), 1.f, 1e-5f);
    }
    Scene joined = cube(R"(<float name="maxSmoothAngle" value="100"/>)", "0.6.0");
    EXPECT_EQ(mesh_of(joined).p.size(), 8u);
    for (size_t i = 0; i < 8; ++i)
        EXPECT_NEAR(
            glm::dot(mesh_of(joined).n[i], glm::normalize(mesh_of(joined).p[i] - Vec3(0.5f))), 1.f,
            1e-5f);
    expect_scene_error(scene3(R"(<shape type="obj"><string name="filename" value=")" + obj +
                                  R"("/><float name="maxSmoothAngle" value="30"/>
        <boolean name="faceNormals" value="true"/></shape>)",
                              "0.6.0"),
                       "max_smooth_angle and face_normals cannot both be given", 2);
    expect_scene_error(scene3(R"(<shape type="obj"><string name="filename" value=")" + obj +
                              R"("/><float name="max_smooth_angle" value="30"/></shape>)"),
                       "'max_smooth_angle' is not used", 2);
}

// Between smooth faces (a finely cut cylinder) a large angle keeps the vertices shared and a
// small one splits them all.
TEST(MeshNormals, SplitSharpEdgesKeepsSmoothOnesJoined) {
    Mesh m;
    const int n = 16;
    for (int i = 0; i < n; ++i) {
        float a = 2.f * 3.14159265f * i / n;
        m.p.push_back({std::cos(a), std::sin(a), 0.f});
        m.p.push_back({std::cos(a), std::sin(a), 1.f});
    }
    for (int i = 0; i < n; ++i) {
        uint32_t a = 2 * i, b = 2 * i + 1, c = 2 * ((i + 1) % n), d = c + 1;
        m.tris.push_back({a, c, d});
        m.tris.push_back({a, d, b});
    }
    Mesh keep = m;
    split_sharp_edges(keep, 30.f); // neighbours turn by 22.5 degrees
    EXPECT_EQ(keep.p.size(), m.p.size());
    for (size_t i = 0; i < keep.p.size(); ++i) // radial, as a cylinder's normal
        EXPECT_NEAR(glm::dot(keep.n[i], glm::normalize(Vec3(keep.p[i].x, keep.p[i].y, 0.f))), 1.f,
                    1e-5f);
    Mesh cut = m;
    split_sharp_edges(cut, 10.f);
    EXPECT_EQ(cut.p.size(), 2u * 2u * n); // every vertex once per quad beside it
}
