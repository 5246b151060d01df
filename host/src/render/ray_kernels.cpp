#include "render/ray_kernels.hpp"

#include "render/sampler.hpp"

#include <gilab/sampling.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

namespace gilab {

namespace {

constexpr uint32_t kRays = 1024; // per kind and measurement: 16 batches
constexpr int kRounds = 5;       // the fastest round of each kernel counts

RTCRay embree_ray(Vec3 o, Vec3 d, float tmax) {
    RTCRay r{};
    r.org_x = o.x, r.org_y = o.y, r.org_z = o.z;
    r.dir_x = d.x, r.dir_y = d.y, r.dir_z = d.z;
    r.tnear = 0.f;
    r.tfar = tmax;
    r.mask = 0xFFFFFFFFu;
    return r;
}

// Seconds for the fastest of kRounds passes over `rays`, traced in batches of kChunk.
template <class Trace> double fastest(Trace&& trace) {
    double best = 1e30;
    for (int round = 0; round < kRounds; ++round) {
        auto t0 = std::chrono::steady_clock::now();
        trace();
        best = std::min(
            best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    return best;
}

// Stream rate / one-by-one rate of closest-hit queries for these rays.
float hit_gain(RTCScene scene, const std::vector<RTCRay>& rays, bool coherent) {
    std::vector<RTCRayHit> rh(rays.size());
    auto reset = [&] {
        for (size_t i = 0; i < rays.size(); ++i) {
            rh[i].ray = rays[i];
            rh[i].hit.geomID = RTC_INVALID_GEOMETRY_ID;
            rh[i].hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        }
    };
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags =
        coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
    double single = 0, stream = 0;
    for (int k = 0; k < 2; ++k) { // interleaved, so that a slow moment falls on both
        single += fastest([&] {
            reset();
            for (RTCRayHit& r : rh)
                rtcIntersect1(scene, &ctx, &r);
        });
        stream += fastest([&] {
            reset();
            for (size_t b = 0; b < rh.size(); b += RayKernels::kChunk)
                rtcIntersect1M(scene, &ctx, &rh[b], RayKernels::kChunk, sizeof(RTCRayHit));
        });
    }
    return stream > 0 ? float(single / stream) : 1.f;
}

float occlusion_gain(RTCScene scene, const std::vector<RTCRay>& rays) {
    std::vector<RTCRay> r(rays.size());
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
    double single = 0, stream = 0;
    for (int k = 0; k < 2; ++k) {
        single += fastest([&] {
            r = rays;
            for (RTCRay& x : r)
                rtcOccluded1(scene, &ctx, &x);
        });
        stream += fastest([&] {
            r = rays;
            for (size_t b = 0; b < r.size(); b += RayKernels::kChunk)
                rtcOccluded1M(scene, &ctx, &r[b], RayKernels::kChunk, sizeof(RTCRay));
        });
    }
    return stream > 0 ? float(single / stream) : 1.f;
}

} // namespace

std::string RayKernels::describe() const {
    auto one = [](const char* what, bool stream, float gain) {
        char buf[96];
        std::snprintf(buf, sizeof buf, "%s %s (streams at %.2fx)", what,
                      stream ? "streamed" : "one by one", double(gain));
        return std::string(buf);
    };
    return "ray batches: " + one("camera rays", stream_coherent, coherent_gain) + ", " +
           one("closest hits", stream_incoherent, incoherent_gain) + ", " +
           one("shadow rays", stream_occlusion, occlusion_gain);
}

RayKernels measure_ray_kernels(RTCScene scene, const Scene& sc) {
    RayKernels k;
    if (sc.shapes.empty()) return k;
    Vec3 lo = sc.bounds_lo, hi = sc.bounds_hi, ext = hi - lo;
    uint64_t state = 0x243f6a8885a308d3ull; // fixed: the same rays on every run
    auto u = [&] {
        state = mix64(state + 0x9e3779b97f4a7c15ull);
        return float(state >> 40) * 0x1p-24f;
    };
    // Camera rays: the samples of consecutive pixels of the middle row, as render_pixels_from_hits
    // batches them (here 16 samples per pixel).
    std::vector<RTCRay> camera, random, shadow;
    for (uint32_t i = 0; i < kRays; ++i) {
        float fx = float(sc.film.width) * 0.25f + float(i / 16) + u();
        float fy = float(sc.film.height) * 0.5f + u();
        Vec3 o, d;
        float t0, t1;
        sc.camera.ray(fx, fy, Vec2(u(), u()), o, d, t0, t1);
        RTCRay r = embree_ray(o, d, t1);
        r.tnear = t0;
        camera.push_back(r);
        Vec3 a = lo + ext * Vec3(u(), u(), u());
        random.push_back(embree_ray(a, square_to_uniform_sphere(Vec2(u(), u())), kInfinity));
        Vec3 b = lo + ext * Vec3(u(), u(), u());
        shadow.push_back(embree_ray(a, b - a, 1.f));
    }
    k.coherent_gain = hit_gain(scene, camera, true);
    k.incoherent_gain = hit_gain(scene, random, false);
    k.occlusion_gain = occlusion_gain(scene, shadow);
    k.stream_coherent = k.coherent_gain > 1.05f;
    k.stream_incoherent = k.incoherent_gain > 1.05f;
    k.stream_occlusion = k.occlusion_gain > 1.05f;
    return k;
}

} // namespace gilab
