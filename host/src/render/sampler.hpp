// Samplers as counter-based hashes of (seed, pixel, sample index, dimension): no state is
// shared between threads, so an image does not depend on how tiles are scheduled.
#pragma once

#include "model/scene.hpp"

#include <gilab/gilab_api.h>
#include <gilab/hash.hpp>

namespace gilab {

class Sampler {
  public:
    enum class Kind { Independent, Stratified };
    explicit Sampler(const SamplerDesc& desc);

    void start(gl_sampler& s, uint32_t px, uint32_t py, uint32_t index) const;
    float next_1d(gl_sampler& s) const;
    void next_2d(gl_sampler& s, float& u1, float& u2) const;
    bool independent() const { return kind_ == Kind::Independent; } // lanes kernels: one mix
    uint64_t seed() const { return seed_; }

  private:
    Kind kind_;
    uint32_t spp_;
    uint64_t seed_;
};

// What start writes: a sample's words from the seed, its pixel and its index (inline for the
// lanes kernels, which start 256 samples in one vectorized loop).
inline void start_words(uint64_t seed, gl_sampler& s, uint32_t px, uint32_t py, uint32_t index) {
    s.words[3] = mix64(seed * 0x9e3779b97f4a7c15ull ^ mix64((uint64_t(py) << 32) | px));
    s.words[0] = mix64(s.words[3] ^ (uint64_t(index) * 0xd1b54a32d192ed03ull));
    s.words[1] = index;
    s.words[2] = 0;
}

// Draw `dim` of a sample: one mix of its stream key, and the floats in [0, 1) that its 24-bit
// fields give (the high bits; next_2d's second number the 24 below them; 24 bits never round
// to 1). Inline, with signed
// conversions, for the lanes kernels, which draw for 256 samples in one vectorized loop.
inline uint64_t draw_hash(const gl_sampler& s, uint64_t dim) {
    return mix64(s.words[0] + (dim + 1) * 0x9e3779b97f4a7c15ull);
}
inline float high_unit(uint64_t h) { return float(int32_t(h >> 40)) * 0x1p-24f; }
inline float low_unit(uint64_t h) { return float(int32_t((h >> 16) & 0xffffffu)) * 0x1p-24f; }

// Permutation of [0, n) keyed by `key` (Kensler 2013, "Correlated Multi-Jittered Sampling").
uint32_t permute(uint32_t i, uint32_t n, uint32_t key);

} // namespace gilab
