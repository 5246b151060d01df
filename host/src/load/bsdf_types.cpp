// The BSDF registry: every <bsdf> type gilab knows, each with the parameters it reads and the
// code that builds it from them (Mitsuba 3's names and defaults; 0.x files arrive upgraded, and
// where 0.6 means something else the loader follows 0.6 in them).
#include "load/loader_internal.hpp"
#include "load/optical_constants.hpp"

namespace gilab {

namespace {

using P = ElementParam;
using R = Registered<BsdfLoad>;
using TexturePtr = std::shared_ptr<const Texture>;

const P kIntIor{"int_ior", "float or IOR name", "bk7", "index of refraction inside"};
const P kExtIor{"ext_ior", "float or IOR name", "air", "index of refraction outside"};
const P kSpecularReflectance{"specular_reflectance", "texture", "1", "scales the reflected light"};
const P kSpecularTransmittance{"specular_transmittance", "texture", "1",
                               "scales the transmitted light"};
const P kFlipInvalid{"flip_invalid_normals", "boolean", "true", "accepted (as Mitsuba 3)"};
const P kShadowing{"use_shadowing_function", "boolean", "true", "accepted (as Mitsuba 3)"};
const P kConserve{"ensure_energy_conservation", "boolean", "true",
                  "a reflectance, transmittance or opacity above 1 is scaled to a largest value of "
                  "0.99, with a warning, as 0.6 does",
                  true};

const std::vector<P> kConductor = {
    {"material", "string", "none (0.x: Cu)",
     "a conductor preset (Mitsuba's table); none is a perfect mirror"},
    {"eta", "texture", "0", "real part of the index of refraction (instead of material)"},
    {"k", "texture", "1", "imaginary part (absorption)"},
    kSpecularReflectance,
    {"ext_eta", "float or IOR name", "air",
     "0.6: the index outside, which eta and k are relative to", true}};
const std::vector<P> kDielectric = {kIntIor, kExtIor, kSpecularReflectance, kSpecularTransmittance};
const std::vector<P> kPlastic = {
    {"int_ior", "float or IOR name", "polypropylene", "index of refraction of the coat"},
    kExtIor,
    {"diffuse_reflectance", "texture", "0.5", "albedo of the diffuse base"},
    {"specular_reflectance", "texture", "(none)", "scales the coat's reflection"},
    {"nonlinear", "boolean", "false", "colour shift from interreflection inside the coat"}};
const P kDistribution{"distribution", "string", "beckmann",
                      "microfacet distribution: beckmann or ggx"};
const P kSampleVisible{"sample_visible", "boolean", "true",
                       "accepted; gilab always samples the visible normals"};
const P kAlpha{"alpha", "float or texture", "0.1", "roughness (microfacet alpha)"};
const std::vector<P> kRough = {
    kDistribution,
    kSampleVisible,
    kAlpha,
    {"alpha_u", "float or texture", "0.1", "roughness along the tangent (anisotropic)"},
    {"alpha_v", "float or texture", "0.1", "roughness along the bitangent"}};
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
const std::vector<P> kPrincipled = joined(
    kPrincipledShared,
    {{"metallic", "texture", "0", "metallic weight"},
     {"clearcoat", "texture", "0", "clear-coat weight"},
     {"clearcoat_gloss", "texture", "0", "clear-coat glossiness"},
     {"eta", "float", "(from specular)", "index of refraction (instead of specular)"},
     {"specular", "float", "0.5", "specular level, Disney's (instead of eta)"},
     {"main_specular_sampling_rate", "float", "1", "relative rate of sampling the specular lobe"},
     {"clearcoat_sampling_rate", "float", "1", "relative rate of sampling the clear coat"}});
const std::vector<P> kPrincipledThin =
    joined(kPrincipledShared,
           {{"diff_trans", "texture", "0", "diffuse transmission"},
            {"eta", "texture", "1.5", "index of refraction of the sheet"},
            {"specular_reflectance_sampling_rate", "float", "1", "relative rate of sampling"},
            {"specular_transmittance_sampling_rate", "float", "1", "relative rate of sampling"},
            {"diffuse_transmittance_sampling_rate", "float", "1", "relative rate of sampling"}});

std::unique_ptr<BsdfNode> conductor(BsdfBuild& b, bool rough) {
    const Properties& p = b.p;
    TexturePtr eta, k;
    // 0.6's conductors are copper unless told otherwise; Mitsuba 3's are perfect mirrors.
    std::string material = p.get_string("material", p.legacy() ? "Cu" : "none");
    if (p.has("eta") || p.child_named("eta") || p.has("k") || p.child_named("k")) {
        if (p.has("material"))
            throw SceneError(p.loc_of("material"), "give either material or eta and k");
        eta = b.texture("eta", 0.f);
        k = b.texture("k", 1.f);
    } else {
        auto preset = conductor_preset(material);
        if (!preset)
            throw SceneError(p.loc_of("material"), "unknown conductor material \"" + material +
                                                       "\"; expected one of " + conductor_names());
        eta = Texture::constant(preset->eta);
        k = Texture::constant(preset->k);
    }
    if (p.legacy()) { // 0.6's extEta: the index outside, which eta and k are relative to
        float ext = b.loader.ior(p, "ext_eta", "air");
        if (!eta->is_constant() || !k->is_constant())
            throw SceneError(b.loc, "a 0.x conductor's eta and k are numbers");
        eta = Texture::constant(eta->value / ext);
        k = Texture::constant(k->value / ext);
    }
    Roughness r = rough ? b.loader.roughness(p, true, true) : Roughness{};
    return make_conductor(
        eta, k, b.conserving("specular_reflectance", b.texture("specular_reflectance", 1.f)), r);
}

std::unique_ptr<BsdfNode> dielectric(BsdfBuild& b, bool rough, bool thin) {
    float eta = b.loader.ior(b.p, "int_ior", "bk7") / b.loader.ior(b.p, "ext_ior", "air");
    Roughness r = rough ? b.loader.roughness(b.p, true, true) : Roughness{};
    if (eta == 1.f && r.rough)
        throw SceneError(b.loc, "roughdielectric needs int_ior different from ext_ior");
    return make_dielectric(
        eta, b.conserving("specular_reflectance", b.texture("specular_reflectance", 1.f)),
        b.conserving("specular_transmittance", b.texture("specular_transmittance", 1.f)), r, thin);
}

std::unique_ptr<BsdfNode> plastic(BsdfBuild& b, bool rough) {
    float eta = b.loader.ior(b.p, "int_ior", "polypropylene") / b.loader.ior(b.p, "ext_ior", "air");
    if (eta == 1.f) throw SceneError(b.loc, b.p.type() + " needs int_ior different from ext_ior");
    Roughness r = rough ? b.loader.roughness(b.p, false, false) : Roughness{};
    return make_plastic(
        eta, b.conserving("diffuse_reflectance", b.texture("diffuse_reflectance", 0.5f)),
        b.conserving("specular_reflectance", b.optional_texture("specular_reflectance")),
        b.p.get_bool("nonlinear", false), r);
}

// A normal or bump map's BSDF reads these as Mitsuba 3's does, and gilab has no use for them.
void accept_normal_options(const Properties& p) {
    p.get_bool("flip_invalid_normals", true);
    p.get_bool("use_shadowing_function", true);
}

const std::vector<R> kListed = {
    {{"bsdf",
      "diffuse",
      "Lambertian reflection",
      true,
      false,
      {{"reflectance", "texture", "0.5", "albedo"}}},
     [](BsdfBuild& b) {
         return make_diffuse(b.conserving("reflectance", b.texture("reflectance", 0.5f)));
     }},
    {{"bsdf", "twosided", "one or two nested BSDFs, on the front and back faces"},
     [](BsdfBuild& b) {
         auto k = b.nested(1, 2);
         return make_twosided(k[0], k.size() > 1 ? k[1] : k[0]);
     }},
    {{"bsdf", "conductor", "smooth conductor (Fresnel of a complex index)", true, false,
      kConductor},
     [](BsdfBuild& b) { return conductor(b, false); }},
    {{"bsdf", "roughconductor", "rough conductor (microfacets)", true, false,
      joined(kConductor, kRough)},
     [](BsdfBuild& b) { return conductor(b, true); }},
    {{"bsdf", "dielectric", "smooth dielectric interface", true, false, kDielectric},
     [](BsdfBuild& b) { return dielectric(b, false, false); }},
    {{"bsdf", "thindielectric", "thin dielectric sheet (no refraction of the ray)", true, false,
      kDielectric},
     [](BsdfBuild& b) { return dielectric(b, false, true); }},
    {{"bsdf", "roughdielectric", "rough dielectric interface (microfacets)", true, false,
      joined(kDielectric, kRough)},
     [](BsdfBuild& b) { return dielectric(b, true, false); }},
    {{"bsdf", "plastic", "diffuse base under a smooth dielectric coat", true, false, kPlastic},
     [](BsdfBuild& b) { return plastic(b, false); }},
    {{"bsdf", "roughplastic", "diffuse base under a rough coat", true, false,
      joined(kPlastic, kRoughIsotropic)},
     [](BsdfBuild& b) { return plastic(b, true); }},
    {{"bsdf", "principled", "Disney's principled BSDF, as Mitsuba 3 has it", true, false,
      kPrincipled},
     [](BsdfBuild& b) { return b.loader.build_principled(b.p, false); }},
    {{"bsdf", "principledthin", "the principled BSDF of a thin sheet", true, false,
      kPrincipledThin},
     [](BsdfBuild& b) { return b.loader.build_principled(b.p, true); }},
    {{"bsdf",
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
     [](BsdfBuild& b) { return make_hair(b.loader.hair_params(b.p)); }},
    {{"bsdf",
      "mask",
      "a nested BSDF, seen through where opacity is below 1",
      true,
      false,
      {{"opacity", "texture", "0.5", "opacity"}}},
     [](BsdfBuild& b) {
         return make_mask(b.conserving("opacity", b.texture("opacity", 0.5f)), b.nested(1, 1)[0]);
     }},
    {{"bsdf",
      "blendbsdf",
      "two nested BSDFs, mixed by weight",
      true,
      false,
      {{"weight", "texture", "0.5", "weight of the second"}}},
     [](BsdfBuild& b) {
         auto k = b.nested(2, 2);
         return make_blend(b.texture("weight", 0.5f), k[0], k[1], Loader::as_number(b.p));
     }},
    {{"bsdf", "null", "no surface: rays pass on"}, [](BsdfBuild&) { return make_null(); }},
    {{"bsdf",
      "normalmap",
      "a nested BSDF under the normals of a texture",
      true,
      false,
      {{"normalmap", "texture", "(required)", "tangent-space normals"}, kFlipInvalid, kShadowing}},
     [](BsdfBuild& b) {
         auto child = b.p.child_named("normalmap");
         if (!child) throw SceneError(b.loc, "normalmap needs a <texture name=\"normalmap\">");
         auto bsdf = make_normalmap(b.loader.build_texture(*child), b.nested(1, 1)[0]);
         accept_normal_options(b.p);
         return bsdf;
     }},
    {{"bsdf",
      "bumpmap",
      "a nested BSDF under the normals of a height texture",
      true,
      false,
      {{"scale", "float", "1", "scales the height"}, kFlipInvalid, kShadowing}},
     [](BsdfBuild& b) {
         std::vector<ChildObject> textures = b.p.children("texture");
         if (textures.size() != 1)
             throw SceneError(b.loc, "bumpmap needs exactly one nested <texture> (the height)");
         auto bsdf = make_bumpmap(b.loader.uv_texture(textures[0], "a bump map's height"),
                                  b.loader.number(b.p, "scale", 1.f), b.nested(1, 1)[0]);
         accept_normal_options(b.p);
         return bsdf;
     }},
    // Known, not modelled: refused, or diffuse under --approximate-unsupported.
    {{"bsdf", "coating", "a dielectric coat on a nested BSDF (0.6)", false}},
    {{"bsdf", "roughcoating", "a rough coat on a nested BSDF (0.6)", false}},
    {{"bsdf", "phong", "the Phong model (0.6)", false}},
    {{"bsdf", "ward", "the Ward model (0.6)", false}},
    {{"bsdf", "hk", "the Hanrahan-Krueger layer (0.6)", false}},
    {{"bsdf", "difftrans", "diffuse transmission (0.6)", false}},
    {{"bsdf", "roughdiffuse", "Oren-Nayar (0.6)", false}},
    {{"bsdf", "irawan", "woven cloth (0.6)", false}},
    {{"bsdf", "dipole", "subsurface scattering (0.6)", false}},
    {{"bsdf", "sssbrdf", "subsurface scattering (0.6)", false}},
    {{"bsdf", "mixturebsdf", "a weighted mixture of BSDFs (0.6)", false}},
    {{"bsdf", "measured", "measured RGL data (Mitsuba 3)", false}},
    {{"bsdf", "pplastic", "polarized plastic (Mitsuba 3)", false}},
    {{"bsdf", "polarizer", "a polarizer (Mitsuba 3; gilab renders no polarization)", false}},
    {{"bsdf", "retarder", "a retarder (Mitsuba 3; gilab renders no polarization)", false}},
    {{"bsdf", "circular", "a circular polarizer (Mitsuba 3; gilab renders no polarization)",
      false}},
    {{"bsdf", "measured_polarized", "measured polarized data (Mitsuba 3)", false}},
};

} // namespace

const std::vector<Registered<BsdfLoad>>& bsdf_types() {
    // 0.6 reads ensureEnergyConservation on every BSDF (its base class does); gilab too.
    static const std::vector<R> types = [] {
        std::vector<R> t = kListed;
        for (R& r : t)
            if (r.type.modelled) r.type.params.push_back(kConserve);
        return t;
    }();
    return types;
}

} // namespace gilab
