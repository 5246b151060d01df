#include "load/mesh_io.hpp"

#include "util/log.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

namespace gilab {

namespace {

enum class Fmt { Ascii, Little, Big };

struct PlyProp {
    std::string name;
    int size = 0; // bytes of the value (or of the list items)
    bool is_float = false, is_signed = false;
    bool is_list = false;
    int count_size = 0; // bytes of the list count
};

struct PlyElement {
    std::string name;
    uint64_t count = 0;
    std::vector<PlyProp> props;
};

bool type_info(const std::string& t, int& size, bool& is_float, bool& is_signed) {
    struct T {
        const char* a;
        const char* b;
        int size;
        bool f, s;
    };
    static const T types[] = {
        {"char", "int8", 1, false, true},    {"uchar", "uint8", 1, false, false},
        {"short", "int16", 2, false, true},  {"ushort", "uint16", 2, false, false},
        {"int", "int32", 4, false, true},    {"uint", "uint32", 4, false, false},
        {"float", "float32", 4, true, true}, {"double", "float64", 8, true, true}};
    for (const T& x : types)
        if (t == x.a || t == x.b) {
            size = x.size;
            is_float = x.f;
            is_signed = x.s;
            return true;
        }
    return false;
}

// Mitsuba's PLY colours: properties r, g, b (or red, green, blue) of vertices or faces.
// Integer channels are normalized and read as sRGB-encoded, as Mitsuba reads them; floats are
// linear as they stand.
struct ColorProps {
    int idx[3] = {-1, -1, -1};
    bool found() const { return idx[0] >= 0 && idx[1] >= 0 && idx[2] >= 0; }
    static ColorProps find(const PlyElement& e) {
        ColorProps c;
        const char* short_names[3] = {"r", "g", "b"};
        const char* long_names[3] = {"red", "green", "blue"};
        for (size_t i = 0; i < e.props.size(); ++i)
            for (int k = 0; k < 3; ++k)
                if (!e.props[i].is_list &&
                    (e.props[i].name == short_names[k] || e.props[i].name == long_names[k]))
                    c.idx[k] = int(i);
        return c;
    }
    Color read(const PlyElement& e, const std::vector<double>& row) const {
        Color out;
        for (int k = 0; k < 3; ++k) {
            const PlyProp& p = e.props[size_t(idx[k])];
            double v = row[size_t(idx[k])];
            if (!p.is_float) {
                double max = std::ldexp(1.0, 8 * p.size - (p.is_signed ? 1 : 0)) - 1.0;
                v = std::clamp(v / max, 0.0, 1.0);
                v = v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
            }
            out[k] = float(v);
        }
        return out;
    }
};

// Mitsuba 3's other PLY attributes: a run of properties NAME_p whose postfixes follow x, y, z,
// r, g, b, 0, 1, 2 or 1, 2, 3, one or three long, is the attribute `kind`_NAME (`kind`_NAME_color
// for an r, g, b run). Anything else is ignored with a warning, as Mitsuba ignores it.
struct AttributeGroup {
    std::string name;
    std::vector<int> idx; // the element's properties, in order
};

std::vector<AttributeGroup> attribute_groups(const PlyElement& e, const std::string& kind,
                                             const std::set<std::string>& reserved,
                                             const std::string& path) {
    static const char* kRuns[4] = {"xyzw", "rgba", "0123", "1234"};
    std::vector<AttributeGroup> out;
    std::set<std::string> seen;
    std::string prefix;
    int run = -1; // the open group's postfix run
    std::vector<int> idx;
    auto ignored = [&](const std::string& what) {
        warn("PLY '" + path + "': " + what + " is not a mesh attribute gilab reads: ignored");
    };
    auto flush = [&] {
        if (run < 0) return;
        if (idx.size() == 1 || idx.size() == 3)
            out.push_back({kind + "_" + prefix + (run == 1 ? "_color" : ""), idx});
        else
            ignored(kind + " attribute '" + prefix + "' with " + std::to_string(idx.size()) +
                    " fields (Mitsuba reads 1 or 3)");
        seen.insert(prefix);
        run = -1;
        idx.clear();
    };
    for (size_t i = 0; i < e.props.size(); ++i) {
        const PlyProp& p = e.props[i];
        if (p.is_list || reserved.count(p.name)) continue;
        size_t cut = p.name.find_last_of('_');
        std::string pre = cut == std::string::npos ? "" : p.name.substr(0, cut);
        char post = cut != std::string::npos && cut + 2 == p.name.size() ? p.name.back() : 0;
        if (run >= 0 && pre == prefix && idx.size() < 4 && post == kRuns[run][idx.size()]) {
            idx.push_back(int(i));
            continue;
        }
        flush();
        for (int r = 0; r < 4 && post && !seen.count(pre); ++r)
            if (post == kRuns[r][0]) {
                run = r;
                prefix = pre;
                idx = {int(i)};
                break;
            }
        if (run < 0) ignored(kind + " property '" + p.name + "'");
    }
    flush();
    return out;
}

// Reads the groups' values of one row into the mesh's arrays (`copies` times: a polygon's
// triangles).
void read_groups(const std::vector<AttributeGroup>& groups, const std::vector<double>& row,
                 std::vector<MeshAttributeArray>& arrays, size_t copies) {
    for (size_t g = 0; g < groups.size(); ++g)
        for (size_t c = 0; c < copies; ++c)
            for (int i : groups[g].idx)
                arrays[g].values.push_back(float(row[size_t(i)]));
}

class PlyReader {
  public:
    PlyReader(const std::string& path, const SourceLoc& loc) : path_(path), loc_(loc) {}

