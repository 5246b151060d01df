// Textures and emitters.
#include "io/image_io.hpp"
#include "load/element_types.hpp"
#include "load/loader_internal.hpp"
#include "model/camera.hpp"

#include "util/log.hpp"

#include <glm/gtc/matrix_transform.hpp>

namespace gilab {

namespace {
Texture bitmap(DecodedTexture&& image) {
    Texture t;
    t.kind = Texture::Kind::Bitmap;
    t.width = image.width;
    t.height = image.height;
    t.pixels = std::move(image.pixels);
    t.value = image.mean;
    return t;
}
} // namespace

// A copy of t with every value times s (0.6's scale texture), baked into its texels.
std::shared_ptr<const Texture> scaled(const Texture& t, Color s) {
    auto c = std::make_shared<Texture>(t);
    c->value *= s;
    for (Color& px : c->pixels)
        px *= s;
    if (c->kind == Texture::Kind::MeshAttribute) c->scale *= s;
    if (c->kind == Texture::Kind::Checkerboard) {
        c->color0 = scaled(*c->color0, s);
        c->color1 = scaled(*c->color1, s);
    }
    return c;
}

// The largest channel value the texture takes (0.6's getMaximum().max()); a mesh attribute's
// colours are taken to be at most its scale.
float texture_max(const Texture& t) {
    auto max3 = [](Color c) { return std::max({c.x, c.y, c.z}); };
    switch (t.kind) {
    case Texture::Kind::Bitmap: {
        float m = 0.f;
        for (const Color& px : t.pixels)
            m = std::max(m, max3(px));
        return m;
    }
    case Texture::Kind::Checkerboard:
        return std::max(texture_max(*t.color0), texture_max(*t.color1));
    case Texture::Kind::MeshAttribute:
        return max3(t.scale);
    default:
        return max3(t.value);
    }
}

std::shared_ptr<const Texture> Loader::build_texture(const ChildObject& obj) {
    auto it = texture_memo_.find(obj.node);
    if (it != texture_memo_.end()) return it->second;
    if (obj.node->tag != "texture")
        throw SceneError(obj.loc, "expected a <texture>, but this names a <" + obj.node->tag + ">");
    Properties p = props(*obj.node);
    element_type("texture", p.type(), p.legacy(), obj.node->loc);
    auto tex = std::make_shared<Texture>();
    if (p.type() == "bitmap") {
        if (!p.has("filename"))
            throw SceneError(obj.node->loc, "<texture type=\"bitmap\"> needs a filename");
        std::string file = resolve_file(p.get_string("filename", ""), p.loc_of("filename"));
        TextureDecode decode;
        if (p.get_bool("raw", false)) decode.curve = TextureDecode::Curve::Linear;
        std::string filter = p.get_string("filter_type", p.legacy() ? "ewa" : "bilinear");
        if (p.legacy()) legacy_bitmap(p, filter, decode);
        *tex = bitmap(load_texture_image(file, decode, p.loc_of("filename")));
        if (filter != "bilinear" && filter != "nearest")
            throw SceneError(p.loc_of("filter_type"), "filter_type must be bilinear or nearest");
        tex->nearest = filter == "nearest";
        auto wrap_mode = [&](const std::string& name, const std::string& def) {
            std::string wrap = p.get_string(name, def);
            if (wrap == "repeat") return Texture::Wrap::Repeat;
            if (wrap == "mirror") return Texture::Wrap::Mirror;
            if (wrap == "clamp") return Texture::Wrap::Clamp;
            // 0.6's zero and one, also called black and white
            if (p.legacy() && (wrap == "zero" || wrap == "black")) return Texture::Wrap::Zero;
            if (p.legacy() && (wrap == "one" || wrap == "white")) return Texture::Wrap::One;
            throw SceneError(p.loc_of(name),
                             name + " must be repeat, mirror or clamp" +
                                 (p.legacy() ? ", zero (black) or one (white)" : ""));
        };
        std::string both = p.get_string("wrap_mode", "repeat");
        tex->wrap_u = tex->wrap_v = wrap_mode("wrap_mode", "repeat");
        if (p.legacy()) { // 0.6's wrapModeU and wrapModeV, wrapMode their default
            tex->wrap_u = wrap_mode("wrap_mode_u", both);
            tex->wrap_v = wrap_mode("wrap_mode_v", both);
        }
        p.get_string("format", "variant"); // storage precision: gilab keeps 32-bit floats
    } else if (p.type() == "checkerboard") {
        tex->kind = Texture::Kind::Checkerboard;
        tex->color0 = color_or_texture(p, "color0", Color(0.4f));
        tex->color1 = color_or_texture(p, "color1", Color(0.2f));
        tex->value = 0.5f * (tex->color0->value + tex->color1->value);
    } else if (p.type() == "mesh_attribute") {
        // Mitsuba's attribute of the shape being shaded; gilab reads PLY colours
        tex->kind = Texture::Kind::MeshAttribute;
        std::string name = p.get_string("name", "");
        bool face = name.rfind("face_", 0) == 0;
        if (!face && name.rfind("vertex_", 0) != 0)
            throw SceneError(p.has("name") ? p.loc_of("name") : obj.node->loc,
                             "mesh_attribute name \"" + name +
                                 "\" names no mesh attribute; expected vertex_NAME or face_NAME "
                                 "(vertex_color, face_color, or a PLY property group NAME_0..)");
        tex->attribute = name;
        tex->face_attribute = face;
        tex->scale = Color(p.get_float("scale", 1.f));
        tex->value = 0.5f * tex->scale; // a stand-in mean; only light power estimates read it
    } else if (p.legacy() && p.type() == "vertexcolors") { // 0.6's name for the mesh's colours
        tex->kind = Texture::Kind::MeshAttribute;
        tex->attribute = "vertex_color";
        tex->value = Color(0.5f);
    } else if (p.legacy() && p.type() == "scale") {
        // 0.6's scale: a nested texture (or `value`) times a colour or a number
        std::vector<ChildObject> nested = p.children("texture");
        if (nested.size() + p.has("value") != 1)
            throw SceneError(obj.node->loc,
                             "<texture type=\"scale\"> needs one nested texture or a value");
        std::shared_ptr<const Texture> inner =
            nested.empty() ? Texture::constant(p.get_color("value", {})) : build_texture(nested[0]);
        Color s = p.get_color("scale", Color(1.f));
        if (!(std::min({s.x, s.y, s.z}) > 0.f))
            throw SceneError(p.loc_of("scale"), "scale must be positive (as in Mitsuba 0.6)");
        finish(p);
        return texture_memo_[obj.node] = scaled(*inner, s);
    } else if (p.type() == "rawconstant") { // Mitsuba's constant without colour conversion
        tex->value = p.has("value") && p.find("value")->kind == Property::Kind::Vector
                         ? p.get_vector("value", Vec3(0.f))
                         : p.get_color("value", Color(1.f));
    } else {
        throw SceneError(obj.node->loc,
                         "texture type \"" + p.type() + "\" is registered but not loaded (a bug)");
    }
    bool has_uv = !tex->is_constant() && tex->kind != Texture::Kind::MeshAttribute;
    if (!has_uv && p.mentions("to_uv"))
        throw SceneError(p.loc_of("to_uv"), "a constant texture has no to_uv");
    if (has_uv && p.has("to_uv")) {
        glm::mat4 m = p.get_transform("to_uv", glm::mat4(1.f));
        tex->to_uv = glm::mat3(glm::vec3(m[0][0], m[0][1], 0.f), glm::vec3(m[1][0], m[1][1], 0.f),
                               glm::vec3(m[3][0], m[3][1], 1.f));
        tex->transformed = true;
    }
    finish(p);
    texture_memo_[obj.node] = tex;
    return tex;
}

// A 0.6 bitmap's own parameters. Its filters become gilab's lookups: EWA and trilinear
// filtering prefilter the texture over a pixel's footprint, which gilab's pixel samples
// integrate instead (bilinear lookups, as Mitsuba 3 has them; README, "Differences").
void Loader::legacy_bitmap(const Properties& p, std::string& filter, TextureDecode& decode) {
    for (char& ch : filter) // 0.6 reads the filter's name in either case
        ch = char(std::tolower(static_cast<unsigned char>(ch)));
    if (filter == "ewa" || filter == "trilinear")
        filter = "bilinear";
    else if (filter != "bilinear" && filter != "nearest")
        throw SceneError(p.loc_of("filter_type"),
                         "filterType must be ewa, trilinear, bilinear or nearest (Mitsuba 0.6)");
    if (!(p.get_float("max_anisotropy", 20.f) > 0.f))
        throw SceneError(p.loc_of("max_anisotropy"), "maxAnisotropy must be positive");
    p.get_bool("cache", false); // 0.6's MIP map cache file: gilab makes no MIP map
    if (p.has("gamma")) {
        float g = p.get_float("gamma", 0.f);
        if (g == 1.f)
            decode.curve = TextureDecode::Curve::Linear;
        else if (g == -1.f)
            decode.curve = TextureDecode::Curve::Srgb;
        else if (g > 0.f && std::isfinite(g)) {
            decode.curve = TextureDecode::Curve::Power;
            decode.gamma = g;
        } else if (g != 0.f) // 0 is 0.6's "from the file"
            throw SceneError(p.loc_of("gamma"),
                             "gamma must be positive, -1 (sRGB) or 0 (the file's own)");
    }
    if (p.has("channel")) { // found in the image by its name when it is read
        std::string c = p.get_string("channel", "");
        for (char& ch : c)
            ch = char(std::tolower(static_cast<unsigned char>(ch)));
        if (c.size() != 1 || std::string("rgbaxyz").find(c[0]) == std::string::npos)
            throw SceneError(p.loc_of("channel"), "channel must be r, g, b, a, x, y or z");
        decode.channel = c[0];
    }
}

std::shared_ptr<const Texture> Loader::uv_texture(const ChildObject& obj, const char* what) {
    std::shared_ptr<const Texture> t = build_texture(obj);
    if (t->reads_mesh())
        throw SceneError(obj.loc, std::string("a mesh_attribute cannot be ") + what +
                                      ": only a BSDF sees the mesh at a hit");
    return t;
}

std::shared_ptr<const Texture> Loader::color_or_texture(const Properties& p,
                                                        const std::string& name, Color def) {
    if (auto child = p.child_named(name)) return build_texture(*child);
    auto t = std::make_shared<Texture>();
    t->value = p.get_color(name, def);
    return t;
}

int Loader::build_emitter(const XmlNode& node, int shape) {
    Properties p = props(node);
    Emitter e;
    e.name = p.id().empty() ? p.type() : p.id();
    const std::string& type = p.type();
    element_type("emitter", type, p.legacy(), node.loc);
    glm::mat4 to_world = p.get_transform("to_world", glm::mat4(1.f));
    e.sampling_weight = p.get_float("sampling_weight", 1.f);
    if (!(e.sampling_weight >= 0.f))
        throw SceneError(p.loc_of("sampling_weight"), "sampling_weight must be >= 0");
    auto check_color = [&](const std::string& name, Color c) {
        if (c.x < 0.f || c.y < 0.f || c.z < 0.f)
            warn(p.loc_of(name).str() + ": " + name + " has negative components");
        return c;
    };
    if (type == "constant" || type == "envmap") {
        // As in Mitsuba 0.6 and 3: escaped rays see one environment, whose density light
        // sampling's MIS weights use (a second one's would be left out of them: a biased image).
        if (environment_ && environment_ != &node)
            throw SceneError(node.loc, "the scene may only contain one environment emitter "
                                       "(constant or envmap); the first is at " +
                                           environment_->loc.str());
        environment_ = &node;
    }
    if (type == "area") {
        if (shape < 0) throw SceneError(node.loc, "an area emitter must be attached to a shape");
        e.kind = Emitter::Kind::Area;
        e.shape = shape;
        if (auto child = p.child_named("radiance")) {
            e.radiance_texture = uv_texture(*child, "an emitter's radiance");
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
            if (auto tex = p.child_named("texture"))
                e.texture = uv_texture(*tex, "a spot's texture");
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
        if (auto tex = p.child_named("irradiance")) uv_texture(*tex, "a projector's image");
        e.texture = color_or_texture(p, "irradiance", Color(1.f));
        e.scale = p.get_float("scale", 1.f);
        e.position = Vec3(to_world[3]);
        e.direction = glm::normalize(Vec3(to_world[2]));
        e.axis_x = glm::normalize(Vec3(to_world[0]));
        e.axis_y = glm::normalize(Vec3(to_world[1]));
        Camera frustum; // the projector shares the perspective camera's fov conventions
        float fov;
        std::string axis;
        field_of_view(p, fov, axis);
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
    } else if (type == "envmap") {
        e.kind = Emitter::Kind::Envmap;
        if (!p.has("filename")) throw SceneError(node.loc, "envmap needs a filename");
        std::string file = resolve_file(p.get_string("filename", ""), p.loc_of("filename"));
        Texture image = bitmap(load_texture_image(file, {}, p.loc_of("filename")));
        float scale = p.get_float("scale", 1.f);
        if (!(scale >= 0.f)) throw SceneError(p.loc_of("scale"), "envmap scale must be >= 0");
        p.get_bool("mis_compensation", false);
        e.envmap = std::make_shared<EnvMap>(std::move(image), scale, glm::mat3(to_world));
    } else if (type == "directional") {
        e.kind = Emitter::Kind::Directional;
        e.irradiance = check_color("irradiance", p.get_color("irradiance", Color(1.f)));
        Vec3 d = p.has("direction") ? p.get_vector("direction", Vec3(0, 0, 1)) : Vec3(to_world[2]);
        if (glm::length(d) == 0.f)
            throw SceneError(node.loc, "directional emitter needs a nonzero direction");
        e.direction = glm::normalize(d);
    } else {
        throw SceneError(node.loc,
                         "emitter type \"" + type + "\" is registered but not loaded (a bug)");
    }
    finish(p);
    scene_.emitters.push_back(std::move(e));
    return int(scene_.emitters.size()) - 1;
}

} // namespace gilab
