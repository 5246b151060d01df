// Mitsuba 0.x scenes as Mitsuba 0.6 wrote them: names upgraded by Mitsuba 3's rule, 0.6's own
// parameters and defaults where they differ from 3's, and meshes' normals as Mitsuba makes them.
#include "scene_helpers.hpp"

#include "render/bsdf/bsdf_node.hpp"
#include "scene/mesh_io.hpp"
#include "scene/xml.hpp"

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
    EXPECT_EQ(s.bsdfs[0]->diffuse_reflectance()->wrap, Texture::Wrap::Clamp);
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
