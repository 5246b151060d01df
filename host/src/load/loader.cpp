#include "load/loader_internal.hpp"

#include "io/image_io.hpp"
#include "util/log.hpp"

#include <algorithm>
#include <filesystem>
#include <functional>

namespace fs = std::filesystem;

namespace gilab {

Loader::Loader(const XmlScene& xml, const LoadOptions& opts, Scene& scene)
    : xml_(xml), opts_(opts), scene_(scene), prefetch_(xml) {
    scene_.source_files = xml.files;
    collect_ids(xml.root);
    refuse_reference_cycles(xml.root);
}

void Loader::collect_ids(const XmlNode& n) {
    for (const XmlNode& c : n.children) {
        if (c.tag != "ref")
            for (const auto& [k, v] : c.attrs)
                if (k == "id") {
                    if (ids_.count(v))
                        throw SceneError(c.loc, "id \"" + v + "\" is used twice (first at " +
                                                    ids_[v]->loc.str() + ")");
                    ids_[v] = &c;
                }
        collect_ids(c);
    }
}

// A <ref> back to an element that contains it would send every builder around the loop
// without end: refused up front, naming each element of the cycle.
void Loader::refuse_reference_cycles(const XmlNode& root) const {
    std::vector<const XmlNode*> path; // from the root to the element being walked
    std::set<const XmlNode*> done;    // walked whole: no cycle runs through it
    auto name = [](const XmlNode* n) {
        std::string id = n->attr_or("id", "");
        return "<" + n->tag + (id.empty() ? "" : " id=\"" + id + "\"") + "> (" + n->loc.str() + ")";
    };
    std::function<void(const XmlNode&)> walk = [&](const XmlNode& n) {
        if (done.count(&n)) return;
        path.push_back(&n);
        for (const XmlNode& c : n.children) {
            if (c.tag != "ref") {
                walk(c);
                continue;
            }
            auto it = ids_.find(c.attr_or("id", ""));
            if (it == ids_.end()) continue; // named where it is used
            auto back = std::find(path.begin(), path.end(), it->second);
            if (back != path.end()) {
                std::string cycle;
                for (auto e = back; e != path.end(); ++e)
                    if ((*e)->find_attr("id") || e == back) cycle += name(*e) + " -> ";
                throw SceneError(c.loc, "reference cycle: " + cycle + "back to " + name(*back) +
                                            " by this <ref>");
            }
            walk(*it->second);
        }
        path.pop_back();
        done.insert(&n);
    };
    walk(root);
}

DecodedTexture Loader::texture_image(const std::string& file, const TextureDecode& decode,
                                     const SourceLoc& loc) {
    std::optional<TexturePixels> read = prefetch_.pixels(file);
    return read ? decode_texture(*read, decode, file, loc) : load_texture_image(file, decode, loc);
}

std::string Loader::resolve_file(const std::string& name, const SourceLoc& loc) const {
    scene_.source_files.push_back(find_scene_file(name, loc.file, xml_.search_dirs, loc));
    return scene_.source_files.back();
}

void Loader::run() {
    for (const XmlNode& c : xml_.root.children) {
        if (c.tag == "integrator") {
            if (have_integrator_) throw SceneError(c.loc, "the scene has a second <integrator>");
            have_integrator_ = true;
            if (!opts_.integrator) build_integrator(c);
        } else if (c.tag == "sensor") {
            if (have_sensor_)
                throw SceneError(c.loc, "the scene has a second <sensor>; gilab renders one");
            have_sensor_ = true;
            build_sensor(c);
        } else if (c.tag == "shape") {
            build_shape(c);
        } else if (c.tag == "emitter") {
            std::string type = c.attr_or("type", "");
            if (type == "area") {
                if (c.attr_or("id", "").empty())
                    throw SceneError(
                        c.loc, "an area emitter must be nested in (or referenced by) a <shape>");
                continue; // built by the shape that references it
            }
            build_emitter(c, -1);
        } else if (c.tag == "bsdf" || c.tag == "texture" || c.tag == "medium" || c.tag == "phase" ||
                   c.tag == "volume") {
            continue; // built on reference
        } else if (c.tag == "boolean" &&
                   c.attr_or("name", "") == "embree_use_robust_intersections") {
            // Mitsuba 3's switch for Embree's robust mode: watertight at shared edges, slower
            scene_.robust_intersections = parse_bool(c.attr("value"), c.loc);
        } else {
            throw SceneError(
                c.loc, "unknown element <" + c.tag +
                           "> in <scene>; expected integrator, "
                           "sensor, shape, emitter, bsdf, texture, medium, phase, volume, include, "
                           "default, path or "
                           "<boolean name=\"embree_use_robust_intersections\">");
        }
    }
    if (opts_.integrator) scene_.integrator = parse_integrator_spec(*opts_.integrator);
    if (!have_sensor_) {
        warn(xml_.root.loc.str() + ": the scene has no <sensor>; using Mitsuba's default camera");
        scene_.camera.setup(glm::mat4(1.f), 45.f, "x", scene_.film.width, scene_.film.height);
    }
    for (const XmlNode& c : xml_.root.children) // Mitsuba loads and ignores them: said once each
        if (c.tag == "medium" && !medium_memo_.count(&c))
            warn(c.loc.str() + ": this <medium> fills nothing: no shape names it as its interior "
                               "or exterior, and no sensor or emitter holds it");
    if (opts_.spp) scene_.sampler.sample_count = *opts_.spp;
    if (opts_.seed) scene_.sampler.seed = *opts_.seed;
    check_integrator_fits(scene_, scene_.integrator);
    scene_.finalize();
}

// Imperfect shadow maps splat points drawn on every surface in proportion to area; an SDF grid
// has no area to draw from (none in Mitsuba 3 either), so its shadows would silently be missing.
void check_integrator_fits(const Scene& scene, const IntegratorDesc& integrator) {
    bool sdf = false;
    for (const std::vector<Shape>* list : {&scene.shapes, &scene.prototypes})
        for (const Shape& s : *list)
            sdf = sdf || s.kind == Shape::Kind::SdfGrid;
    if (!sdf) return;
    for (const auto& [name, prop] : integrator.params)
        if (name == "visibility" && prop.kind == ParamValue::Kind::String && prop.s == "ism")
            throw SceneError(prop.loc.file.empty() ? integrator.loc : prop.loc,
                             "visibility=ism draws its points on the scene's surfaces, and an "
                             "sdfgrid offers none (it has no area): use visibility=ray or "
                             "shadowmap with SDF grids");
}

void Loader::build_integrator(const XmlNode& node) {
    const XmlNode* n = &node;
    // Mitsuba's `moment` (variances) and `aov` (extra channels) wrap the integrator that makes
    // the image: that one is rendered, and the wrapper said once.
    for (std::string type = n->attr_or("type", ""); type == "moment" || type == "aov";
         type = n->attr_or("type", "")) {
        const XmlNode* child = nullptr;
        for (const XmlNode& c : n->children)
            if (c.tag == "integrator" && !child) child = &c;
        if (!child)
            throw SceneError(n->loc, "<integrator type=\"" + type +
                                         "\"> needs a nested integrator: gilab renders that one");
        warn(n->loc.str() + ": <integrator type=\"" + type +
             "\"> is not rendered, its nested <integrator type=\"" + child->attr_or("type", "") +
             "\"> is" +
             (type == "moment" ? " (variances: gilab render --variance)"
                               : " (the AOV channels are not written)"));
        n = child;
    }
    std::string type = n->attr_or("type", "");
    if (type == "prbvolpath")
        throw SceneError(n->loc, "<integrator type=\"prbvolpath\"> is Mitsuba 3's differentiable "
                                 "volumetric path tracer; gilab renders media with volpath");
    scene_.integrator.type = n->attr("type");
    scene_.integrator.loc = n->loc;
    n->attr_or("id", "");
    n->attr_or("name", ""); // its channel name, inside an aov
    n->check_attrs_used();
    for (const XmlNode& c : n->children) {
        if (c.tag == "integrator" || c.tag == "ref")
            throw SceneError(c.loc, "nested <" + c.tag + "> in <integrator type=\"" +
                                        scene_.integrator.type + "\"> is not supported");
    }
    Properties p = props(*n);
    for (const XmlNode& c : n->children) {
        std::string name = c.attr_or("name", "");
        if (const Property* prop = p.find(name))
            scene_.integrator.params.emplace_back(name, param_value(*prop));
    }
    // Integrator parameters are checked against the plugin's schema when it is instantiated.
}

// Mitsuba's field of view: `fov` along `fov_axis`, or else `focal_length` (default 50mm) on
// 35 mm film (36 x 24 mm), which gives the angle along the film's diagonal.
void Loader::field_of_view(const Properties& p, float& fov, std::string& axis) const {
    if (p.has("fov")) {
        if (p.has("focal_length"))
            throw SceneError(p.loc_of("focal_length"), "give either fov or focal_length");
        fov = p.get_float("fov", 0.f);
        axis = p.get_string("fov_axis", "x");
    } else {
        float mm = 50.f;
        if (p.has("focal_length")) {
            const Property* f = p.find("focal_length");
            if (f->kind == Property::Kind::String) {
                std::string v = f->s;
                if (v.size() > 2 && v.compare(v.size() - 2, 2, "mm") == 0) v.resize(v.size() - 2);
                mm = float(parse_float(v, f->loc));
            } else {
                mm = p.get_float("focal_length", 50.f);
            }
            if (!(mm > 0.f))
                throw SceneError(p.loc_of("focal_length"),
                                 "focal_length must be positive, e.g. \"35mm\"");
        }
        fov = glm::degrees(2.f * std::atan(std::sqrt(36.f * 36.f + 24.f * 24.f) / (2.f * mm)));
        axis = "diagonal";
        if (p.has("fov_axis")) p.get_string("fov_axis", "x"); // it names the axis of `fov` only
    }
    if (!(fov > 0.f && fov < 180.f))
        throw SceneError(p.loc_of("fov"), "fov must be in (0, 180) degrees");
}

void Loader::build_sensor(const XmlNode& node) {
    Properties p = props(node);
    const Camera::Kind kind = registered_type(sensor_types(), p.type(), p.legacy(), node.loc).load;
    glm::mat4 to_world = p.get_transform("to_world", glm::mat4(1.f));
    float fov = 0.f;
    std::string axis = "x";
    if (kind != Camera::Kind::Orthographic) field_of_view(p, fov, axis);
    float near_clip = p.get_float("near_clip", 1e-2f), far_clip = p.get_float("far_clip", 1e4f);
    if (!(near_clip > 0.f) || !(far_clip > near_clip))
        throw SceneError(node.loc, "need 0 < near_clip < far_clip");
    float aperture = 0.f, focus = far_clip;
    if (kind == Camera::Kind::ThinLens) { // Mitsuba 3's parameters and defaults
        if (!p.has("aperture_radius"))
            throw SceneError(node.loc, "a thinlens sensor needs aperture_radius");
        aperture = p.get_float("aperture_radius", 0.f);
        if (!(aperture > 0.f))
            throw SceneError(p.loc_of("aperture_radius"),
                             "aperture_radius must be positive (a pinhole is \"perspective\")");
        focus = p.get_float("focus_distance", far_clip);
        if (!(focus > 0.f))
            throw SceneError(p.loc_of("focus_distance"), "focus_distance must be positive");
        for (int c = 0; c < 3; ++c)
            if (std::abs(glm::length(Vec3(to_world[c])) - 1.f) > 1e-4f)
                throw SceneError(p.loc_of("to_world"),
                                 "a thinlens sensor's to_world must not scale (as in Mitsuba)");
    } else if (kind == Camera::Kind::Perspective) {
        p.get_float("focus_distance", 0.f); // meaningful only for thin lenses
    }
    if (p.has("shutter_open") || p.has("shutter_close"))
        warn(p.loc_of(p.has("shutter_open") ? "shutter_open" : "shutter_close").str() +
             ": the shutter is ignored: nothing in a gilab scene moves during an exposure, so it "
             "cannot change the image");
    p.get_float("shutter_open", 0.f);
    p.get_float("shutter_close", 0.f);

    for (const ChildObject& f : p.children("film")) {
        Properties fp = props(*f.node);
        const FilmLoad film_kind =
            registered_type(film_types(), fp.type(), fp.legacy(), f.loc).load;
        FilmDesc& film = scene_.film;
        film.width = int(fp.get_int("width", 768));
        film.height = int(fp.get_int("height", 576));
        if (film.width <= 0 || film.height <= 0 || film.width > 1 << 16 || film.height > 1 << 16)
            throw SceneError(f.loc, "film width and height must be in [1, 65536]");
        film.pixel_format = fp.get_string("pixel_format", "rgb");
        if (film.pixel_format != "rgb" && film.pixel_format != "rgba" &&
            film.pixel_format != "luminance")
            throw SceneError(fp.loc_of("pixel_format"),
                             "pixel_format must be rgb, rgba or luminance");
        film.component_format = fp.get_string("component_format", "float16");
        if (film.component_format != "float16" && film.component_format != "float32")
            throw SceneError(fp.loc_of("component_format"),
                             "component_format must be float16 or float32");
        std::string ff = fp.get_string("file_format", "openexr");
        (void)ff; // the output name's extension decides; the scene's choice is advisory
        fp.get_bool("banner", false);
        if (film_kind == FilmLoad::Display) { // 0.x LDR film: its tonemapping is our OCIO view
            fp.get_float("gamma", -1.f);
            fp.get_float("exposure", 0.f);
            fp.get_string("tonemap_method", "gamma");
        }
        for (const ChildObject& r : fp.children("rfilter")) {
            Properties rp = props(*r.node);
            FilterDesc& fd = film.filter;
            fd.kind = registered_type(rfilter_types(), rp.type(), rp.legacy(), r.loc).load;
            if (fd.kind == FilterDesc::Kind::Box) {
                fd.radius = 0.5f;
            } else if (fd.kind == FilterDesc::Kind::Tent) {
                fd.radius = rp.get_float("radius", 1.f);
            } else {
                fd.stddev = rp.get_float("stddev", 0.5f);
                fd.radius = 4.f * fd.stddev;
            }
            if (!(fd.radius > 0.f) || fd.radius > 16.f)
                throw SceneError(r.loc, "filter radius must be in (0, 16]");
            finish(rp);
        }
        finish(fp);
    }
    for (const ChildObject& s : p.children("sampler")) {
        Properties sp = props(*s.node);
        scene_.sampler.pattern =
            registered_type(sampler_types(), sp.type(), sp.legacy(), s.loc).load;
        scene_.sampler.type = sp.type();
        int64_t n = sp.get_int("sample_count", 4);
        if (n < 1 || n > (int64_t(1) << 30))
            throw SceneError(sp.loc_of("sample_count"), "sample_count must be in [1, 2^30]");
        scene_.sampler.sample_count = int(n);
        int64_t seed = sp.get_int("seed", 0);
        scene_.sampler.seed = uint64_t(seed);
        sp.get_bool("jitter", true);
        sp.get_int("dimension", 0);
        sp.get_int("scramble", 0);
        finish(sp);
    }
    Camera& cam = scene_.camera;
    cam.near_clip = near_clip;
    cam.far_clip = far_clip;
    try {
        if (kind == Camera::Kind::Orthographic)
            cam.setup_orthographic(to_world, scene_.film.width, scene_.film.height);
        else
            cam.setup(to_world, fov, axis, scene_.film.width, scene_.film.height);
    } catch (const Error& e) {
        throw SceneError(p.loc_of("fov_axis"), e.what());
    }
    if (kind == Camera::Kind::ThinLens) {
        cam.kind = Camera::Kind::ThinLens;
        cam.lens_radius = aperture;
        cam.focus_distance = focus;
    }
    scene_.sensor_medium = nested_medium(p, "a sensor"); // the medium the camera is in
    finish(p);
}

std::map<std::string, std::string> parse_defines(const std::vector<std::string>& defines) {
    std::map<std::string, std::string> out;
    for (const std::string& d : defines) {
        size_t eq = d.find('=');
        if (eq == std::string::npos || eq == 0) throw Error("-D needs name=value, got '" + d + "'");
        out[d.substr(0, eq)] = d.substr(eq + 1);
    }
    return out;
}

ParamValue param_value(const Property& p) {
    ParamValue v;
    switch (p.kind) {
    case Property::Kind::Bool:
        v.kind = ParamValue::Kind::Bool;
        break;
    case Property::Kind::Int:
        v.kind = ParamValue::Kind::Int;
        break;
    case Property::Kind::Float:
        v.kind = ParamValue::Kind::Float;
        break;
    case Property::Kind::String:
        v.kind = ParamValue::Kind::String;
        break;
    default:
        v.kind = ParamValue::Kind::Other;
        break;
    }
    v.b = p.b;
    v.i = p.i;
    v.f = p.f;
    v.s = p.s;
    v.written_as = kind_name(p.kind);
    v.loc = p.loc;
    return v;
}

IntegratorDesc parse_integrator_spec(const std::string& spec) {
    IntegratorDesc d;
    size_t colon = spec.find(':');
    d.type = spec.substr(0, colon);
    if (d.type.empty())
        throw SceneError({}, "--integrator needs a type, e.g. path or path:max_depth=3");
    if (colon == std::string::npos) return d;
    std::string rest = spec.substr(colon + 1);
    size_t start = 0;
    while (start <= rest.size()) {
        size_t comma = rest.find(',', start);
        std::string kv =
            rest.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        size_t eq = kv.find('=');
        if (eq == std::string::npos || eq == 0)
            throw SceneError({}, "--integrator parameter \"" + kv + "\" is not name=value");
        Property p;
        std::string k = kv.substr(0, eq), v = kv.substr(eq + 1);
        SourceLoc loc;
        if (v == "true" || v == "false") {
            p.kind = Property::Kind::Bool;
            p.b = v == "true";
        } else if (v.find_first_not_of("+-0123456789") == std::string::npos && !v.empty()) {
            p.kind = Property::Kind::Int;
            p.i = parse_int(v, loc);
        } else if (v.find_first_not_of("+-0123456789.eE") == std::string::npos && !v.empty()) {
            p.kind = Property::Kind::Float;
            p.f = parse_float(v, loc);
        } else {
            p.kind = Property::Kind::String;
            p.s = v;
        }
        d.params.emplace_back(k, param_value(p));
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    return d;
}

Scene load_scene_string(const std::string& text, const std::string& virtual_path,
                        const LoadOptions& opts) {
    XmlOptions xo;
    xo.defines = opts.defines;
    xo.drop_integrator = opts.integrator.has_value();
    xo.search_dirs = opts.search_dirs;
    XmlScene xml = load_xml_scene_string(text, virtual_path, xo);
    Scene scene;
    scene.path = virtual_path;
    Loader(xml, opts, scene).run();
    return scene;
}

Scene load_scene_tree(const XmlScene& tree, const std::string& name, const LoadOptions& opts) {
    Scene scene;
    scene.path = name;
    Loader(tree, opts, scene).run();
    return scene;
}

Scene load_scene(const std::string& path, const LoadOptions& opts) {
    XmlOptions xo;
    xo.defines = opts.defines;
    xo.drop_integrator = opts.integrator.has_value();
    xo.search_dirs = opts.search_dirs;
    XmlScene xml = load_xml_scene(path, xo);
    Scene scene;
    scene.path = path;
    Loader(xml, opts, scene).run();
    return scene;
}

} // namespace gilab
