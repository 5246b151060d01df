// BSDFs, textures and emitters.
#include "io/image_io.hpp"
#include "render/camera.hpp"
#include "scene/loader_internal.hpp"

#include "util/log.hpp"

#include <glm/gtc/matrix_transform.hpp>

namespace gilab {

namespace {
// Mitsuba BSDFs gilab does not model; they render as diffuse with one warning per type.
const std::set<std::string> kFallbackBsdfs = {
    "conductor",    "roughconductor", "dielectric", "thindielectric", "roughdielectric",
    "plastic",      "roughplastic",   "principled", "principledthin", "blendbsdf",
    "mask",         "bumpmap",        "normalmap",  "coating",        "roughcoating",
    "phong",        "ward",           "hk",         "difftrans",      "null",
    "polarizer",    "measured",       "pplastic",   "retarder",       "circular",
    "roughdiffuse", "irawan",         "dipole",     "sssbrdf",        "mixturebsdf"};
} // namespace

std::shared_ptr<const Texture> Loader::build_texture(const ChildObject& obj) {
    auto it = texture_memo_.find(obj.node);
    if (it != texture_memo_.end()) return it->second;
    if (obj.node->tag != "texture")
        throw SceneError(obj.loc, "expected a <texture>, but this names a <" + obj.node->tag + ">");
    Properties p = props(*obj.node);
    if (p.type() != "bitmap")
        throw SceneError(obj.node->loc, "texture type \"" + p.type() +
                                            "\" is not supported; gilab has \"bitmap\"");
    if (!p.has("filename"))
        throw SceneError(obj.node->loc, "<texture type=\"bitmap\"> needs a filename");
    std::string file = resolve_file(p.get_string("filename", ""), p.loc_of("filename"));
    bool raw = p.get_bool("raw", false);
    p.get_string("filter_type", "bilinear");
    p.get_string("wrap_mode", "repeat");
    auto tex = std::make_shared<Texture>(load_texture_image(file, raw, p.loc_of("filename")));
    finish(p);
    texture_memo_[obj.node] = tex;
    return tex;
}

std::shared_ptr<const Texture> Loader::color_or_texture(const Properties& p,
                                                        const std::string& name, Color def) {
    if (auto child = p.child_named(name)) return build_texture(*child);
    auto t = std::make_shared<Texture>();
    t->value = p.get_color(name, def);
    return t;
}

int Loader::build_bsdf(const ChildObject& obj) {
    auto it = bsdf_memo_.find(obj.node);
    if (it != bsdf_memo_.end()) return it->second;
    if (obj.node->tag != "bsdf")
        throw SceneError(obj.loc, "expected a <bsdf>, but this names a <" + obj.node->tag + ">");
    Properties p = props(*obj.node);
    Bsdf b;
    b.name = p.id().empty() ? p.type() : p.id();
    if (p.type() == "diffuse") {
        b.reflectance = color_or_texture(p, "reflectance", Color(0.5f));
        finish(p);
    } else if (p.type() == "twosided") {
        std::vector<ChildObject> kids = p.children("bsdf");
        if (kids.size() != 1)
            throw SceneError(obj.node->loc, "twosided needs exactly one nested <bsdf>");
        b.kind = Bsdf::Kind::TwoSided;
        b.child = build_bsdf(kids[0]);
        finish(p);
    } else if (kFallbackBsdfs.count(p.type())) {
        if (fallback_warned_.insert(p.type()).second)
            warn(obj.node->loc.str() + ": BSDF \"" + p.type() +
                 "\" is not modelled; rendering it as diffuse with its diffuse reflectance (0.5 if "
                 "none)");
        std::string name = p.has("diffuse_reflectance") ? "diffuse_reflectance" : "reflectance";
        if (p.child_named(name) || p.has(name))
            b.reflectance = color_or_texture(p, name, Color(0.5f));
        else
            b.reflectance = color_or_texture(p, "base_color", Color(0.5f));
        for (const ChildObject& c : p.children("bsdf"))
            build_bsdf(c); // validate nested ones
        p.mark_all_used();
    } else {
        throw SceneError(obj.node->loc,
                         "BSDF type \"" + p.type() +
                             "\" is unknown; gilab models diffuse "
                             "and twosided (other Mitsuba BSDFs fall back to diffuse)");
    }
    int index = int(scene_.bsdfs.size());
    scene_.bsdfs.push_back(std::move(b));
    bsdf_memo_[obj.node] = index;
    return index;
}

int Loader::build_emitter(const XmlNode& node, int shape) {
    Properties p = props(node);
    Emitter e;
    e.name = p.id().empty() ? p.type() : p.id();
    const std::string& type = p.type();
    glm::mat4 to_world = p.get_transform("to_world", glm::mat4(1.f));
    e.sampling_weight = p.get_float("sampling_weight", 1.f);
    if (!(e.sampling_weight >= 0.f))
        throw SceneError(p.loc_of("sampling_weight"), "sampling_weight must be >= 0");
    auto check_color = [&](const std::string& name, Color c) {
        if (c.x < 0.f || c.y < 0.f || c.z < 0.f)
            warn(p.loc_of(name).str() + ": " + name + " has negative components");
        return c;
    };
    if (type == "area") {
        if (shape < 0) throw SceneError(node.loc, "an area emitter must be attached to a shape");
        e.kind = Emitter::Kind::Area;
        e.shape = shape;
        if (auto child = p.child_named("radiance")) {
            e.radiance_texture = build_texture(*child);
            e.radiance = e.radiance_texture->value;
        } else {
            e.radiance = check_color("radiance", p.get_color("radiance", Color(1.f)));
        }
    } else if (type == "point" || type == "spot") {
        e.kind = type == "point" ? Emitter::Kind::Point : Emitter::Kind::Spot;
        e.intensity = check_color("intensity", p.get_color("intensity", Color(1.f)));
        e.position = p.has("position") ? p.get_point("position", Vec3(0.f)) : Vec3(to_world[3]);
        if (type == "spot") {
            e.direction = glm::normalize(Vec3(to_world[2]));
            e.axis_x = glm::normalize(Vec3(to_world[0]));
            e.axis_y = glm::normalize(Vec3(to_world[1]));
            if (auto tex = p.child_named("texture")) e.texture = build_texture(*tex);
            float cutoff = p.get_float("cutoff_angle", 20.f);
            float beam = p.get_float("beam_width", cutoff * 0.75f);
            if (!(cutoff > 0.f && cutoff <= 180.f) || !(beam > 0.f && beam <= cutoff))
                throw SceneError(node.loc,
                                 "spot needs 0 < beam_width <= cutoff_angle <= 180 degrees");
            e.cutoff = glm::radians(cutoff);
            e.beam_width = glm::radians(beam);
            e.cos_cutoff = std::cos(e.cutoff);
            e.cos_falloff_start = std::cos(e.beam_width);
        }
    } else if (type == "projector") {
        e.kind = Emitter::Kind::Projector;
        e.texture = color_or_texture(p, "irradiance", Color(1.f));
        e.scale = p.get_float("scale", 1.f);
        e.position = Vec3(to_world[3]);
        e.direction = glm::normalize(Vec3(to_world[2]));
        e.axis_x = glm::normalize(Vec3(to_world[0]));
        e.axis_y = glm::normalize(Vec3(to_world[1]));
        Camera frustum; // the projector shares the perspective camera's fov conventions
        float fov;
        std::string axis = p.get_string("fov_axis", "x");
        if (p.has("fov")) {
            fov = p.get_float("fov", 0.f);
        } else { // Mitsuba: a 35 mm focal length, measured along the film's diagonal
            std::string fl = p.get_string("focal_length", "50mm");
            float mm = float(parse_float(fl.substr(0, fl.find("mm")), p.loc_of("focal_length")));
            fov = glm::degrees(2.f * std::atan(std::sqrt(36.f * 36.f + 24.f * 24.f) / (2.f * mm)));
            axis = "diagonal";
        }
        if (!(fov > 0.f && fov < 180.f))
            throw SceneError(p.loc_of("fov"), "projector fov must be in (0, 180) degrees");
        int w = e.texture->is_constant() ? 1 : e.texture->width,
            h = e.texture->is_constant() ? 1 : e.texture->height;
        try {
            frustum.setup(glm::mat4(1.f), fov, axis, w, h);
        } catch (const Error& err) {
            throw SceneError(p.loc_of("fov_axis"), err.what());
        }
        e.tan_x = frustum.tan_half_x;
        e.tan_y = frustum.tan_half_y;
    } else if (type == "constant") {
        e.kind = Emitter::Kind::Constant;
        e.radiance = check_color("radiance", p.get_color("radiance", Color(1.f)));
    } else if (type == "directional") {
        e.kind = Emitter::Kind::Directional;
        e.irradiance = check_color("irradiance", p.get_color("irradiance", Color(1.f)));
        Vec3 d = p.has("direction") ? p.get_vector("direction", Vec3(0, 0, 1)) : Vec3(to_world[2]);
        if (glm::length(d) == 0.f)
            throw SceneError(node.loc, "directional emitter needs a nonzero direction");
        e.direction = glm::normalize(d);
    } else {
        throw SceneError(node.loc, "emitter type \"" + type +
                                       "\" is not supported; expected area, point, "
                                       "spot, projector, constant or directional");
    }
    finish(p);
    scene_.emitters.push_back(std::move(e));
    return int(scene_.emitters.size()) - 1;
}

} // namespace gilab
