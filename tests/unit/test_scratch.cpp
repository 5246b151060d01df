// The SDK's ScratchPool: a tile's working memory, reused by later tiles, never shared by two at
// once.
#include <gilab/scratch.hpp>

#include <gtest/gtest.h>

#include <set>

using gilab::ScratchPool;

TEST(ScratchPool, LeasesAtOnceAreDistinctAndGivenBackOnesAreReused) {
    ScratchPool<int> pool;
    std::set<int*> seen;
    {
        auto a = pool.take();
        auto b = pool.take();
        EXPECT_NE(&*a, &*b);
        EXPECT_EQ(*a, 0); // value-initialized
        *a = 7;
        seen = {&*a, &*b};
    }
    EXPECT_EQ(pool.size(), 2u);
    for (int round = 0; round < 3; ++round) {
        auto c = pool.take();
        EXPECT_TRUE(seen.count(&*c)) << "a new one made while two were free";
    }
    EXPECT_EQ(pool.size(), 2u);
    auto d = pool.take(), e = pool.take(), f = pool.take();
    EXPECT_EQ(pool.size(), 3u);
    EXPECT_EQ(std::set<int*>({&*d, &*e, &*f}).size(), 3u);
}
