// Textures and emitters.
#include "io/image_io.hpp"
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

using P = ElementParam;
const P kToUv{"to_uv", "transform", "identity", "maps the texture coordinates"};

Texture::Wrap wrap_mode(const Properties& p, const std::string& name, const std::string& def) {
    std::string wrap = p.get_string(name, def);
    if (wrap == "repeat") return Texture::Wrap::Repeat;
    if (wrap == "mirror") return Texture::Wrap::Mirror;
    if (wrap == "clamp") return Texture::Wrap::Clamp;
    // 0.6's zero and one, also called black and white
    if (p.legacy() && (wrap == "zero" || wrap == "black")) return Texture::Wrap::Zero;
    if (p.legacy() && (wrap == "one" || wrap == "white")) return Texture::Wrap::One;
    throw SceneError(p.loc_of(name), name + " must be repeat, mirror or clamp" +
                                         (p.legacy() ? ", zero (black) or one (white)" : ""));
}

// A colour an emitter gives, with a warning when it has negative components.
Color checked(const Properties& p, const std::string& name, Color c) {
    if (c.x < 0.f || c.y < 0.f || c.z < 0.f)
        warn(p.loc_of(name).str() + ": " + name + " has negative components");
    return c;
}

const P kSamplingWeight{"sampling_weight", "float", "1", "relative probability of being sampled"};
const P kUnplaced{"to_world", "transform", "identity",
                  "accepted; unused (the light does not depend on where it is placed)"};
const P kPosition{"position", "point", "(to_world's origin)", "where it is"};

