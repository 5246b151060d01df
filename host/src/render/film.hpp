// Film: filtered sample accumulation in per-tile blocks merged in tile order (so the image is
// bit-identical for any thread count), a thread-safe splat buffer, and non-finite accounting.
#pragma once

#include "render/scene.hpp"

#include <atomic>
#include <mutex>
#include <string>
#include <vector>

namespace gilab {

struct Image {
    int width = 0, height = 0, channels = 3;
    std::vector<float> data; // row-major, interleaved
    float* at(int x, int y) { return &data[(size_t(y) * width + x) * channels]; }
    const float* at(int x, int y) const { return &data[(size_t(y) * width + x) * channels]; }
};

class Film {
  public:
    static constexpr int kTileSize = 32;

    explicit Film(const FilmDesc& desc);

    int width() const { return desc_.width; }
    int height() const { return desc_.height; }
    const FilmDesc& desc() const { return desc_; }
    size_t tile_count() const { return tiles_.size(); }

    struct Block; // accumulation for one tile plus its filter margin
    struct Tile {
        int x0, y0, x1, y1;
        Block* block;
    };
    const Tile& tile(size_t i) const { return tiles_[i]; }

    void add(Block& block, float fx, float fy, Color value);
    void splat(float fx, float fy, Color value);
    // Adds every tile block into the image in tile order, then clears the blocks.
    void merge_blocks();

    // Mean per pixel: filtered samples plus splats / samples_per_pixel.
    Image develop(double samples_per_pixel) const;
    // Per-pixel variance of the mean (box-filter exact; an estimate for wider filters).
    Image variance() const;

    uint64_t nonfinite_count() const { return nonfinite_.load(); }
    std::string nonfinite_report() const;

    // Bytes the film will allocate; used to refuse films larger than memory up front.
    static double bytes_needed(const FilmDesc& desc);

  private:
    void record_nonfinite(float fx, float fy, Color v);

    FilmDesc desc_;
    int radius_px_;
    std::vector<Tile> tiles_;
    std::vector<Block*> blocks_;
    std::vector<double> accum_; // per pixel: w, wr, wg, wb, wr2, wg2, wb2, w2
    std::vector<std::atomic<float>> splat_;
    std::atomic<uint64_t> nonfinite_{0};
    mutable std::mutex report_mutex_;
    std::vector<std::string> nonfinite_first_;

  public:
    ~Film();
    Film(const Film&) = delete;
    Film& operator=(const Film&) = delete;
};

} // namespace gilab
