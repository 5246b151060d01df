// The same `path` plugin binary, run by the real host and by examples/foreign-host (which knows
// nothing of Embree, OIIO, OCIO or tinyxml2), must produce statistically the same image.
#include "render_util.hpp"
#include "stats.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>

using namespace gilab;
using namespace gilab::test;

namespace {
// The image `plugin` renders on the foreign host against the main host's `path`, z-tested.
void agrees_with_main_host(const std::string& plugin, const std::string& integrator) {
    // Path tracing's heavy tails need many samples before variance estimates are trustworthy.
    const int res = 16, spp = 2048, depth = 6;
    std::string out = ::testing::TempDir() + "/foreign.bin";
    std::string cmd = std::string(GILAB_FOREIGN_HOST) + " " + GILAB_PLUGIN_DIR + "/" + plugin +
                      " " + integrator + " " + out + " " + std::to_string(res) + " " +
                      std::to_string(spp) + " " + std::to_string(depth);
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    std::ifstream in(out, std::ios::binary);
    char magic[4];
    uint32_t w = 0, h = 0;
    in.read(magic, 4);
    in.read(reinterpret_cast<char*>(&w), 4);
    in.read(reinterpret_cast<char*>(&h), 4);
    ASSERT_EQ(std::string(magic, 4), "GLFH");
    ASSERT_EQ(w, uint32_t(res));
    std::vector<float> fh(size_t(w) * h * 6);
    in.read(reinterpret_cast<char*>(fh.data()), std::streamsize(fh.size() * sizeof(float)));
    ASSERT_TRUE(in.good());

    LoadOptions lo;
    lo.defines = {{"res", std::to_string(res)},
                  {"spp", std::to_string(spp)},
                  {"max_depth", std::to_string(depth)}};
    RenderResult r = render_file(std::string(GILAB_SOURCE_DIR) + "/scenes/cornell-box.xml", lo);
    std::vector<float> a, va, b, vb;
    for (size_t i = 0; i < size_t(w) * h; ++i)
        for (int c = 0; c < 3; ++c) {
            a.push_back(r.image.data[i * 3 + c]);
            va.push_back(r.variance.data[i * 3 + c]);
            b.push_back(fh[i * 6 + c]);
            vb.push_back(fh[i * 6 + 3 + c]);
        }
    ZTestResult z = z_test(a, va, b, vb);
    EXPECT_GE(z.pass_fraction(), 0.9975) << z.summary();
    EXPECT_LT(std::abs(z.aggregate_z), 3.0) << z.summary();
    EXPECT_GT(z.mean_a, 0.05) << "the image should not be black";
}
} // namespace

TEST(ForeignHost, PathPluginAgreesWithMainHost) { agrees_with_main_host("gilab_path.so", "path"); }

// volpath asks interface 12's media queries, which the foreign host answers for its vacuum:
// the image is path's.
TEST(ForeignHost, VolpathPluginInVacuumAgreesWithMainHostsPath) {
    agrees_with_main_host("gilab_volpath.so", "volpath");
}
