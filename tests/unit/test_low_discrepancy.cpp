// The SDK's low-discrepancy points (gilab/low_discrepancy.hpp): scrambling must keep each
// sequence's strata exactly, for every key, and different keys must give independent sets.
#include "stats.hpp"

#include <gilab/low_discrepancy.hpp>

#include <gtest/gtest.h>

#include <tuple>
#include <vector>

using namespace gilab;
using namespace gilab::test;

namespace {
constexpr uint32_t kKeys[] = {1u, 0x9e3779b9u, 0xdeadbeefu, 0x12345678u, 0xfffffffeu};
} // namespace

// Points [j b^k, (j + 1) b^k) of any Halton dimension, scrambled with any key, fall one in each
// interval of width b^-k (a digit permutation is a bijection of each digit); the float is the
// point rounded down.
TEST(LowDiscrepancy, ScrambledHaltonKeepsItsStrata) {
    for (uint32_t key : kKeys) {
        ScrambledHalton halton(key);
        for (int dim = 0; dim < kHaltonDimensions; ++dim) {
            uint32_t b = kHaltonPrimes[dim];
            uint32_t n = b;
            while (n * b <= 4096)
                n *= b;
            for (uint32_t block = 0; block < 2; ++block) {
                std::vector<int> seen(n, 0);
                for (uint32_t i = 0; i < n; ++i) {
                    uint64_t index = uint64_t(block) * n + i;
                    double u = halton.exact(dim, index);
                    float f = halton(dim, index);
                    ASSERT_TRUE(u >= 0.0 && u < 1.0) << u;
                    ASSERT_TRUE(f >= 0.f && f < 1.f && double(f) <= u && u - double(f) < 1e-7);
                    // + 1e-9: a point on a boundary (its later digits all permuted to 0) may be
                    // summed a rounding error below it
                    ++seen[std::min<uint32_t>(n - 1, uint32_t(u * n + 1e-9))];
                }
                for (uint32_t s = 0; s < n; ++s)
                    ASSERT_EQ(seen[s], 1) << "dim " << dim << " key " << key << " stratum " << s
                                          << " of " << n << ", block " << block;
            }
        }
    }
}

// Over keys, one point of a dimension is uniform, and two dimensions' points are jointly
// uniform: the scrambles of different dimensions are independent (chi-square, 1 %).
TEST(LowDiscrepancy, ScrambledHaltonKeysGiveIndependentSets) {
    constexpr int kBins = 16, kDraws = 40000;
    const std::tuple<int, int, uint32_t> cases[] = {{0, 1, 0u}, {3, 4, 7u}, {0, 15, 100u}};
    std::vector<double> joint[3];
    for (auto& j : joint)
        j.assign(kBins * kBins, 0.0);
    for (uint32_t k = 0; k < kDraws; ++k) {
        ScrambledHalton halton(hash_u32(k * 2654435761u + 17u));
        for (int c = 0; c < 3; ++c) {
            auto [d0, d1, i] = cases[c];
            float a = halton(d0, i), b = halton(d1, i);
            joint[c][size_t(a * kBins) * kBins + size_t(b * kBins)] += 1;
        }
    }
    std::vector<double> expected(kBins * kBins, double(kDraws) / double(kBins * kBins));
    for (int c = 0; c < 3; ++c) {
        Chi2Result r = chi2_test(joint[c], expected);
        EXPECT_GT(r.p_value, 0.01) << "dims " << std::get<0>(cases[c]) << ", "
                                   << std::get<1>(cases[c]) << ": " << r.summary();
    }
}

// The scrambled (0,2)-sequence: the first 2^m points, for any keys, fall one in each of the
// 2^m elementary intervals of every shape 2^a x 2^(m - a).
TEST(LowDiscrepancy, ScrambledSobolIsANetForEveryKey) {
    for (uint32_t kx : kKeys)
        for (uint32_t ky : {0u, 0x5bd1e995u, 0xffffffffu})
            for (int m : {4, 8, 10}) {
                uint32_t n = 1u << m;
                for (int a = 0; a <= m; ++a) {
                    std::vector<int> seen(n, 0);
                    for (uint32_t k = 0; k < n; ++k) {
                        Vec2 u = scrambled_sobol_2d(k, kx, ky);
                        ASSERT_TRUE(u.x >= 0.f && u.x < 1.f && u.y >= 0.f && u.y < 1.f);
                        uint32_t cx = uint32_t(u.x * float(1u << a));
                        uint32_t cy = uint32_t(u.y * float(1u << (m - a)));
                        ++seen[(cx << (m - a)) | cy];
                    }
                    for (uint32_t c = 0; c < n; ++c)
                        ASSERT_EQ(seen[c], 1) << "m " << m << ", shape 2^" << a << " x 2^"
                                              << (m - a) << ", cell " << c;
                }
            }
}
