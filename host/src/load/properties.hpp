// Phase 2: one scene object's typed parameters. Every lookup marks the parameter used, so that
// a misspelt or unsupported parameter is reported (error by default) instead of ignored.
#pragma once

#include "xml.hpp"

#include <gilab/math.hpp>
#include <glm/mat4x4.hpp>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace gilab {

struct Property {
    enum class Kind { Bool, Int, Float, String, Color, Point, Vector, Transform };
    Kind kind = Kind::Float;
    bool b = false;
    int64_t i = 0;
    double f = 0;
    std::string s;
    Vec3 v{0.f};
    glm::mat4 m{1.f};
    SourceLoc loc;
    mutable bool used = false;
};

const char* kind_name(Property::Kind k);

// A nested object: inline element, or the target of a <ref>.
struct ChildObject {
    std::string name; // name="..." attribute, may be empty
    const XmlNode* node = nullptr;
    SourceLoc loc; // of the element or the <ref> that names it
};

using IdTable = std::map<std::string, const XmlNode*>;

class Properties {
  public:
    Properties(const XmlNode& node, const IdTable& ids);

    const std::string& tag() const { return tag_; }
    const std::string& type() const { return type_; }
    const std::string& id() const { return id_; }
    const SourceLoc& loc() const { return loc_; }
    // Written in a 0.x file: where Mitsuba 0.6 and 3 differ, 0.6's meaning holds.
    bool legacy() const { return legacy_; }

    bool has(const std::string& name) const {
        if (observer) observer(*this, name);
        return props_.count(name) != 0;
    }
    bool get_bool(const std::string& name, bool def) const;
    int64_t get_int(const std::string& name, int64_t def) const;
    float get_float(const std::string& name, float def) const;
    std::string get_string(const std::string& name, const std::string& def) const;
    Color get_color(const std::string& name, Color def) const;
    Vec3 get_point(const std::string& name, Vec3 def) const;
    Vec3 get_vector(const std::string& name, Vec3 def) const;
    glm::mat4 get_transform(const std::string& name, const glm::mat4& def) const;
    const Property* find(const std::string& name) const; // marks used
    SourceLoc loc_of(const std::string& name) const;

    // Nested objects with the given tag (e.g. "bsdf"), marked used.
    std::vector<ChildObject> children(const std::string& tag) const;
    // The nested object called `name` (a texture given as parameter), if any; marked used.
    std::optional<ChildObject> child_named(const std::string& name) const;

    // Whether the element gives `name`, asked only to refuse it where it does not belong: not
    // a parameter the element reads (and not told to the observer below).
    bool mentions(const std::string& name) const;
    // Told every parameter name the loader asks for (has, find and the get_ calls, child_named),
    // given or not: how a test proves that docs/scene-format.md lists what the loader reads.
    // Null outside that test.
    static inline void (*observer)(const Properties& p, const std::string& name) = nullptr;

    // For objects rendered by a stand-in (BSDF fallback): their parameters are theirs, not ours.
    void mark_all_used() const;
    // Parameters and nested objects nobody asked for: error, or warning when allowed.
    void check_unused(bool allow_unused) const;

  private:
    std::string tag_, type_, id_;
    SourceLoc loc_;
    bool legacy_ = false;
    std::map<std::string, Property> props_;
    struct Child {
        std::string tag;
        ChildObject obj;
        mutable bool used = false;
    };
    std::vector<Child> children_;
};

// Strict number parsing: the whole string, finite, in range; errors name `loc`.
double parse_float(const std::string& s, const SourceLoc& loc);
int64_t parse_int(const std::string& s, const SourceLoc& loc);
bool parse_bool(const std::string& s, const SourceLoc& loc);
std::vector<double> parse_float_list(const std::string& s, const SourceLoc& loc);
glm::mat4 parse_transform(const XmlNode& node);
// The linear RGB of an <rgb>, <srgb> or <spectrum value="..."> element.
Color parse_color(const XmlNode& node);

} // namespace gilab
