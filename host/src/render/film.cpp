#include "film.hpp"

#include "util/error.hpp"
#include "util/parallel.hpp"

#include <cmath>
#include <cstdio>

namespace gilab {

namespace {
constexpr int kStride = 8;
std::atomic<uint64_t> g_film_ids{1};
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
    // accumulation, blocks with margins, splats (this pass and total), batch sums
    return pixels * (kStride * 8.0 + kStride * 4.0 * 1.5 + 3 * 4.0 + 3 * 8.0 + 6 * 8.0);
}

Film::Film(const FilmDesc& desc, size_t thread_splat_budget)
    : desc_(desc), splat_(size_t(desc.width) * desc.height * 3), id_(g_film_ids.fetch_add(1)),
      thread_splat_budget_(thread_splat_budget),
      splat_total_(size_t(desc.width) * desc.height * 3, 0.0),
      batch_(size_t(desc.width) * desc.height * 6, 0.0) {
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

namespace {
void atomic_add(std::atomic<float>& a, float v) {
    float old = a.load(std::memory_order_relaxed);
    while (!a.compare_exchange_weak(old, old + v, std::memory_order_relaxed)) {
    }
}
} // namespace

void Film::splat(float fx, float fy, Color v) {
    if (!is_finite(v) || !std::isfinite(fx) || !std::isfinite(fy)) {
        record_nonfinite(fx, fy, v);
        return;
    }
    int px = int(fx), py = int(fy);
    if (px < 0 || py < 0 || px >= desc_.width || py >= desc_.height) return;
    // Stored once: a store on every splat would bounce the flag's cache line between threads.
    if (!splats_used_.load(std::memory_order_relaxed))
        splats_used_.store(true, std::memory_order_relaxed);
    size_t i = (size_t(py) * desc_.width + px) * 3;
    if (ThreadSplats* mine = thread_splats()) {
        __builtin_prefetch(&mine->data[i], 1);
        mine->add_pending();
        mine->pending = i;
        mine->pending_value = v;
        return;
    }
    if (!shared_splats_used_.load(std::memory_order_relaxed))
        shared_splats_used_.store(true, std::memory_order_relaxed);
    for (int c = 0; c < 3; ++c)
        atomic_add(splat_[i + c], v[c]);
}

Film::ThreadSplats* Film::thread_splats() {
    struct Cached {
        uint64_t film = 0;
        ThreadSplats* buffer = nullptr;
    };
    thread_local Cached cached; // film ids are never reused, so a stale entry cannot match
    if (cached.film == id_) return cached.buffer;
    size_t n = size_t(desc_.width) * desc_.height * 3;
    ThreadSplats* buffer = nullptr;
    {
        std::lock_guard<std::mutex> lock(thread_splats_mutex_);
        if ((thread_splats_.size() + 1) * n * sizeof(float) <= thread_splat_budget_) {
            thread_splats_.push_back(std::make_unique<ThreadSplats>());
            buffer = thread_splats_.back().get();
            buffer->data = std::make_unique<float[]>(n); // zeroed
        }
    }
    cached = {id_, buffer};
    return buffer;
}

void Film::end_pass(uint32_t pass_spp) {
    // Row by row in parallel: a film row gathers its pixels from every block that covers it,
    // in tile order, so no two threads write one pixel and the sums do not depend on them.
    double nk = pass_spp;
    std::vector<float*> per_thread; // the pass's threads have finished: none is being added
    {
        std::lock_guard<std::mutex> lock(thread_splats_mutex_);
        for (auto& b : thread_splats_) {
            b->add_pending();
            per_thread.push_back(b->data.get());
        }
    }
    parallel_for_chunks(size_t(desc_.height), 0, [&](size_t y_begin, size_t y_end) {
        std::vector<double> pass(size_t(desc_.width) * 4); // w, wr, wg, wb of this pass
        for (int y = int(y_begin); y < int(y_end); ++y) {
            std::fill(pass.begin(), pass.end(), 0.0);
            for (Block* b : blocks_) {
                if (y < b->y0 || y >= b->y0 + b->h) continue;
                for (int x = 0; x < b->w; ++x) {
                    float* s = &b->data[(size_t(y - b->y0) * b->w + x) * kStride];
                    size_t i = size_t(y) * desc_.width + (x + b->x0);
                    double* d = &accum_[i * kStride];
                    for (int k = 0; k < kStride; ++k)
                        d[k] += s[k];
                    for (int k = 0; k < 4; ++k)
                        pass[(x + b->x0) * 4 + k] += s[k];
                    std::fill(s, s + kStride, 0.f);
                }
            }
            bool splats = splats_used_.load(std::memory_order_relaxed);
            bool shared = shared_splats_used_.load(std::memory_order_relaxed);
            for (int x = 0; x < desc_.width; ++x) {
                size_t i = size_t(y) * desc_.width + x;
                const double* pw = &pass[size_t(x) * 4];
                double inv_w = pw[0] > 0 ? 1.0 / pw[0] : 0.0;
                for (int c = 0; c < 3; ++c) {
                    double p = pw[1 + c] * inv_w;
                    if (splats) { // the exchange is a locked instruction: only where needed
                        double sp = shared
                                        ? splat_[i * 3 + c].exchange(0.f, std::memory_order_relaxed)
                                        : 0.0;
                        for (float* b : per_thread) {
                            sp += b[i * 3 + c];
                            b[i * 3 + c] = 0.f;
                        }
                        splat_total_[i * 3 + c] += sp;
                        if (nk > 0) p += sp / nk;
                    }
                    batch_[i * 6 + c] += nk * p;
                    batch_[i * 6 + 3 + c] += nk * p * p;
                }
            }
        }
    });
    ++passes_;
    samples_ += pass_spp;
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
            if (spp > 0) v += splat_total_[i * 3 + c] / spp;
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
    bool batch = splats_used_ && passes_ >= 2;
    double N = double(samples_);
    for (size_t i = 0; i < size_t(img.width) * img.height; ++i) {
        const double* a = &accum_[i * kStride];
        for (int c = 0; c < 3; ++c) {
            double v = 0;
            if (batch) {
                double mean = batch_[i * 6 + c] / N;
                v = std::max(0.0, batch_[i * 6 + 3 + c] - N * mean * mean) / ((passes_ - 1) * N);
            } else if (a[0] > 0) {
                double n_eff = a[0] * a[0] / a[7]; // Kish's effective sample count
                double mean = a[1 + c] / a[0];
                double var =
                    std::max(0.0, a[4 + c] / a[0] - mean * mean) * n_eff / std::max(1.0, n_eff - 1);
                v = var / n_eff;
            }
            img.data[i * 3 + c] = std::isfinite(v) ? float(v) : 0.f;
        }
    }
    return img;
}

int Film::aux_image(const std::string& name) {
    std::lock_guard<std::mutex> lock(aux_mutex_);
    for (size_t i = 0; i < aux_.size(); ++i)
        if (aux_[i].name == name) return int(i);
    size_t n = size_t(desc_.width) * desc_.height * 3;
    Aux a{name, std::make_unique<std::atomic<float>[]>(n)};
    for (size_t i = 0; i < n; ++i)
        a.data[i].store(0.f, std::memory_order_relaxed);
    aux_.push_back(std::move(a));
    return int(aux_.size()) - 1;
}

void Film::aux_splat(int image, float fx, float fy, Color v) {
    if (image < 0 || size_t(image) >= aux_.size()) return;
    if (!is_finite(v) || !std::isfinite(fx) || !std::isfinite(fy)) {
        record_nonfinite(fx, fy, v);
        return;
    }
    int px = int(fx), py = int(fy);
    if (px < 0 || py < 0 || px >= desc_.width || py >= desc_.height) return;
    std::atomic<float>* s = &aux_[image].data[(size_t(py) * desc_.width + px) * 3];
    for (int c = 0; c < 3; ++c)
        atomic_add(s[c], v[c]);
}

std::vector<std::pair<std::string, Image>> Film::develop_aux(double spp) const {
    std::vector<std::pair<std::string, Image>> out;
    for (const Aux& a : aux_) {
        Image img;
        img.width = desc_.width;
        img.height = desc_.height;
        img.data.resize(size_t(img.width) * img.height * 3);
        for (size_t i = 0; i < img.data.size(); ++i)
            img.data[i] = spp > 0 ? float(a.data[i].load(std::memory_order_relaxed) / spp) : 0.f;
        out.emplace_back(a.name, std::move(img));
    }
    return out;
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