using EmitterR = Registered<EmitterLoad>;
const std::vector<EmitterR> kEmitters = {
    {{"emitter",
      "area",
      "light from the surface of the shape it is nested in",
      true,
      false,
      {{"radiance", "rgb or texture", "1", "emitted radiance"}, kSamplingWeight, kUnplaced}},
     [](EmitterBuild& b) {
         if (b.shape < 0)
             throw SceneError(b.node.loc, "an area emitter must be attached to a shape");
         b.e.kind = Emitter::Kind::Area;
         b.e.shape = b.shape;
         if (auto child = b.p.child_named("radiance")) {
             b.e.radiance_texture = b.loader.uv_texture(*child, "an emitter's radiance");
             b.e.radiance = b.e.radiance_texture->value;
         } else {
             b.e.radiance = checked(b.p, "radiance", b.p.get_color("radiance", Color(1.f)));
         }
     }},
    {{"emitter",
      "point",
      "an isotropic point light",
      true,
      false,
      {{"intensity", "rgb", "1", "radiant intensity"}, kPosition, kToWorldParam, kSamplingWeight}},
     [](EmitterBuild& b) {
         b.e.kind = Emitter::Kind::Point;
         b.e.intensity = checked(b.p, "intensity", b.p.get_color("intensity", Color(1.f)));
         b.e.position =
             b.p.has("position") ? b.p.get_point("position", Vec3(0.f)) : Vec3(b.to_world[3]);
     }},
    {{"emitter",
      "spot",
      "a spot light along +z of to_world",
      true,
      false,
      {{"intensity", "rgb", "1", "radiant intensity on the axis"},
       kPosition,
       {"cutoff_angle", "float", "20", "half-angle of the cone, degrees"},
       {"beam_width", "float", "cutoff_angle x 3/4", "where the falloff starts, degrees"},
       {"texture", "texture", "(none)", "modulates the intensity over the cone"},
       kToWorldParam,
       kSamplingWeight}},
     [](EmitterBuild& b) {
         const Properties& p = b.p;
         Emitter& e = b.e;
         e.kind = Emitter::Kind::Spot;
         e.intensity = checked(p, "intensity", p.get_color("intensity", Color(1.f)));
         e.position = p.has("position") ? p.get_point("position", Vec3(0.f)) : Vec3(b.to_world[3]);
         e.direction = glm::normalize(Vec3(b.to_world[2]));
         e.axis_x = glm::normalize(Vec3(b.to_world[0]));
         e.axis_y = glm::normalize(Vec3(b.to_world[1]));
         if (auto tex = p.child_named("texture"))
             e.texture = b.loader.uv_texture(*tex, "a spot's texture");
         float cutoff = p.get_float("cutoff_angle", 20.f);
         float beam = p.get_float("beam_width", cutoff * 0.75f);
         if (!(cutoff > 0.f && cutoff <= 180.f) || !(beam > 0.f && beam <= cutoff))
             throw SceneError(b.node.loc,
                              "spot needs 0 < beam_width <= cutoff_angle <= 180 degrees");
         e.cutoff = glm::radians(cutoff);
         e.beam_width = glm::radians(beam);
         e.cos_cutoff = std::cos(e.cutoff);
         e.cos_falloff_start = std::cos(e.beam_width);
     }},
    {{"emitter",
      "projector",
      "a texture projected along +z of to_world",
      true,
      false,
      {{"irradiance", "texture", "1", "the projected image"},
       {"scale", "float", "1", "scales it"},
       {"fov", "float", "(from focal_length)", "field of view, degrees"},
       {"fov_axis", "string", "x", "as the sensors'"},
       {"focal_length", "string", "50mm", "as the sensors'"},
       kToWorldParam,
       kSamplingWeight}},
     [](EmitterBuild& b) {
         const Properties& p = b.p;
         Emitter& e = b.e;
         e.kind = Emitter::Kind::Projector;
         if (auto tex = p.child_named("irradiance"))
             b.loader.uv_texture(*tex, "a projector's image");
         e.texture = b.loader.color_or_texture(p, "irradiance", Color(1.f));
         e.scale = p.get_float("scale", 1.f);
         e.position = Vec3(b.to_world[3]);
         e.direction = glm::normalize(Vec3(b.to_world[2]));
         e.axis_x = glm::normalize(Vec3(b.to_world[0]));
         e.axis_y = glm::normalize(Vec3(b.to_world[1]));
         Camera frustum; // the projector shares the perspective camera's fov conventions
         float fov;
         std::string axis;
         b.loader.field_of_view(p, fov, axis);
         int w = e.texture->is_constant() ? 1 : e.texture->width,
             h = e.texture->is_constant() ? 1 : e.texture->height;
         try {
             frustum.setup(glm::mat4(1.f), fov, axis, w, h);
         } catch (const Error& err) {
             throw SceneError(p.loc_of("fov_axis"), err.what());
         }
         e.tan_x = frustum.tan_half_x;
         e.tan_y = frustum.tan_half_y;
     }},
    {{"emitter",
      "constant",
      "uniform light from every direction",
      true,
      false,
      {{"radiance", "rgb", "1", "radiance"}, kSamplingWeight, kUnplaced}},
     [](EmitterBuild& b) {
         b.environment();
         b.e.kind = Emitter::Kind::Constant;
         b.e.radiance = checked(b.p, "radiance", b.p.get_color("radiance", Color(1.f)));
     }},
    {{"emitter",
      "envmap",
      "an environment map (latitude-longitude image)",
      true,
      false,
      {kFilenameParam,
       {"scale", "float", "1", "scales the radiance"},
       kToWorldParam,
       {"mis_compensation", "boolean", "false", "accepted"},
       kSamplingWeight}},
     [](EmitterBuild& b) {
         const Properties& p = b.p;
         b.environment();
         b.e.kind = Emitter::Kind::Envmap;
         if (!p.has("filename")) throw SceneError(b.node.loc, "envmap needs a filename");
         std::string file =
             b.loader.resolve_file(p.get_string("filename", ""), p.loc_of("filename"));
         Texture image = bitmap(b.loader.texture_image(file, {}, p.loc_of("filename")));
         float scale = p.get_float("scale", 1.f);
         if (!(scale >= 0.f)) throw SceneError(p.loc_of("scale"), "envmap scale must be >= 0");
         p.get_bool("mis_compensation", false);
         b.e.envmap = std::make_shared<EnvMap>(std::move(image), scale, glm::mat3(b.to_world));
     }},
    {{"emitter",
      "directional",
      "a distant light",
      true,
      false,
      {{"irradiance", "rgb", "1", "irradiance on a surface facing it"},
       {"direction", "vector", "(to_world's +z)", "where the light travels"},
       kToWorldParam,
       kSamplingWeight}},
     [](EmitterBuild& b) {
         const Properties& p = b.p;
         b.e.kind = Emitter::Kind::Directional;
         b.e.irradiance = checked(p, "irradiance", p.get_color("irradiance", Color(1.f)));
         Vec3 d =
             p.has("direction") ? p.get_vector("direction", Vec3(0, 0, 1)) : Vec3(b.to_world[2]);
         if (glm::length(d) == 0.f)
             throw SceneError(b.node.loc, "directional emitter needs a nonzero direction");
         b.e.direction = glm::normalize(d);
     }},
    {{"emitter", "sunsky", "Mitsuba's sun and sky model", false}},
    {{"emitter", "sun", "Mitsuba's sun model (0.6)", false}},
    {{"emitter", "sky", "Mitsuba's sky model (0.6)", false}},
    {{"emitter", "collimated", "0.6's collimated beam", false}},
};

