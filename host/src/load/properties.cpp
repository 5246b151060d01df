#include "properties.hpp"

#include "color/spectrum.hpp"
#include "util/log.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <set>

namespace gilab {

const char* kind_name(Property::Kind k) {
    switch (k) {
    case Property::Kind::Bool:
        return "boolean";
    case Property::Kind::Int:
        return "integer";
    case Property::Kind::Float:
        return "float";
    case Property::Kind::String:
        return "string";
    case Property::Kind::Color:
        return "rgb/spectrum";
    case Property::Kind::Point:
        return "point";
    case Property::Kind::Vector:
        return "vector";
    case Property::Kind::Transform:
        return "transform";
    }
    return "?";
}

double parse_float(const std::string& s, const SourceLoc& loc) {
    const char* begin = s.c_str();
    char* end = nullptr;
    errno = 0;
    double v = std::strtod(begin, &end);
    while (end && *end && std::isspace(static_cast<unsigned char>(*end)))
        ++end;
    if (end == begin || *end != '\0') throw SceneError(loc, "expected a number, got \"" + s + "\"");
    if (!std::isfinite(v) || errno == ERANGE) {
        if (!(errno == ERANGE && std::isfinite(v))) // underflow to 0/denormal is fine
            throw SceneError(loc, "the number \"" + s + "\" is not finite or overflows");
    }
    if (std::abs(v) > 3.4e38) throw SceneError(loc, "the number \"" + s + "\" overflows a float");
    return v;
}

int64_t parse_int(const std::string& s, const SourceLoc& loc) {
    const char* begin = s.c_str();
    char* end = nullptr;
    errno = 0;
    long long v = std::strtoll(begin, &end, 10);
    while (end && *end && std::isspace(static_cast<unsigned char>(*end)))
        ++end;
    if (end == begin || *end != '\0')
        throw SceneError(loc, "expected an integer, got \"" + s + "\"");
    if (errno == ERANGE) throw SceneError(loc, "the integer \"" + s + "\" overflows");
    return v;
}

bool parse_bool(const std::string& s, const SourceLoc& loc) {
    if (s == "true" || s == "1") return true;
    if (s == "false" || s == "0") return false;
    throw SceneError(loc, "expected true or false, got \"" + s + "\"");
}

std::vector<double> parse_float_list(const std::string& s, const SourceLoc& loc) {
    std::vector<double> out;
    std::string token;
    auto flush = [&] {
        if (!token.empty()) out.push_back(parse_float(token, loc));
        token.clear();
    };
    for (char c : s) {
        if (c == ',' || std::isspace(static_cast<unsigned char>(c)))
            flush();
        else
            token += c;
    }
    flush();
    return out;
}

namespace {

Vec3 parse_vec3(const XmlNode& n, float def) {
    if (const std::string* v = n.find_attr("value")) {
        std::vector<double> f = parse_float_list(*v, n.loc);
        if (f.size() == 1) return Vec3(float(f[0]));
        if (f.size() != 3)
            throw SceneError(n.loc, "<" + n.tag + "> value needs 1 or 3 numbers, got " +
                                        std::to_string(f.size()));
        return Vec3(float(f[0]), float(f[1]), float(f[2]));
    }
    Vec3 r(def);
    const char* axes[3] = {"x", "y", "z"};
    for (int i = 0; i < 3; ++i)
        if (const std::string* a = n.find_attr(axes[i])) r[i] = float(parse_float(*a, n.loc));
    return r;
}

Vec3 parse_point_attr(const XmlNode& n, const std::string& name) {
    std::vector<double> f = parse_float_list(n.attr(name), n.loc);
    if (f.size() != 3)
        throw SceneError(n.loc, "<" + n.tag + "> " + name + " needs 3 numbers, got " +
                                    std::to_string(f.size()));
    return Vec3(float(f[0]), float(f[1]), float(f[2]));
}

glm::mat4 lookat(Vec3 origin, Vec3 target, Vec3 up, const SourceLoc& loc) {
    Vec3 dir = target - origin;
    if (glm::length(dir) == 0.f) throw SceneError(loc, "<lookat> origin and target coincide");
    dir = glm::normalize(dir);
    Vec3 left = glm::cross(up, dir);
    if (glm::length(left) < 1e-12f)
        throw SceneError(loc, "<lookat> up vector is parallel to the viewing direction");
    left = glm::normalize(left);
    Vec3 new_up = glm::cross(dir, left);
    glm::mat4 m(1.f);
    m[0] = glm::vec4(left, 0.f);
    m[1] = glm::vec4(new_up, 0.f);
    m[2] = glm::vec4(dir, 0.f);
    m[3] = glm::vec4(origin, 1.f);
    return m;
}

// Rodrigues' formula in double precision. Quarter turns get exact sines and cosines, so that a
// rectangle rotated by 90 degrees has its vertices exactly in the plane (no 4e-8 residue).
glm::mat4 rotation(Vec3 axis_f, double degrees) {
    glm::dvec3 a = glm::normalize(glm::dvec3(axis_f));
    double turns = degrees / 90.0, c, s;
    if (turns == std::floor(turns)) {
        const double cq[4] = {1, 0, -1, 0}, sq[4] = {0, 1, 0, -1};
        int q = int(std::fmod(std::fmod(turns, 4.0) + 4.0, 4.0));
        c = cq[q];
        s = sq[q];
    } else {
        const double to_rad = 3.14159265358979323846 / 180.0;
        c = std::cos(degrees * to_rad);
        s = std::sin(degrees * to_rad);
    }
    glm::mat4 m(1.f);
    for (int col = 0; col < 3; ++col)
        for (int row = 0; row < 3; ++row) {
            double v = (1 - c) * a[row] * a[col] + (row == col ? c : 0.0);
            // the cross-product matrix [a]x, row-major: [[0,-z,y],[z,0,-x],[-y,x,0]]
            int k = 3 - row - col;
            if (row != col) v += s * ((row + 1) % 3 == col ? -a[k] : a[k]);
            m[col][row] = float(v);
        }
    return m;
}

glm::mat4 transform_step(const XmlNode& c) {
    if (c.tag == "translate") {
        return glm::translate(glm::mat4(1.f), parse_vec3(c, 0.f));
    } else if (c.tag == "scale") {
        return glm::scale(glm::mat4(1.f), parse_vec3(c, 1.f));
    } else if (c.tag == "rotate") {
        Vec3 axis = parse_vec3(c, 0.f);
        float angle = float(parse_float(c.attr("angle"), c.loc));
        if (glm::length(axis) == 0.f) throw SceneError(c.loc, "<rotate> needs a nonzero axis");
        return rotation(axis, double(angle));
    } else if (c.tag == "matrix") {
        std::vector<double> f = parse_float_list(c.attr("value"), c.loc);
        glm::mat4 m(1.f);
        if (f.size() == 16) {
            for (int r = 0; r < 4; ++r)
                for (int k = 0; k < 4; ++k)
                    m[k][r] = float(f[r * 4 + k]); // row-major input
        } else if (f.size() == 9) {
            for (int r = 0; r < 3; ++r)
                for (int k = 0; k < 3; ++k)
                    m[k][r] = float(f[r * 3 + k]);
        } else {
            throw SceneError(c.loc,
                             "<matrix> needs 16 (or 9) numbers, got " + std::to_string(f.size()));
        }
        return m;
    } else if (c.tag == "lookat") {
        Vec3 up = c.find_attr("up") ? parse_point_attr(c, "up") : Vec3(0, 1, 0);
        return lookat(parse_point_attr(c, "origin"), parse_point_attr(c, "target"), up, c.loc);
    }
    throw SceneError(c.loc, "unknown transform step <" + c.tag +
                                ">; expected translate, rotate, scale, matrix or lookat");
}

} // namespace

Color parse_color(const XmlNode& n) {
    const std::string& value = n.attr("value");
    if (n.tag == "spectrum" && value.find(':') != std::string::npos) {
        std::vector<std::pair<float, float>> samples;
        std::string item;
        auto flush = [&] {
            if (item.find_first_not_of(" \t\r\n") == std::string::npos) return;
            size_t colon = item.find(':');
            if (colon == std::string::npos)
                throw SceneError(n.loc, "spectrum entry \"" + item + "\" is not wavelength:value");
            float l = float(parse_float(item.substr(0, colon), n.loc));
            float v = float(parse_float(item.substr(colon + 1), n.loc));
            if (!samples.empty() && l <= samples.back().first)
                throw SceneError(n.loc, "spectrum wavelengths must increase");
            samples.emplace_back(l, v);
        };
        for (char c : value) {
            if (c == ',') {
                flush();
                item.clear();
            } else {
                item += c;
            }
        }
        flush();
        if (samples.empty()) throw SceneError(n.loc, "empty spectrum");
        return spectrum_to_rgb(samples);
    }
    std::vector<double> f = parse_float_list(value, n.loc);
    Color c;
    if (f.size() == 1)
        c = Color(float(f[0]));
    else if (f.size() == 3 && n.tag != "spectrum")
        c = Color(float(f[0]), float(f[1]), float(f[2]));
    else
        throw SceneError(n.loc, "<" + n.tag + "> needs 1" + (n.tag == "spectrum" ? "" : " or 3") +
                                    " values, got " + std::to_string(f.size()));
    if (n.tag == "srgb") c = Color(srgb_to_linear(c.x), srgb_to_linear(c.y), srgb_to_linear(c.z));
    return c;
}

namespace {

const std::set<std::string> kObjectTags = {"bsdf",   "emitter", "texture", "shape",      "sampler",
                                           "film",   "rfilter", "sensor",  "integrator", "ref",
                                           "medium", "phase",   "volume"};

} // namespace

glm::mat4 parse_transform(const XmlNode& node) {
    glm::mat4 m(1.f);
    for (const XmlNode& c : node.children) {
        glm::mat4 step = transform_step(c);
        c.check_attrs_used();
        m = step * m;
    }
    float det = glm::determinant(glm::mat3(m));
    bool finite = true;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
            finite = finite && std::isfinite(m[i][j]);
    if (!finite || !(std::abs(det) > 1e-36f))
        throw SceneError(node.loc, "singular or non-finite transform (determinant " +
                                       std::to_string(det) + ")");
    return m;
}

Properties::Properties(const XmlNode& node, const IdTable& ids) {
    tag_ = node.tag;
    loc_ = node.loc;
    legacy_ = node.legacy;
    type_ = node.attr_or("type", "");
    id_ = node.attr_or("id", "");
    node.attr_or("name", "");
    node.check_attrs_used();
    for (const XmlNode& c : node.children) {
        if (kObjectTags.count(c.tag)) {
            Child ch;
            ch.tag = c.tag;
            ch.obj.loc = c.loc;
            if (c.tag == "ref") {
                std::string id = c.attr("id");
                ch.obj.name = c.attr_or("name", "");
                c.check_attrs_used();
                auto it = ids.find(id);
                if (it == ids.end())
                    throw SceneError(c.loc, "<ref id=\"" + id + "\"> names no object");
                ch.obj.node = it->second;
                ch.tag = it->second->tag;
            } else {
                ch.obj.name = c.attr_or("name", "");
                ch.obj.node = &c;
            }
            children_.push_back(ch);
            continue;
        }
        Property p;
        p.loc = c.loc;
        std::string name = c.attr("name");
        if (c.tag == "integer") {
            p.kind = Property::Kind::Int;
            p.i = parse_int(c.attr("value"), c.loc);
        } else if (c.tag == "float") {
            p.kind = Property::Kind::Float;
            p.f = parse_float(c.attr("value"), c.loc);
        } else if (c.tag == "boolean") {
            p.kind = Property::Kind::Bool;
            p.b = parse_bool(c.attr("value"), c.loc);
        } else if (c.tag == "string") {
            p.kind = Property::Kind::String;
            p.s = c.attr("value");
        } else if (c.tag == "rgb" || c.tag == "srgb" || c.tag == "spectrum") {
            p.kind = Property::Kind::Color;
            p.v = parse_color(c);
        } else if (c.tag == "point" || c.tag == "vector") {
            p.kind = c.tag == "point" ? Property::Kind::Point : Property::Kind::Vector;
            p.v = parse_vec3(c, 0.f);
        } else if (c.tag == "transform") {
            p.kind = Property::Kind::Transform;
            p.m = parse_transform(c);
        } else {
            throw SceneError(c.loc, "unknown element <" + c.tag + "> inside <" + tag_ + ">");
        }
        c.check_attrs_used();
        if (props_.count(name)) throw SceneError(c.loc, "parameter '" + name + "' is given twice");
        props_[name] = p;
    }
}

const Property* Properties::find(const std::string& name) const {
    if (observer) observer(*this, name);
    auto it = props_.find(name);
    if (it == props_.end()) return nullptr;
    it->second.used = true;
    return &it->second;
}

SourceLoc Properties::loc_of(const std::string& name) const {
    auto it = props_.find(name);
    return it == props_.end() ? loc_ : it->second.loc;
}

namespace {
[[noreturn]] void wrong_kind(const Property& p, const std::string& name, const char* expected) {
    throw SceneError(p.loc,
                     "parameter '" + name + "' must be " + expected + ", got " + kind_name(p.kind));
}
} // namespace

bool Properties::get_bool(const std::string& name, bool def) const {
    const Property* p = find(name);
    if (!p) return def;
    if (p->kind != Property::Kind::Bool) wrong_kind(*p, name, "a boolean");
    return p->b;
}

int64_t Properties::get_int(const std::string& name, int64_t def) const {
    const Property* p = find(name);
    if (!p) return def;
    if (p->kind != Property::Kind::Int) wrong_kind(*p, name, "an integer");
    return p->i;
}

float Properties::get_float(const std::string& name, float def) const {
    const Property* p = find(name);
    if (!p) return def;
    if (p->kind == Property::Kind::Int) return float(p->i);
    if (p->kind != Property::Kind::Float) wrong_kind(*p, name, "a float");
    return float(p->f);
}

std::string Properties::get_string(const std::string& name, const std::string& def) const {
    const Property* p = find(name);
    if (!p) return def;
    if (p->kind != Property::Kind::String) wrong_kind(*p, name, "a string");
    return p->s;
}

Color Properties::get_color(const std::string& name, Color def) const {
    const Property* p = find(name);
    if (!p) return def;
    if (p->kind == Property::Kind::Float) return Color(float(p->f));
    if (p->kind != Property::Kind::Color) wrong_kind(*p, name, "an rgb or spectrum");
    return p->v;
}

Vec3 Properties::get_point(const std::string& name, Vec3 def) const {
    const Property* p = find(name);
    if (!p) return def;
    if (p->kind != Property::Kind::Point && p->kind != Property::Kind::Vector)
        wrong_kind(*p, name, "a point");
    return p->v;
}

Vec3 Properties::get_vector(const std::string& name, Vec3 def) const {
    return get_point(name, def);
}

glm::mat4 Properties::get_transform(const std::string& name, const glm::mat4& def) const {
    const Property* p = find(name);
    if (!p) return def;
    if (p->kind != Property::Kind::Transform) wrong_kind(*p, name, "a transform");
    return p->m;
}

std::vector<ChildObject> Properties::children(const std::string& tag) const {
    std::vector<ChildObject> out;
    for (const Child& c : children_)
        if (c.tag == tag) {
            c.used = true;
            out.push_back(c.obj);
        }
    return out;
}

bool Properties::mentions(const std::string& name) const {
    if (props_.count(name)) return true;
    for (const Child& c : children_)
        if (c.obj.name == name) return true;
    return false;
}

std::optional<ChildObject> Properties::child_named(const std::string& name) const {
    if (observer) observer(*this, name);
    for (const Child& c : children_)
        if (!c.obj.name.empty() && c.obj.name == name) {
            c.used = true;
            return c.obj;
        }
    return std::nullopt;
}

void Properties::mark_all_used() const {
    for (const auto& [name, p] : props_)
        p.used = true;
    for (const Child& c : children_)
        c.used = true;
}

void Properties::check_unused(bool allow_unused) const {
    std::string what = "<" + tag_ + (type_.empty() ? "" : " type=\"" + type_ + "\"") + ">";
    for (const auto& [name, p] : props_)
        if (!p.used) {
            std::string msg = "parameter '" + name + "' is not used by " + what;
            if (!allow_unused)
                throw SceneError(p.loc, msg + " (--allow-unused makes this a warning)");
            warn(p.loc.str() + ": " + msg);
        }
    for (const Child& c : children_)
        if (!c.used) {
            std::string msg = "nested <" + c.tag + "> is not used by " + what;
            if (!allow_unused)
                throw SceneError(c.obj.loc, msg + " (--allow-unused makes this a warning)");
            warn(c.obj.loc.str() + ": " + msg);
        }
}

} // namespace gilab
