// Pull-push (plugin/vpl/pull_push.hpp) on hand-made maps.
#include "vpl/pull_push.hpp"

#include <gtest/gtest.h>

using namespace gilab;

namespace {
constexpr float U = kUndefined;
}

TEST(PullPush, CompleteMapIsLeftAloneWithoutAPyramid) {
    std::vector<float> m = {1, 2, 3, 4};
    PullPushResult r = pull_push(m, 2);
    EXPECT_EQ(r.levels, 1);
    EXPECT_TRUE(r.filled);
    EXPECT_EQ(m, (std::vector<float>{1, 2, 3, 4}));
}

TEST(PullPush, HoleTakesTheMeanOfItsBlocksDefinedTexels) {
    // 4x4; the top-left block has three defined texels (mean 2), the others are complete
    std::vector<float> m = {1, 2, 5, 5, //
                            3, U, 5, 5, //
                            7, 7, 9, 9, //
                            7, 7, 9, 9};
    PullPushResult r = pull_push(m, 4);
    EXPECT_EQ(r.levels, 2); // level 1 (2x2) is already complete: the pull stops there
    EXPECT_TRUE(r.filled);
    EXPECT_FLOAT_EQ(m[5], 2.f);
    // defined texels unchanged
    EXPECT_EQ(m[0], 1.f);
    EXPECT_EQ(m[1], 2.f);
    EXPECT_EQ(m[4], 3.f);
    EXPECT_EQ(m[15], 9.f);
}

TEST(PullPush, AnEmptyBlockIsFilledFromTheNextCoarserLevel) {
    // 4x4 with the whole top-left 2x2 block undefined: level 1 has a hole there, level 2 (1x1)
    // is the mean of level 1's three defined texels: (5 + 7 + 9) / 3 = 7
    std::vector<float> m = {U, U, 5, 5, //
                            U, U, 5, 5, //
                            7, 7, 9, 9, //
                            7, 7, 9, 9};
    PullPushResult r = pull_push(m, 4);
    EXPECT_EQ(r.levels, 3);
    EXPECT_TRUE(r.filled);
    for (int i : {0, 1, 4, 5})
        EXPECT_FLOAT_EQ(m[size_t(i)], 7.f) << i;
    EXPECT_EQ(m[2], 5.f);
    EXPECT_EQ(m[8], 7.f);
}

TEST(PullPush, MeanIsOfDefinedTexelsOnlyAtEveryLevel) {
    // 8x8, one defined texel (4) in the top-left 4x4 quadrant, the rest of the map 1: the
    // quadrant's holes come from level 2 (2x2), whose top-left texel is 4, not a mix with holes
    std::vector<float> m(64, 1.f);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x)
            m[size_t(y * 8 + x)] = U;
    m[size_t(1 * 8 + 2)] = 4.f;
    PullPushResult r = pull_push(m, 8);
    EXPECT_EQ(r.levels, 3); // 8x8, 4x4 (holes), 2x2 complete
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x)
            EXPECT_FLOAT_EQ(m[size_t(y * 8 + x)], 4.f) << x << "," << y;
    EXPECT_EQ(m[63], 1.f);
}

TEST(PullPush, MapWithNoDefinedTexelStaysUndefined) {
    std::vector<float> m(16, U);
    PullPushResult r = pull_push(m, 4);
    EXPECT_FALSE(r.filled);
    EXPECT_EQ(r.levels, 3);
    for (float v : m)
        EXPECT_EQ(v, U);
    std::vector<float> one = {U};
    EXPECT_FALSE(pull_push(one, 1).filled);
}