    Mesh read() {
        std::ifstream in(path_, std::ios::binary);
        if (!in) fail("cannot open the file");
        std::ostringstream ss;
        ss << in.rdbuf();
        data_ = ss.str();
        if (data_.rfind("ply", 0) != 0) fail("not a PLY file (it does not start with 'ply')");
        parse_header();
        Mesh m;
        for (const PlyElement& e : elements_) {
            if (e.name == "vertex")
                read_vertices(e, m);
            else if (e.name == "face")
                read_faces(e, m);
            else
                skip_element(e);
        }
        if (m.p.empty() || m.tris.empty()) fail("no vertices or no faces");
        return m;
    }

  private:
    [[noreturn]] void fail(const std::string& why) const {
        throw SceneError(loc_, "PLY '" + path_ + "': " + why);
    }

    std::string next_line() {
        size_t end = data_.find('\n', pos_);
        if (end == std::string::npos) fail("the header does not end with end_header");
        std::string line = data_.substr(pos_, end - pos_);
        pos_ = end + 1;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        return line;
    }

    void parse_header() {
        if (next_line() != "ply") fail("not a PLY file (the first line is not 'ply')");
        for (;;) {
            std::istringstream ls(next_line());
            std::string kw;
            ls >> kw;
            if (kw == "format") {
                std::string f;
                ls >> f;
                if (f == "ascii")
                    fmt_ = Fmt::Ascii;
                else if (f == "binary_little_endian")
                    fmt_ = Fmt::Little;
                else if (f == "binary_big_endian")
                    fmt_ = Fmt::Big;
                else
                    fail("unknown format '" + f + "'");
            } else if (kw == "element") {
                PlyElement e;
                std::string count;
                ls >> e.name >> count;
                try {
                    size_t used = 0;
                    e.count = std::stoull(count, &used);
                    if (used != count.size()) throw 0;
                } catch (...) {
                    fail("bad element count '" + count + "'");
                }
                elements_.push_back(e);
            } else if (kw == "property") {
                if (elements_.empty()) fail("property before any element");
                PlyProp p;
                std::string t;
                ls >> t;
                if (t == "list") {
                    std::string ct, it;
                    ls >> ct >> it >> p.name;
                    bool f, s;
                    if (!type_info(ct, p.count_size, f, s) || f)
                        fail("bad list count type '" + ct + "'");
                    if (!type_info(it, p.size, p.is_float, p.is_signed))
                        fail("bad list item type '" + it + "'");
                    p.is_list = true;
                } else {
                    ls >> p.name;
                    if (!type_info(t, p.size, p.is_float, p.is_signed))
                        fail("bad property type '" + t + "'");
                }
                elements_.back().props.push_back(p);
            } else if (kw == "end_header") {
                break;
            } else if (kw == "comment" || kw == "obj_info" || kw.empty()) {
                continue;
            } else {
                fail("unexpected header line starting with '" + kw + "'");
            }
        }
        // Refuse counts the file cannot hold before anything is allocated.
        for (const PlyElement& e : elements_) {
            uint64_t row = 0;
            for (const PlyProp& p : e.props)
                row += p.is_list ? p.count_size : p.size;
            if (fmt_ == Fmt::Ascii) row = std::max<uint64_t>(row ? 2 * e.props.size() : 0, 0);
            if (row && e.count > (data_.size() - pos_) / row + 1)
                fail("element '" + e.name + "' declares " + std::to_string(e.count) +
                     " entries but the file is too short for them");
        }
    }

