#include "render/ray_kernels.hpp"

#include "render/sampler.hpp"

#include <gilab/sampling.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

namespace gilab {

namespace {

constexpr uint32_t kRays = 1024; // per timed pass: 16 batches
// Per kernel, alternating with the other; the fastest counts. Every timed pass traces rays of
// its own (slice i of each kind, probe_ray): the same rays again would teach the branch
// predictor their traversal, which favours single rays (camera rays on the box: streams at
// 1.6x single rays when 1,024 rays were traced over and over, 2.3x on fresh ones).
constexpr int kPasses = 10;

RTCRay embree_ray(Vec3 o, Vec3 d, float tmax) {
    RTCRay r{};
    r.org_x = o.x, r.org_y = o.y, r.org_z = o.z;
    r.dir_x = d.x, r.dir_y = d.y, r.dir_z = d.z;
    r.tnear = 0.f;
    r.tfar = tmax;
    r.mask = 0xFFFFFFFFu;
    return r;
}

template <class Trace> double seconds(Trace&& trace) {
    auto t0 = std::chrono::steady_clock::now();
    trace();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Stream rate / one-by-one rate: kPasses of each kernel, alternating, each on the slice of
// fresh rays load(i) puts in place; the fastest pass of each counts.
template <class Load, class Single, class Stream>
float gain(Load&& load, Single&& single, Stream&& stream) {
    double t_single = 1e30, t_stream = 1e30;
    for (int p = 0; p < kPasses; ++p) {
        load(2 * size_t(p));
        t_single = std::min(t_single, seconds(single));
        load(2 * size_t(p) + 1);
        t_stream = std::min(t_stream, seconds(stream));
    }
    return float(t_single / t_stream);
}

// Rays like the integrators': camera rays, 16 samples per pixel of consecutive pixels from the
// middle row on (as render_pixels_from_hits batches them), random rays inside the scene's
// bounds, and shadow rays between random points in them. Ray i of a kind is a hash of (kind,
// i): the same rays on every run, made where they are traced. (Held in arrays, the 61,440
// rays cost 13 ms of page faults on a virtual machine, every time they were made.)
enum class Probe { Camera, Random, Shadow };

RTCRay probe_ray(const Scene& sc, Probe kind, size_t i) {
    uint64_t key = mix64(0x243f6a8885a308d3ull ^ (uint64_t(kind) << 56) ^ uint64_t(i));
    auto u = [&] {
        key = mix64(key + 0x9e3779b97f4a7c15ull);
        return float(key >> 40) * 0x1p-24f;
    };
    Vec3 lo = sc.bounds_lo, ext = sc.bounds_hi - sc.bounds_lo;
    if (kind == Probe::Camera) {
        const uint32_t w = uint32_t(std::max(1, sc.film.width)),
                       h = uint32_t(std::max(1, sc.film.height));
        uint32_t pixel = uint32_t(i / 16) + (h / 2) * w;
        float fx = float(pixel % w) + u(), fy = float((pixel / w) % h) + u();
        Vec3 o, d;
        float t0, t1;
        sc.camera.ray(fx, fy, Vec2(u(), u()), o, d, t0, t1);
        RTCRay r = embree_ray(o, d, t1);
        r.tnear = t0;
        return r;
    }
    Vec3 a = lo + ext * Vec3(u(), u(), u());
    if (kind == Probe::Random)
        return embree_ray(a, square_to_uniform_sphere(Vec2(u(), u())), kInfinity);
    Vec3 b = lo + ext * Vec3(u(), u(), u());
    return embree_ray(a, b - a, 1.f);
}

// Closest-hit queries on camera or random probe rays.
float hit_gain(RTCScene scene, const Scene& sc, Probe kind) {
    std::vector<RTCRayHit> rh(kRays);
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = kind == Probe::Camera ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT
                                      : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
    return gain(
        [&](size_t slice) {
            for (size_t i = 0; i < kRays; ++i) {
                rh[i].ray = probe_ray(sc, kind, slice * kRays + i);
                rh[i].hit.geomID = RTC_INVALID_GEOMETRY_ID;
                rh[i].hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
            }
        },
        [&] {
            for (RTCRayHit& r : rh)
                rtcIntersect1(scene, &ctx, &r);
        },
        [&] {
            for (size_t b = 0; b < rh.size(); b += RayKernels::kChunk)
                rtcIntersect1M(scene, &ctx, &rh[b], RayKernels::kChunk, sizeof(RTCRayHit));
        });
}

float occlusion_gain(RTCScene scene, const Scene& sc) {
    std::vector<RTCRay> r(kRays);
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
    return gain(
        [&](size_t slice) {
            for (size_t i = 0; i < kRays; ++i)
                r[i] = probe_ray(sc, Probe::Shadow, slice * kRays + i);
        },
        [&] {
            for (RTCRay& x : r)
                rtcOccluded1(scene, &ctx, &x);
        },
        [&] {
            for (size_t b = 0; b < r.size(); b += RayKernels::kChunk)
                rtcOccluded1M(scene, &ctx, &r[b], RayKernels::kChunk, sizeof(RTCRay));
        });
}

} // namespace

std::string RayKernels::describe() const {
    auto one = [](const char* what, bool stream, float gain) {
        char buf[96];
        std::snprintf(buf, sizeof buf, "%s %s (streams at %.2fx)", what,
                      stream ? "streamed" : "one by one", double(gain));
        return std::string(buf);
    };
    char tree[96];
    if (bvh.measured)
        std::snprintf(tree, sizeof tree, "; BVH %s (Morton at %.2fx SAH)",
                      bvh.morton ? "Morton" : "SAH", double(bvh.gain));
    else
        std::snprintf(tree, sizeof tree, "; BVH %s", bvh.morton ? "Morton" : "SAH");
    return "ray batches: " + one("camera rays", stream_coherent, coherent_gain) + ", " +
           one("closest hits", stream_incoherent, incoherent_gain) + ", " +
           one("shadow rays", stream_occlusion, occlusion_gain) + tree;
}

RayKernels measure_ray_kernels(RTCScene scene, const Scene& sc) {
    RayKernels k;
    if (sc.shapes.empty()) return k;
    k.coherent_gain = hit_gain(scene, sc, Probe::Camera);
    k.incoherent_gain = hit_gain(scene, sc, Probe::Random);
    k.occlusion_gain = occlusion_gain(scene, sc);
    k.stream_coherent = k.coherent_gain > 1.05f;
    k.stream_incoherent = k.incoherent_gain > 1.05f;
    k.stream_occlusion = k.occlusion_gain > 1.05f;
    return k;
}

float morton_gain(RTCScene morton, RTCScene sah, const Scene& sc) {
    if (sc.shapes.empty()) return 1.f;
    std::vector<RTCRayHit> rh(kRays);
    std::vector<RTCRay> occ(kRays);
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    // One pass: kRays of each kind through `scene`, from slice `slice` of the probe rays.
    auto pass = [&](RTCScene scene, size_t slice) {
        double t = 0;
        for (Probe kind : {Probe::Camera, Probe::Random}) {
            for (size_t i = 0; i < kRays; ++i) {
                rh[i].ray = probe_ray(sc, kind, slice * kRays + i);
                rh[i].hit.geomID = RTC_INVALID_GEOMETRY_ID;
                rh[i].hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
            }
            t += seconds([&] {
                for (RTCRayHit& r : rh)
                    rtcIntersect1(scene, &ctx, &r);
            });
        }
        for (size_t i = 0; i < kRays; ++i)
            occ[i] = probe_ray(sc, Probe::Shadow, slice * kRays + i);
        t += seconds([&] {
            for (RTCRay& r : occ)
                rtcOccluded1(scene, &ctx, &r);
        });
        return t;
    };
    double t_morton = 1e30, t_sah = 1e30;
    for (int i = 0; i < kPasses; ++i) {
        t_sah = std::min(t_sah, pass(sah, 2 * size_t(i)));
        t_morton = std::min(t_morton, pass(morton, 2 * size_t(i) + 1));
    }
    return float(t_sah / t_morton);
}

} // namespace gilab
