// The registries of scene elements: the one list of the types gilab loads and of the Mitsuba
// types it knows but refuses, with the parameters each reads (element_types.hpp).
#include "load/element_types.hpp"

#include <cctype>
#include <sstream>

namespace gilab {

namespace {

using P = ElementParam;

// Parameters several types share.
const P kToWorld{"to_world", "transform", "identity", "object to world"};
const P kConserve{"ensure_energy_conservation", "boolean", "true",
                  "a reflectance, transmittance or opacity above 1 is scaled to a largest value of "
                  "0.99, with a warning, as 0.6 does",
                  true};
const P kIntIor{"int_ior", "float or IOR name", "bk7", "index of refraction inside"};
const P kExtIor{"ext_ior", "float or IOR name", "air", "index of refraction outside"};
const P kDistribution{"distribution", "string", "beckmann",
                      "microfacet distribution: beckmann or ggx"};
const P kSampleVisible{"sample_visible", "boolean", "true",
                       "accepted; gilab always samples the visible normals"};
const P kAlpha{"alpha", "float or texture", "0.1", "roughness (microfacet alpha)"};
const P kAlphaU{"alpha_u", "float or texture", "0.1", "roughness along the tangent (anisotropic)"};
const P kAlphaV{"alpha_v", "float or texture", "0.1", "roughness along the bitangent"};
const P kFlipInvalid{"flip_invalid_normals", "boolean", "true", "accepted (as Mitsuba 3)"};
const P kShadowing{"use_shadowing_function", "boolean", "true", "accepted (as Mitsuba 3)"};
const P kFilename{"filename", "string", "(required)",
                  "the file, found beside the scene, in its "
                  "<path>s and -a folders"};
const P kFlipNormals{"flip_normals", "boolean", "false",
                     "turn the normals (and the side that emits) over"};
const P kSilhouette{"silhouette_sampling_weight", "float", "1",
                    "accepted (only differentiable rendering samples silhouettes)"};
const P kFaceNormals{"face_normals", "boolean", "false (true for a serialized mesh stored flat)",
                     "flat shading: drop the file's vertex normals"};
const P kSmoothAngle{"max_smooth_angle", "float", "(the file's normals)",
                     "0.6: smooth vertex normals, split at edges sharper than this many degrees",
                     true};
const P kSamplingWeight{"sampling_weight", "float", "1", "relative probability of being sampled"};
const P kUnplaced{"to_world", "transform", "identity",
                  "accepted; unused (the light does not depend on where it is placed)"};
const P kSpecularReflectance{"specular_reflectance", "texture", "1", "scales the reflected light"};
const P kSpecularTransmittance{"specular_transmittance", "texture", "1",
                               "scales the transmitted light"};

std::vector<P> with(std::vector<P> a, const std::vector<P>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
}

const std::vector<P> kConductor = {
    {"material", "string", "none (0.x: Cu)",
     "a conductor preset (Mitsuba's table); none is a perfect mirror"},
    {"eta", "texture", "0", "real part of the index of refraction (instead of material)"},
    {"k", "texture", "1", "imaginary part (absorption)"},
    kSpecularReflectance,
    {"ext_eta", "float or IOR name", "air",
     "0.6: the index outside, which eta and k are relative to", true},
    kConserve};
const std::vector<P> kDielectric = {kIntIor, kExtIor, kSpecularReflectance, kSpecularTransmittance,
                                    kConserve};
const std::vector<P> kPlastic = {
    {"int_ior", "float or IOR name", "polypropylene", "index of refraction of the coat"},
    kExtIor,
    {"diffuse_reflectance", "texture", "0.5", "albedo of the diffuse base"},
    {"specular_reflectance", "texture", "(none)", "scales the coat's reflection"},
    {"nonlinear", "boolean", "false", "colour shift from interreflection inside the coat"},
    kConserve};
const std::vector<P> kRough = {kDistribution, kSampleVisible, kAlpha, kAlphaU, kAlphaV};
const std::vector<P> kRoughIsotropic = {kDistribution, kSampleVisible, kAlpha};

const std::vector<P> kPrincipledShared = {
    {"base_color", "texture", "0.5", "the base colour"},
    {"roughness", "texture", "0.5", "surface roughness"},
    {"anisotropic", "texture", "0", "anisotropy of the specular lobe"},
    {"spec_trans", "texture", "0", "specular transmission"},
    {"sheen", "texture", "0", "sheen weight"},
    {"sheen_tint", "texture", "0", "how much the sheen takes the base colour"},
    {"flatness", "texture", "0", "subsurface look of the diffuse lobe"},
    {"spec_tint", "texture", "0", "how much the specular takes the base colour"},
    {"diffuse_reflectance_sampling_rate", "float", "1",
     "relative rate of sampling the diffuse lobe"}};
const std::vector<P> kPrincipled = with(
    kPrincipledShared,
    {{"metallic", "texture", "0", "metallic weight"},
     {"clearcoat", "texture", "0", "clear-coat weight"},
     {"clearcoat_gloss", "texture", "0", "clear-coat glossiness"},
     {"eta", "float", "(from specular)", "index of refraction (instead of specular)"},
     {"specular", "float", "0.5", "specular level, Disney's (instead of eta)"},
     {"main_specular_sampling_rate", "float", "1", "relative rate of sampling the specular lobe"},
     {"clearcoat_sampling_rate", "float", "1", "relative rate of sampling the clear coat"}});
const std::vector<P> kPrincipledThin =
    with(kPrincipledShared,
         {{"diff_trans", "texture", "0", "diffuse transmission"},
          {"eta", "texture", "1.5", "index of refraction of the sheet"},
          {"specular_reflectance_sampling_rate", "float", "1", "relative rate of sampling"},
          {"specular_transmittance_sampling_rate", "float", "1", "relative rate of sampling"},
          {"diffuse_transmittance_sampling_rate", "float", "1", "relative rate of sampling"}});

const std::vector<P> kMesh = {kFilename,    kToWorld,     kFaceNormals,
                              kSmoothAngle, kFlipNormals, kSilhouette};
const std::vector<P> kBuiltinShape = {kToWorld, kFlipNormals, kSilhouette};
const std::vector<P> kCurve = {kFilename, kToWorld, kSilhouette};

const std::vector<P> kCamera = {
    kToWorld,
    {"fov", "float", "(from focal_length)", "field of view in degrees, along fov_axis"},
    {"fov_axis", "string", "x", "x, y, diagonal, smaller or larger"},
    {"focal_length", "string", "50mm", "on 35 mm film (instead of fov)"},
    {"near_clip", "float", "0.01", "nearest distance seen"},
    {"far_clip", "float", "10000", "farthest distance seen"},
    {"focus_distance", "float", "far_clip", "thinlens: distance in focus (perspective: accepted)"},
    {"shutter_open", "float", "0", "accepted, with a warning: nothing moves during an exposure"},
    {"shutter_close", "float", "0", "as shutter_open"}};

const std::vector<P> kFilm = {
    {"width", "integer", "768", "pixels"},
    {"height", "integer", "576", "pixels"},
    {"pixel_format", "string", "rgb", "rgb, rgba or luminance"},
    {"component_format", "string", "float16", "float16 or float32 (EXR channels)"},
    {"file_format", "string", "openexr", "accepted; the output name's extension decides"},
    {"banner", "boolean", "false", "accepted (0.x)"}};

const std::vector<P> kSampler = {{"sample_count", "integer", "4", "samples per pixel"},
                                 {"seed", "integer", "0", "seed of every pixel's samples"},
                                 {"jitter", "boolean", "true", "accepted"},
                                 {"dimension", "integer", "0", "accepted (0.x)"},
                                 {"scramble", "integer", "0", "accepted (0.x)"}};

const char* kNoMedia =
    "participating media are outside what gilab renders: surfaces only, in vacuum";

const char* kSamplerDoc = "counter-based hashes of (seed, pixel, sample, dimension); "
                          "stratified for the first dimensions where named so";

const std::vector<ElementType> kListed = {
    // <bsdf>
    {"bsdf",
     "diffuse",
     "Lambertian reflection",
     true,
     false,
     {{"reflectance", "texture", "0.5", "albedo"}, kConserve}},
    {"bsdf", "twosided", "one or two nested BSDFs, on the front and back faces"},
    {"bsdf", "conductor", "smooth conductor (Fresnel of a complex index)", true, false, kConductor},
    {"bsdf", "roughconductor", "rough conductor (microfacets)", true, false,
     with(kConductor, kRough)},
    {"bsdf", "dielectric", "smooth dielectric interface", true, false, kDielectric},
    {"bsdf", "thindielectric", "thin dielectric sheet (no refraction of the ray)", true, false,
     kDielectric},
    {"bsdf", "roughdielectric", "rough dielectric interface (microfacets)", true, false,
     with(kDielectric, kRough)},
    {"bsdf", "plastic", "diffuse base under a smooth dielectric coat", true, false, kPlastic},
    {"bsdf", "roughplastic", "diffuse base under a rough coat", true, false,
     with(kPlastic, kRoughIsotropic)},
    {"bsdf", "principled", "Disney's principled BSDF, as Mitsuba 3 has it", true, false,
     kPrincipled},
    {"bsdf", "principledthin", "the principled BSDF of a thin sheet", true, false, kPrincipledThin},
    {"bsdf",
     "hair",
     "the hair BSDF of pbrt and Mitsuba 3 (Chiang et al. 2016)",
     true,
     false,
     {{"longitudinal_roughness", "float", "0.3", "in [0, 1]"},
      {"azimuthal_roughness", "float", "0.3", "in [0, 1]"},
      {"scale_tilt", "float", "2", "cuticle scale angle, degrees"},
      {"int_ior", "float or IOR name", "amber", "index of refraction of the fibre"},
      kExtIor,
      {"sigma_a", "texture", "(from melanin)",
       "absorption (instead of the melanin concentrations)"},
      {"eumelanin", "float", "1.3", "concentration"},
      {"pheomelanin", "float", "0.2", "concentration"},
      {"scale", "float", "1", "scales the absorption"}}},
    {"bsdf",
     "mask",
     "a nested BSDF, seen through where opacity is below 1",
     true,
     false,
     {{"opacity", "texture", "0.5", "opacity"}, kConserve}},
    {"bsdf",
     "blendbsdf",
     "two nested BSDFs, mixed by weight",
     true,
     false,
     {{"weight", "texture", "0.5", "weight of the second"}}},
    {"bsdf", "null", "no surface: rays pass on"},
    {"bsdf",
     "normalmap",
     "a nested BSDF under the normals of a texture",
     true,
     false,
     {{"normalmap", "texture", "(required)", "tangent-space normals"}, kFlipInvalid, kShadowing}},
    {"bsdf",
     "bumpmap",
     "a nested BSDF under the normals of a height texture",
     true,
     false,
     {{"scale", "float", "1", "scales the height"}, kFlipInvalid, kShadowing}},
    {"bsdf", "coating", "a dielectric coat on a nested BSDF (0.6)", false},
    {"bsdf", "roughcoating", "a rough coat on a nested BSDF (0.6)", false},
    {"bsdf", "phong", "the Phong model (0.6)", false},
    {"bsdf", "ward", "the Ward model (0.6)", false},
    {"bsdf", "hk", "the Hanrahan-Krueger layer (0.6)", false},
    {"bsdf", "difftrans", "diffuse transmission (0.6)", false},
    {"bsdf", "roughdiffuse", "Oren-Nayar (0.6)", false},
    {"bsdf", "irawan", "woven cloth (0.6)", false},
    {"bsdf", "dipole", "subsurface scattering (0.6)", false},
    {"bsdf", "sssbrdf", "subsurface scattering (0.6)", false},
    {"bsdf", "mixturebsdf", "a weighted mixture of BSDFs (0.6)", false},
    {"bsdf", "measured", "measured RGL data (Mitsuba 3)", false},
    {"bsdf", "pplastic", "polarized plastic (Mitsuba 3)", false},
    {"bsdf", "polarizer", "a polarizer (Mitsuba 3; gilab renders no polarization)", false},
    {"bsdf", "retarder", "a retarder (Mitsuba 3; gilab renders no polarization)", false},
    {"bsdf", "circular", "a circular polarizer (Mitsuba 3; gilab renders no polarization)", false},
    {"bsdf", "measured_polarized", "measured polarized data (Mitsuba 3)", false},

    // <shape>
    {"shape", "obj", "Wavefront OBJ mesh", true, false,
     with(kMesh,
          {{"flip_tex_coords", "boolean", "true", "v becomes 1 - v, as Mitsuba reads OBJ"}})},
    {"shape", "ply", "PLY mesh (ASCII or binary), with its colour and other attributes", true,
     false, with(kMesh, {{"flip_tex_coords", "boolean", "false", "v becomes 1 - v"}})},
    {"shape", "serialized", "Mitsuba's serialized mesh", true, false,
     with(kMesh, {{"shape_index", "integer", "0", "which mesh of the file"}})},
    {"shape", "rectangle", "the square [-1, 1]^2 at z = 0, facing +z", true, false, kBuiltinShape},
    {"shape", "cube", "the cube [-1, 1]^3", true, false, kBuiltinShape},
    {"shape", "disk", "the unit disk at z = 0, facing +z", true, false, kBuiltinShape},
    {"shape", "cylinder", "an open cylinder", true, false,
     with(kBuiltinShape, {{"p0", "point", "0, 0, 0", "centre of one end"},
                          {"p1", "point", "0, 0, 1", "centre of the other"},
                          {"radius", "float", "1", "radius"}})},
    {"shape", "sphere", "an exact sphere", true, false,
     with(kBuiltinShape,
          {{"center", "point", "0, 0, 0", "centre"}, {"radius", "float", "1", "radius"}})},
    {"shape", "linearcurve", "round linear curves from a text file of x y z radius lines", true,
     false, kCurve},
    {"shape", "bsplinecurve", "round cubic B-spline curves from the same format", true, false,
     kCurve},
    {"shape",
     "sdfgrid",
     "the zero level of a signed distance grid (.vol) over [0, 1]^3",
     true,
     false,
     {kFilename,
      kToWorld,
      kSilhouette,
      {"normals", "string", "smooth", "smooth (interpolated gradient) or analytic (per voxel)"}}},
    {"shape", "shapegroup", "shapes to be instanced (not rendered where defined)"},
    {"shape", "instance", "a shapegroup, placed by to_world", true, false, {kToWorld}},
    {"shape", "ellipsoids", "Mitsuba 3's volumetric primitives", false},
    {"shape", "ellipsoidsmesh", "Mitsuba 3's volumetric primitives", false},
    {"shape", "heightfield", "0.6's height field", false},
    {"shape", "hair", "0.6's hair shape (Mitsuba 3's curves are modelled)", false},

    // <emitter>
    {"emitter",
     "area",
     "light from the surface of the shape it is nested in",
     true,
     false,
     {{"radiance", "rgb or texture", "1", "emitted radiance"}, kSamplingWeight, kUnplaced}},
    {"emitter",
     "point",
     "an isotropic point light",
     true,
     false,
     {{"intensity", "rgb", "1", "radiant intensity"},
      {"position", "point", "(to_world's origin)", "where it is"},
      kToWorld,
      kSamplingWeight}},
    {"emitter",
     "spot",
     "a spot light along +z of to_world",
     true,
     false,
     {{"intensity", "rgb", "1", "radiant intensity on the axis"},
      {"position", "point", "(to_world's origin)", "where it is"},
      {"cutoff_angle", "float", "20", "half-angle of the cone, degrees"},
      {"beam_width", "float", "cutoff_angle x 3/4", "where the falloff starts, degrees"},
      {"texture", "texture", "(none)", "modulates the intensity over the cone"},
      kToWorld,
      kSamplingWeight}},
    {"emitter",
     "projector",
     "a texture projected along +z of to_world",
     true,
     false,
     {{"irradiance", "texture", "(required)", "the projected image"},
      {"scale", "float", "1", "scales it"},
      {"fov", "float", "(from focal_length)", "field of view, degrees"},
      {"fov_axis", "string", "x", "as the sensors'"},
      {"focal_length", "string", "50mm", "as the sensors'"},
      kToWorld,
      kSamplingWeight}},
    {"emitter",
     "constant",
     "uniform light from every direction",
     true,
     false,
     {{"radiance", "rgb", "1", "radiance"}, kSamplingWeight, kUnplaced}},
    {"emitter",
     "envmap",
     "an environment map (latitude-longitude image)",
     true,
     false,
     {kFilename,
      {"scale", "float", "1", "scales the radiance"},
      kToWorld,
      {"mis_compensation", "boolean", "false", "accepted"},
      kSamplingWeight}},
    {"emitter",
     "directional",
     "a distant light",
     true,
     false,
     {{"irradiance", "rgb", "1", "irradiance on a surface facing it"},
      {"direction", "vector", "(to_world's +z)", "where the light travels"},
      kToWorld,
      kSamplingWeight}},
    {"emitter", "sunsky", "Mitsuba's sun and sky model", false},
    {"emitter", "sun", "Mitsuba's sun model (0.6)", false},
    {"emitter", "sky", "Mitsuba's sky model (0.6)", false},
    {"emitter", "collimated", "0.6's collimated beam", false},

    // <texture>
    {"texture",
     "bitmap",
     "an image, bilinear or nearest",
     true,
     false,
     {kFilename,
      {"filter_type", "string", "bilinear (0.x: ewa)",
       "bilinear or nearest; 0.x's ewa and trilinear are read as bilinear (gilab supersamples "
       "pixels instead)"},
      {"wrap_mode", "string", "repeat", "repeat, mirror or clamp (0.x also zero, one)"},
      {"wrap_mode_u", "string", "wrap_mode", "0.6: along u", true},
      {"wrap_mode_v", "string", "wrap_mode", "0.6: along v", true},
      {"raw", "boolean", "false", "read the values as stored, without the sRGB curve"},
      {"gamma", "float", "(the file's)", "0.6: 1 linear, -1 sRGB, else a power curve", true},
      {"channel", "string", "(all)", "0.6: r, g, b, a, x, y or z", true},
      {"max_anisotropy", "float", "20", "0.6: accepted", true},
      {"cache", "boolean", "(automatic)", "0.6: accepted", true},
      {"format", "string", "variant", "accepted; gilab keeps 32-bit floats"},
      {"to_uv", "transform", "identity", "maps the texture coordinates"}}},
    {"texture",
     "checkerboard",
     "two colours in a checker pattern",
     true,
     false,
     {{"color0", "rgb or texture", "0.4", "one colour"},
      {"color1", "rgb or texture", "0.2", "the other"},
      {"to_uv", "transform", "identity", "maps the texture coordinates"}}},
    {"texture",
     "mesh_attribute",
     "a PLY mesh's attribute at the shading point",
     true,
     false,
     {{"name", "string", "(required)", "vertex_NAME or face_NAME"},
      {"scale", "float", "1", "scales it"}}},
    {"texture",
     "rawconstant",
     "a constant, without colour conversion",
     true,
     false,
     {{"value", "rgb, float or vector", "1", "the value"}}},
    {"texture",
     "scale",
     "0.6: a nested texture (or value) times a colour",
     true,
     true,
     {{"value", "rgb", "(a nested texture)", "the value, instead of a nested texture"},
      {"scale", "rgb", "1", "the factor, positive"}}},
    {"texture", "vertexcolors", "0.6: the mesh's vertex colours", true, true},
    {"texture", "gridtexture", "0.6's grid texture", false, true},
    {"texture", "wireframe", "0.6's wireframe texture", false, true},
    {"texture", "curvature", "0.6's curvature texture", false, true},

    // <sensor>
    {"sensor", "perspective", "a pinhole camera", true, false, kCamera},
    {"sensor", "thinlens", "a thin-lens camera (depth of field)", true, false,
     with(kCamera, {{"aperture_radius", "float", "(required)", "radius of the lens"}})},
    {"sensor",
     "orthographic",
     "a parallel projection of [-1, 1]^2 of its to_world",
     true,
     false,
     {kToWorld,
      {"near_clip", "float", "0.01", "nearest distance seen"},
      {"far_clip", "float", "10000", "farthest distance seen"},
      {"shutter_open", "float", "0", "accepted, with a warning"},
      {"shutter_close", "float", "0", "as shutter_open"}}},
    {"sensor", "radiancemeter", "Mitsuba's radiance meter", false},
    {"sensor", "irradiancemeter", "Mitsuba's irradiance meter", false},
    {"sensor", "fisheye", "a fisheye lens (0.6)", false},
    {"sensor", "spherical", "a spherical camera (0.6)", false},

    // <film>
    {"film", "hdrfilm", "a linear image", true, false, kFilm},
    {"film", "ldrfilm", "0.x: a display image; gilab writes both, its tone mapping the OCIO view",
     true, false,
     with(kFilm, {{"gamma", "float", "-1", "accepted (the OCIO view decides)"},
                  {"exposure", "float", "0", "accepted (gilab render --exposure)"},
                  {"tonemap_method", "string", "gamma", "accepted"}})},
    {"film", "specfilm", "Mitsuba 3's spectral film", false},

    // <rfilter>
    {"rfilter", "box", "box of radius 0.5"},
    {"rfilter", "tent", "tent", true, false, {{"radius", "float", "1", "in pixels, at most 16"}}},
    {"rfilter",
     "gaussian",
     "Gaussian, cut off at 4 standard deviations (the default filter)",
     true,
     false,
     {{"stddev", "float", "0.5", "in pixels"}}},
    {"rfilter", "mitchell", "the Mitchell-Netravali filter", false},
    {"rfilter", "catmullrom", "the Catmull-Rom filter", false},
    {"rfilter", "lanczos", "the Lanczos filter", false},

    // <sampler>
    {"sampler", "independent", "independent uniform samples", true, false, kSampler},
    {"sampler", "stratified", kSamplerDoc, true, false, kSampler},
    {"sampler", "multijitter", kSamplerDoc, true, false, kSampler},
    {"sampler", "ldsampler", kSamplerDoc, true, false, kSampler},
    {"sampler", "halton", kSamplerDoc, true, false, kSampler},
    {"sampler", "sobol", kSamplerDoc, true, false, kSampler},
    {"sampler", "orthogonal", kSamplerDoc, true, false, kSampler},

    // <medium> and <phase>: participating media are the next issue's
    {"medium", "homogeneous", kNoMedia, false},
    {"medium", "heterogeneous", kNoMedia, false},
    {"phase", "isotropic", kNoMedia, false},
    {"phase", "hg", kNoMedia, false},
    {"phase", "rayleigh", kNoMedia, false},
    {"phase", "blendphase", kNoMedia, false},
};

// 0.6 reads ensureEnergyConservation on every BSDF (its base class does); gilab too.
std::vector<ElementType> registered() {
    std::vector<ElementType> types = kListed;
    for (ElementType& t : types)
        if (t.kind == std::string("bsdf") && t.modelled) {
            bool listed = false;
            for (const ElementParam& p : t.params)
                listed = listed || p.name == std::string(kConserve.name);
            if (!listed) t.params.push_back(kConserve);
        }
    return types;
}

const std::vector<ElementType> kTypes = registered();

const char* label(const std::string& kind) { return kind == "bsdf" ? "BSDF" : kind.c_str(); }

} // namespace

const std::vector<ElementType>& element_types() { return kTypes; }

const std::vector<const char*>& element_kinds() {
    static const std::vector<const char*> kinds = {"bsdf",   "shape", "emitter", "texture",
                                                   "sensor", "film",  "rfilter", "sampler",
                                                   "medium", "phase"};
    return kinds;
}

std::string modelled_types(const std::string& kind, bool legacy) {
    std::vector<const char*> names;
    for (const ElementType& t : kTypes)
        if (kind == t.kind && t.modelled && (legacy || !t.legacy_only)) names.push_back(t.name);
    std::string out = names.empty() ? "none" : "";
    for (size_t i = 0; i < names.size(); ++i)
        out += std::string(i == 0 ? "" : i + 1 == names.size() ? " and " : ", ") + names[i];
    return out;
}

const ElementType& element_type(const std::string& kind, const std::string& name, bool legacy,
                                const SourceLoc& loc, bool allow_unmodelled, const char* hint) {
    std::string what = std::string(label(kind)) + " type \"" + name + "\"";
    for (const ElementType& t : kTypes) {
        if (kind != t.kind || name != t.name || (t.legacy_only && !legacy)) continue;
        if (t.modelled || allow_unmodelled) return t;
        throw SceneError(loc, what + " is not modelled by gilab (" + t.doc + "); gilab has " +
                                  modelled_types(kind, legacy) + (hint ? hint : ""));
    }
    throw SceneError(loc, what + " is not supported; gilab has " + modelled_types(kind, legacy));
}

std::string format_elements_markdown() {
    std::ostringstream ss;
    ss << "# Scene elements\n\n"
          "Generated by `gilab elements --markdown` from the loader's registries "
          "(`host/src/load/element_types.cpp`); a test keeps this file equal to that output, "
          "and another loads every type listed and checks that the loader reads exactly the "
          "parameters listed. Names are Mitsuba 3's: a 0.x file's camelCase names are read "
          "as their snake_case forms, and parameters marked 0.x are read in 0.x files only, "
          "with 0.6's meaning. A type not listed, or listed as refused, is an error naming "
          "the file, the line and what gilab has. The integrators are plugins: "
          "docs/integrators.md.\n\n";
    for (const char* kind : element_kinds()) {
        ss << "## `<" << kind << ">`\n\n";
        std::string refused;
        for (const ElementType& t : kTypes) {
            if (std::string(t.kind) != kind) continue;
            if (!t.modelled) {
                refused +=
                    std::string(refused.empty() ? "" : ", ") + "`" + t.name + "` (" + t.doc + ")";
                continue;
            }
            std::string doc = t.doc;
            doc[0] = char(std::toupper(static_cast<unsigned char>(doc[0])));
            ss << "### `" << t.name << "`" << (t.legacy_only ? " (0.x files)" : "") << "\n\n"
               << doc << ".\n\n";
            if (t.params.empty()) continue;
            ss << "| parameter | type | default | meaning |\n|---|---|---|---|\n";
            for (const ElementParam& p : t.params)
                ss << "| `" << p.name << "`" << (p.legacy_only ? " (0.x)" : "") << " | " << p.type
                   << " | " << p.default_value << " | " << p.doc << " |\n";
            ss << "\n";
        }
        if (!refused.empty())
            ss << "Refused with a message saying that gilab does not model them: " << refused
               << ".\n\n";
    }
    return ss.str();
}

std::string format_elements_text() {
    std::ostringstream ss;
    for (const char* kind : element_kinds())
        for (const ElementType& t : kTypes) {
            if (std::string(t.kind) != kind) continue;
            ss << "<" << kind << " type=\"" << t.name << "\">"
               << (t.modelled ? "" : " (not modelled)") << (t.legacy_only ? " (0.x files)" : "")
               << ": " << t.doc << "\n";
            for (const ElementParam& p : t.params)
                ss << "  " << p.name << " (" << p.type << ", default " << p.default_value
                   << (p.legacy_only ? ", 0.x files" : "") << "): " << p.doc << "\n";
        }
    return ss.str();
}

} // namespace gilab