    double read_value(int size, bool is_float, bool is_signed) {
        if (fmt_ == Fmt::Ascii) {
            while (pos_ < data_.size() && std::isspace(static_cast<unsigned char>(data_[pos_])))
                ++pos_;
            if (pos_ >= data_.size()) fail("file ends early (truncated)");
            const char* b = data_.c_str() + pos_;
            char* end = nullptr;
            double v = std::strtod(b, &end);
            if (end == b) fail("bad number in ASCII data");
            pos_ += size_t(end - b);
            return v;
        }
        if (pos_ + size_t(size) > data_.size()) fail("file ends early (truncated)");
        unsigned char buf[8];
        std::memcpy(buf, data_.data() + pos_, size_t(size));
        pos_ += size_t(size);
        if (fmt_ == Fmt::Big) std::reverse(buf, buf + size);
        if (is_float) {
            if (size == 4) {
                float f;
                std::memcpy(&f, buf, 4);
                return f;
            }
            double d;
            std::memcpy(&d, buf, 8);
            return d;
        }
        uint64_t u = 0;
        for (int i = size - 1; i >= 0; --i)
            u = (u << 8) | buf[i];
        if (is_signed && size < 8 && (u >> (size * 8 - 1)) & 1) u |= ~uint64_t(0) << (size * 8);
        return is_signed ? double(int64_t(u)) : double(u);
    }

    void read_vertices(const PlyElement& e, Mesh& m) {
        int ix = -1, iy = -1, iz = -1, inx = -1, iny = -1, inz = -1, iu = -1, iv = -1;
        for (size_t i = 0; i < e.props.size(); ++i) {
            const std::string& n = e.props[i].name;
            int k = int(i);
            if (n == "x")
                ix = k;
            else if (n == "y")
                iy = k;
            else if (n == "z")
                iz = k;
            else if (n == "nx")
                inx = k;
            else if (n == "ny")
                iny = k;
            else if (n == "nz")
                inz = k;
            else if (n == "u" || n == "s" || n == "texture_u" || n == "texture_s")
                iu = k;
            else if (n == "v" || n == "t" || n == "texture_v" || n == "texture_t")
                iv = k;
        }
        if (ix < 0 || iy < 0 || iz < 0) fail("vertices have no x, y, z");
        bool has_n = inx >= 0 && iny >= 0 && inz >= 0, has_uv = iu >= 0 && iv >= 0;
        ColorProps colors = ColorProps::find(e);
        std::vector<AttributeGroup> groups = attribute_groups(
            e, "vertex", {"x", "y", "z",         "nx",        "ny",        "nz",        "u", "v",
                          "s", "t", "texture_u", "texture_v", "texture_s", "texture_t", "r", "g",
                          "b", "a", "red",       "green",     "blue",      "alpha"},
            path_);
        m.vertex_attributes = arrays_for(groups, colors.found(), "vertex");
        m.p.reserve(e.count);
        std::vector<double> row(e.props.size());
        for (uint64_t i = 0; i < e.count; ++i) {
            for (size_t k = 0; k < e.props.size(); ++k) {
                const PlyProp& p = e.props[k];
                if (p.is_list) {
                    uint64_t n = read_list_length(p, "vertex " + std::to_string(i));
                    for (uint64_t j = 0; j < n; ++j)
                        read_value(p.size, p.is_float, p.is_signed);
                    row[k] = 0;
                } else {
                    row[k] = read_value(p.size, p.is_float, p.is_signed);
                }
            }
            Vec3 p = Vec3(float(row[ix]), float(row[iy]), float(row[iz]));
            if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
                fail("vertex " + std::to_string(i) + " is not finite");
            m.p.push_back(p);
            if (has_n) m.n.emplace_back(float(row[inx]), float(row[iny]), float(row[inz]));
            if (has_uv) m.uv.emplace_back(float(row[iu]), float(row[iv]));
            if (colors.found()) m.vertex_color.push_back(colors.read(e, row));
            read_groups(groups, row, m.vertex_attributes, 1);
        }
        take_colors(m.vertex_attributes, "vertex_color", m.vertex_color);
    }

    // The arrays for an element's groups; a second colour attribute is refused.
    std::vector<MeshAttributeArray> arrays_for(const std::vector<AttributeGroup>& groups,
                                               bool have_colors, const std::string& kind) {
        std::vector<MeshAttributeArray> out;
        for (const AttributeGroup& g : groups) {
            if (g.name == kind + "_color" && have_colors)
                fail("the " + kind + "s have colours twice (r, g, b and a group named color)");
            out.push_back({g.name, int(g.idx.size()), {}});
        }
        return out;
    }

