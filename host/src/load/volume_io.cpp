#include "load/volume_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>

namespace gilab {

VolumeFile load_volume(const std::string& path, const SourceLoc& loc) {
    auto fail = [&](const std::string& what) -> SceneError {
        return SceneError(loc, "grid file '" + path + "': " + what);
    };
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        throw SceneError(loc, "grid file '" + path + "' does not exist or is not a file");
    // read whole, then parsed: what is checked is what is used
    std::ifstream in(path, std::ios::binary);
    if (!in) throw fail("cannot be opened");
    std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                     std::istreambuf_iterator<char>());
    if (!in.eof() && in.fail()) throw fail("cannot be read");
    // header: "VOL", version byte, encoding, three sizes and the channel count (int32 each),
    // six floats of bounds; then the values (little-endian, as Mitsuba writes them)
    if (bytes.size() < 48) throw fail("too short for a .vol header (48 bytes)");
    const unsigned char* head = bytes.data();
    if (std::memcmp(head, "VOL", 3) != 0) throw fail("not a Mitsuba .vol file (no 'VOL' magic)");
    if (head[3] != 3)
        throw fail("version " + std::to_string(int(head[3])) + "; only version 3 is read");
    auto i32 = [&](int at) {
        int32_t v;
        std::memcpy(&v, head + at, 4);
        return v;
    };
    if (i32(4) != 1)
        throw fail("encoding " + std::to_string(i32(4)) +
                   "; only 1 (float32) is read, as in Mitsuba 3");
    VolumeFile v;
    v.res = {i32(8), i32(12), i32(16)};
    v.channels = i32(20);
    if (v.res.x <= 0 || v.res.y <= 0 || v.res.z <= 0 || v.channels <= 0)
        throw fail("sizes " + std::to_string(v.res.x) + " x " + std::to_string(v.res.y) + " x " +
                   std::to_string(v.res.z) + " with " + std::to_string(v.channels) +
                   " channels; each must be positive");
    float b[6];
    std::memcpy(b, head + 24, sizeof b);
    v.bounds_lo = {b[0], b[1], b[2]};
    v.bounds_hi = {b[3], b[4], b[5]};
    // the product in double first: four 31-bit sizes overflow 64 bits (a wrapped count once
    // passed this check)
    const uint64_t have = (bytes.size() - 48) / 4;
    const double asked = double(v.res.x) * v.res.y * v.res.z * v.channels;
    if (asked > double(have))
        throw fail("truncated: its sizes ask for " +
                   std::to_string(uint64_t(std::min(asked, 1e19))) + " values, the file has " +
                   std::to_string(have));
    const uint64_t count =
        uint64_t(v.res.x) * uint64_t(v.res.y) * uint64_t(v.res.z) * uint64_t(v.channels);
    v.values.resize(size_t(count));
    std::memcpy(v.values.data(), head + 48, size_t(count) * 4);
    for (size_t i = 0; i < v.values.size(); ++i)
        if (!std::isfinite(v.values[i]))
            throw fail("value " + std::to_string(i) + " is not finite");
    return v;
}

} // namespace gilab
