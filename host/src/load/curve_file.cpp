#include "load/mesh_io.hpp"

#include "util/log.hpp"

#include <charconv>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace gilab {

namespace {

bool blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

} // namespace

Curves load_curves(const std::string& path, Curves::Basis basis, const glm::mat4& to_world,
                   const SourceLoc& loc) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        throw SceneError(loc, "curve file '" + path + "' does not exist or is not a file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw SceneError(loc, "cannot open curve file '" + path + "'");
    Curves cv;
    cv.basis = basis;
    const int order = cv.order();
    const char* kind = basis == Curves::Basis::Linear ? "linear curve" : "B-spline curve";
    size_t first = 0; // the current curve's first control point
    int first_line = 0, line_no = 0;
    auto finish_curve = [&] {
        size_t n = cv.control.size() - first;
        if (n == 0) return;
        if (n < size_t(order))
            throw SceneError({path, first_line, 0},
                             std::string("a ") + kind + " needs at least " + std::to_string(order) +
                                 " control points; this one has " + std::to_string(n));
        for (size_t i = first; i + size_t(order) <= cv.control.size(); ++i)
            cv.segments.push_back(uint32_t(i));
        first = cv.control.size();
    };
    std::string line;
    bool warned_extra = false;
    while (std::getline(in, line)) {
        ++line_no;
        const char *c = line.data(), *end = c + line.size();
        while (c < end && blank(*c))
            ++c;
        if (c == end) { // an empty line ends a curve
            finish_curve();
            continue;
        }
        if (cv.control.size() == first) first_line = line_no;
        float v[4];
        for (float& x : v) {
            while (c < end && blank(*c))
                ++c;
            if (c + 1 < end && *c == '+' && c[1] != '-')
                ++c; // strtof's sign, which from_chars lacks
            auto [next, err] = std::from_chars(c, end, x);
            if (err != std::errc() || next == c)
                throw SceneError({path, line_no, int(c - line.data()) + 1},
                                 "expected four numbers per line (x y z radius), found '" + line +
                                     "'");
            c = next;
        }
        while (c < end && blank(*c))
            ++c;
        if (c != end && !warned_extra) { // Mitsuba 3 reads four numbers and ignores the rest
            warn(path + ":" + std::to_string(line_no) + ": what follows x y z radius is ignored, " +
                 "as Mitsuba 3 ignores it (said once per file): '" + line + "'");
            warned_extra = true;
        }
        Vec3 p = Vec3(to_world * glm::vec4(v[0], v[1], v[2], 1.f));
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            throw SceneError({path, line_no, 0},
                             "a control point is not finite (after to_world): '" + line + "'");
        if (!std::isfinite(v[3]) || v[3] < 0.f)
            throw SceneError({path, line_no, 0},
                             "a control point's radius must be finite and at least 0: '" + line +
                                 "'");
        cv.control.emplace_back(p, v[3]);
        if (cv.control.size() > size_t(UINT32_MAX))
            throw SceneError({path, line_no, 0}, "more control points than 2^32 - 1");
    }
    finish_curve();
    if (cv.control.empty())
        throw SceneError(loc, "curve file '" + path + "' has no control points");
    return cv;
}

} // namespace gilab
