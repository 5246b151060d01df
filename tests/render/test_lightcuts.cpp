// gather=lightcuts against the full gather over the same VPL set, its cut-size limit, and
// clamping with bias compensation over cuts (still unbiased).
#include "box_testing.hpp"

#include <algorithm>
#include <cmath>

using namespace gilab;
using namespace gilab::test;

namespace {

float lum(const float* c) { return 0.212671f * c[0] + 0.715160f * c[1] + 0.072169f * c[2]; }

struct CutError {
    double within = 0; // fraction of pixels whose relative error is at most `tol`
    double mean = 0;   // mean relative error
};
CutError cut_error(const Image& cut, const Image& full, double tol) {
    CutError e;
    size_t n = size_t(full.width) * full.height;
    for (size_t i = 0; i < n; ++i) {
        double f = lum(&full.data[3 * i]), c = lum(&cut.data[3 * i]);
        double rel = std::abs(c - f) / std::max(f, 1e-6);
        e.within += (rel <= tol) / double(n);
        e.mean += rel / double(n);
    }
    return e;
}

} // namespace

// The same light paths (seed, sampler) gathered both ways, one sample per pixel, on the box and
// on the glossy box, whose rough conductors and plastics are cut by the host's BSDF bounds. Each
// node's bound is held to a third of `error` of the point's total, so that their sum stays
// within it: at the default 0.02 at least 99 % of the pixels are within 2 % (Walter's whole
// `error` per node gave 83-87 %); at 0.005, at least 99.5 %.
TEST(Lightcuts, StayWithinTheirErrorOfTheFullGather) {
    struct Case {
        const char* scene;
        int paths, res;
    };
    for (Case c :
         {Case{"cornell-box.xml", 2730, 64}, Case{"cornell-box.xml", 21850, 32},
          Case{"cornell-box-glossy.xml", 2730, 48}, Case{"cornell-box-glossy.xml", 21850, 24}}) {
        std::string ir = "ir:max_depth=5,vpl_count=" + std::to_string(c.paths);
        RenderResult full = box(ir, c.res, 1, 0, c.scene);
        double vpls = full.stats.at("vpl_count");
        for (double error : {0.005, 0.02}) {
            RenderResult cut =
                box(ir + ",gather=lightcuts,error=" + std::to_string(error), c.res, 1, 0, c.scene);
            CutError e2 = cut_error(cut.image, full.image, 0.02);
            double size = cut.stats.at("lightcuts_mean_cut_size");
            std::printf("%s, %.0f VPLs, error %.3f: mean cut %.0f; %.2f %% of pixels within 2 %%, "
                        "mean relative error %.4f (%.2f s against %.2f s)\n",
                        c.scene, vpls, error, size, 100 * e2.within, e2.mean, cut.seconds,
                        full.seconds);
            bool tight = error < 0.01;
            EXPECT_LT(e2.mean, tight ? 0.004 : 0.01) << c.scene << " " << vpls;
            EXPECT_GE(e2.within, tight ? 0.995 : 0.99) << c.scene << " " << vpls;
            if (!tight) {
                EXPECT_LT(size, 0.12 * vpls) << c.scene;
            }
            EXPECT_EQ(cut.stats.at("lightcuts_full_gathers"), 0.0) << c.scene; // glossy too
        }
    }
}

// max_cut bounds every cut; points seen through the glass take the full gather (they may take
// only the VPLs of lower bounces, and the tree mixes all of them).
TEST(Lightcuts, CutSizeLimitAndFullGatherBehindGlass) {
    RenderResult capped = box("ir:max_depth=5,vpl_count=1024,gather=lightcuts,max_cut=16", 24, 1);
    EXPECT_LE(capped.stats.at("lightcuts_mean_cut_size"), 16.0);
    EXPECT_GT(capped.stats.at("lightcuts_capped_fraction"), 0.5);
    EXPECT_GT(capped.stats.at("lightcuts_tree_bytes"), 0.0);
    EXPECT_EQ(capped.nonfinite, 0u);

    RenderResult glass =
        box("ir:max_depth=5,vpl_count=1024,gather=lightcuts", 24, 1, 0, "cornell-box-glass.xml");
    EXPECT_GT(glass.stats.at("lightcuts_full_gathers"), 0.0);
    EXPECT_GT(glass.stats.at("lightcuts_vpls_beside_tree"), 0.0); // VPLs on the glossy floor
}

// A cut node stands for its cluster by a representative drawn in proportion to luminance and
// scaled by lum(cluster) / lum(representative), an unbiased estimate of the cluster's sum; the
// clamp applies to that term, and Kollig & Keller's compensation puts back what it removed.
// Paired over seeds (the same VPLs and pixel samples in all three renders, so that the VPL
// set's noise cancels): the compensated cut agrees with the unclamped one, the clamped cut
// alone is darker.
TEST(Lightcuts, ClampedCutsWithCompensationStayUnbiased) {
    const int seeds = 12;
    std::vector<double> comp_minus_ir, clamped_minus_ir;
    double removed = 0;
    for (int s = 0; s < seeds; ++s) {
        std::string tail = ",max_depth=5,vpl_count=1024,gather=lightcuts,seed=" + std::to_string(s);
        std::string clamped = "clamped_ir:clamping=0.3" + tail;
        double ir = mean(box("ir:" + tail.substr(1), 16, 16, s).image);
        RenderResult c = box(clamped, 16, 16, s);
        removed += c.stats.at("clamped_energy_fraction") / seeds;
        clamped_minus_ir.push_back(mean(c.image) - ir);
        comp_minus_ir.push_back(mean(box(clamped + ",bias_compensation=true", 16, 16, s).image) -
                                ir);
    }
    auto z_of = [&](const std::vector<double>& d) {
        double m = 0, v = 0;
        for (double x : d)
            m += x / seeds;
        for (double x : d)
            v += (x - m) * (x - m) / (seeds - 1);
        return m / std::sqrt(v / seeds);
    };
    double z_comp = z_of(comp_minus_ir), z_clamped = z_of(clamped_minus_ir);
    std::printf("lightcuts, clamping 0.3 removes %.1f %% of the VPL energy; against unclamped: "
                "compensated z %.2f, clamped z %.2f\n",
                100 * removed, z_comp, z_clamped);
    EXPECT_LT(std::abs(z_comp), 3.5); // t with 11 degrees of freedom: 0.5 % two-sided
    EXPECT_LT(z_clamped, -3.5);
}

