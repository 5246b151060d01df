#include "scene_dict.hpp"

#include "load/element_types.hpp"
#include "load/mesh_io.hpp"
#include "load/properties.hpp"
#include "model/scene.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <charconv>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>

namespace py = pybind11;

namespace gilab {

namespace {

// The shortest text that reads back as the same double.
std::string number_text(double v) {
    char buf[32];
    auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

SourceLoc at(const std::string& where) { return SourceLoc{where, 0, 0}; }

// The tag of a plugin type: the kind whose registry names it (a modelled type before one
// gilab refuses, so that "hair" is the BSDF), or an integrator's, which plugins provide (and
// what the key "integrator" holds, so that a missing plugin is the renderer's to name).
std::string tag_of(const std::string& type, const std::string& key, const DictContext& cx,
                   const std::string& where) {
    const ElementType* found = nullptr;
    for (const ElementType* t : element_types())
        if (type == t->name && !t->legacy_only && (!found || (!found->modelled && t->modelled)))
            found = t;
    if (found) return found->kind;
    if (key == "integrator" || cx.integrators.count(type) || type == "moment" || type == "aov")
        return "integrator";
    throw SceneError(at(where), "no scene element or integrator plugin has the type \"" + type +
                                    "\" (gilab elements and gilab plugins list them)");
}

py::array_t<double> as_numbers(const py::handle& v) {
    auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(v);
    if (!a) PyErr_Clear();
    return a;
}

template <class T, int N>
std::vector<T> rows(const py::dict& d, const char* key, const std::string& where, bool required,
                    size_t expect) {
    if (!d.contains(key)) {
        if (required) throw SceneError(at(where), std::string("a mesh needs ") + key);
        return {};
    }
    auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(d[key]);
    if (!a) {
        PyErr_Clear();
        throw SceneError(at(where + "['" + key + "']"), "expected an array of numbers");
    }
    if (a.ndim() != 2 || a.shape(1) != N || (expect && size_t(a.shape(0)) != expect))
        throw SceneError(at(where + "['" + key + "']"),
                         "expected an array of shape (" +
                             (expect ? std::to_string(expect) : std::string("n")) + ", " +
                             std::to_string(N) + ")");
    std::vector<T> out(size_t(a.shape(0)));
    const double* p = a.data();
    for (size_t i = 0; i < out.size(); ++i)
        for (int c = 0; c < N; ++c) {
            double x = p[i * N + c];
            if constexpr (std::is_same_v<typename T::value_type, unsigned>) {
                if (!(x >= 0 && x < 4294967296.0 && x == std::floor(x)))
                    throw SceneError(at(where + "['" + key + "']"),
                                     "expected vertex indices, got " + number_text(x));
                out[i][c] = unsigned(x);
            } else {
                out[i][c] = float(x);
            }
        }
    return out;
}

std::shared_ptr<const Mesh> mesh_of(const py::dict& d, const std::string& where) {
    auto m = std::make_shared<Mesh>();
    m->p = rows<Vec3, 3>(d, "vertex_positions", where, true, 0);
    m->tris = rows<glm::uvec3, 3>(d, "faces", where, true, 0);
    m->n = rows<Vec3, 3>(d, "vertex_normals", where, false, m->p.size());
    m->uv = rows<Vec2, 2>(d, "vertex_texcoords", where, false, m->p.size());
    return m;
}

XmlNode object_node(const py::dict& d, const std::string& key, bool top, const DictContext& cx,
                    const std::string& where);

// One parameter (or nested object) of an object.
XmlNode value_node(const py::handle& v, const std::string& key, const DictContext& cx,
                   const std::string& where) {
    XmlNode n;
    n.loc = at(where);
    auto put = [&](const char* tag, const std::string& value) {
        n.tag = tag;
        n.attrs = {{"name", key}, {"value", value}};
        return n;
    };
    if (py::isinstance<py::dict>(v)) return object_node(v.cast<py::dict>(), key, false, cx, where);
    if (py::isinstance<py::bool_>(v)) return put("boolean", v.cast<bool>() ? "true" : "false");
    if (py::isinstance<py::int_>(v)) return put("integer", std::to_string(v.cast<int64_t>()));
    if (py::isinstance<py::float_>(v)) return put("float", number_text(v.cast<double>()));
    if (py::isinstance<py::str>(v)) return put("string", v.cast<std::string>());
    if (py::array_t<double> a = as_numbers(v)) {
        if (a.ndim() == 0) return put("float", number_text(*a.data()));
        if (a.ndim() == 2 && a.shape(0) == 4 && a.shape(1) == 4) { // row-major, as Mitsuba's
            std::string m;
            for (int i = 0; i < 16; ++i)
                m += (i ? " " : "") + number_text(a.data()[i]);
            n.tag = "transform";
            n.attrs = {{"name", key}};
            XmlNode matrix;
            matrix.tag = "matrix";
            matrix.attrs = {{"value", m}};
            matrix.loc = n.loc;
            n.children.push_back(matrix);
            return n;
        }
        if (a.ndim() == 1 && a.shape(0) == 3)
            return put("point", number_text(a.data()[0]) + " " + number_text(a.data()[1]) + " " +
                                    number_text(a.data()[2]));
    }
    throw SceneError(n.loc, "expected a bool, number, string, 3-vector, 4x4 matrix or a dict "
                            "with a \"type\", got " +
                                std::string(py::str(py::type::of(v).attr("__name__"))));
}

XmlNode object_node(const py::dict& d, const std::string& key, bool top, const DictContext& cx,
                    const std::string& where) {
    XmlNode n;
    n.loc = at(where);
    if (!d.contains("type") || !py::isinstance<py::str>(d["type"]))
        throw SceneError(n.loc, "an object needs a \"type\" (a string)");
    const std::string type = d["type"].cast<std::string>();
    if (type == "ref") {
        if (top) throw SceneError(n.loc, "a reference belongs inside an object");
        if (!d.contains("id") || !py::isinstance<py::str>(d["id"]))
            throw SceneError(n.loc, "a reference needs an \"id\" (a string)");
        n.tag = "ref";
        n.attrs = {{"name", key}, {"id", d["id"].cast<std::string>()}};
        return n;
    }
    if (type == "rgb" || type == "spectrum") {
        if (top) throw SceneError(n.loc, "a colour belongs inside an object");
        n.tag = type;
        n.attrs = {{"name", key}};
        for (auto [k, v] : d) {
            std::string name = py::str(k);
            if (name == "type") continue;
            std::string w = where + "['" + name + "']";
            if (name == "filename" && type == "spectrum") {
                n.attrs.emplace_back("filename", v.cast<std::string>());
            } else if (name == "value") {
                std::string text;
                if (py::isinstance<py::float_>(v) || py::isinstance<py::int_>(v)) {
                    text = number_text(v.cast<double>());
                } else if (py::array_t<double> a = as_numbers(v)) {
                    bool pairs = type == "spectrum" && a.ndim() == 2 && a.shape(1) == 2;
                    if (!pairs && a.ndim() != 1)
                        throw SceneError(at(w), "expected a number or a list of numbers");
                    for (py::ssize_t i = 0; i < (pairs ? a.shape(0) : a.size()); ++i)
                        text += (i ? pairs ? ", " : " " : "") +
                                (pairs ? number_text(a.data()[2 * i]) + ":" +
                                             number_text(a.data()[2 * i + 1])
                                       : number_text(a.data()[i]));
                } else {
                    throw SceneError(at(w), "expected a number or a list of numbers");
                }
                n.attrs.emplace_back("value", text);
            } else {
                throw SceneError(at(w), "a " + type + " takes value" +
                                            (type == "spectrum" ? " or filename" : "") + ", not " +
                                            name);
            }
        }
        return n;
    }
    n.tag = type == "mesh" ? "shape" : tag_of(type, key, cx, where);
    n.attrs = {{"type", type}};
    if (top)
        n.attrs.emplace_back("id", key);
    else if (!key.empty())
        n.attrs.emplace_back("name", key);
    if (type == "mesh") n.mesh = mesh_of(d, where);
    for (auto [k, v] : d) {
        std::string name = py::str(k);
        if (name == "type") continue;
        if (type == "mesh" && (name == "vertex_positions" || name == "faces" ||
                               name == "vertex_normals" || name == "vertex_texcoords"))
            continue;
        if (name == "id") {
            if (!py::isinstance<py::str>(v)) throw SceneError(n.loc, "an id is a string");
            if (top)
                n.attrs[1].second = v.cast<std::string>();
            else
                n.attrs.emplace_back("id", v.cast<std::string>());
            continue;
        }
        n.children.push_back(value_node(v, name, cx, where + "['" + name + "']"));
    }
    return n;
}

} // namespace

XmlScene scene_tree_from_dict(const py::dict& scene, const DictContext& cx) {
    XmlScene s;
    s.version = "3.0.0";
    s.root.tag = "scene";
    s.root.attrs = {{"version", s.version}};
    s.root.loc = at("dict");
    if (!scene.contains("type") || !py::isinstance<py::str>(scene["type"]) ||
        scene["type"].cast<std::string>() != "scene")
        throw SceneError(s.root.loc, "a scene dict needs \"type\": \"scene\"");
    for (auto [k, v] : scene) {
        std::string key = py::str(k);
        if (key == "type") continue;
        std::string where = "dict['" + key + "']";
        if (key == "embree_use_robust_intersections" && py::isinstance<py::bool_>(v)) {
            s.root.children.push_back(value_node(v, key, cx, where));
            continue;
        }
        if (!py::isinstance<py::dict>(v))
            throw SceneError(at(where), "a scene holds objects (dicts with a \"type\")");
        s.root.children.push_back(object_node(v.cast<py::dict>(), key, true, cx, where));
    }
    s.search_dirs.push_back(std::filesystem::current_path().string());
    for (const std::string& d : cx.search_dirs)
        s.search_dirs.push_back(d);
    return s;
}

namespace {

py::array_t<float> float_rows(const float* data, size_t rows, size_t cols) {
    py::array_t<float> a({py::ssize_t(rows), py::ssize_t(cols)});
    std::memcpy(a.mutable_data(), data, rows * cols * sizeof(float));
    return a;
}

// The geometry of a ply, obj or serialized shape, as load_dict's mesh arrays.
void read_mesh_into(py::dict& d, const XmlNode& n, const std::string& type, const XmlScene& tree) {
    std::string file;
    bool flip = type == "obj"; // Mitsuba flips an OBJ's v unless told not to, a PLY's if told
    int64_t index = 0;
    for (const XmlNode& c : n.children) {
        std::string name = c.attr_or("name", "");
        if (name == "filename") file = c.attr("value");
        if (name == "flip_tex_coords") flip = parse_bool(c.attr("value"), c.loc);
        if (name == "shape_index") index = parse_int(c.attr("value"), c.loc);
    }
    if (file.empty()) throw SceneError(n.loc, "<shape type=\"" + type + "\"> needs a filename");
    std::string path = find_scene_file(file, n.loc.file, tree.search_dirs, n.loc);
    bool flat = false;
    Mesh m = type == "obj"   ? load_obj(path, n.loc)
             : type == "ply" ? load_ply(path, n.loc)
                             : load_serialized(path, int(index), n.loc, &flat);
    if (type == "serialized") flip = false;
    for (Vec2& uv : m.uv) // to Mitsuba's convention, v down the image, as a PLY file keeps it
        if (flip) uv.y = 1.f - uv.y;
    d["vertex_positions"] = float_rows(&m.p[0].x, m.p.size(), 3);
    py::array_t<int64_t> faces({py::ssize_t(m.tris.size()), py::ssize_t(3)});
    for (size_t i = 0; i < m.tris.size(); ++i)
        for (int c = 0; c < 3; ++c)
            faces.mutable_data()[i * 3 + c] = int64_t(m.tris[i][c]);
    d["faces"] = faces;
    if (!m.n.empty()) d["vertex_normals"] = float_rows(&m.n[0].x, m.n.size(), 3);
    if (!m.uv.empty()) d["vertex_texcoords"] = float_rows(&m.uv[0].x, m.uv.size(), 2);
    if (flat) d["face_normals"] = true;
}

py::object value_of(const XmlNode& c) {
    const std::string& t = c.tag;
    if (t == "boolean") return py::bool_(parse_bool(c.attr("value"), c.loc));
    if (t == "integer") return py::int_(parse_int(c.attr("value"), c.loc));
    if (t == "float") return py::float_(parse_float(c.attr("value"), c.loc));
    if (t == "string") return py::str(c.attr("value"));
    if (t == "point" || t == "vector") {
        if (const std::string* v = c.find_attr("value")) {
            std::vector<double> f = parse_float_list(*v, c.loc);
            if (f.size() == 1) f.assign(3, f[0]);
            return py::cast(f);
        }
        std::vector<double> f(3, 0.0);
        const char* axes[3] = {"x", "y", "z"};
        for (int i = 0; i < 3; ++i)
            if (const std::string* a = c.find_attr(axes[i])) f[size_t(i)] = parse_float(*a, c.loc);
        return py::cast(f);
    }
    if (t == "rgb" || t == "srgb" || t == "spectrum") {
        py::dict d;
        d["type"] = "rgb";
        std::vector<double> f;
        if (t == "rgb") f = parse_float_list(c.attr("value"), c.loc); // as written
        if (f.size() != 3) {
            Color col = parse_color(c);
            f = {col.x, col.y, col.z};
        }
        d["value"] = f;
        return py::object(std::move(d));
    }
    if (t == "transform") {
        if (c.children.size() == 1 && c.children[0].tag == "matrix") { // its numbers, as written
            std::vector<double> f = parse_float_list(c.children[0].attr("value"), c.loc);
            if (f.size() == 16) {
                parse_transform(c); // refused where a file would be: singular, not finite
                py::array_t<double> a({4, 4});
                std::memcpy(a.mutable_data(), f.data(), sizeof(double) * 16);
                return py::object(std::move(a));
            }
        }
        glm::mat4 m = parse_transform(c);
        py::array_t<double> a({4, 4});
        for (int r = 0; r < 4; ++r)
            for (int k = 0; k < 4; ++k)
                a.mutable_data()[r * 4 + k] = m[k][r]; // row-major, as Mitsuba writes it
        return py::object(std::move(a));
    }
    throw SceneError(c.loc, "<" + t + "> has no load_dict form");
}

using TagsOfIds = std::map<std::string, std::string>;

py::dict object_dict(const XmlNode& n, const XmlScene& tree, bool meshes, const TagsOfIds& tags) {
    py::dict d;
    std::string type = n.attr_or("type", "");
    if (n.tag == "ref") {
        d["type"] = "ref";
        d["id"] = n.attr("id");
        return d;
    }
    const bool mesh_file =
        meshes && n.tag == "shape" && (type == "ply" || type == "obj" || type == "serialized");
    d["type"] = mesh_file ? "mesh" : type;
    if (mesh_file) read_mesh_into(d, n, type, tree);
    int unnamed = 0;
    for (const XmlNode& c : n.children) {
        std::string name = c.attr_or("name", "");
        if (mesh_file && (name == "filename" || name == "flip_tex_coords" || name == "shape_index"))
            continue;
        if (name.empty()) { // an unnamed nested object: keyed by its tag (a ref by its target's)
            std::string tag = c.tag;
            if (c.tag == "ref")
                if (auto it = tags.find(c.attr_or("id", "")); it != tags.end()) tag = it->second;
            name = d.contains(tag) ? tag + "_" + std::to_string(unnamed++) : tag;
        }
        bool object = c.tag == "ref" || c.find_attr("type") ||
                      (c.tag != "rgb" && c.tag != "srgb" && c.tag != "spectrum" &&
                       c.tag != "transform" && !c.find_attr("value") && c.children.size());
        d[py::str(name)] = object ? py::object(object_dict(c, tree, meshes, tags)) : value_of(c);
    }
    return d;
}

} // namespace

py::dict dict_from_scene_tree(const XmlScene& tree, bool meshes) {
    TagsOfIds tags;
    std::function<void(const XmlNode&)> collect = [&](const XmlNode& n) {
        for (const XmlNode& c : n.children) {
            if (c.tag != "ref")
                if (const std::string* id = c.find_attr("id")) tags[*id] = c.tag;
            collect(c);
        }
    };
    collect(tree.root);
    py::dict d;
    d["type"] = "scene";
    int unnamed = 0;
    for (const XmlNode& c : tree.root.children) {
        std::string id = c.attr_or("id", "");
        if (id.empty()) id = c.tag + "_" + std::to_string(unnamed++);
        if (c.tag == "boolean") {
            d[py::str(c.attr("name"))] = value_of(c);
            continue;
        }
        d[py::str(id)] = object_dict(c, tree, meshes, tags);
    }
    return d;
}

} // namespace gilab
