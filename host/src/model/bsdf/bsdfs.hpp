// Constructors of the host's BSDFs, with the parameters the scene loader resolved (Mitsuba 3's
// names and defaults; see scene/load_bsdf.cpp). Nested BSDFs are owned by the scene.
#pragma once

#include "model/bsdf/bsdf_node.hpp"
#include "model/bsdf/microfacet.hpp"

namespace gilab {

using TexturePtr = std::shared_ptr<const Texture>;

struct Roughness {
    bool rough = false;
    Microfacet::Type type = Microfacet::Type::Beckmann;
    TexturePtr alpha_u, alpha_v; // equal for isotropic surfaces
    Texture::AsNumber as_number = Texture::AsNumber::Luminance;
    bool anisotropic() const { return alpha_u != alpha_v; }
    Microfacet at(const ShadingPoint& sp) const {
        return {type, std::max(1e-4f, alpha_u->eval_1(sp, as_number)),
                std::max(1e-4f, alpha_v->eval_1(sp, as_number))};
    }
};

std::unique_ptr<BsdfNode> make_diffuse(TexturePtr reflectance);
std::unique_ptr<BsdfNode> make_conductor(TexturePtr eta, TexturePtr k, TexturePtr specular,
                                         Roughness r);
// eta: interior over exterior IOR. thin: a thin sheet (no refraction), never rough.
std::unique_ptr<BsdfNode> make_dielectric(float eta, TexturePtr specular_reflectance,
                                          TexturePtr specular_transmittance, Roughness r,
                                          bool thin);
std::unique_ptr<BsdfNode> make_plastic(float eta, TexturePtr diffuse, TexturePtr specular,
                                       bool nonlinear, Roughness r);
// Mitsuba's principled: textures that a scene leaves out are null (their lobes are absent).
struct PrincipledParams {
    TexturePtr base_color, roughness; // always given (defaults 0.5)
    TexturePtr anisotropic, spec_trans, sheen, sheen_tint, flatness, spec_tint, metallic, clearcoat,
        clearcoat_gloss;
    TexturePtr diff_trans, eta_texture; // principledthin only
    float eta = 1.5f;
    float spec_rate = 1.f, clearcoat_rate = 1.f, diffuse_rate = 1.f; // lobe sampling weights
};
std::unique_ptr<BsdfNode> make_principled(const PrincipledParams& p);
std::unique_ptr<BsdfNode> make_principled_thin(const PrincipledParams& p);
// Mitsuba 3's hair fibre: absorption from the two melanins' concentrations, or sigma_a (times
// scale) when given; eta is interior over exterior.
struct HairParams {
    float eumelanin = 1.3f, pheomelanin = 0.2f;
    TexturePtr sigma_a; // null: from the melanins
    float scale = 1.f;
    float eta = 1.55f;
    float longitudinal_roughness = 0.3f, azimuthal_roughness = 0.3f;
    float scale_tilt = 2.f; // degrees
};
std::unique_ptr<BsdfNode> make_hair(const HairParams& p);
std::unique_ptr<BsdfNode> make_twosided(const BsdfNode* front, const BsdfNode* back);
std::unique_ptr<BsdfNode> make_mask(TexturePtr opacity, const BsdfNode* nested);
std::unique_ptr<BsdfNode> make_blend(TexturePtr weight, const BsdfNode* first,
                                     const BsdfNode* second, Texture::AsNumber as_number);
std::unique_ptr<BsdfNode> make_null();
std::unique_ptr<BsdfNode> make_normalmap(TexturePtr normals, const BsdfNode* nested);
std::unique_ptr<BsdfNode> make_bumpmap(TexturePtr height, float scale, const BsdfNode* nested);

} // namespace gilab
