#include "film.hpp"

#include "util/error.hpp"

#include <cmath>
#include <cstdio>

namespace gilab {

namespace {
constexpr int kStride = 8;
} // namespace

struct Film::Block {
    int x0, y0, w, h; // covers the tile plus the filter margin, clipped to the film
    std::vector<float> data;
};

float FilterDesc::eval(float dx, float dy) const {
    switch (kind) {
    case Kind::Box:
        return (std::abs(dx) <= radius && std::abs(dy) <= radius) ? 1.f : 0.f;
    case Kind::Tent:
        return std::max(0.f, 1.f - std::abs(dx) / radius) *
               std::max(0.f, 1.f - std::abs(dy) / radius);
    case Kind::Gaussian: {
        auto g = [&](float d) {
            float a = 1.f / (2.f * stddev * stddev);
            return std::max(0.f, std::exp(-a * d * d) - std::exp(-a * radius * radius));
        };
        return g(dx) * g(dy);
    }
    }
    return 0.f;
}

double Film::bytes_needed(const FilmDesc& d) {
    double pixels = double(d.width) * double(d.height);
    return pixels * (kStride * 8.0 + 4.0 + kStride * 4.0 * 1.5 + 4.0 * 3 * 3);
}

Film::Film(const FilmDesc& desc) : desc_(desc), splat_(size_t(desc.width) * desc.height * 3) {
    radius_px_ = desc.filter.kind == FilterDesc::Kind::Box ? 0 : int(std::ceil(desc.filter.radius));
    for (auto& s : splat_)
        s.store(0.f, std::memory_order_relaxed);
    accum_.assign(size_t(desc.width) * desc.height * kStride, 0.0);
    for (int y = 0; y < desc.height; y += kTileSize)
        for (int x = 0; x < desc.width; x += kTileSize) {
            auto* b = new Block;
            b->x0 = std::max(0, x - radius_px_);
            b->y0 = std::max(0, y - radius_px_);
            int x1 = std::min(desc.width, x + kTileSize + radius_px_);
            int y1 = std::min(desc.height, y + kTileSize + radius_px_);
            b->w = x1 - b->x0;
            b->h = y1 - b->y0;
            b->data.assign(size_t(b->w) * b->h * kStride, 0.f);
            blocks_.push_back(b);
            tiles_.push_back({x, y, std::min(desc.width, x + kTileSize),
                              std::min(desc.height, y + kTileSize), b});
        }
}

Film::~Film() {
    for (Block* b : blocks_)
        delete b;
}

void Film::record_nonfinite(float fx, float fy, Color v) {
    uint64_t n = nonfinite_.fetch_add(1);
    if (n < 5) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "pixel (%d, %d): (%g, %g, %g)", int(fx), int(fy), v.x, v.y,
                      v.z);
        std::lock_guard<std::mutex> lock(report_mutex_);
        nonfinite_first_.push_back(buf);
    }
}

void Film::add(Block& b, float fx, float fy, Color v) {
    if (!is_finite(v) || !std::isfinite(fx) || !std::isfinite(fy)) {
        record_nonfinite(fx, fy, v);
        return;
    }
    const FilterDesc& f = desc_.filter;
    int px0 = int(std::ceil(fx - 0.5f - f.radius)), px1 = int(std::floor(fx - 0.5f + f.radius));
    int py0 = int(std::ceil(fy - 0.5f - f.radius)), py1 = int(std::floor(fy - 0.5f + f.radius));
    if (f.kind == FilterDesc::Kind::Box) { // exactly the pixel that contains the sample
        px0 = px1 = std::min(int(fx), desc_.width - 1);
        py0 = py1 = std::min(int(fy), desc_.height - 1);
    }
    px0 = std::max(px0, b.x0);
    py0 = std::max(py0, b.y0);
    px1 = std::min(px1, b.x0 + b.w - 1);
    py1 = std::min(py1, b.y0 + b.h - 1);
    for (int py = py0; py <= py1; ++py)
        for (int px = px0; px <= px1; ++px) {
            float w =
                f.kind == FilterDesc::Kind::Box ? 1.f : f.eval(px + 0.5f - fx, py + 0.5f - fy);
            if (w == 0.f) continue;
            float* d = &b.data[(size_t(py - b.y0) * b.w + (px - b.x0)) * kStride];
            d[0] += w;
            d[1] += w * v.x;
            d[2] += w * v.y;
            d[3] += w * v.z;
            d[4] += w * v.x * v.x;
            d[5] += w * v.y * v.y;
            d[6] += w * v.z * v.z;
            d[7] += w * w;
        }
}

void Film::splat(float fx, float fy, Color v) {
    if (!is_finite(v) || !std::isfinite(fx) || !std::isfinite(fy)) {
        record_nonfinite(fx, fy, v);
        return;
    }
    int px = int(fx), py = int(fy);
    if (px < 0 || py < 0 || px >= desc_.width || py >= desc_.height) return;
    std::atomic<float>* s = &splat_[(size_t(py) * desc_.width + px) * 3];
    for (int c = 0; c < 3; ++c) {
        float old = s[c].load(std::memory_order_relaxed);
        while (!s[c].compare_exchange_weak(old, old + v[c], std::memory_order_relaxed)) {
        }
    }
}

void Film::merge_blocks() {
    for (Block* b : blocks_) {
        for (int y = 0; y < b->h; ++y)
            for (int x = 0; x < b->w; ++x) {
                float* s = &b->data[(size_t(y) * b->w + x) * kStride];
                double* d = &accum_[(size_t(y + b->y0) * desc_.width + (x + b->x0)) * kStride];
                for (int k = 0; k < kStride; ++k) {
                    d[k] += s[k];
                    s[k] = 0.f;
                }
            }
    }
}

Image Film::develop(double spp) const {
    Image img;
    img.width = desc_.width;
    img.height = desc_.height;
    img.data.assign(size_t(img.width) * img.height * 3, 0.f);
    for (size_t i = 0; i < size_t(img.width) * img.height; ++i) {
        const double* a = &accum_[i * kStride];
        for (int c = 0; c < 3; ++c) {
            double v = a[0] > 0 ? a[1 + c] / a[0] : 0.0;
            if (spp > 0) v += splat_[i * 3 + c].load(std::memory_order_relaxed) / spp;
            img.data[i * 3 + c] = std::isfinite(v) ? float(v) : 0.f;
        }
    }
    return img;
}

Image Film::variance() const {
    Image img;
    img.width = desc_.width;
    img.height = desc_.height;
    img.data.assign(size_t(img.width) * img.height * 3, 0.f);
    for (size_t i = 0; i < size_t(img.width) * img.height; ++i) {
        const double* a = &accum_[i * kStride];
        if (!(a[0] > 0)) continue;
        double n_eff = a[0] * a[0] / a[7]; // Kish's effective sample count
        for (int c = 0; c < 3; ++c) {
            double mean = a[1 + c] / a[0];
            double var =
                std::max(0.0, a[4 + c] / a[0] - mean * mean) * n_eff / std::max(1.0, n_eff - 1);
            double v = var / n_eff;
            img.data[i * 3 + c] = std::isfinite(v) ? float(v) : 0.f;
        }
    }
    return img;
}

std::string Film::nonfinite_report() const {
    std::lock_guard<std::mutex> lock(report_mutex_);
    std::string s = std::to_string(nonfinite_.load()) + " non-finite samples dropped";
    if (!nonfinite_first_.empty()) {
        s += "; first at";
        for (const std::string& e : nonfinite_first_)
            s += " " + e + ";";
    }
    return s;
}

} // namespace gilab
