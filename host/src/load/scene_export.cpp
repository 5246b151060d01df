#include "load/scene_export.hpp"

#include "util/error.hpp"
#include "util/markup.hpp"

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <unistd.h>

namespace fs = std::filesystem;

namespace gilab {

namespace {

void write_node(std::ostringstream& o, const XmlNode& n, int depth,
                const std::function<std::string(const XmlNode&)>& mesh_file) {
    std::string pad(size_t(depth) * 4, ' ');
    const bool memory_mesh = n.tag == "shape" && n.mesh;
    o << pad << '<' << n.tag;
    for (const auto& [k, v] : n.attrs)
        o << ' ' << k << "=\"" << markup_escaped(memory_mesh && k == "type" ? "ply" : v) << '"';
    if (n.children.empty() && !memory_mesh) {
        o << "/>\n";
        return;
    }
    o << ">\n";
    if (memory_mesh)
        o << pad << "    <string name=\"filename\" value=\"" << markup_escaped(mesh_file(n))
          << "\"/>\n";
    for (const XmlNode& c : n.children)
        write_node(o, c, depth + 1, mesh_file);
    o << pad << "</" << n.tag << ">\n";
}

// A file name from an object's id: letters, digits, '-', '_' and '.', nothing else.
std::string file_stem(const std::string& id) {
    std::string s;
    for (char c : id)
        s += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.' ? c
                                                                                             : '_';
    return s.empty() || s[0] == '.' ? "mesh" + s : s;
}

void write_file(const std::string& path, const std::string& bytes) {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f.write(bytes.data(), std::streamsize(bytes.size()));
    f.close();
    if (!f) throw Error("cannot write '" + path + "'");
}

std::string ply_bytes(const Mesh& m) {
    std::ostringstream o;
    o << "ply\nformat binary_little_endian 1.0\ncomment written by gilab\nelement vertex "
      << m.p.size() << "\nproperty float x\nproperty float y\nproperty float z\n";
    if (!m.n.empty()) o << "property float nx\nproperty float ny\nproperty float nz\n";
    if (!m.uv.empty()) o << "property float u\nproperty float v\n";
    o << "element face " << m.tris.size()
      << "\nproperty list uchar int vertex_indices\nend_header\n";
    std::string out = o.str();
    auto put = [&](const void* p, size_t n) { out.append(static_cast<const char*>(p), n); };
    static_assert(sizeof(float) == 4 && sizeof(int32_t) == 4);
    for (size_t i = 0; i < m.p.size(); ++i) { // x86 and ARM are little-endian: bytes as they are
        put(&m.p[i], 12);
        if (!m.n.empty()) put(&m.n[i], 12);
        if (!m.uv.empty()) put(&m.uv[i], 8);
    }
    for (const glm::uvec3& t : m.tris) {
        const unsigned char three = 3;
        put(&three, 1);
        int32_t v[3] = {int32_t(t.x), int32_t(t.y), int32_t(t.z)};
        put(v, 12);
    }
    return out;
}

} // namespace

std::string scene_xml(const XmlNode& root,
                      const std::function<std::string(const XmlNode&)>& mesh_file) {
    std::ostringstream o;
    o << "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n";
    write_node(o, root, 0, mesh_file);
    return o.str();
}

void save_ply(const std::string& path, const Mesh& mesh) { write_file(path, ply_bytes(mesh)); }

void export_scene(const XmlNode& root, const std::string& path) {
    fs::path out = fs::absolute(path);
    if (out.filename().empty() || !fs::is_directory(out.parent_path()))
        throw Error("cannot export to '" + path + "': its folder does not exist");
    const std::string mesh_dir = out.stem().string() + "-meshes";
    std::map<const XmlNode*, std::string> names;
    std::set<std::string> taken;
    std::function<void(const XmlNode&)> name_meshes = [&](const XmlNode& n) {
        if (n.tag == "shape" && n.mesh) {
            std::string stem = file_stem(n.attr_or("id", "mesh")), name = stem + ".ply";
            for (int k = 2; taken.count(name); ++k)
                name = stem + "-" + std::to_string(k) + ".ply";
            taken.insert(name);
            names[&n] = mesh_dir + "/" + name;
        }
        for (const XmlNode& c : n.children)
            name_meshes(c);
    };
    name_meshes(root);

    // Every file under a temporary name first; renamed into place only when all are written.
    const std::string tmp = ".gilab-tmp-" + std::to_string(::getpid());
    std::vector<std::pair<fs::path, fs::path>> written;
    try {
        if (!names.empty()) fs::create_directories(out.parent_path() / mesh_dir);
        std::function<void(const XmlNode&)> write_meshes = [&](const XmlNode& n) {
            if (auto it = names.find(&n); it != names.end()) {
                fs::path final_path = out.parent_path() / it->second;
                fs::path tmp_path = final_path.string() + tmp;
                written.emplace_back(tmp_path, final_path);
                save_ply(tmp_path.string(), *n.mesh);
            }
            for (const XmlNode& c : n.children)
                write_meshes(c);
        };
        write_meshes(root);
        fs::path tmp_xml = out.string() + tmp;
        written.emplace_back(tmp_xml, out);
        write_file(tmp_xml.string(),
                   scene_xml(root, [&](const XmlNode& n) { return names.at(&n); }));
    } catch (...) {
        std::error_code ec;
        for (const auto& [t, f] : written)
            fs::remove(t, ec);
        throw;
    }
    for (const auto& [t, f] : written)
        fs::rename(t, f);
}

} // namespace gilab
