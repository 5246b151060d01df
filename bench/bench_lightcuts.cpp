// gilab_bench_lightcuts: ir's two gathers over 1k to 100k VPLs on the bundled box (64x64,
// 1 spp): render time, mean cut size, the tree's memory, and the cut's error against the full
// gather where that is rendered (up to --full-max VPLs). The figure the issue asks for:
// lightcuts over ~100k VPLs against the full gather over ~1k.
// Usage: gilab_bench_lightcuts [--res R] [--full-max N]
#include "bench_common.hpp"
#include "load/loader.hpp"
#include "plugin_registry/registry.hpp"
#include "render/renderer.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>

using namespace gilab;
using namespace gilab::bench;

int main(int argc, char** argv) {
    int res = 64, full_max = 33000;
    for (int i = 1; i + 1 < argc; ++i) {
        if (!std::strcmp(argv[i], "--res")) res = std::atoi(argv[i + 1]);
        if (!std::strcmp(argv[i], "--full-max")) full_max = std::atoi(argv[i + 1]);
    }
    PluginRegistry plugins;
    plugins.load_all({GILAB_PLUGIN_DIR});
    auto ir = [](int paths) { return "ir:max_depth=5,vpl_count=" + std::to_string(paths); };
    // VPLs per light path on this box, from a probe
    double per_path = render(box(1, ir(4096)), plugins, {}).stats.at("vpl_count") / 4096;
    std::printf("box %dx%d, 1 spp, max_depth 5, 2 threads\n", res, res);
    std::printf("%8s %10s %10s %9s %10s %12s %10s\n", "VPLs", "full (s)", "cuts (s)", "mean cut",
                "tree (MB)", "within 2 %", "mean rel");
    double full_1k = 0, cuts_100k = 0;
    for (int target : {1000, 4000, 16000, 32000, 100000}) {
        int paths = std::max(1, int(std::lround(target / per_path)));
        RenderResult cut = render(box(res, ir(paths) + ",gather=lightcuts"), plugins, {});
        double vpls = cut.stats.at("vpl_count");
        std::printf("%8.0f", vpls);
        if (vpls <= full_max) {
            RenderResult full = render(box(res, ir(paths)), plugins, {});
            size_t n = size_t(res) * res, within = 0;
            double rel = 0;
            for (size_t i = 0; i < n; ++i) {
                const float *c = &cut.image.data[3 * i], *f = &full.image.data[3 * i];
                double lc = 0.212671 * c[0] + 0.715160 * c[1] + 0.072169 * c[2];
                double lf = 0.212671 * f[0] + 0.715160 * f[1] + 0.072169 * f[2];
                double r = std::abs(lc - lf) / std::max(lf, 1e-6);
                within += r <= 0.02;
                rel += r / double(n);
            }
            std::printf(" %10.3f %10.3f %9.1f %10.2f %11.2f%% %10.4f\n", full.seconds, cut.seconds,
                        cut.stats.at("lightcuts_mean_cut_size"),
                        cut.stats.at("lightcuts_tree_bytes") / 1048576.0, 100.0 * within / n, rel);
            if (target == 1000) full_1k = full.seconds;
        } else {
            std::printf(" %10s %10.3f %9.1f %10.2f %12s %10s\n", "-", cut.seconds,
                        cut.stats.at("lightcuts_mean_cut_size"),
                        cut.stats.at("lightcuts_tree_bytes") / 1048576.0, "-", "-");
        }
        if (target == 100000) cuts_100k = cut.seconds;
    }
    if (full_1k > 0)
        std::printf("lightcuts over ~100k VPLs / full gather over ~1k: %.2fx the time\n",
                    cuts_100k / full_1k);
    return 0;
}
