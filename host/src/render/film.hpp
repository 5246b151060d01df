// Film: filtered sample accumulation in per-tile blocks, each keeping its own sums across passes
// and merged in tile order when developed (so the image is bit-identical for any thread count,
// and for any number of ranks that render disjoint tiles), a thread-safe splat buffer, and
// non-finite accounting.
#pragma once

#include "io/image_types.hpp"
#include "model/scene.hpp"
#include "util/zeroed_array.hpp"

#include <cstdint>

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace gilab {

class Cluster;

class Film {
  public:
    static constexpr int kTileSize = 32;

    // Per-thread splat buffers are used while all of them together fit `thread_splat_budget`.
    static constexpr size_t kThreadSplatBudget = size_t(256) << 20;
    explicit Film(const FilmDesc& desc, size_t thread_splat_budget = kThreadSplatBudget);

    int width() const { return desc_.width; }
    int height() const { return desc_.height; }
    const FilmDesc& desc() const { return desc_; }
    size_t tile_count() const { return tiles_.size(); }
    bool splats_used() const { return splats_used_.load(std::memory_order_relaxed); }

    struct Block; // accumulation for one tile plus its filter margin
    struct Tile {
        int x0, y0, x1, y1;
        Block* block;
    };
    const Tile& tile(size_t i) const { return tiles_[i]; }

    void add(Block& block, float fx, float fy, Color value);
    void splat(float fx, float fy, Color value);
    // Ends a pass of `pass_spp` samples per pixel: adds every tile block's pass into its sums,
    // clears it, and, with `batch_variance`, records the pass's own estimate for the batch
    // variance (without it, variance() does not see the splats' spread). In a distributed render
    // (`cluster`, every rank calling) each rank has rendered its own tiles; there, with
    // `batch_variance`, once any rank has splatted, the passes' estimates and splats are summed
    // at rank 0, which alone keeps the batch variance and the splat total; without it each rank
    // keeps its own splat total until merge_ranks.
    void end_pass(uint32_t pass_spp, Cluster* cluster = nullptr, bool batch_variance = true);
    // Brings the ranks' tiles, auxiliary images and non-finite counts to rank 0 at the end of
    // a distributed render (every rank calling): then rank 0 develops the whole image.
    void merge_ranks(Cluster& cluster);

    // Mean per pixel: filtered samples plus splats / samples_per_pixel.
    Image develop(double samples_per_pixel) const;
    // Per-pixel variance of the mean. Without splats, from the samples themselves (exact for
    // the box filter); with splats (light tracing), from the spread of the passes' estimates,
    // which accounts for every contribution to a pixel.
    Image variance() const;

    // Auxiliary images: splat-only accumulators developed like splats.
    int aux_image(const std::string& name);
    void aux_splat(int image, float fx, float fy, Color value);
    std::vector<std::pair<std::string, Image>> develop_aux(double samples_per_pixel) const;

    uint64_t nonfinite_count() const { return nonfinite_.load(); }
    std::string nonfinite_report() const;

    // Bytes the film will allocate (besides at most kThreadSplatBudget in per-thread buffers); used
    // to refuse films larger than memory up front.
    static double bytes_needed(const FilmDesc& desc);

  private:
    void record_nonfinite(float fx, float fy, Color v);
    // A thread's own splat buffer. Each splat is added one splat late: the call that brings it
    // asks for its cache line and adds the previous one, whose line has arrived meanwhile (the
    // buffer is larger than the caches, and light tracing splats at random pixels).
    struct ThreadSplats {
        ZeroedArray<float> data;
        size_t pending = kNone; // index of the splat not yet added
        Color pending_value{0.f};
        static constexpr size_t kNone = ~size_t(0);
        void add_pending() {
            if (pending == kNone) return;
            for (int c = 0; c < 3; ++c)
                data[pending + c] += pending_value[c];
            pending = kNone;
        }
    };
    ThreadSplats* thread_splats();
    void splat_pixel(size_t pixel, Color value); // into this thread's buffer, or splat_

    FilmDesc desc_;
    int radius_px_;
    std::vector<Tile> tiles_;
    std::vector<Block> blocks_;
    ZeroedArray<float> block_pass_;  // the blocks' samples of this pass, block after block
    ZeroedArray<double> block_sums_; // and of the passes before
    // Per pixel: w, wr, wg, wb, wr2, wg2, wb2, w2, summed from the blocks' sums in tile order.
    ZeroedArray<double> pixel_sums() const;
    ZeroedArray<float> splat_; // this pass, added to atomically
    // This pass's splats of each thread that has splatted, while they fit a memory budget: a
    // thread's own buffer takes its splats without a locked instruction each (bdpt 3-4 % faster).
    // Threads past the budget splat into splat_ atomically.
    uint64_t id_; // which film a thread's cached buffer belongs to
    size_t thread_splat_budget_;
    std::mutex thread_splats_mutex_;
    std::vector<std::unique_ptr<ThreadSplats>> thread_splats_;
    ZeroedArray<double> splat_total_; // earlier passes
    std::atomic<bool> splats_used_{false};
    std::atomic<bool> shared_splats_used_{false}; // a thread splatted into splat_
    bool splat_totals_per_rank_ = false;          // a distributed render without batch variance
    ZeroedArray<double> batch_;          // per pixel and channel: sum n_k P_k, sum n_k P_k^2
    std::vector<double> pass_estimates_; // a distributed pass's, summed at rank 0
    uint32_t batch_passes_ = 0;  // the passes in batch_: all, or a distributed render's since
    uint64_t batch_samples_ = 0; // the first splat

    struct Aux {
        std::string name;
        ZeroedArray<float> data; // added to atomically
    };
    std::vector<Aux> aux_;
    std::mutex aux_mutex_;
    std::atomic<uint64_t> nonfinite_{0};
    mutable std::mutex report_mutex_;
    std::vector<std::string> nonfinite_first_;

  public:
    ~Film();
    Film(const Film&) = delete;
    Film& operator=(const Film&) = delete;
};

} // namespace gilab
