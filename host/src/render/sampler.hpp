// Samplers as counter-based hashes of (seed, pixel, sample index, dimension): no state is
// shared between threads, so an image does not depend on how tiles are scheduled.
#pragma once

#include "render/scene.hpp"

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

  private:
    Kind kind_;
    uint32_t spp_;
    uint64_t seed_;
};

// Permutation of [0, n) keyed by `key` (Kensler 2013, "Correlated Multi-Jittered Sampling").
uint32_t permute(uint32_t i, uint32_t n, uint32_t key);

} // namespace gilab
