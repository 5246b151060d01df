// Mitsuba's .serialized meshes, versions 3 and 4 (what Mitsuba 0.5, 0.6 and 3 write): per mesh a
// 4-byte header (magic 0x041C, version) and a zlib stream holding the flag word, the name
// (version 4), the counts, position / normal / uv / colour arrays and the triangles. Several
// meshes may follow one another; the file then ends in a table of their offsets and their
// count, which `shape_index` picks from. Every count is checked against what the stream holds.
#include "load/mesh_io.hpp"

#include <zlib.h>

#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

namespace gilab {

namespace {

constexpr uint16_t kMagic = 0x041C;
enum Flags : uint32_t {
    kNormals = 0x0001,
    kTexcoords = 0x0002,
    kColors = 0x0008,
    kFaceNormals = 0x0010,
    kDouble = 0x2000,
};

class SerializedReader {
  public:
    SerializedReader(const std::string& path, const SourceLoc& loc) : path_(path), loc_(loc) {}

    Mesh read(int shape_index, bool& face_normals) {
        std::ifstream in(path_, std::ios::binary);
        if (!in) fail("cannot open the file");
        std::ostringstream ss;
        ss << in.rdbuf();
        file_ = ss.str();
        if (file_.size() < 4 || u16(0) != kMagic)
            fail("not a Mitsuba .serialized file (its first two bytes are not 0x041C)");
        int version = u16(2);
        if (version == 5)
            fail("is a version 5 .serialized file, which gilab does not read yet (versions 3 "
                 "and 4, what Mitsuba 0.6 and 3 write by default, are read); convert it to PLY");
        if (version != 3 && version != 4)
            fail("has .serialized version " + std::to_string(version) + "; expected 3 or 4");
        size_t offset = 0;
        if (shape_index < 0) fail("shape_index must not be negative");
        if (shape_index > 0) offset = mesh_offset(shape_index, version);
        if (offset > file_.size() - 4 || u16(offset) != kMagic || u16(offset + 2) != version)
            fail("mesh " + std::to_string(shape_index) + " has no header at offset " +
                 std::to_string(offset));
        inflate_from(offset + 4);
        return parse(version, face_normals);
    }

  private:
    [[noreturn]] void fail(const std::string& what) const {
        throw SceneError(loc_, "mesh file '" + path_ + "' " + what);
    }
    uint16_t u16(size_t at) const {
        return uint16_t(uint8_t(file_[at]) | (uint8_t(file_[at + 1]) << 8));
    }
    template <class T> T file_value(size_t at) const {
        T v;
        std::memcpy(&v, file_.data() + at, sizeof v); // the format is little-endian, as is x86
        return v;
    }

    // The table at the end: uint32 count last, before it one offset per mesh (uint64 from
    // version 4 on, uint32 before).
    size_t mesh_offset(int index, int version) const {
        if (file_.size() < 8) fail("is too short for a table of meshes");
        uint32_t count = file_value<uint32_t>(file_.size() - 4);
        if (uint32_t(index) >= count)
            fail("holds " + std::to_string(count) + " meshes: shape_index " +
                 std::to_string(index) + " is out of range");
        size_t width = version >= 4 ? 8 : 4;
        if (uint64_t(count) * width + 4 > file_.size()) fail("has a damaged table of meshes");
        size_t at = file_.size() - 4 - width * (count - uint32_t(index));
        return width == 8 ? size_t(file_value<uint64_t>(at)) : size_t(file_value<uint32_t>(at));
    }

