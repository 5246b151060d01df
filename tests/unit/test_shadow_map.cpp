// The shadow-map depth test (plugin/vpl/shadow_map.hpp) on hand-made maps: which texel a
// direction falls in, the relative and slope-scaled biases, and the edge cases.
#include "vpl/shadow_map.hpp"

#include <gtest/gtest.h>

using namespace gilab;
using namespace gilab::vpl;

namespace {

// A VPL at the origin facing +z, a res x res map filled with `depth`.
struct TestMap {
    std::vector<float> depth;
    MapView view;
    TestMap(int res, float fill, float bias, float slope) : depth(size_t(res) * res, fill) {
        view = {depth.data(), {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, res, bias, slope};
    }
};

} // namespace

TEST(ShadowMap, DirectionsFallInTheirParaboloidTexel) {
    TestMap m(4, 1.f, 0.f, 0.f);
    // straight ahead: the paraboloid's centre, texel (2, 2) of 4 x 4
    EXPECT_EQ(map_probe(m.view, {0, 0, 3}, 3.f, 1.f).texel, 2 * 4 + 2);
    // toward the horizon along -x and -y: the first column and row (u = l.x / (1 + l.z))
    EXPECT_EQ(map_probe(m.view, {-1, 0, 0.01f}, std::sqrt(1.0001f), 1.f).texel, 2 * 4 + 0);
    EXPECT_EQ(map_probe(m.view, {0, -1, 0.01f}, std::sqrt(1.0001f), 1.f).texel, 0 * 4 + 2);
    // at 45 degrees toward +x: u = sin 45 / (1 + cos 45) = 0.414, texel 2 + 0.414 * 2 -> 2
    float h = std::sqrt(0.5f);
    EXPECT_EQ(map_probe(m.view, {h, 0, h}, 1.f, 1.f).texel, 2 * 4 + 2);
    // behind the VPL: no texel, never lit
    EXPECT_EQ(map_probe(m.view, {0, 0, -1}, 1.f, 1.f).texel, -1);
    EXPECT_FALSE(map_lit(m.view, {0, 0, -1}, 1.f, 1.f));
    EXPECT_FALSE(map_lit(m.view, {1, 0, 0}, 1.f, 1.f)); // on the horizon: lz = 0
}

TEST(ShadowMap, RelativeBiasDecidesNearTheStoredDepth) {
    TestMap m(8, 2.f, 0.01f, 0.f);
    EXPECT_TRUE(map_lit(m.view, {0, 0, 1.9f}, 1.9f, 1.f));     // in front of the occluder
    EXPECT_TRUE(map_lit(m.view, {0, 0, 2.015f}, 2.015f, 1.f)); // the occluder itself, within 1 %
    EXPECT_FALSE(map_lit(m.view, {0, 0, 2.03f}, 2.03f, 1.f));  // behind it
}

TEST(ShadowMap, SlopeBiasGrowsWithTheReceiversTilt) {
    // 2.1 behind a stored 2.0: lit only for a receiver tilted enough that the texel's angular
    // size (slope 0.25 rad) times tan(theta) covers the 0.1 difference
    TestMap m(8, 2.f, 0.f, 0.25f);
    EXPECT_FALSE(map_lit(m.view, {0, 0, 2.1f}, 2.1f, 1.f)); // facing the VPL: tan 0
    EXPECT_TRUE(map_lit(m.view, {0, 0, 2.1f}, 2.1f, 0.5f)); // 60 degrees: 2.1 * 0.25 * 1.73
    // the cosine is clamped at 0.1: a grazing receiver's slack is bounded, dist * slope * 9.95
    TestMap g(8, 2.f, 0.f, 0.01f);
    EXPECT_TRUE(map_lit(g.view, {0, 0, 2.2f}, 2.2f, 0.f));  // slack 0.219 covers 0.2
    EXPECT_FALSE(map_lit(g.view, {0, 0, 2.5f}, 2.5f, 0.f)); // slack 0.249 does not cover 0.5
}

TEST(ShadowMap, EmptyTexelsAreLitEvenWithoutBias) {
    // an infinite stored depth times a zero bias is NaN: the test must not depend on it
    TestMap m(4, kInfinity, 0.f, 0.f);
    EXPECT_TRUE(map_lit(m.view, {0.3f, -0.2f, 5.f}, glm::length(Vec3(0.3f, -0.2f, 5.f)), 1.f));
    TestMap biased(4, kInfinity, 0.02f, 0.1f);
    EXPECT_TRUE(map_lit(biased.view, {0, 0, 1e30f}, 1e30f, 0.3f));
}

TEST(ShadowMap, ProbesAreFiniteForAnyDirection) {
    // straight behind the VPL dist + lz = 0: the texel index must still be in range
    TestMap m(16, 1.f, 0.01f, 0.1f);
    for (Vec3 d :
         {Vec3(0, 0, -1), Vec3(1e-30f, 0, -1), Vec3(0, 1e-20f, 1e-20f), Vec3(1e20f, 0, 1)}) {
        MapProbe q = map_probe(m.view, d, glm::length(d), 0.5f);
        EXPECT_TRUE(q.texel == -1 || (q.texel >= 0 && q.texel < 256)) << q.texel;
    }
}