using TextureR = Registered<TextureLoad>;
const std::vector<TextureR> kTextures = {
    {{"texture",
      "bitmap",
      "an image, bilinear or nearest",
      true,
      false,
      {kFilenameParam,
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
       kToUv}},
     [](TextureBuild& b) -> std::shared_ptr<const Texture> {
         const Properties& p = b.p;
         if (!p.has("filename"))
             throw SceneError(b.loc, "<texture type=\"bitmap\"> needs a filename");
         std::string file =
             b.loader.resolve_file(p.get_string("filename", ""), p.loc_of("filename"));
         TextureDecode decode;
         if (p.get_bool("raw", false)) decode.curve = TextureDecode::Curve::Linear;
         std::string filter = p.get_string("filter_type", p.legacy() ? "ewa" : "bilinear");
         if (p.legacy()) b.loader.legacy_bitmap(p, filter, decode);
         b.tex = bitmap(b.loader.texture_image(file, decode, p.loc_of("filename")));
         if (filter != "bilinear" && filter != "nearest")
             throw SceneError(p.loc_of("filter_type"), "filter_type must be bilinear or nearest");
         b.tex.nearest = filter == "nearest";
         std::string both = p.get_string("wrap_mode", "repeat");
         b.tex.wrap_u = b.tex.wrap_v = wrap_mode(p, "wrap_mode", "repeat");
         if (p.legacy()) { // 0.6's wrapModeU and wrapModeV, wrapMode their default
             b.tex.wrap_u = wrap_mode(p, "wrap_mode_u", both);
             b.tex.wrap_v = wrap_mode(p, "wrap_mode_v", both);
         }
         p.get_string("format", "variant"); // storage precision: gilab keeps 32-bit floats
         return nullptr;
     }},
    {{"texture",
      "checkerboard",
      "two colours in a checker pattern",
      true,
      false,
      {{"color0", "rgb or texture", "0.4", "one colour"},
       {"color1", "rgb or texture", "0.2", "the other"},
       kToUv}},
     [](TextureBuild& b) -> std::shared_ptr<const Texture> {
         b.tex.kind = Texture::Kind::Checkerboard;
         b.tex.color0 = b.loader.color_or_texture(b.p, "color0", Color(0.4f));
         b.tex.color1 = b.loader.color_or_texture(b.p, "color1", Color(0.2f));
         b.tex.value = 0.5f * (b.tex.color0->value + b.tex.color1->value);
         return nullptr;
     }},
    {{"texture",
      "mesh_attribute",
      "a PLY mesh's attribute at the shading point",
      true,
      false,
      {{"name", "string", "(required)", "vertex_NAME or face_NAME"},
       {"scale", "float", "1", "scales it"}}},
     [](TextureBuild& b) -> std::shared_ptr<const Texture> {
         // Mitsuba's attribute of the shape being shaded; gilab reads PLY colours
         const Properties& p = b.p;
         b.tex.kind = Texture::Kind::MeshAttribute;
         std::string name = p.get_string("name", "");
         bool face = name.rfind("face_", 0) == 0;
         if (!face && name.rfind("vertex_", 0) != 0)
             throw SceneError(p.has("name") ? p.loc_of("name") : b.loc,
                              "mesh_attribute name \"" + name +
                                  "\" names no mesh attribute; expected vertex_NAME or face_NAME "
                                  "(vertex_color, face_color, or a PLY property group NAME_0..)");
         b.tex.attribute = name;
         b.tex.face_attribute = face;
         b.tex.scale = Color(p.get_float("scale", 1.f));
         b.tex.value = 0.5f * b.tex.scale; // a stand-in mean; only light power estimates read it
         return nullptr;
     }},
    {{"texture",
      "rawconstant",
      "a constant, without colour conversion",
      true,
      false,
      {{"value", "rgb, float or vector", "1", "the value"}}},
     [](TextureBuild& b) -> std::shared_ptr<const Texture> {
         const Properties& p = b.p;
         b.tex.value = p.has("value") && p.find("value")->kind == Property::Kind::Vector
                           ? p.get_vector("value", Vec3(0.f))
                           : p.get_color("value", Color(1.f));
         return nullptr;
     }},
    {{"texture",
      "scale",
      "0.6: a nested texture (or value) times a colour",
      true,
      true,
      {{"value", "rgb", "(a nested texture)", "the value, instead of a nested texture"},
       {"scale", "rgb", "1", "the factor, positive"}}},
     [](TextureBuild& b) -> std::shared_ptr<const Texture> {
         // 0.6's scale: a nested texture (or `value`) times a colour or a number
         const Properties& p = b.p;
         std::vector<ChildObject> nested = p.children("texture");
         if (nested.size() + p.has("value") != 1)
             throw SceneError(b.loc,
                              "<texture type=\"scale\"> needs one nested texture or a value");
         std::shared_ptr<const Texture> inner = nested.empty()
                                                    ? Texture::constant(p.get_color("value", {}))
                                                    : b.loader.build_texture(nested[0]);
         Color s = p.get_color("scale", Color(1.f));
         if (!(std::min({s.x, s.y, s.z}) > 0.f))
             throw SceneError(p.loc_of("scale"), "scale must be positive (as in Mitsuba 0.6)");
         return scaled(*inner, s);
     }},
    {{"texture", "vertexcolors", "0.6: the mesh's vertex colours", true, true},
     [](TextureBuild& b) -> std::shared_ptr<const Texture> {
         b.tex.kind = Texture::Kind::MeshAttribute;
         b.tex.attribute = "vertex_color";
         b.tex.value = Color(0.5f);
         return nullptr;
     }},
    {{"texture", "gridtexture", "0.6's grid texture", false, true}},
    {{"texture", "wireframe", "0.6's wireframe texture", false, true}},
    {{"texture", "curvature", "0.6's curvature texture", false, true}},
};

} // namespace

