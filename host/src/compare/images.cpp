// The report's pictures: false-colour error maps and the labelled contact sheet (OIIO's colour
// map, resampling and text, through the image I/O module).
#include "compare/report.hpp"

#include "io/image_io.hpp"
#include "util/log.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>

namespace fs = std::filesystem;

namespace gilab {

void write_error_image(const std::string& path, const Image& img, const Image& ref) {
    Image level{img.width, img.height, 1, std::vector<float>(size_t(img.width) * img.height)};
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            double e = 0;
            for (int c = 0; c < 3; ++c) {
                double a = img.at(x, y)[c], r = ref.at(x, y)[c];
                double d = std::isfinite(a) && std::isfinite(r) ? a - r : 1e3;
                e += d * d / (r * r + kRelMseEpsilon) / 3.0;
            }
            *level.at(x, y) =
                float(std::clamp((std::log10(std::max(e, 1e-12)) + 4.0) / 4.0, 0.0, 1.0));
        }
    write_display_referred(path, color_map(level, "inferno"));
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
    Image sheet{width, height, 3, std::vector<float>(size_t(width) * height * 3, 0.12f)};
    auto place = [&](const std::string& file, int col, int row) {
        Image small = resize_image(read_image(file), tw, th);
        int x0 = pad + col * (tw + pad), y0 = pad + row * (th + pad);
        for (int y = 0; y < small.height && y0 + y < height; ++y)
            for (int x = 0; x < small.width && x0 + x < width; ++x)
                for (int c = 0; c < 3; ++c)
                    sheet.at(x0 + x, y0 + y)[c] = small.at(x, y)[c];
    };
    bool text_ok = true;
    place((d / "reference.png").string(), 0, 0);
    for (size_t i = 0; i < shown.size(); ++i) {
        place((d / "images" / (shown[i]->id + ".png")).string(), int(i) + 1, 0);
        place((d / "errors" / (shown[i]->id + ".png")).string(), int(i) + 1, 1);
    }
    for (int c = 0; c < cols; ++c)
        for (size_t k = 0; k < labels[size_t(c)].size() && text_ok; ++k) {
            int x = pad + c * (tw + pad), y = 2 * th + 3 * pad + 10 + int(k) * line_h;
            text_ok = draw_text(sheet, x, y, labels[size_t(c)][k], font, Color(0.95f));
        }
    if (!text_ok) warn("compare: the contact sheet has no labels (no DejaVuSans font found)");
    write_display_referred((d / "contact.png").string(), sheet);
}

} // namespace gilab
