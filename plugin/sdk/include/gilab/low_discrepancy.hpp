// SPDX-License-Identifier: Apache-2.0
// Low-discrepancy sequences for plugins that choose their own sample points (light paths, rays
// from a VPL, sub-pixel positions): a scrambled (0,2)-sequence, and Halton points whose digits
// are randomly permuted per seed, so that independent seeds give independent point sets that
// keep the sequence's stratification.
#pragma once

#include "hash.hpp"
#include "math.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace gilab {

inline constexpr uint32_t kHaltonPrimes[] = {2,  3,  5,  7,  11, 13, 17, 19, 23, 29, 31, 37,
                                             41, 43, 47, 53, 59, 61, 67, 71, 73, 79, 83, 89};
inline constexpr int kHaltonDimensions = int(sizeof kHaltonPrimes / sizeof kHaltonPrimes[0]);

// A scrambling key from two uniform draws (of a sampler the caller seeds).
inline uint32_t scramble_key(float a, float b) {
    return hash_u32(uint32_t(a * 0x1p24f) ^ hash_u32(uint32_t(b * 0x1p24f) + 0x2545f491u));
}

// The first two dimensions of the Sobol sequence as 32-bit fractions: the base-2 radical
// inverse (i's bits reversed) and the second.
inline uint32_t sobol1_bits(uint32_t n) {
    n = (n << 16) | (n >> 16);
    n = ((n & 0x00ff00ffu) << 8) | ((n & 0xff00ff00u) >> 8);
    n = ((n & 0x0f0f0f0fu) << 4) | ((n & 0xf0f0f0f0u) >> 4);
    n = ((n & 0x33333333u) << 2) | ((n & 0xccccccccu) >> 2);
    return ((n & 0x55555555u) << 1) | ((n & 0xaaaaaaaau) >> 1);
}
inline uint32_t sobol2_bits(uint32_t n) {
    uint32_t r = 0;
    for (uint32_t v = 1u << 31; n != 0; n >>= 1, v ^= v >> 1)
        if (n & 1) r ^= v;
    return r;
}
inline float bits_to_unit(uint32_t bits) { return float(bits >> 8) * 0x1p-24f; } // < 1

// Point k of the (0,2)-sequence (Sobol's first two dimensions), each coordinate's bits XORed
// with a key (Kollig and Keller's random digit scrambling): the first 2^m points of any keys
// still fall one in each of the 2^m elementary intervals of every shape.
inline Vec2 scrambled_sobol_2d(uint32_t k, uint32_t key_x, uint32_t key_y) {
    return {bits_to_unit(sobol1_bits(k) ^ key_x), bits_to_unit(sobol2_bits(k) ^ key_y)};
}

// Halton points whose digits are permuted, one permutation per digit position and dimension,
// all drawn from a key: any b^k consecutive points from a multiple of b^k still fall one in
// each interval of width b^-k, and the digits beyond i's own are permuted zeros, which fill each
// interval at random. A key is one point set. The permutations (25 bits of digits in each of
// the kHaltonDimensions dimensions, about 6 KB) are drawn once, at construction.
class ScrambledHalton {
  public:
    explicit ScrambledHalton(uint32_t key) {
        for (int dim = 0; dim < kHaltonDimensions; ++dim) {
            const uint32_t b = kHaltonPrimes[dim];
            first_[dim] = uint32_t(perms_.size());
            uint32_t dim_key = hash_u32(key ^ hash_u32(uint32_t(dim) + 0x9e3779b9u));
            int digits = 0;
            for (double f = 1.0 / b; f > 0x1p-25; f /= b)
                ++digits;
            digits_[dim] = uint8_t(digits);
            for (int digit = 0; digit < digits; ++digit) {
                size_t at = perms_.size();
                for (uint32_t k = 0; k < b; ++k)
                    perms_.push_back(uint8_t(k));
                uint32_t h = hash_u32(dim_key + uint32_t(digit) * 0x632be5abu);
                for (uint32_t k = b - 1; k > 0; --k) { // Fisher-Yates, one hash per step
                    h = hash_u32(h + k);
                    std::swap(perms_[at + k], perms_[at + h % (k + 1)]);
                }
            }
        }
    }
    // Point i of dimension `dim` (0 <= dim < kHaltonDimensions), in double, so that the strata
    // hold exactly.
    double exact(int dim, uint64_t i) const {
        const uint32_t b = kHaltonPrimes[dim];
        const uint8_t* perm = &perms_[first_[dim]];
        double inv = 1.0 / b, f = inv, r = 0.0;
        for (int digit = 0; digit < digits_[dim]; ++digit, f *= inv, perm += b) {
            r += f * double(perm[i % b]);
            i /= b;
        }
        return r;
    }
    // The point rounded down to a float, so that it stays within its stratum.
    float operator()(int dim, uint64_t i) const {
        double r = exact(dim, i);
        float u = float(r);
        if (double(u) > r) u = std::nextafter(u, 0.f);
        return std::min(u, 0.99999994f);
    }

  private:
    std::vector<uint8_t> perms_;
    uint32_t first_[kHaltonDimensions] = {};
    uint8_t digits_[kHaltonDimensions] = {};
};

} // namespace gilab