    // A three-float group named color is the mesh's vertex_color (or face_color), as in Mitsuba.
    static void take_colors(std::vector<MeshAttributeArray>& arrays, const std::string& name,
                            std::vector<Color>& colors) {
        for (size_t a = 0; a < arrays.size(); ++a) {
            if (arrays[a].name != name || arrays[a].dim != 3) continue;
            for (size_t i = 0; i < arrays[a].values.size() / 3; ++i)
                colors.push_back(arrays[a].at(i));
            arrays.erase(arrays.begin() + long(a));
            return;
        }
    }

    void read_faces(const PlyElement& e, Mesh& m) {
        int list = -1;
        for (size_t i = 0; i < e.props.size(); ++i)
            if (e.props[i].is_list &&
                (e.props[i].name == "vertex_indices" || e.props[i].name == "vertex_index"))
                list = int(i);
        if (list < 0) fail("faces have no vertex_indices list");
        ColorProps colors = ColorProps::find(e);
        std::vector<AttributeGroup> groups = attribute_groups(
            e, "face", {"r", "g", "b", "a", "red", "green", "blue", "alpha"}, path_);
        m.face_attributes = arrays_for(groups, colors.found(), "face");
        std::vector<uint32_t> poly;
        std::vector<double> row(e.props.size());
        for (uint64_t i = 0; i < e.count; ++i) {
            size_t triangles_before = m.tris.size();
            for (size_t k = 0; k < e.props.size(); ++k) {
                const PlyProp& p = e.props[k];
                if (!p.is_list) {
                    row[k] = read_value(p.size, p.is_float, p.is_signed);
                    continue;
                }
                uint64_t n = read_list_length(p, "face " + std::to_string(i));
                if (int(k) != list) {
                    for (uint64_t j = 0; j < n; ++j)
                        read_value(p.size, p.is_float, p.is_signed);
                    continue;
                }
                if (n < 3 || n > 1024)
                    fail("face " + std::to_string(i) + " has " + std::to_string(n) + " vertices");
                poly.clear();
                for (uint64_t j = 0; j < n; ++j) {
                    double idx = read_value(p.size, p.is_float, p.is_signed);
                    if (!(idx >= 0) || idx >= double(m.p.size()) || idx != std::floor(idx))
                        fail("face " + std::to_string(i) + " has vertex index " + number(idx) +
                             " out of range [0, " + std::to_string(m.p.size()) + ")");
                    poly.push_back(uint32_t(idx));
                }
                for (size_t j = 1; j + 1 < poly.size(); ++j)
                    m.tris.emplace_back(poly[0], poly[j], poly[j + 1]);
            }
            if (colors.found()) m.face_color.resize(m.tris.size(), colors.read(e, row));
            read_groups(groups, row, m.face_attributes, m.tris.size() - triangles_before);
        }
        take_colors(m.face_attributes, "face_color", m.face_color);
    }

    // A value as the file has it (any double: never cast to an integer for a message).
    static std::string number(double v) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.17g", v);
        return buf;
    }

    // ASCII files can hold anything where a count belongs: checked before it is cast.
    uint64_t read_list_length(const PlyProp& p, const std::string& what) {
        double count = read_value(p.count_size, false, false);
        if (!(count >= 0 && count <= 1e9) || count != std::floor(count))
            fail(what + " has a list length of " + number(count) +
                 ", expected a whole number from 0 to 1e9");
        return uint64_t(count);
    }

    void skip_element(const PlyElement& e) {
        if (e.props.empty()) return; // nothing stored, however many it declares
        for (uint64_t i = 0; i < e.count; ++i)
            for (const PlyProp& p : e.props) {
                uint64_t n = p.is_list ? read_list_length(p, e.name + " " + std::to_string(i)) : 1;
                for (uint64_t j = 0; j < n; ++j)
                    read_value(p.size, p.is_float, p.is_signed);
            }
    }

    std::string path_;
    SourceLoc loc_;
    std::string data_;
    size_t pos_ = 0;
    Fmt fmt_ = Fmt::Ascii;
    std::vector<PlyElement> elements_;
};

} // namespace

Mesh load_ply(const std::string& path, const SourceLoc& loc) { return PlyReader(path, loc).read(); }

} // namespace gilab