const std::vector<Registered<TextureLoad>>& texture_types() { return kTextures; }
const std::vector<Registered<EmitterLoad>>& emitter_types() { return kEmitters; }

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
    const TextureLoad load =
        registered_type(texture_types(), p.type(), p.legacy(), obj.node->loc).load;
    auto tex = std::make_shared<Texture>();
    TextureBuild build{*this, p, obj.node->loc, *tex};
    if (std::shared_ptr<const Texture> whole = load(build)) { // a texture of its own making
        finish(p);
        return texture_memo_[obj.node] = whole;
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
    const EmitterLoad load = registered_type(emitter_types(), p.type(), p.legacy(), node.loc).load;
    glm::mat4 to_world = p.get_transform("to_world", glm::mat4(1.f));
    e.sampling_weight = p.get_float("sampling_weight", 1.f);
    if (!(e.sampling_weight >= 0.f))
        throw SceneError(p.loc_of("sampling_weight"), "sampling_weight must be >= 0");
    auto environment = [&] {
        // As in Mitsuba 0.6 and 3: escaped rays see one environment, whose density light
        // sampling's MIS weights use (a second one's would be left out of them: a biased image).
        if (environment_ && environment_ != &node)
            throw SceneError(node.loc, "the scene may only contain one environment emitter "
                                       "(constant or envmap); the first is at " +
                                           environment_->loc.str());
        environment_ = &node;
    };
    EmitterBuild build{*this, node, p, e, to_world, shape, environment};
    load(build);
    // where its light starts: an area emitter's shape's outside, else a nested <medium>
    if (shape >= 0)
        e.medium = scene_.shapes[size_t(shape)].exterior;
    else
        e.medium = nested_medium(p, "an emitter");
    finish(p);
    scene_.emitters.push_back(std::move(e));
    return int(scene_.emitters.size()) - 1;
}

} // namespace gilab
