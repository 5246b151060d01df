#include "film.hpp"

#include "dist/cluster.hpp"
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
    float* data;      // this pass, in block_pass_
    double* sums;     // the passes before, in block_sums_
    size_t size() const { return size_t(w) * h * kStride; }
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
    // blocks with margins (pass and sums), splats (this pass and total), batch sums, and the
    // pixel sums while developing
    return pixels * (kStride * 12.0 * 1.5 + kStride * 8.0 + 3 * 4.0 + 3 * 8.0 + 6 * 8.0);
}

Film::Film(const FilmDesc& desc, size_t thread_splat_budget)
    : desc_(desc), splat_(size_t(desc.width) * desc.height * 3), id_(g_film_ids.fetch_add(1)),
      thread_splat_budget_(thread_splat_budget), splat_total_(size_t(desc.width) * desc.height * 3),
      batch_(size_t(desc.width) * desc.height * 6) {
    radius_px_ = desc.filter.kind == FilterDesc::Kind::Box ? 0 : int(std::ceil(desc.filter.radius));
    size_t total = 0;
    for (int y = 0; y < desc.height; y += kTileSize)
        for (int x = 0; x < desc.width; x += kTileSize) {
            Block b{};
            b.x0 = std::max(0, x - radius_px_);
            b.y0 = std::max(0, y - radius_px_);
            b.w = std::min(desc.width, x + kTileSize + radius_px_) - b.x0;
            b.h = std::min(desc.height, y + kTileSize + radius_px_) - b.y0;
            total += b.size();
            blocks_.push_back(b);
            tiles_.push_back({x, y, std::min(desc.width, x + kTileSize),
                              std::min(desc.height, y + kTileSize), nullptr});
        }
    block_pass_ = ZeroedArray<float>(total);
    block_sums_ = ZeroedArray<double>(total);
    size_t at = 0;
    for (size_t t = 0; t < blocks_.size(); ++t) {
        blocks_[t].data = block_pass_.data() + at;
        blocks_[t].sums = block_sums_.data() + at;
        at += blocks_[t].size();
        tiles_[t].block = &blocks_[t];
    }
}

Film::~Film() = default;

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

namespace {
constexpr int kMaxFootprint = 34; // pixels along one axis, for radii up to 16

// The pixels a filtered sample at (fx, fy) reaches, and its separable weights along each axis.
struct Footprint {
    int x0, y0, nx, ny;
    float wx[kMaxFootprint], wy[kMaxFootprint];
    Footprint(const FilterDesc& f, float fx, float fy) {
        x0 = int(std::ceil(fx - 0.5f - f.radius));
        y0 = int(std::ceil(fy - 0.5f - f.radius));
        nx = std::min(int(std::floor(fx - 0.5f + f.radius)) - x0 + 1, kMaxFootprint);
        ny = std::min(int(std::floor(fy - 0.5f + f.radius)) - y0 + 1, kMaxFootprint);
        float w00 = f.eval(0.f, 0.f); // eval(d, 0) / eval(0, 0) is the factor along one axis
        for (int i = 0; i < nx; ++i)
            wx[i] = f.eval(x0 + i + 0.5f - fx, 0.f) / w00;
        for (int j = 0; j < ny; ++j)
            wy[j] = f.eval(0.f, y0 + j + 0.5f - fy) / w00;
    }
};
} // namespace