    void inflate_from(size_t at) {
        z_stream z{};
        if (inflateInit(&z) != Z_OK) fail("cannot be decompressed (zlib would not start)");
        z.next_in = reinterpret_cast<Bytef*>(file_.data() + at);
        z.avail_in = uInt(std::min<size_t>(file_.size() - at, 0x7fffffff));
        std::vector<unsigned char> chunk(1 << 16);
        int rc = Z_OK;
        while (rc == Z_OK) {
            z.next_out = chunk.data();
            z.avail_out = uInt(chunk.size());
            rc = inflate(&z, Z_NO_FLUSH);
            data_.append(reinterpret_cast<const char*>(chunk.data()), chunk.size() - z.avail_out);
        }
        inflateEnd(&z);
        if (rc != Z_STREAM_END)
            fail(std::string("has a damaged compressed stream (zlib: ") +
                 (z.msg ? z.msg : "truncated") + ")");
    }

    // Reads from the inflated stream, checking the bytes are there.
    void take(void* out, size_t bytes, const char* what) {
        if (bytes > data_.size() - pos_)
            fail(std::string("ends inside its ") + what + " (the counts promise more data)");
        if (out) std::memcpy(out, data_.data() + pos_, bytes);
        pos_ += bytes;
    }
    template <class T> T value(const char* what) {
        T v;
        take(&v, sizeof v, what);
        return v;
    }
    // `count` tuples of `dim` reals, in float or double.
    std::vector<float> reals(uint64_t count, int dim, bool dbl, const char* what) {
        size_t width = dbl ? 8 : 4;
        if (count > (data_.size() - pos_) / (width * size_t(dim)))
            fail(std::string("ends inside its ") + what + " (the counts promise more data)");
        std::vector<float> out(size_t(count) * size_t(dim));
        for (float& f : out)
            f = dbl ? float(value<double>(what)) : value<float>(what);
        return out;
    }

    Mesh parse(int version, bool& face_normals) {
        uint32_t flags = value<uint32_t>("flags");
        if (version == 4)
            while (value<char>("name") != 0) {
            }
        uint64_t nv = value<uint64_t>("vertex count"), nf = value<uint64_t>("triangle count");
        if (nv > 0xffffffffull) fail("has more vertices than 32-bit indices can address");
        bool dbl = (flags & kDouble) != 0;
        Mesh m;
        std::vector<float> p = reals(nv, 3, dbl, "positions");
        std::vector<float> n, uv;
        if (flags & kNormals) n = reals(nv, 3, dbl, "normals");
        if (flags & kTexcoords) uv = reals(nv, 2, dbl, "texture coordinates");
        if (flags & kColors) reals(nv, 3, dbl, "vertex colours"); // not rendered, as in Mitsuba
        face_normals = (flags & kFaceNormals) != 0;
        if (nf > (data_.size() - pos_) / 12)
            fail("ends inside its triangles (the counts promise more data)");
        m.p.reserve(size_t(nv) + 1);
        for (size_t i = 0; i < nv; ++i)
            m.p.push_back({p[3 * i], p[3 * i + 1], p[3 * i + 2]});
        for (size_t i = 0; i < n.size() / 3; ++i)
            m.n.push_back({n[3 * i], n[3 * i + 1], n[3 * i + 2]});
        for (size_t i = 0; i < uv.size() / 2; ++i)
            m.uv.push_back({uv[2 * i], uv[2 * i + 1]});
        m.tris.resize(size_t(nf));
        take(m.tris.data(), size_t(nf) * 12, "triangles");
        for (size_t t = 0; t < m.tris.size(); ++t)
            for (int k = 0; k < 3; ++k)
                if (m.tris[t][k] >= nv)
                    fail("triangle " + std::to_string(t) + " refers to vertex " +
                         std::to_string(m.tris[t][k]) + " of " + std::to_string(nv));
        for (const Vec3& v : m.p)
            if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
                fail("has a non-finite vertex position");
        return m;
    }

    std::string path_;
    SourceLoc loc_;
    std::string file_, data_;
    size_t pos_ = 0;
};

} // namespace

Mesh load_serialized(const std::string& path, int shape_index, const SourceLoc& loc,
                     bool* face_normals) {
    bool flat = false;
    Mesh m = SerializedReader(path, loc).read(shape_index, flat);
    if (face_normals) *face_normals = flat;
    return m;
}

} // namespace gilab
