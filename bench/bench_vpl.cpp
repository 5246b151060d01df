// gilab_bench_vpl: VPL generation time, gather cost per VPL per megapixel with ray and with
// shadow-map visibility, the gather's shadow-ray rate against raw rtcOccluded1 measured in the
// same run, and shadow maps' speed-up and relMSE against exact visibility.
// Usage: gilab_bench_vpl [--vpls N] [--shadow-map-resolution R]
#include "bench_common.hpp"
#include "compare/metrics.hpp"
#include "load/loader.hpp"
#include "plugin_registry/registry.hpp"
#include "render/accel.hpp"
#include "render/renderer.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>

using namespace gilab;
using namespace gilab::bench;

int main(int argc, char** argv) {
    int target = 1024, smres = 64;
    for (int i = 1; i + 1 < argc; ++i) {
        if (!std::strcmp(argv[i], "--vpls")) target = std::atoi(argv[i + 1]);
        if (!std::strcmp(argv[i], "--shadow-map-resolution")) smres = std::atoi(argv[i + 1]);
    }
    PluginRegistry plugins;
    plugins.load_all({GILAB_PLUGIN_DIR});
    // Light paths leave a VPL at every bounce: the number of paths that gives about `target`
    // VPLs, from the VPLs per path of a probe.
    auto ir_with = [](int paths) { return "ir:max_depth=5,vpl_count=" + std::to_string(paths); };
    double per_path = render(box(1, ir_with(target)), plugins, {}).stats.at("vpl_count") / target;
    int paths = std::max(1, int(std::lround(target / per_path)));
    std::string ir = ir_with(paths);
    std::string sm = ir + ",visibility=shadowmap,shadow_map_resolution=" + std::to_string(smres);

    Scene probe = box(256, ir);
    double raw_occ;
    {
        Accel accel(probe);
        raw_occ =
            raw_occluded_rate(static_cast<RTCScene>(accel.raw_scene()), make_rays(probe, 2000000));
    }
    std::printf("raw Embree rtcOccluded1 on the Cornell box: %.2f Mrays/s\n", raw_occ * 1e-6);

    // A 1x1 film: the render is the preprocess (VPL tracing, shadow maps) plus one pixel.
    RenderResult gen = render(box(1, ir), plugins, {});
    RenderResult gen_sm = render(box(1, sm), plugins, {});
    double vpls = gen.stats.at("vpl_count");
    std::printf("%d light paths -> %.0f VPLs: generation %.3f s; with %d^2 shadow maps %.3f s\n",
                paths, vpls, gen.seconds, smres, gen_sm.seconds);

    RenderResult ray = render(box(256, ir), plugins, {});
    RenderResult map = render(box(256, sm), plugins, {});
    double mp = 256.0 * 256.0 * 1e-6;
    double t_ray = ray.seconds - gen.seconds, t_map = map.seconds - gen_sm.seconds;
    std::printf("gather, 256x256, 1 spp:\n");
    std::printf("  ray visibility:        %.3f s  %.2f ms per VPL per megapixel  %.2f Mrays/s "
                "(%.3f of raw occluded)\n",
                t_ray, t_ray / (vpls * mp) * 1e3, ray.rays / ray.seconds * 1e-6,
                ray.rays / ray.seconds / raw_occ);
    std::printf("  shadow-map visibility: %.3f s  %.2f ms per VPL per megapixel\n", t_map,
                t_map / (vpls * mp) * 1e3);
    std::printf("  shadow maps vs rays: %.2fx faster in the gather, %.2fx including map creation\n",
                t_ray / t_map, ray.seconds / map.seconds);
    std::printf("  relMSE of shadow-map against ray visibility: %.4g\n",
                compare_images(map.image, ray.image).rel_mse);
    // RSM frame: 512x512, 1 spp, 256 VPLs subsampled from the light's 32^2-per-face RSM; the
    // indirect light without visibility (classic), with shadow rays, with shadow maps.
    std::string rsm = "rsm:gather=subsample,vpl_count=256,resolution=32";
    RenderResult classic = render(box(512, rsm), plugins, {});
    RenderResult rsm_ray = render(box(512, rsm + ",indirect_visibility=true"), plugins, {});
    RenderResult rsm_map =
        render(box(512, rsm + ",indirect_visibility=true,visibility=shadowmap"), plugins, {});
    std::printf("rsm, 512x512, 256 VPLs: %.3f s per frame without indirect visibility, %.3f s "
                "with shadow rays, %.3f s with 64^2 shadow maps (relMSE %.3g against rays)\n",
                classic.seconds, rsm_ray.seconds, rsm_map.seconds,
                compare_images(rsm_map.image, rsm_ray.image).rel_mse);
    return 0;
}
