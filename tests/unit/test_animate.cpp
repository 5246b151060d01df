// gilab animate's pieces: interpolated defaults, frame file names, the scene difference.
#include "animate/animate.hpp"
#include "load/loader.hpp"
#include "util/error.hpp"

#include <gtest/gtest.h>

using namespace gilab;

TEST(Animate, DefinesInterpolateNumbersAndListsAndKeepTheRest) {
    FrameDefines d({"x=-0.5:0.5", "c=0,1,2:1,1,0", "spp=16", "integrator=ir:vpl_count=64"});
    EXPECT_TRUE(d.animated());
    std::map<std::string, std::string> f0 = d.at(0, 5), f2 = d.at(2, 5), f4 = d.at(4, 5);
    EXPECT_EQ(f0["x"], "-0.5");
    EXPECT_EQ(f2["x"], "0");
    EXPECT_EQ(f4["x"], "0.5");
    EXPECT_EQ(f2["c"], "0.5, 1, 1");
    EXPECT_EQ(f4["spp"], "16");
    EXPECT_EQ(f4["integrator"], "ir:vpl_count=64"); // not two numbers: a plain value
    EXPECT_EQ(d.at(0, 1)["x"], "-0.5");             // one frame: the start
    EXPECT_THROW(FrameDefines({"c=0,1:1"}), Error);
    EXPECT_THROW(FrameDefines({"=3"}), Error);
}

TEST(Animate, FramePaths) {
    EXPECT_EQ(frame_path("frames/f_####.exr", 7), "frames/f_0007.exr");
    EXPECT_EQ(frame_path("f_##.png", 123), "f_123.png");
    EXPECT_EQ(frame_path("out/shot.exr", 3), "out/shot_0003.exr");
}

TEST(Animate, OnlyMovedEmittersAreAChangeThatKeepsTheInstance) {
    std::string file = std::string(GILAB_SOURCE_DIR) + "/scenes/cornell-box.xml";
    auto load = [&](std::map<std::string, std::string> d) {
        LoadOptions lo;
        lo.defines = std::move(d);
        return load_scene(file, lo);
    };
    Scene a = load({{"light_x", "0"}}), b = load({{"light_x", "0.25"}}),
          same = load({{"light_x", "0"}}), res = load({{"res", "64"}});
    std::optional<SceneChange> c = emitters_only_change(a, b);
    ASSERT_TRUE(c.has_value());
    ASSERT_EQ(c->moved_emitters.size(), 1u);
    EXPECT_EQ(c->moved_emitters[0], 0);
    c = emitters_only_change(a, same);
    ASSERT_TRUE(c.has_value());
    EXPECT_TRUE(c->moved_emitters.empty());
    EXPECT_FALSE(emitters_only_change(a, res).has_value()); // the film changed
}