void Film::add(Block& b, float fx, float fy, Color v) {
    if (!is_finite(v) || !std::isfinite(fx) || !std::isfinite(fy)) {
        record_nonfinite(fx, fy, v);
        return;
    }
    auto accumulate = [&](int px, int py, float w) {
        float* d = &b.data[(size_t(py - b.y0) * b.w + (px - b.x0)) * kStride];
        d[0] += w;
        d[1] += w * v.x;
        d[2] += w * v.y;
        d[3] += w * v.z;
        d[4] += w * v.x * v.x;
        d[5] += w * v.y * v.y;
        d[6] += w * v.z * v.z;
        d[7] += w * w;
    };
    if (desc_.filter.kind == FilterDesc::Kind::Box) { // exactly the pixel that contains the sample
        int px = std::min(int(fx), desc_.width - 1), py = std::min(int(fy), desc_.height - 1);
        if (px >= b.x0 && py >= b.y0 && px < b.x0 + b.w && py < b.y0 + b.h) accumulate(px, py, 1.f);
        return;
    }
    Footprint fp(desc_.filter, fx, fy);
    for (int j = 0; j < fp.ny; ++j) {
        int py = fp.y0 + j;
        if (py < b.y0 || py >= b.y0 + b.h || fp.wy[j] == 0.f) continue;
        for (int i = 0; i < fp.nx; ++i) {
            int px = fp.x0 + i;
            float w = fp.wx[i] * fp.wy[j];
            if (px >= b.x0 && px < b.x0 + b.w && w != 0.f) accumulate(px, py, w);
        }
    }
}

namespace {
void atomic_add(float& value, float v) {
    std::atomic_ref<float> a(value);
    float old = a.load(std::memory_order_relaxed);
    while (!a.compare_exchange_weak(old, old + v, std::memory_order_relaxed)) {
    }
}
} // namespace

// A light-traced sample spreads over the filter's footprint as a camera sample does, with
// weights summing to one over the whole footprint (Mitsuba's normalized splat): what falls off
// the film is lost, as in Mitsuba.
void Film::splat(float fx, float fy, Color v) {
    if (!is_finite(v) || !std::isfinite(fx) || !std::isfinite(fy)) {
        record_nonfinite(fx, fy, v);
        return;
    }
    const FilterDesc& f = desc_.filter;
    if (f.kind == FilterDesc::Kind::Box) {
        int px = int(fx), py = int(fy);
        if (px >= 0 && py >= 0 && px < desc_.width && py < desc_.height)
            splat_pixel(size_t(py) * desc_.width + px, v);
        return;
    }
    Footprint fp(f, fx, fy);
    float sx = 0.f, sy = 0.f;
    for (int i = 0; i < fp.nx; ++i)
        sx += fp.wx[i];
    for (int j = 0; j < fp.ny; ++j)
        sy += fp.wy[j];
    if (!(sx * sy > 0.f)) return;
    float norm = 1.f / (sx * sy);
    for (int j = 0; j < fp.ny; ++j) {
        int py = fp.y0 + j;
        if (py < 0 || py >= desc_.height || fp.wy[j] == 0.f) continue;
        for (int i = 0; i < fp.nx; ++i) {
            int px = fp.x0 + i;
            if (px >= 0 && px < desc_.width && fp.wx[i] != 0.f)
                splat_pixel(size_t(py) * desc_.width + px, v * (fp.wx[i] * fp.wy[j] * norm));
        }
    }
}

void Film::splat_pixel(size_t pixel, Color v) {
    // Stored once: a store on every splat would bounce the flag's cache line between threads.
    if (!splats_used_.load(std::memory_order_relaxed))
        splats_used_.store(true, std::memory_order_relaxed);
    size_t i = pixel * 3;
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
            buffer->data = ZeroedArray<float>(n);
        }
    }
    cached = {id_, buffer};
    return buffer;
}

