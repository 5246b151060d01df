// gilab_bench: ray-query throughput through the host interface against raw Embree
// (rtcIntersect1 / rtcOccluded1) on the same rays in the same run, and the path integrator's
// ray rate against that raw rate. Usage: gilab_bench [--rays N] [--threads N]
#include "bench_common.hpp"
#include "load/loader.hpp"
#include "plugin_registry/registry.hpp"
#include "render/accel.hpp"
#include "render/context.hpp"
#include "render/renderer.hpp"

#include <embree3/rtcore.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <optional>
#include <random>

using namespace gilab;
using namespace gilab::bench;

namespace {

// A 1M-triangle height field of bumps inside the Cornell box's room.
std::string big_mesh_scene(int n) {
    std::string ply = "/tmp/gilab_bench_mesh.ply";
    FILE* f = std::fopen(ply.c_str(), "wb");
    int nv = (n + 1) * (n + 1);
    std::fprintf(
        f,
        "ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty float x\nproperty float "
        "y\n"
        "property float z\nelement face %d\nproperty list uchar int vertex_indices\nend_header\n",
        nv, 2 * n * n);
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            float x = -1 + 2.f * i / n, z = -1 + 2.f * j / n;
            float v[3] = {x, 0.5f + 0.2f * std::sin(17 * x) * std::cos(13 * z), z};
            std::fwrite(v, 4, 3, f);
        }
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            int a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
            unsigned char three = 3;
            int t1[3] = {a, c, b}, t2[3] = {b, c, d};
            std::fwrite(&three, 1, 1, f);
            std::fwrite(t1, 4, 3, f);
            std::fwrite(&three, 1, 1, f);
            std::fwrite(t2, 4, 3, f);
        }
    std::fclose(f);
    return R"(<scene version="3.0.0"><sensor type="perspective"/>
      <shape type="ply"><string name="filename" value=")" +
           ply + R"("/></shape>
      <shape type="cube"><transform name="to_world"><scale value="1"/><translate y="1"/></transform>
        <boolean name="flip_normals" value="true"/></shape></scene>)";
}

struct QueryRates {
    double raw_hit, raw_hit_record, host_hit, host_hit_n, raw_occ, host_occ, host_occ_n;
};

QueryRates measure(const Scene& s, size_t n) {
    Accel accel(s);
    Film film(s.film);
    Sampler sampler(s.sampler);
    RenderContext ctx(s, accel, film, sampler, 1, nullptr);
    const gl_host_api& api = ctx.api;
    RaySet rs = make_rays(s, n);
    auto scene = static_cast<RTCScene>(accel.raw_scene());
    volatile int sink = 0;
    QueryRates q{};
    q.raw_hit = raw_intersect_rate(scene, rs);
    // The same surface record the host returns, built right after rtcIntersect1 without the
    // C interface: separates the cost of the record from the cost of the boundary.
    q.raw_hit_record = rate(n, 3, [&](size_t b, size_t e) {
        int hits = 0;
        RTCIntersectContext c;
        rtcInitIntersectContext(&c);
        gl_hit h;
        for (size_t i = b; i < e; ++i) {
            RTCRayHit rh = to_rtc(rs.rays[i]);
            rtcIntersect1(scene, &c, &rh);
            if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
                accel.fill_hit(rh.hit.geomID, rh.hit.primID, rh.hit.u, rh.hit.v, rs.rays[i],
                               rh.ray.tfar, {rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z}, h);
                ++hits;
            }
        }
        sink = sink + hits;
    });
    q.host_hit = rate(n, 3, [&](size_t b, size_t e) {
        int hits = 0;
        gl_hit h;
        for (size_t i = b; i < e; ++i)
            hits += api.intersect(api.ctx, &rs.rays[i], &h);
        sink = sink + hits;
    });
    q.host_hit_n = rate(n, 3, [&](size_t b, size_t e) {
        std::vector<gl_hit> h(e - b);
        std::vector<int32_t> hit(e - b);
        api.intersect_n(api.ctx, &rs.rays[b], h.data(), hit.data(), uint32_t(e - b));
        sink = sink + hit[0];
    });
    q.raw_occ = raw_occluded_rate(scene, rs);
    q.host_occ = rate(n, 3, [&](size_t b, size_t e) {
        int occ = 0;
        for (size_t i = b; i < e; ++i)
            occ += api.occluded(api.ctx, &rs.from[i], &rs.to[i]);
        sink = sink + occ;
    });
    q.host_occ_n = rate(n, 3, [&](size_t b, size_t e) {
        std::vector<int32_t> occ(e - b);
        api.occluded_n(api.ctx, &rs.from[b], &rs.to[b], occ.data(), uint32_t(e - b));
        sink = sink + occ[0];
    });
    return q;
}

