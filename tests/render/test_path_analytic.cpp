// The path integrator against closed-form answers (analytic.hpp).
#include "analytic.hpp"

using namespace gilab::test;

TEST(PathAnalytic, WhiteFurnaceUnbounded) { check_furnace("path", 0.5f, 1.f, -1); }
TEST(PathAnalytic, WhiteFurnaceHighAlbedo) { check_furnace("path", 0.9f, 0.25f, -1); }
TEST(PathAnalytic, WhiteFurnaceDepthLimited) { check_furnace("path", 0.8f, 1.f, 3); }
TEST(PathAnalytic, PointLitPlane) { check_point_lit_plane("path"); }