// Point-like real emitters join the VPLs in the tree: a closed diffuse room lit by 48 point
// lights of different colours and one spot, no area light. The cut (with the emitters' light
// taken from the tree, direct=sample or direct=vpl) against the full gather (every emitter
// exact, direct=vpl) over the same VPLs: 99 % of pixels within 2 %, and the emitters' light is
// in the cut (the room is lit from the tree alone with direct=sample: no emitter is sampled).
TEST(Lightcuts, PointLightsJoinTheTree) {
    std::string lights;
    for (int i = 0; i < 48; ++i) {
        float x = -0.8f + 1.6f * float(i % 8) / 7.f, z = -0.8f + 1.6f * float(i / 8) / 5.f;
        float y = 0.5f + 0.4f * float((i * 5) % 7) / 6.f;
        lights += "<emitter type=\"point\"><point name=\"position\" x=\"" + std::to_string(x) +
                  "\" y=\"" + std::to_string(y) + "\" z=\"" + std::to_string(z) +
                  "\"/><rgb name=\"intensity\" value=\"" + std::to_string(0.02f + 0.01f * (i % 3)) +
                  ", " + std::to_string(0.02f + 0.01f * (i % 5)) + ", 0.03\"/></emitter>";
    }
    lights += R"(<emitter type="spot"><transform name="to_world"><lookat origin="0, 0.9, 0"
        target="0, -1, 0" up="0, 0, 1"/></transform><rgb name="intensity" value="1"/>
        <float name="cutoff_angle" value="40"/></emitter>)";
    auto wall = [](const char* transform, const char* rgb) {
        return std::string("<shape type=\"rectangle\"><transform name=\"to_world\">") + transform +
               "</transform><bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"" + rgb +
               "\"/></bsdf></shape>";
    };
    std::string room = wall(R"(<rotate x="1" angle="-90"/><translate y="-1"/>)", "0.7, 0.7, 0.7") +
                       wall(R"(<rotate x="1" angle="90"/><translate y="1"/>)", "0.7, 0.7, 0.7") +
                       wall(R"(<translate z="-1"/>)", "0.7, 0.7, 0.7") +
                       wall(R"(<rotate x="1" angle="180"/><translate z="1"/>)", "0.7, 0.7, 0.7") +
                       wall(R"(<rotate y="1" angle="90"/><translate x="-1"/>)", "0.6, 0.1, 0.1") +
                       wall(R"(<rotate y="1" angle="-90"/><translate x="1"/>)", "0.1, 0.5, 0.1");
    auto render = [&](const std::string& params) {
        std::string xml = R"(<scene version="3.0.0"><integrator type="ir">)" + params +
                          R"(</integrator><sensor type="perspective"><float name="fov" value="80"/>
            <transform name="to_world"><lookat origin="0, 0, 0.95" target="0, 0, 0" up="0, 1, 0"/></transform>
            <film type="hdrfilm"><integer name="width" value="48"/><integer name="height" value="48"/></film>
            <sampler type="independent"><integer name="sample_count" value="1"/></sampler></sensor>)" +
                          room + lights + "</scene>";
        return render_xml(xml);
    };
    const std::string common = R"(<integer name="max_depth" value="5"/>
        <integer name="vpl_count" value="2000"/>)";
    RenderResult full = render(common + R"(<string name="direct" value="vpl"/>)");
    for (const char* direct : {"sample", "vpl"}) {
        RenderResult cut = render(common + R"(<string name="gather" value="lightcuts"/>
            <string name="direct" value=")" +
                                  direct + "\"/>");
        CutError e = cut_error(cut.image, full.image, 0.02);
        std::printf("49 point-like emitters in the tree (direct=%s): mean cut %.0f of %.0f VPLs "
                    "and lights; %.2f %% of pixels within 2 %%, mean relative error %.4f\n",
                    direct, cut.stats.at("lightcuts_mean_cut_size"),
                    cut.stats.at("vpl_count") + cut.stats.at("lightcuts_lights_in_tree"),
                    100 * e.within, e.mean);
        EXPECT_EQ(cut.stats.at("lightcuts_lights_in_tree"), 49.0);
        EXPECT_GE(e.within, 0.99) << direct;
        EXPECT_LT(e.mean, 0.01) << direct;
        EXPECT_GT(mean(cut.image), 0.5 * mean(full.image)); // not lit by the VPLs alone
        EXPECT_EQ(cut.nonfinite, 0u);
    }
}
