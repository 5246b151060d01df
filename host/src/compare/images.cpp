// The report's pictures that OIIO draws: false-colour error maps and the labelled contact sheet.
#include "compare/report.hpp"

#include "util/error.hpp"
#include "util/log.hpp"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <cmath>
#include <filesystem>
#include <sstream>

namespace fs = std::filesystem;

namespace gilab {

namespace {

Image from_buf(const OIIO::ImageBuf& b) {
    Image img;
    img.width = b.spec().width;
    img.height = b.spec().height;
    img.channels = 3;
    img.data.resize(size_t(img.width) * img.height * 3);
    b.get_pixels(OIIO::ROI(0, img.width, 0, img.height, 0, 1, 0, 3), OIIO::TypeDesc::FLOAT,
                 img.data.data());
    return img;
}

OIIO::ImageBuf to_buf(const Image& img) {
    OIIO::ImageBuf b(OIIO::ImageSpec(img.width, img.height, 3, OIIO::TypeDesc::FLOAT));
    b.set_pixels(OIIO::ROI(0, img.width, 0, img.height, 0, 1, 0, 3), OIIO::TypeDesc::FLOAT,
                 img.data.data());
    return b;
}

} // namespace

void write_error_image(const std::string& path, const Image& img, const Image& ref) {
    OIIO::ImageBuf level(OIIO::ImageSpec(img.width, img.height, 1, OIIO::TypeDesc::FLOAT));
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            double e = 0;
            for (int c = 0; c < 3; ++c) {
                double a = img.at(x, y)[c], r = ref.at(x, y)[c];
                double d = std::isfinite(a) && std::isfinite(r) ? a - r : 1e3;
                e += d * d / (r * r + kRelMseEpsilon) / 3.0;
            }
            float v = float(std::clamp((std::log10(std::max(e, 1e-12)) + 4.0) / 4.0, 0.0, 1.0));
            level.setpixel(x, y, &v, 1);
        }
    OIIO::ImageBuf coloured = OIIO::ImageBufAlgo::color_map(level, 0, "inferno");
    if (coloured.has_error()) throw Error("false-colour map: " + coloured.geterror());
    write_display_referred(path, from_buf(coloured));
}

// Greedy word wrap to lines of at most `width` characters.
std::vector<std::string> wrap(const std::string& text, size_t width) {
    std::vector<std::string> lines;
    std::string word, line;
    std::istringstream in(text);
    while (in >> word) {
        if (!line.empty() && line.size() + 1 + word.size() > width) {
            lines.push_back(line);
            line.clear();
        }
        line += (line.empty() ? "" : " ") + word.substr(0, width);
    }
    if (!line.empty()) lines.push_back(line);
    return lines;
}

// One column per image (reference first): the picture, its error map below, the label
// wrapped under them; every thumbnail 192 pixels wide.
void write_contact_sheet(const std::string& dir, const CompareReport& report) {
    fs::path d(dir);
    Image ref = read_image((d / "reference.png").string());
    const int tw = 192, th = std::max(1, ref.height * tw / std::max(ref.width, 1));
    const int pad = 8, line_h = 14, font = 11;
    const size_t chars = size_t(tw / 6.5);
    std::vector<const CompareRow*> shown;
    for (const CompareRow& r : report.rows)
        if (r.ok) shown.push_back(&r);
    std::string ref_label = "reference " + report.reference.integrator;
    for (size_t at = ref_label.find(','); at != std::string::npos; at = ref_label.find(',', at + 2))
        ref_label.replace(at, 1, ", ");
    std::vector<std::vector<std::string>> labels = {wrap(ref_label, chars)};
    for (const CompareRow* r : shown) {
        std::vector<std::string> l = wrap(r->label, chars);
        char buf[96];
        std::snprintf(buf, sizeof buf, "%s, relMSE %.3g",
                      format_seconds(r->render_seconds.median).c_str(), r->error.rel_mse);
        l.push_back(buf);
        labels.push_back(l);
    }
    size_t lines = 0;
    for (const auto& l : labels)
        lines = std::max(lines, l.size());
    int cols = int(labels.size());
    int width = cols * (tw + pad) + pad, height = 2 * th + 3 * pad + int(lines) * line_h + pad;
    OIIO::ImageBuf sheet(OIIO::ImageSpec(width, height, 3, OIIO::TypeDesc::FLOAT));
    const float bg[3] = {0.12f, 0.12f, 0.12f};
    OIIO::ImageBufAlgo::fill(sheet, bg);
    auto place = [&](const std::string& file, int col, int row) {
        OIIO::ImageBuf src = to_buf(read_image(file));
        OIIO::ImageBuf small = OIIO::ImageBufAlgo::resize(src, "", 0.f, OIIO::ROI(0, tw, 0, th));
        OIIO::ImageBufAlgo::paste(sheet, pad + col * (tw + pad), pad + row * (th + pad), 0, 0,
                                  small);
    };
    bool text_ok = true;
    place((d / "reference.png").string(), 0, 0);
    for (size_t i = 0; i < shown.size(); ++i) {
        place((d / "images" / (shown[i]->id + ".png")).string(), int(i) + 1, 0);
        place((d / "errors" / (shown[i]->id + ".png")).string(), int(i) + 1, 1);
    }
    const float white[3] = {0.95f, 0.95f, 0.95f};
    for (int c = 0; c < cols; ++c)
        for (size_t k = 0; k < labels[size_t(c)].size(); ++k) {
            int x = pad + c * (tw + pad), y = 2 * th + 3 * pad + 10 + int(k) * line_h;
            if (!OIIO::ImageBufAlgo::render_text(sheet, x, y, labels[size_t(c)][k], font,
                                                 "DejaVuSans", white))
                text_ok = false;
        }
    if (!text_ok) warn("compare: the contact sheet has no labels (no DejaVuSans font found)");
    write_display_referred((d / "contact.png").string(), from_buf(sheet));
}

} // namespace gilab
