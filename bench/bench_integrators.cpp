// gilab_bench_integrators: path and bdpt on the Cornell box. Equal spp: time per sample and
// rays per second against the raw Embree rate measured in the same run. Equal time: relMSE
// against a long bdpt reference. Usage: gilab_bench_integrators [--reference-seconds S]
#include "bench_common.hpp"
#include "compare/metrics.hpp"
#include "load/loader.hpp"
#include "plugin_registry/registry.hpp"
#include "render/accel.hpp"
#include "render/renderer.hpp"

#include <cstdio>
#include <cstring>

using namespace gilab;
using namespace gilab::bench;

namespace {

Scene box(const std::string& integrator, int res, int spp) {
    LoadOptions lo;
    lo.defines = {{"res", std::to_string(res)},
                  {"spp", std::to_string(spp)},
                  {"max_depth", "5"},
                  {"integrator", integrator}};
    return load_scene(std::string(GILAB_SOURCE_DIR) + "/scenes/cornell-box.xml", lo);
}

double rel_mse(const Image& a, const Image& ref) { return compare_images(a, ref).rel_mse; }

} // namespace

int main(int argc, char** argv) {
    double ref_seconds = 60;
    for (int i = 1; i + 1 < argc; ++i)
        if (!std::strcmp(argv[i], "--reference-seconds")) ref_seconds = std::atof(argv[i + 1]);
    PluginRegistry plugins;
    plugins.load_all({GILAB_PLUGIN_DIR});

    // Best of three, the two integrators alternating and the raw rate measured between them,
    // so that a slow moment of the machine does not land on one side of a ratio only.
    Scene probe = box("path", 256, 1);
    const char* names[] = {"path", "bdpt"};
    RenderResult best[2];
    double raw = 0;
    {
        Accel accel(probe);
        RaySet rs = make_rays(probe, 2000000);
        for (int rep = 0; rep < 3; ++rep) {
            raw = std::max(raw, raw_intersect_rate(static_cast<RTCScene>(accel.raw_scene()), rs));
            for (int k = 0; k < 2; ++k) {
                RenderResult r = render(box(names[k], 256, 16), plugins, {});
                if (rep == 0 || r.seconds < best[k].seconds) best[k] = std::move(r);
            }
        }
    }
    std::printf("raw Embree rtcIntersect1 on the Cornell box: %.2f Mrays/s (best of the run)\n\n",
                raw * 1e-6);
    std::printf("equal spp: 256x256, 16 spp, max_depth 5, best of 3\n");
    std::printf("  %-6s %9s %12s %14s %10s\n", "", "seconds", "Msamples/s", "Mrays/s", "vs raw");
    double samples = 256.0 * 256 * 16;
    for (int k = 0; k < 2; ++k)
        std::printf("  %-6s %9.2f %12.3f %14.2f %10.3f\n", names[k], best[k].seconds,
                    samples / best[k].seconds * 1e-6, best[k].rays / best[k].seconds * 1e-6,
                    best[k].rays / best[k].seconds / raw);
    std::printf("  bdpt time per sample / path's: %.2f\n", best[1].seconds / best[0].seconds);

    std::printf("\nequal time: 128x128, relMSE against bdpt for %.0f s (eps 1e-2)\n", ref_seconds);
    Scene ref_scene = box("bdpt", 128, 1);
    RenderOptions ro;
    ro.time_budget = ref_seconds;
    RenderResult ref = render(ref_scene, plugins, ro);
    std::printf("  reference: %u spp\n", ref.spp_done);
    std::printf("  %-8s", "seconds");
    for (const char* name : {"path", "bdpt"})
        std::printf(" %12s", name);
    std::printf("\n");
    for (double t : {0.5, 1.0, 2.0, 4.0, 8.0}) {
        std::printf("  %-8.1f", t);
        for (const char* name : {"path", "bdpt"}) {
            Scene s = box(name, 128, 1);
            s.sampler.seed = 7;
            RenderOptions o;
            o.time_budget = t;
            RenderResult r = render(s, plugins, o);
            std::printf(" %12.3g", rel_mse(r.image, ref.image));
        }
        std::printf("\n");
    }
    return 0;
}