void Film::end_pass(uint32_t pass_spp, Cluster* cluster, bool batch_variance) {
    bool distributed = cluster && cluster->size() > 1;
    // Without the batch variance, a distributed render's ranks keep their own splat totals,
    // summed once at the end (merge_ranks); with it, rank 0 keeps the batch statistics from the
    // first pass any rank splatted in (before that no pixel's estimate needs another rank's
    // splats), and each pass's estimates are summed there.
    bool reduce = distributed && batch_variance;
    if (distributed && !batch_variance) splat_totals_per_rank_ = true;
    if (reduce)
        splats_used_.store(cluster->max_all(splats_used_.load() ? 1 : 0) > 0,
                           std::memory_order_relaxed);
    bool splats = splats_used_.load(std::memory_order_relaxed);
    bool shared = shared_splats_used_.load(std::memory_order_relaxed);
    // Per pixel of the whole film when the ranks' pass estimates must be summed: w, wr, wg, wb
    // of this pass, then the splats' r, g, b.
    constexpr int kPass = 7;
    bool summed = reduce && splats;
    std::vector<double>& reduced = pass_estimates_; // kept: a fresh one would fault every pass
    if (summed) reduced.assign(size_t(desc_.width) * desc_.height * kPass, 0.0);

    double nk = pass_spp;
    std::vector<float*> per_thread; // the pass's threads have finished: none is being added
    {
        std::lock_guard<std::mutex> lock(thread_splats_mutex_);
        for (auto& b : thread_splats_) {
            b->add_pending();
            per_thread.push_back(b->data.data());
        }
    }
    // The pass's estimate of a pixel: its samples of this pass (from every block that covers
    // it, in tile order) normalized by their weights, plus this pass's splats.
    auto record = [&](size_t i, const double* pw, const double* sp) {
        double inv_w = pw[0] > 0 ? 1.0 / pw[0] : 0.0;
        for (int c = 0; c < 3; ++c) {
            double p = pw[1 + c] * inv_w;
            if (splats) {
                splat_total_[i * 3 + c] += sp[c];
                if (nk > 0) p += sp[c] / nk;
            }
            if (!batch_variance) continue; // its pages stay untouched
            batch_[i * 6 + c] += nk * p;
            batch_[i * 6 + 3 + c] += nk * p * p;
        }
    };
    // Row by row in parallel: a film row gathers its pixels from every block that covers it, in
    // tile order, so no two threads write one pixel and the sums do not depend on them.
    parallel_for_chunks(size_t(desc_.height), 0, [&](size_t y_begin, size_t y_end) {
        std::vector<double> pass(summed ? 0 : size_t(desc_.width) * kPass); // else `reduced`
        for (int y = int(y_begin); y < int(y_end); ++y) {
            double* row = summed ? &reduced[size_t(y) * desc_.width * kPass] : pass.data();
            if (!summed) std::fill(pass.begin(), pass.end(), 0.0);
            for (size_t t = 0; t < blocks_.size(); ++t) {
                Block* b = &blocks_[t];
                if (y < b->y0 || y >= b->y0 + b->h) continue;
                // Another rank's tile is all zeros here: folding it would cost every rank the
                // whole film each pass.
                if (distributed && cluster->share_owner(t) != cluster->rank()) continue;
                size_t at = size_t(y - b->y0) * b->w * kStride;
                float* s = &b->data[at];
                double* d = &b->sums[at];
                for (int x = 0; x < b->w * kStride; ++x)
                    d[x] += s[x];
                for (int x = 0; x < b->w; ++x)
                    for (int k = 0; k < 4; ++k)
                        row[(x + b->x0) * kPass + k] += s[x * kStride + k];
                std::fill(s, s + b->w * kStride, 0.f);
            }
            for (int x = 0; x < desc_.width && splats; ++x) {
                size_t i = size_t(y) * desc_.width + x;
                for (int c = 0; c < 3; ++c) {
                    // the exchange is a locked instruction: only where needed
                    double sp = shared ? std::atomic_ref<float>(splat_[i * 3 + c])
                                             .exchange(0.f, std::memory_order_relaxed)
                                       : 0.0;
                    for (float* b : per_thread) {
                        sp += b[i * 3 + c];
                        b[i * 3 + c] = 0.f;
                    }
                    row[size_t(x) * kPass + 4 + c] = sp;
                }
            }
            if (!reduce && (splats || batch_variance))
                for (int x = 0; x < desc_.width; ++x)
                    record(size_t(y) * desc_.width + x, &row[size_t(x) * kPass],
                           &row[size_t(x) * kPass + 4]);
        }
    });
    if (summed) {
        cluster->sum_to_root(reduced.data(), reduced.size());
        if (cluster->root())
            parallel_for_chunks(size_t(desc_.width) * desc_.height, 0, [&](size_t b, size_t e) {
                for (size_t i = b; i < e; ++i)
                    record(i, &reduced[i * kPass], &reduced[i * kPass + 4]);
            });
    }
    if (!reduce || splats) {
        ++batch_passes_;
        batch_samples_ += pass_spp;
    }
}

