// `vpl` as Mitsuba 0.6's vpl: its sample count as VPLs, direct light from VPLs on the emitters,
// each VPL clamped at its own distance, the camera jittered over the VPLs; and the smooth
// direct light (`direct=vpl`) that ir and clamped_ir can take too.
#include "box_testing.hpp"
#include "io/image_io.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

using namespace gilab;
using namespace gilab::test;

namespace {

// Grain: the median over pixels of |value - mean of its four neighbours| / value, which a
// smooth gradient leaves near zero and the median keeps away from edges.
double grain(const Image& img) {
    std::vector<double> d;
    for (int y = 1; y + 1 < img.height; ++y)
        for (int x = 1; x + 1 < img.width; ++x) {
            double c = img.at(x, y)[1];
            double n = 0.25 * (img.at(x - 1, y)[1] + img.at(x + 1, y)[1] + img.at(x, y - 1)[1] +
                               img.at(x, y + 1)[1]);
            if (c > 1e-4) d.push_back(std::abs(c - n) / c);
        }
    std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
    return d[d.size() / 2];
}

struct Spread {
    double mean = 0, var_of_mean = 0;
};
Spread spread(const std::vector<double>& v) {
    Spread s;
    for (double x : v)
        s.mean += x / double(v.size());
    for (double x : v)
        s.var_of_mean += (x - s.mean) * (x - s.mean) / double(v.size() - 1) / double(v.size());
    return s;
}

} // namespace

// direct=vpl moves the area light's direct light into VPLs on it: the same expectation as one
// emitter sample per point (paired over seeds: the indirect VPLs are the same ones), without the
// sample's grain in a one-sample image.
TEST(DirectVpl, AgreesWithSampledDirectLightWithoutItsGrain) {
    std::vector<double> diff;
    for (int s = 0; s < 8; ++s) {
        std::string ir = "ir:max_depth=5,vpl_count=256,seed=" + std::to_string(s);
        double sampled = mean(box(ir, 16, 16, s).image);
        diff.push_back(mean(box(ir + ",direct=vpl", 16, 16, s).image) - sampled);
    }
    Spread d = spread(diff);
    double z = d.mean / std::sqrt(d.var_of_mean);
    std::printf("direct=vpl minus direct=sample, over 8 seeds: %.5f (z %.2f)\n", d.mean, z);
    EXPECT_LT(std::abs(z), 3.5); // t with 7 degrees of freedom: 1 % two-sided

    // one gather per pixel, at its centre (vpl with one camera sample), 1024 VPLs
    auto once = [](const char* direct) {
        LoadOptions lo;
        lo.defines = {{"res", "64"}, {"spp", "1024"}};
        lo.integrator = std::string("vpl:max_depth=5,pixel_samples=1,direct=") + direct;
        return render_file(scene_file("cornell-box.xml"), lo);
    };
    double g_sampled = grain(once("sample").image), g_smooth = grain(once("vpl").image);
    std::printf("grain of one gather per pixel: direct=sample %.4f, direct=vpl %.4f\n", g_sampled,
                g_smooth);
    EXPECT_LT(g_smooth, 0.25 * g_sampled);
}

// Mitsuba 0.6 counts VPLs, not light paths: it traces paths until there are as many VPLs as
// its sample count (the last path whole).
TEST(Vpl, SampleCountIsTheNumberOfVpls) {
    for (int n : {64, 1000}) {
        LoadOptions lo;
        lo.defines = {{"res", "8"}, {"spp", std::to_string(n)}};
        lo.integrator = "vpl:max_depth=5";
        RenderResult r = render_file(scene_file("cornell-box.xml"), lo);
        double vpls = r.stats.at("vpl_count"), paths = r.stats.at("light_paths");
        std::printf("vpl, sample count %d: %.0f VPLs from %.0f light paths\n", n, vpls, paths);
        EXPECT_GE(vpls, n);
        EXPECT_LE(vpls, n + 3); // an emitter VPL and at most three bounces from the last path
        EXPECT_LT(paths, n);
    }
}

// Without clamping, `vpl` (its default: scrambled Halton light paths, no pruning; pruned as
// Mitsuba prunes; independent paths) and `ir` with direct=vpl (independent or scrambled Halton
// paths) are all unbiased estimates of the same max_depth-5 transport: their means over
// independent renders agree.
TEST(Vpl, AgreesWithIrInEnergyWithoutClamping) {
    const int seeds = 10;
    const std::pair<const char*, const char*> variants[] = {
        {"vpl", "vpl:max_depth=5,clamping=0"},
        {"vpl, pruned", "vpl:max_depth=5,clamping=0,prune=true"},
        {"vpl, independent paths", "vpl:max_depth=5,clamping=0,quasi_random=false"}};
    std::vector<double> ir, ir_quasi, v[3];
    for (int s = 0; s < seeds; ++s) {
        std::string ir_config = "ir:max_depth=5,vpl_count=400,direct=vpl,seed=" + std::to_string(s);
        ir.push_back(mean(box(ir_config, 16, 16, s).image));
        ir_quasi.push_back(mean(box(ir_config + ",quasi_random=true", 16, 16, s).image));
        LoadOptions lo;
        lo.defines = {{"res", "16"}, {"spp", "1024"}};
        lo.seed = uint64_t(s);
        for (int k = 0; k < 3; ++k) {
            lo.integrator = variants[k].second;
            v[k].push_back(mean(render_file(scene_file("cornell-box.xml"), lo).image));
        }
    }
    Spread a = spread(ir);
    auto agree = [&](const char* name, const std::vector<double>& other) {
        Spread b = spread(other);
        double z = (b.mean - a.mean) / std::sqrt(a.var_of_mean + b.var_of_mean);
        std::printf("%s, unclamped: mean %.5f against ir %.5f (z %.2f)\n", name, b.mean, a.mean, z);
        EXPECT_LT(std::abs(z), 3.6) << name; // Welch's t, ~18 d.o.f.: 0.2 %
    };
    for (int k = 0; k < 3; ++k)
        agree(variants[k].first, v[k]);
    agree("ir, scrambled Halton paths", ir_quasi);
}

