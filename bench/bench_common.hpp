// Shared by the benchmarks: incoherent ray sets, best-of-N rates, raw Embree baselines.
#pragma once

#include "load/loader.hpp"
#include "model/scene.hpp"

#include <gilab/sampling.hpp>

#include <embree3/rtcore.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <random>
#include <vector>

namespace gilab::bench {

// The bundled Cornell box at res x res, 1 spp, with the given integrator.
inline Scene box(int res, const std::string& integrator) {
    LoadOptions lo;
    lo.defines = {{"res", std::to_string(res)}, {"spp", "1"}};
    lo.integrator = integrator;
    return load_scene(std::string(GILAB_SOURCE_DIR) + "/scenes/cornell-box.xml", lo);
}

using Clock = std::chrono::steady_clock;

struct RaySet {
    std::vector<gl_ray> rays;
    std::vector<gl_point> from, to;
};

// Incoherent rays like a path tracer's bounces: origins inside the bounds, uniform directions.
inline RaySet make_rays(const Scene& s, size_t n) {
    RaySet r;
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> u(0.f, 1.f);
    Vec3 lo = s.bounds_lo + 0.01f * (s.bounds_hi - s.bounds_lo),
         hi = s.bounds_hi - 0.01f * (s.bounds_hi - s.bounds_lo);
    for (size_t i = 0; i < n; ++i) {
        Vec3 o = lo + Vec3(u(rng), u(rng), u(rng)) * (hi - lo);
        float z = 1 - 2 * u(rng), phi = 2 * kPi * u(rng), rr = std::sqrt(std::max(0.f, 1 - z * z));
        Vec3 d(rr * std::cos(phi), rr * std::sin(phi), z);
        r.rays.push_back({to_gl(o), to_gl(d), 0.f, kInfinity});
        Vec3 e = o + d * (0.5f * glm::length(hi - lo));
        r.from.push_back({to_gl(o), {0, 0, 0}, {0, 0, 0}});
        r.to.push_back({to_gl(e), {0, 0, 0}, {0, 0, 0}});
    }
    return r;
}

template <class F> double rate(size_t n, int repeats, F&& body) {
    double best = 0;
    for (int k = 0; k < repeats; ++k) {
        auto t0 = Clock::now();
        tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1024),
                          [&](const tbb::blocked_range<size_t>& r) { body(r.begin(), r.end()); });
        double s = std::chrono::duration<double>(Clock::now() - t0).count();
        best = std::max(best, n / s);
    }
    return best;
}

// An Embree ray-hit record for a gilab ray, no hit yet.
inline RTCRayHit to_rtc(const gl_ray& r) {
    RTCRayHit rh{};
    rh.ray = {r.org.x, r.org.y, r.org.z, r.tmin,      r.dir.x, r.dir.y,
              r.dir.z, 0.f,     r.tmax,  0xFFFFFFFFu, 0,       0};
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    return rh;
}

// Rays per second of bare rtcIntersect1 on a scene's Embree handle.
inline double raw_intersect_rate(RTCScene scene, const RaySet& rs) {
    volatile int sink = 0;
    return rate(rs.rays.size(), 3, [&](size_t b, size_t e) {
        int hits = 0;
        RTCIntersectContext c;
        rtcInitIntersectContext(&c);
        for (size_t i = b; i < e; ++i) {
            RTCRayHit rh = to_rtc(rs.rays[i]);
            rtcIntersect1(scene, &c, &rh);
            hits += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
        }
        sink = sink + hits;
    });
}

// Rays per second of bare rtcOccluded1 along the ray set's segments.
inline double raw_occluded_rate(RTCScene scene, const RaySet& rs) {
    volatile int sink = 0;
    return rate(rs.rays.size(), 3, [&](size_t b, size_t e) {
        int occ = 0;
        RTCIntersectContext c;
        rtcInitIntersectContext(&c);
        for (size_t i = b; i < e; ++i) {
            Vec3 o = to_vec(rs.from[i].p), d = to_vec(rs.to[i].p) - o;
            RTCRay r{o.x, o.y, o.z, 0.f, d.x, d.y, d.z, 0.f, 1.f - 1e-4f, 0xFFFFFFFFu, 0, 0};
            rtcOccluded1(scene, &c, &r);
            occ += r.tfar < 0.f;
        }
        sink = sink + occ;
    });
}

// The instruction set of the target_clones the loader picks on this CPU.
inline const char* lanes_isa() {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx512f") ? "AVX-512"
           : __builtin_cpu_supports("avx2")  ? "AVX2"
                                             : "SSE2";
}

} // namespace gilab::bench