void Film::merge_ranks(Cluster& cluster) {
    if (cluster.size() < 2) return;
    // Each block was rendered by one rank: rank 0 takes the other ranks' blocks as they are,
    // straight into its own (fresh buffers would cost a page fault per 4 KiB).
    for (size_t t = 0; t < blocks_.size(); ++t) {
        int owner = cluster.share_owner(t);
        const Block& b = blocks_[t];
        if (owner == 0) continue;
        if (cluster.root())
            cluster.receive_from(owner, b.sums, b.size() * sizeof(double));
        else if (owner == cluster.rank())
            cluster.send_to_root(b.sums, b.size() * sizeof(double));
    }
    // The splat totals each rank kept (no batch variance): summed, in rank order.
    if (cluster.max_all(splat_totals_per_rank_ && splats_used_.load() ? 1 : 0) > 0) {
        cluster.sum_to_root(splat_total_.data(), splat_total_.size());
        splats_used_.store(true);
    }
    // Auxiliary images (bdpt's strategy images) are named by the integrator alike on every rank.
    int64_t n = int64_t(aux_.size());
    if (cluster.max_all(n) != n || cluster.max_all(-n) != -n)
        throw Error("the ranks' integrators made different numbers of auxiliary images");
    size_t pixels = size_t(desc_.width) * desc_.height * 3;
    std::vector<double> aux(pixels);
    for (Aux& a : aux_) {
        for (size_t i = 0; i < pixels; ++i)
            aux[i] = std::atomic_ref<float>(a.data[i]).load(std::memory_order_relaxed);
        cluster.sum_to_root(aux.data(), aux.size());
        if (cluster.root())
            for (size_t i = 0; i < pixels; ++i)
                std::atomic_ref<float>(a.data[i]).store(float(aux[i]), std::memory_order_relaxed);
    }
    double nonfinite = double(nonfinite_.load());
    cluster.sum_to_root(&nonfinite, 1);
    if (cluster.root()) nonfinite_.store(uint64_t(nonfinite));
}

ZeroedArray<double> Film::pixel_sums() const {
    ZeroedArray<double> sums(size_t(desc_.width) * desc_.height * kStride);
    for (const Block& b : blocks_) // in tile order
        for (int y = 0; y < b.h; ++y)
            for (int x = 0; x < b.w; ++x) {
                const double* s = &b.sums[(size_t(y) * b.w + x) * kStride];
                double* d = &sums[(size_t(y + b.y0) * desc_.width + (x + b.x0)) * kStride];
                for (int k = 0; k < kStride; ++k)
                    d[k] += s[k];
            }
    return sums;
}

Image Film::develop(double spp) const {
    Image img;
    img.width = desc_.width;
    img.height = desc_.height;
    img.data.assign(size_t(img.width) * img.height * 3, 0.f);
    ZeroedArray<double> sums = pixel_sums();
    for (size_t i = 0; i < size_t(img.width) * img.height; ++i) {
        const double* a = &sums[i * kStride];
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
    bool batch = splats_used_ && batch_passes_ >= 2;
    double N = double(batch_samples_);
    ZeroedArray<double> sums = pixel_sums();
    for (size_t i = 0; i < size_t(img.width) * img.height; ++i) {
        const double* a = &sums[i * kStride];
        for (int c = 0; c < 3; ++c) {
            double v = 0;
            if (batch) {
                double mean = batch_[i * 6 + c] / N;
                v = std::max(0.0, batch_[i * 6 + 3 + c] - N * mean * mean) /
                    ((batch_passes_ - 1) * N);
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
    aux_.push_back({name, ZeroedArray<float>(size_t(desc_.width) * desc_.height * 3)});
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
    float* s = &aux_[image].data[(size_t(py) * desc_.width + px) * 3];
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
            img.data[i] = spp > 0 ? float(a.data[i] / spp) : 0.f; // the passes have ended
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