// peer-cbox at Mitsuba 0.6's parameters (1024 VPLs, clamping 0.1): the clamp removes what
// Mitsuba's removes (5.1 % of the light outside the emitter's pixels, measured from its own
// clamped and unclamped renders), and the error against the path reference is Mitsuba's
// (relMSE 3.4e-3, measured; here 3.1e-3 at seed 0, 2.7-4.2e-3 over eight seeds, mean 3.3e-3).
TEST(Vpl, PeerCboxAtMitsubasParametersHasMitsubasError) {
    std::string dir = shared_dir() + "/scenes/peer-cbox/";
    if (!std::filesystem::exists(dir + "cbox.xml")) GTEST_SKIP() << "../shared/scenes is absent";
    LoadOptions lo;
    lo.defines = {{"integrator", "vpl"}, {"spp", "1024"}};
    RenderResult r = render_file(dir + "cbox.xml", lo);
    Image ref = read_image(dir + "refs/path_maxdepth5_16384spp.exr");
    double e = compare_images(r.image, ref).rel_mse;
    double removed = r.stats.at("clamped_energy_fraction");
    std::printf("peer-cbox, vpl at Mitsuba's parameters: %.0f VPLs, relMSE %.4g, clamped %.1f %% "
                "(%.2f s)\n",
                r.stats.at("vpl_count"), e, 100 * removed, r.seconds);
    EXPECT_LT(e, 4.5e-3);
    EXPECT_GT(removed, 0.035);
    EXPECT_LT(removed, 0.065);
}

// A light that faces away from everything leaves no VPL: `vpl` stops looking after 10,000 light
// paths (in batches of 256) instead of tracing forever.
TEST(Vpl, SceneThatLeavesNoVplsEndsTheSearch) {
    std::string xml = R"(<scene version="3.0.0">
      <integrator type="vpl"><string name="direct" value="sample"/></integrator>
      <sensor type="perspective"><float name="fov" value="40"/>
        <transform name="to_world"><lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
      </sensor>
      <shape type="rectangle"><bsdf type="diffuse"/></shape>
      <shape type="rectangle">
        <transform name="to_world"><scale value="0.2"/><rotate x="1" angle="180"/>
          <translate z="-1"/></transform>
        <emitter type="area"><rgb name="radiance" value="10"/></emitter></shape></scene>)";
    RenderResult r = render_xml(xml);
    EXPECT_EQ(r.stats.at("vpl_count"), 0.0);
    EXPECT_GE(r.stats.at("light_paths"), 10000.0);
    EXPECT_LT(r.stats.at("light_paths"), 10256.0);
    EXPECT_EQ(r.nonfinite, 0u);
}

// With direct=vpl the clamp bounds the emitter VPLs' light too; bias compensation puts it back
// as the residual of the emission it finds. A light 0.15 above a floor whose clamping distance
// is 0.85, at max_depth 2 (direct light alone, all of it from emitter VPLs), paired over seeds
// against unclamped ir with the same VPLs: the compensated mean agrees, the clamped one does not.
TEST(DirectVpl, CompensationRecoversTheEmitterVplsClampedLight) {
    const std::string xml = R"(<scene version="3.0.0">
      <sensor type="perspective"><float name="fov" value="50"/>
        <transform name="to_world"><lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="16"/></sampler>
        <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="16"/></film>
      </sensor>
      <shape type="rectangle"><transform name="to_world"><scale value="2"/></transform>
        <bsdf type="diffuse"/></shape>
      <shape type="rectangle">
        <transform name="to_world"><scale value="0.3"/><rotate x="1" angle="180"/>
          <translate z="0.15"/></transform>
        <emitter type="area"><rgb name="radiance" value="10"/></emitter></shape></scene>)";
    const int seeds = 12;
    std::vector<double> comp, clamped;
    for (int s = 0; s < seeds; ++s) {
        LoadOptions lo;
        lo.seed = uint64_t(s);
        std::string tail = ",max_depth=2,vpl_count=256,direct=vpl,seed=" + std::to_string(s);
        lo.integrator = "ir:" + tail.substr(1);
        double ir = mean(render_xml(xml, lo).image);
        lo.integrator = "clamped_ir:clamping=0.3" + tail;
        clamped.push_back(mean(render_xml(xml, lo).image) - ir);
        lo.integrator = "clamped_ir:clamping=0.3,bias_compensation=true" + tail;
        comp.push_back(mean(render_xml(xml, lo).image) - ir);
    }
    Spread a = spread(comp), b = spread(clamped);
    double z_comp = a.mean / std::sqrt(a.var_of_mean),
           z_clamped = b.mean / std::sqrt(b.var_of_mean);
    std::printf(
        "emitter VPLs, clamping 0.3 against unclamped: compensated z %.2f, clamped z %.2f\n",
        z_comp, z_clamped);
    EXPECT_LT(std::abs(z_comp), 3.5); // t with 11 degrees of freedom: 0.5 % two-sided
    EXPECT_LT(z_clamped, -3.5);
}
