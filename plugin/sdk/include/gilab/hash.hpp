// SPDX-License-Identifier: Apache-2.0
// Integer mixers, for hashing indices into well-spread bits: the host's samplers and the
// plugins' scrambles share them.
#pragma once

#include <cstdint>

namespace gilab {

inline uint64_t mix64(uint64_t x) { // splitmix64 finalizer
    x ^= x >> 30;
    x *= 0xbf58476d1ce4e5b9ull;
    x ^= x >> 27;
    x *= 0x94d049bb133111ebull;
    x ^= x >> 31;
    return x;
}

// lowbias32 (Wellons): a 32-bit finalizer, for code vectorized over 32-bit lanes (AVX2 has no
// 64-bit multiply).
inline uint32_t mix32(uint32_t x) {
    x ^= x >> 16;
    x *= 0x7feb352du;
    x ^= x >> 15;
    x *= 0x846ca68bu;
    x ^= x >> 16;
    return x;
}

// 32 well-mixed bits of x.
inline uint32_t hash_u32(uint32_t x) { return uint32_t(mix64(x) >> 32); }

} // namespace gilab
