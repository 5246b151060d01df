// Which Embree kernel traces a batch of rays: its stream kernels (rtcIntersect1M,
// rtcOccluded1M) or the same rays one by one. Which is faster depends on the CPU (an AMD EPYC
// traced 64-ray batches of incoherent occlusion rays at 1.2x the one-by-one rate, an Intel
// Xeon at 0.7x), so it is measured when the scene is built, on that scene, never fixed at
// tuning time.
#pragma once

#include "model/scene.hpp"

#include <embree3/rtcore.h>

#include <string>

namespace gilab {

// The BVH builder's choice (Accel): whether the Morton BVH replaced the SAH one, and the ray
// rate it measured against it (single rays: closest hits and shadow rays).
struct BvhGain {
    bool measured = false;
    bool morton = false;
    float gain = 1.f;
};

struct RayKernels {
    // Batches of fewer rays than this are always traced one by one (0.5-0.8 of the rate in
    // streams of 4-16 on both machines).
    static constexpr uint32_t kMinStream = 32;
    // Batches of this many rays are what was measured; longer ones are traced in such chunks.
    static constexpr uint32_t kChunk = 64;

    bool stream_coherent = true;   // camera-ray batches (packets)
    bool stream_incoherent = true; // closest hits of unrelated rays
    bool stream_occlusion = true;  // shadow rays
    // Rate of the stream kernel over the one-by-one rate, as measured (1 when not measured).
    float coherent_gain = 1.f, incoherent_gain = 1.f, occlusion_gain = 1.f;
    BvhGain bvh;

    std::string describe() const;
};

// Times both kernels on rays like the integrators' (camera rays of consecutive pixels, random
// rays inside the scene's bounds, shadow rays between random points in them), fresh rays for
// every timed pass, a few milliseconds in all, and picks the faster for each kind; streams
// must win by 5 %.
RayKernels measure_ray_kernels(RTCScene scene, const Scene& sc);

// Ray rate of the scene `morton` over the same scene `sah`: single closest hits of random
// rays and camera rays and single shadow rays, alternating between the two, fresh rays for
// every timed pass; the fastest pass of each counts.
float morton_gain(RTCScene morton, RTCScene sah, const Scene& sc);

} // namespace gilab
