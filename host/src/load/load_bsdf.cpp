// BSDFs: the parameters BSDFs share (numbers, IORs, roughness), the principled and hair
// parameter sets, and the element itself, built by its type's loader (bsdf_types.cpp). What
// gilab does not model is an error naming the element; --approximate-unsupported renders it as
// diffuse instead, with one warning per type.
#include "load/loader_internal.hpp"
#include "load/optical_constants.hpp"
#include "model/bsdf/bsdfs.hpp"

#include "util/log.hpp"

namespace gilab {

namespace {

// The element's parameters as written, so that two loads of a scene can be compared.
void write_signature(const XmlNode& n, std::string& out) {
    out += "<" + n.tag;
    for (const auto& [k, v] : n.attrs)
        out += " " + k + "=" + v;
    out += ">";
    for (const XmlNode& c : n.children)
        write_signature(c, out);
    out += "</>";
}

} // namespace

float Loader::number(const Properties& p, const std::string& name, float def) {
    if (auto child = p.child_named(name)) {
        // 0.6's rough plastic takes a roughness texture: its coat tables would then vary with
        // alpha, which gilab does not model yet
        bool rough06 = p.legacy() && p.type() == "roughplastic" && name == "alpha";
        throw SceneError(child->loc,
                         "'" + name + "' must be a number here, not a <" + child->node->tag + ">" +
                             (rough06 ? " (Mitsuba 0.6 takes a texture; a rough plastic whose "
                                        "roughness varies is not modelled yet)"
                                      : ""));
    }
    return p.get_float(name, def);
}

// An IOR given as a number or as a name from Mitsuba's table.
float Loader::ior(const Properties& p, const std::string& name, const std::string& def) {
    if (auto child = p.child_named(name)) // an IOR is one number; no texture varies it
        throw SceneError(child->loc,
                         "'" + name + "' must be a number here, not a <" + child->node->tag + ">");
    float v;
    const Property* prop = p.has(name) ? p.find(name) : nullptr;
    if (prop && prop->kind == Property::Kind::String) {
        auto named = named_ior(prop->s);
        if (!named)
            throw SceneError(prop->loc, "unknown IOR name \"" + prop->s +
                                            "\"; expected a number or one of " + ior_names());
        v = *named;
    } else if (prop) {
        v = number(p, name, 1.f);
    } else {
        v = *named_ior(def);
    }
    if (!(v > 0.f)) throw SceneError(p.loc_of(name), name + " must be a positive number");
    return v;
}

Roughness Loader::roughness(const Properties& p, bool allow_anisotropic, bool allow_texture) {
    Roughness r;
    r.rough = true;
    r.as_number = as_number(p);
    std::string dist = p.get_string("distribution", "beckmann");
    if (dist == "beckmann")
        r.type = Microfacet::Type::Beckmann;
    else if (dist == "ggx")
        r.type = Microfacet::Type::GGX;
    else
        throw SceneError(p.loc_of("distribution"),
                         "microfacet distribution \"" + dist +
                             "\" is not supported; expected beckmann or ggx");
    p.get_bool("sample_visible", true); // gilab always samples visible normals
    auto scalar = [&](const std::string& name) {
        std::shared_ptr<const Texture> t;
        if (allow_texture)
            t = color_or_texture(p, name, Color(0.1f));
        else
            t = Texture::constant(Color(number(p, name, 0.1f)));
        if (t->is_constant() && !(t->value.x >= 0.f))
            throw SceneError(p.loc_of(name), name + " must be >= 0");
        return t;
    };
    if (!allow_anisotropic && (p.mentions("alpha_u") || p.mentions("alpha_v")))
        throw SceneError(p.loc_of("alpha_u"),
                         "'" + p.type() + "' is isotropic: give alpha, not alpha_u/alpha_v");
    if (allow_anisotropic && (p.has("alpha_u") || p.has("alpha_v") || p.child_named("alpha_u") ||
                              p.child_named("alpha_v"))) {
        if (p.has("alpha") || p.child_named("alpha"))
            throw SceneError(p.loc_of("alpha"), "give either alpha or alpha_u and alpha_v");
        r.alpha_u = scalar("alpha_u");
        r.alpha_v = scalar("alpha_v");
    } else {
        r.alpha_u = r.alpha_v = scalar("alpha");
    }
    return r;
}

// Mitsuba's principled and principledthin. A lobe exists when its parameter is given, unless
// as the number 0 (Mitsuba's rule); eta comes from `specular` where it is not given.
std::unique_ptr<BsdfNode> Loader::build_principled(const Properties& p, bool thin) {
    PrincipledParams pp;
    auto texture = [&](const std::string& name, float def) {
        return color_or_texture(p, name, Color(def));
    };
    auto lobe = [&](const std::string& name) -> TexturePtr {
        if (p.child_named(name)) return texture(name, 0.f);
        if (!p.has(name)) return nullptr;
        const Property* prop = p.find(name);
        if (prop->kind == Property::Kind::Float && prop->f == 0.0) return nullptr;
        return texture(name, 0.f);
    };
    pp.base_color = texture("base_color", 0.5f);
    pp.roughness = texture("roughness", 0.5f);
    pp.anisotropic = lobe("anisotropic");
    pp.spec_trans = lobe("spec_trans");
    pp.sheen = lobe("sheen");
    pp.sheen_tint = lobe("sheen_tint");
    pp.flatness = lobe("flatness");
    pp.spec_tint = lobe("spec_tint");
    auto rate = [&](const std::string& name) {
        float r = number(p, name, 1.f);
        if (!(r >= 0.f)) throw SceneError(p.loc_of(name), name + " must be >= 0");
        return r;
    };
    if (thin) {
        pp.diff_trans = lobe("diff_trans");
        pp.eta_texture = texture("eta", 1.5f);
        if (pp.eta_texture->is_constant() && !(pp.eta_texture->value.x > 0.f))
            throw SceneError(p.loc_of("eta"), "eta must be positive");
        // gilab picks the thin model's lobes by the macro normal's Fresnel term
        for (const char* n :
             {"specular_reflectance_sampling_rate", "specular_transmittance_sampling_rate",
              "diffuse_transmittance_sampling_rate", "diffuse_reflectance_sampling_rate"})
            rate(n);
        return make_principled_thin(pp);
    }
    pp.metallic = lobe("metallic");
    pp.clearcoat = lobe("clearcoat");
    pp.clearcoat_gloss = lobe("clearcoat_gloss");
    if (p.has("eta") && p.has("specular"))
        throw SceneError(p.loc_of("specular"), "give either eta or specular, not both");
    if (p.has("eta")) {
        pp.eta = number(p, "eta", 1.5f);
        if (!(pp.eta > 0.f)) throw SceneError(p.loc_of("eta"), "eta must be positive");
        if (pp.spec_trans && pp.eta == 1.f) pp.eta = 1.001f;
    } else {
        float specular = number(p, "specular", 0.5f);
        if (!(specular >= 0.f && specular < 12.5f))
            throw SceneError(p.loc_of("specular"), "specular must be in [0, 12.5)");
        if (pp.spec_trans && specular == 0.f) specular = 1e-3f;
        pp.eta = 2.f / (1.f - std::sqrt(0.08f * specular)) - 1.f;
    }
    pp.spec_rate = rate("main_specular_sampling_rate");
    pp.clearcoat_rate = rate("clearcoat_sampling_rate");
    pp.diffuse_rate = rate("diffuse_reflectance_sampling_rate");
    return make_principled(pp);
}

HairParams Loader::hair_params(const Properties& p) {
    HairParams hp;
    for (const char* name : {"longitudinal_roughness", "azimuthal_roughness"}) {
        float r = number(p, name, 0.3f);
        if (!(r >= 0.f && r <= 1.f))
            throw SceneError(p.loc_of(name), std::string(name) + " must be in [0, 1]");
        (name[0] == 'l' ? hp.longitudinal_roughness : hp.azimuthal_roughness) = r;
    }
    hp.scale_tilt = number(p, "scale_tilt", 2.f);
    if (!(std::abs(hp.scale_tilt) < 90.f))
        throw SceneError(p.loc_of("scale_tilt"), "scale_tilt is an angle in degrees, below 90");
    float int_ior = ior(p, "int_ior", "amber"), ext_ior = ior(p, "ext_ior", "air");
    if (int_ior == ext_ior)
        throw SceneError(p.loc_of("int_ior"), "hair needs int_ior different from ext_ior");
    hp.eta = int_ior / ext_ior;
    bool melanin = p.has("eumelanin") || p.has("pheomelanin");
    if (p.has("sigma_a") || p.child_named("sigma_a")) {
        if (melanin)
            throw SceneError(p.loc_of(p.has("eumelanin") ? "eumelanin" : "pheomelanin"),
                             "give either sigma_a or the melanin concentrations, not both");
        hp.sigma_a = color_or_texture(p, "sigma_a", Color(0.f));
        if (hp.sigma_a->is_constant() &&
            glm::min(hp.sigma_a->value.x, glm::min(hp.sigma_a->value.y, hp.sigma_a->value.z)) < 0.f)
            throw SceneError(p.loc_of("sigma_a"), "hair's sigma_a must be at least 0");
    }
    hp.eumelanin = number(p, "eumelanin", 1.3f);
    hp.pheomelanin = number(p, "pheomelanin", 0.2f);
    hp.scale = number(p, "scale", 1.f);
    if (!(hp.eumelanin >= 0.f && hp.pheomelanin >= 0.f && hp.scale >= 0.f))
        throw SceneError(p.loc_of(hp.scale < 0.f ? "scale" : "eumelanin"),
                         "melanin concentrations and scale must be at least 0");
    return hp;
}

int Loader::build_bsdf(const ChildObject& obj) {
    auto it = bsdf_memo_.find(obj.node);
    if (it != bsdf_memo_.end()) return it->second;
    if (obj.node->tag != "bsdf")
        throw SceneError(obj.loc, "expected a <bsdf>, but this names a <" + obj.node->tag + ">");
    Properties p = props(*obj.node);
    const std::string& type = p.type();
    const Registered<BsdfLoad>& registered = registered_type(
        bsdf_types(), type, p.legacy(), obj.node->loc, opts_.approximate_unsupported,
        "; --approximate-unsupported renders it as diffuse");
    auto nested = [&](size_t min, size_t max) {
        std::vector<ChildObject> kids = p.children("bsdf");
        if (kids.size() < min || kids.size() > max)
            throw SceneError(obj.node->loc,
                             "'" + type + "' needs " +
                                 (min == max ? std::to_string(min)
                                             : std::to_string(min) + " or " + std::to_string(max)) +
                                 " nested <bsdf>");
        std::vector<const BsdfNode*> out;
        for (const ChildObject& k : kids)
            out.push_back(scene_.bsdfs[build_bsdf(k)].get());
        return out;
    };
    auto texture = [&](const std::string& name, float def) {
        return color_or_texture(p, name, Color(def));
    };
    auto optional_texture = [&](const std::string& name) -> TexturePtr {
        return p.has(name) || p.child_named(name) ? texture(name, 1.f) : nullptr;
    };
    // 0.6 scales a reflectance, transmittance or opacity whose maximum exceeds 1 down to 0.99
    // (BSDF::ensureEnergyConservation, on unless ensureEnergyConservation is false); Mitsuba 3
    // keeps it as written.
    bool conserve = p.legacy() && p.get_bool("ensure_energy_conservation", true);
    auto conserving = [&](const std::string& name, TexturePtr t) -> TexturePtr {
        float max = t ? texture_max(*t) : 0.f;
        if (!conserve || !(max > 1.f)) return t;
        float s = 0.99f / max;
        warn(obj.node->loc.str() + ": '" + name + "' has a largest value of " +
             std::to_string(max) + "; as Mitsuba 0.6 does, it is scaled by " + std::to_string(s) +
             " (ensureEnergyConservation=false keeps it)");
        return scaled(*t, Color(s));
    };
    std::unique_ptr<BsdfNode> b;
    if (registered.load) {
        BsdfBuild build{*this, p, obj.node->loc, texture, optional_texture, conserving, nested};
        b = registered.load(build);
    } else { // not modelled, and --approximate-unsupported
        if (fallback_warned_.insert(type).second)
            warn(obj.node->loc.str() + ": BSDF \"" + type +
                 "\" is not modelled; --approximate-unsupported renders it as diffuse with its "
                 "diffuse reflectance (0.5 if none)");
        std::string name =
            p.has("diffuse_reflectance") || p.child_named("diffuse_reflectance")
                ? "diffuse_reflectance"
                : (p.has("reflectance") || p.child_named("reflectance") ? "reflectance"
                                                                        : "base_color");
        b = make_diffuse(texture(name, 0.5f));
        for (const ChildObject& c : p.children("bsdf"))
            build_bsdf(c); // validate nested ones
        p.mark_all_used();
    }
    finish(p);
    b->name = p.id().empty() ? type : p.id();
    write_signature(*obj.node, b->signature);
    int index = int(scene_.bsdfs.size());
    scene_.bsdfs.push_back(std::move(b));
    bsdf_memo_[obj.node] = index;
    return index;
}

} // namespace gilab