void print(const char* name, const QueryRates& q) {
    std::printf("\n%s (Mrays/s)\n", name);
    std::printf("  %-34s %8.2f\n", "raw Embree rtcIntersect1", q.raw_hit * 1e-6);
    std::printf("  %-34s %8.2f   ratio %.3f\n", "raw Embree + gilab surface record",
                q.raw_hit_record * 1e-6, q.raw_hit_record / q.raw_hit);
    std::printf("  %-34s %8.2f   ratio %.3f (%.3f to raw + record)\n", "host intersect",
                q.host_hit * 1e-6, q.host_hit / q.raw_hit, q.host_hit / q.raw_hit_record);
    std::printf("  %-34s %8.2f   ratio %.3f\n", "host intersect_n (batched)", q.host_hit_n * 1e-6,
                q.host_hit_n / q.raw_hit);
    std::printf("  %-34s %8.2f\n", "raw Embree rtcOccluded1", q.raw_occ * 1e-6);
    std::printf("  %-34s %8.2f   ratio %.3f\n", "host occluded", q.host_occ * 1e-6,
                q.host_occ / q.raw_occ);
    std::printf("  %-34s %8.2f   ratio %.3f\n", "host occluded_n (batched)", q.host_occ_n * 1e-6,
                q.host_occ_n / q.raw_occ);
}

} // namespace

int main(int argc, char** argv) {
    size_t n = 2000000;
    int threads = 0;
    for (int i = 1; i + 1 < argc; ++i) {
        if (!std::strcmp(argv[i], "--rays")) n = std::stoul(argv[i + 1]);
        if (!std::strcmp(argv[i], "--threads")) threads = std::atoi(argv[i + 1]);
    }
    std::optional<tbb::global_control> gc;
    if (threads > 0) gc.emplace(tbb::global_control::max_allowed_parallelism, size_t(threads));
    std::printf("gilab_bench: %zu incoherent rays per measurement, best of 3, %s threads\n", n,
                threads > 0 ? std::to_string(threads).c_str() : "all");

    LoadOptions lo;
    lo.defines = {{"res", "256"}, {"spp", "32"}, {"max_depth", "5"}};
    Scene box = load_scene(std::string(GILAB_SOURCE_DIR) + "/scenes/cornell-box.xml", lo);
    QueryRates qb = measure(box, n);
    print("Cornell box (scenes/cornell-box.xml, 36 triangles)", qb);

    Scene big = load_scene_string(big_mesh_scene(707), "/tmp/gilab_bench_scene.xml", {});
    size_t tris = 0;
    for (const Shape& s : big.shapes)
        tris += s.mesh.tris.size();
    QueryRates qm = measure(big, n);
    char title[96];
    std::snprintf(title, sizeof title, "Height field (%zu triangles)", tris);
    print(title, qm);

    PluginRegistry plugins;
    plugins.load_all({GILAB_PLUGIN_DIR});
    RenderOptions ro;
    ro.threads = threads;
    // Best of 3 renders, each next to a new measurement of the raw rate, so that the machine's
    // drift over the run (a few percent here) does not land on one side of the ratio only.
    Accel accel(box);
    RaySet rs = make_rays(box, n);
    double raw_hit = qb.raw_hit, raw_occ = qb.raw_occ;
    RenderResult r;
    for (int rep = 0; rep < 3; ++rep) {
        raw_hit =
            std::max(raw_hit, raw_intersect_rate(static_cast<RTCScene>(accel.raw_scene()), rs));
        raw_occ =
            std::max(raw_occ, raw_occluded_rate(static_cast<RTCScene>(accel.raw_scene()), rs));
        RenderResult again = render(box, plugins, ro);
        if (rep == 0 || again.seconds < r.seconds) r = std::move(again);
    }
    double path_rate = r.rays / r.seconds;
    std::printf("\npath integrator on the Cornell box, 256x256, 32 spp, max_depth 5, best of 3\n");
    std::printf("  %-34s %8.2f   %.2f s, %.1f Mrays\n", "rays per second (Mrays/s)",
                path_rate * 1e-6, r.seconds, r.rays * 1e-6);
    std::printf("  %-34s %8.2f   best of the run\n", "raw Embree rtcIntersect1", raw_hit * 1e-6);
    std::printf("  %-34s %8.3f\n", "ratio to raw rtcIntersect1", path_rate / raw_hit);
    double mixed = 2.0 / (1.0 / raw_hit + 1.0 / raw_occ);
    std::printf("  %-34s %8.3f\n", "ratio to raw 50/50 hit+occluded", path_rate / mixed);
    return 0;
}
