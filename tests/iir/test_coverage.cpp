// The Delaunay and Voronoi steps of incremental instant radiosity (plugin/iir/coverage.hpp) on
// small hand-made point sets.
#include "iir/coverage.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using gilab::iir::Coverage;

TEST(IirCoverage, RemovalTakesTheDensestVpl) {
    Coverage c;
    // a coarse square and, near its centre, a pair 0.02 apart; of the pair, 5 has its other
    // nearest neighbour (6) nearer than 4 has
    c.insert(0, {-0.5, -0.5});
    c.insert(1, {0.5, -0.5});
    c.insert(2, {0.5, 0.5});
    c.insert(3, {-0.5, 0.5});
    c.insert(4, {0.0, 0.0});
    c.insert(5, {0.02, 0.0});
    c.insert(6, {0.2, 0.0});
    ASSERT_TRUE(c.densest().has_value());
    EXPECT_EQ(*c.densest(), 5);
    c.remove(5);
    EXPECT_EQ(c.size(), 6u);
    // now 4 and 6 are the closest pair; 6 is nearer to the corners (0.58 against 0.71)
    EXPECT_EQ(*c.densest(), 6);
}

TEST(IirCoverage, InsertionGoesToTheLargestEmptyCircle) {
    Coverage c;
    // four points on a circle of radius 0.5 about (0.3, 0): the Voronoi vertex of the hole is
    // its centre, 0.5 from each; the other circumcentres lie outside the unit disk
    c.insert(0, {0.8, 0.0});
    c.insert(1, {-0.2, 0.0});
    c.insert(2, {0.3, 0.5});
    c.insert(3, {0.3, -0.5});
    std::optional<Coverage::Hole> h = c.thinnest();
    ASSERT_TRUE(h.has_value());
    EXPECT_NEAR(h->centre.x, 0.3, 1e-9);
    EXPECT_NEAR(h->centre.y, 0.0, 1e-9);
    EXPECT_NEAR(h->radius, 0.5, 1e-9);
    // a point in the hole makes it smaller: the next hole is farther out
    c.insert(4, {0.3, 0.0});
    EXPECT_LT(c.thinnest()->radius, 0.5);
}

TEST(IirCoverage, FewPointsStillGiveAHoleInsideTheDisk) {
    Coverage empty;
    ASSERT_TRUE(empty.thinnest().has_value());
    Coverage one;
    one.insert(7, {0.0, 0.0});
    std::optional<Coverage::Hole> h = one.thinnest();
    ASSERT_TRUE(h.has_value());
    EXPECT_LT(h->centre.x * h->centre.x + h->centre.y * h->centre.y, 1.0);
    EXPECT_NEAR(h->radius, 0.95, 1e-9); // the farthest candidate from the centre
    EXPECT_FALSE(one.densest().has_value());
    EXPECT_FALSE(one.insert(8, {0.0, 0.0})); // exactly on an existing VPL
}

// Greedy insertion at the thinnest place covers the disk evenly: the spread of the
// nearest-neighbour distances is far below that of uniform random points.
TEST(IirCoverage, GreedyInsertionIsMoreEvenThanRandom) {
    Coverage greedy, random;
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int i = 0; i < 200;) {
        double x = u(rng), y = u(rng);
        if (x * x + y * y < 1) random.insert(i++, {x, y});
    }
    for (int i = 0; i < 200; ++i)
        greedy.insert(i, greedy.thinnest()->centre);
    double g = greedy.nearest_neighbour_spread(), r = random.nearest_neighbour_spread();
    std::printf("nearest-neighbour spread: greedy %.3f, random %.3f\n", g, r);
    EXPECT_LT(g, 0.5 * r);
}
