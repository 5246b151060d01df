#include "xml.hpp"

#include "util/log.hpp"

#include <tinyxml2.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace fs = std::filesystem;

namespace gilab {

const std::string* XmlNode::find_attr(const std::string& name) const {
    for (size_t i = 0; i < attrs.size(); ++i)
        if (attrs[i].first == name) {
            attr_used.resize(attrs.size());
            attr_used[i] = true;
            return &attrs[i].second;
        }
    return nullptr;
}

const std::string& XmlNode::attr(const std::string& name) const {
    const std::string* v = find_attr(name);
    if (!v) throw SceneError(loc, "<" + tag + "> needs the attribute '" + name + "'");
    return *v;
}

std::string XmlNode::attr_or(const std::string& name, const std::string& fallback) const {
    const std::string* v = find_attr(name);
    return v ? *v : fallback;
}

void XmlNode::check_attrs_used() const {
    attr_used.resize(attrs.size());
    for (size_t i = 0; i < attrs.size(); ++i)
        if (!attr_used[i])
            throw SceneError(loc, "unexpected attribute '" + attrs[i].first + "' on <" + tag + ">");
}

// Mitsuba 3's rule for 0.x names: an underscore where a lower-case letter meets an upper-case
// one, and that run of capitals lower-cased (intIOR -> int_ior, toWorld -> to_world); every other
// character stays as written.
std::string camel_to_snake(const std::string& name) {
    auto lower = [](char c) { return std::islower(static_cast<unsigned char>(c)) != 0; };
    auto upper = [](char c) { return std::isupper(static_cast<unsigned char>(c)) != 0; };
    std::string out;
    for (size_t i = 0; i < name.size(); ++i) {
        if (i == 0 || !lower(name[i - 1]) || !upper(name[i])) {
            out += name[i];
            continue;
        }
        out += '_';
        for (; i < name.size() && upper(name[i]); ++i)
            out += char(std::tolower(static_cast<unsigned char>(name[i])));
        --i;
    }
    return out;
}

namespace {

constexpr size_t kMaxXmlBytes = size_t(256) << 20;

struct SourceText {
    std::string path;
    std::vector<std::string> lines;
    int column_of(int line, const std::string& tag) const {
        if (line < 1 || line > int(lines.size())) return 0;
        size_t pos = lines[line - 1].find("<" + tag);
        return pos == std::string::npos ? 0 : int(pos) + 1;
    }
};

int major_version(const std::string& v, const SourceLoc& loc) {
    int major = 0;
    size_t used = 0;
    try {
        major = std::stoi(v, &used);
    } catch (...) {
        used = 0;
    }
    if (used == 0)
        throw SceneError(loc,
                         "the scene's version attribute must be like \"3.0.0\", got \"" + v + "\"");
    return major;
}

XmlNode convert(const tinyxml2::XMLElement* e, const SourceText& src) {
    XmlNode n;
    n.tag = e->Name();
    n.loc = {src.path, e->GetLineNum(), src.column_of(e->GetLineNum(), n.tag)};
    for (const tinyxml2::XMLAttribute* a = e->FirstAttribute(); a; a = a->Next())
        n.attrs.emplace_back(a->Name(), a->Value());
    for (const tinyxml2::XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement())
        n.children.push_back(convert(c, src));
    return n;
}

std::string read_text_file(const std::string& path, const SourceLoc& from) {
    std::error_code ec;
    if (fs::is_directory(path, ec))
        throw SceneError(from, "'" + path + "' is a directory, expected a scene file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw SceneError(from, "cannot open scene file '" + path + "'");
    std::ostringstream ss;
    ss << in.rdbuf();
    std::string text = ss.str();
    if (text.size() > kMaxXmlBytes)
        throw SceneError(from, "scene file '" + path + "' is larger than 256 MiB");
    return text;
}

// A 0.x bitmap or checkerboard's uscale, vscale, uoffset and voffset (uv * scale + offset, in
// 0.6's Texture2D; uvscale is both scales' default) become the to_uv transform Mitsuba 3 has in
// their place.
void upgrade_uv_mapping(XmlNode& tex) {
    const std::string* type = tex.find_attr("type");
    if (!type || (*type != "bitmap" && *type != "checkerboard")) return;
    std::map<std::string, std::string> given; // by name; "$x" values are substituted later
    std::vector<XmlNode> rest;
    SourceLoc at = tex.loc;
    for (XmlNode& c : tex.children) {
        const std::string* name = c.tag == "float" ? c.find_attr("name") : nullptr;
        const std::string* value = name ? c.find_attr("value") : nullptr;
        if (name && value &&
            (*name == "uscale" || *name == "vscale" || *name == "uvscale" || *name == "uoffset" ||
             *name == "voffset")) {
            given[*name] = *value;
            at = c.loc;
            continue;
        }
        rest.push_back(c);
    }
    if (given.empty()) return; // the texture keeps its children untouched
    auto get = [&](const char* name, const char* fallback) {
        return given.count(name) ? given[name] : std::string(fallback);
    };
    std::string both = get("uvscale", "1");
    XmlNode scale{"scale",
                  {{"x", get("uscale", both.c_str())}, {"y", get("vscale", both.c_str())}},
                  {},
                  at,
                  {}};
    XmlNode shift{
        "translate", {{"x", get("uoffset", "0")}, {"y", get("voffset", "0")}}, {}, at, {}};
    rest.push_back(XmlNode{"transform", {{"name", "to_uv"}}, {scale, shift}, at, {}});
    tex.children = std::move(rest);
}

// Mitsuba 0.x/1.x -> 3.x: property names become snake_case and a few tags change name.
void upgrade(XmlNode& n) {
    n.legacy = true;
    static const std::set<std::string> named_tags = {
        "integer", "float",   "boolean",   "string",  "rgb",     "srgb",       "spectrum",
        "point",   "vector",  "transform", "ref",     "texture", "bsdf",       "emitter",
        "shape",   "sampler", "film",      "rfilter", "sensor",  "integrator", "blackbody"};
    if (n.tag == "lookAt") n.tag = "lookat";
    if (named_tags.count(n.tag))
        for (auto& [k, v] : n.attrs)
            if (k == "name") v = camel_to_snake(v);
    for (XmlNode& c : n.children)
        upgrade(c);
    if (n.tag == "texture") upgrade_uv_mapping(n);
    const std::string* type = n.tag == "bsdf" ? n.find_attr("type") : nullptr;
    if (type && *type == "diffuse") // 0.6's diffuse reads either name; Mitsuba 3 renames it
        for (XmlNode& c : n.children)
            for (auto& [k, v] : c.attrs)
                if (k == "name" && v == "diffuse_reflectance") v = "reflectance";
}

class Reader {
  public:
    explicit Reader(const XmlOptions& opts) : opts_(opts) {}

    XmlNode read(const std::string& text, const std::string& path, const SourceLoc& from,
                 std::string* version_out) {
        std::string canon = fs::weakly_canonical(fs::absolute(path)).string();
        if (std::find(stack_.begin(), stack_.end(), canon) != stack_.end())
            throw SceneError(from, "recursive include of '" + path + "'");
        stack_.push_back(canon);

        SourceText src{path, {}};
        {
            std::istringstream ls(text);
            std::string line;
            while (std::getline(ls, line))
                src.lines.push_back(line);
        }
        tinyxml2::XMLDocument doc;
        if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) {
            std::string why = doc.ErrorStr() ? doc.ErrorStr() : "malformed XML";
            throw SceneError({path, doc.ErrorLineNum(), 0}, "malformed XML: " + why);
        }
        const tinyxml2::XMLElement* root = doc.RootElement();
        if (!root)
            throw SceneError({path, 1, 1}, "no root element; expected <scene version=\"...\">");
        if (const tinyxml2::XMLElement* second = root->NextSiblingElement())
            throw SceneError(
                {path, second->GetLineNum(), src.column_of(second->GetLineNum(), second->Name())},
                "malformed XML: a second root element <" + std::string(second->Name()) +
                    "> after <" + root->Name() + ">");
        XmlNode node = convert(root, src);
        if (node.tag != "scene")
            throw SceneError(node.loc, "root element is <" + node.tag + ">, expected <scene>");
        const std::string& version = node.attr("version");
        node.check_attrs_used();
        if (major_version(version, node.loc) < 2) upgrade(node);
        if (version_out) *version_out = version;
        expand_includes(node, fs::path(path).parent_path());
        stack_.pop_back();
        return node;
    }

    std::vector<std::string> search_dirs; // the <path> folders, in the order read
    std::vector<std::string> files;       // included files, in the order read
    std::string main_dir;                 // the main scene file's folder

    // Where a relative name is looked up after the including file's folder, so far.
    std::vector<std::string> dirs() const {
        std::vector<std::string> d = {main_dir};
        d.insert(d.end(), search_dirs.begin(), search_dirs.end());
        d.insert(d.end(), opts_.search_dirs.begin(), opts_.search_dirs.end());
        return d;
    }

  private:
    void expand_includes(XmlNode& scene, const fs::path& dir) {
        std::vector<XmlNode> out;
        for (XmlNode& c : scene.children) {
            if (c.tag == "include") {
                std::string file = c.attr("filename");
                c.check_attrs_used();
                fs::path p = find_scene_file(file, c.loc.file, dirs(), c.loc);
                XmlNode sub = read(read_text_file(p.string(), c.loc), p.string(), c.loc, nullptr);
                files.push_back(p.lexically_normal().string());
                for (XmlNode& sc : sub.children)
                    out.push_back(std::move(sc));
            } else if (c.tag == "path") {
                std::string value = c.attr("value");
                c.check_attrs_used();
                fs::path p = fs::path(value).is_absolute() ? fs::path(value) : dir / value;
                search_dirs.push_back(p.lexically_normal().string());
            } else {
                out.push_back(std::move(c));
            }
        }
        scene.children = std::move(out);
    }

    const XmlOptions& opts_;
    std::vector<std::string> stack_;
};

bool is_name_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

void substitute(XmlNode& n, const std::map<std::string, std::string>& values,
                std::set<std::string>& used) {
    for (auto& [k, v] : n.attrs) {
        if (v.find('$') == std::string::npos) continue;
        std::string out;
        for (size_t i = 0; i < v.size(); ++i) {
            if (v[i] == '$' && i + 1 < v.size() && is_name_char(v[i + 1])) {
                size_t j = i + 1;
                while (j < v.size() && is_name_char(v[j]))
                    ++j;
                std::string name = v.substr(i + 1, j - i - 1);
                auto it = values.find(name);
                if (it == values.end())
                    throw SceneError(n.loc, "'$" + name + "' has no value: add <default name=\"" +
                                                name + "\" value=\"...\"/> or pass -D " + name +
                                                "=...");
                used.insert(name);
                out += it->second;
                i = j - 1;
            } else {
                out += v[i];
            }
        }
        v = out;
    }
    for (XmlNode& c : n.children)
        substitute(c, values, used);
}

XmlScene finish(Reader& reader, XmlNode root, const std::string& path, const std::string& version,
                const XmlOptions& opts) {
    std::map<std::string, std::string> values = opts.defines;
    std::vector<XmlNode> rest;
    for (XmlNode& c : root.children) {
        if (c.tag == "integrator" && opts.drop_integrator) continue;
        if (c.tag == "default") {
            std::string name = c.attr("name"), value = c.attr("value");
            c.check_attrs_used();
            values.emplace(name, value); // -D wins over <default>
        } else {
            rest.push_back(std::move(c));
        }
    }
    root.children = std::move(rest);
    std::set<std::string> used;
    substitute(root, values, used);
    for (const auto& [k, v] : opts.defines)
        if (!used.count(k)) warn("-D " + k + "=" + v + " is not used by the scene");
    XmlScene scene;
    scene.root = std::move(root);
    scene.search_dirs = reader.dirs();
    scene.version = version;
    std::error_code ec;
    if (fs::is_regular_file(path, ec)) scene.files.push_back(path);
    scene.files.insert(scene.files.end(), reader.files.begin(), reader.files.end());
    return scene;
}

} // namespace

XmlScene load_xml_scene_string(const std::string& text, const std::string& virtual_path,
                               const XmlOptions& options) {
    Reader reader(options);
    reader.main_dir = fs::path(virtual_path).parent_path().string();
    std::string version;
    XmlNode root = reader.read(text, virtual_path, {virtual_path, 0, 0}, &version);
    return finish(reader, std::move(root), virtual_path, version, options);
}

std::string find_scene_file(const std::string& name, const std::string& including_file,
                            const std::vector<std::string>& dirs, const SourceLoc& loc) {
    fs::path p(name);
    if (p.is_absolute()) return p.string();
    std::vector<fs::path> tried = {fs::path(including_file).parent_path()};
    for (const std::string& d : dirs)
        if (std::find(tried.begin(), tried.end(), fs::path(d)) == tried.end()) tried.push_back(d);
    std::error_code ec;
    for (const fs::path& d : tried)
        if (fs::exists(d / p, ec)) return (d / p).lexically_normal().string();
    std::string list;
    for (const fs::path& d : tried)
        list += (list.empty() ? "" : ", ") + ("'" + (d.empty() ? "." : d.string()) + "'");
    throw SceneError(loc, "'" + name + "' does not exist in any folder searched: " + list +
                              " (add one with <path value=\"...\"/> or -a DIR)");
}

XmlScene load_xml_scene(const std::string& path, const XmlOptions& options) {
    std::string text = read_text_file(path, {path, 0, 0});
    return load_xml_scene_string(text, path, options);
}

} // namespace gilab
