// Embree 3 acceleration structure over the scene's shapes, and hit-record construction with
// floating-point error bounds for robust ray spawning.
#pragma once

#include "model/scene.hpp"

#include <gilab/gilab_api.h>

#include <memory>

namespace gilab {

struct RayKernels;

// The BVH over the scene's own shapes: Embree's SAH builder (high quality) or its Morton
// builder (low quality), the faster on this scene as measured when it is built (small scenes;
// large ones take SAH); tests force either.
enum class BvhChoice { Measure, Sah, Morton };

// A shadow segment's rays run from one end (t = 0) to just short of the other: t in
// [0, kSegmentEnd] of the unnormalized direction.
constexpr float kSegmentEnd = 1.f - 1e-4f;
// Shadow segments over lanes: origins and unnormalized directions.
struct SegmentLanes {
    float ox[GL_LANES], oy[GL_LANES], oz[GL_LANES], dx[GL_LANES], dy[GL_LANES], dz[GL_LANES];
};

class Accel {
  public:
    explicit Accel(const Scene& scene, BvhChoice choice = BvhChoice::Measure);
    ~Accel();
    Accel(const Accel&) = delete;
    Accel& operator=(const Accel&) = delete;

    bool intersect(const gl_ray& ray, gl_hit& hit) const;
    bool occluded(Vec3 org, Vec3 dir, float tmax) const; // dir unnormalized, t in [0, tmax]
    // `coherent`: Embree traces the rays as packets (fast for coherent rays only).
    void intersect_n(const gl_ray* rays, gl_hit* hits, int32_t* did_hit, uint32_t n,
                     bool coherent = false) const;
    // The same over structure-of-arrays lanes (accel_lanes.cpp), for trace_lanes and
    // occluded_lanes: no gl_ray or gl_hit between the lanes and Embree. Lanes without a hit
    // get found = 0 and bsdf = -1; inactive lanes are not traced. Both return the number of
    // rays traced.
    uint32_t intersect_lanes(gl_lanes& l, bool coherent) const;
    uint32_t occluded_lanes(const SegmentLanes& s, const int32_t* active, uint32_t n,
                            int32_t* occluded) const;
    // Builds the hit record for a primitive of a shape at barycentrics (b1, b2) or, for
    // spheres, at ray parameter t; curves at their parameter b1 and t, with Embree's
    // unnormalized geometric normal `ng` (in the world, or the instance's group space).
    void fill_hit(uint32_t shape, uint32_t prim, float b1, float b2, const gl_ray& ray, float t,
                  Vec3 ng, gl_hit& hit) const;

    // Bytes held for ray queries: Embree's (by its memory monitor) and the triangle records.
    size_t memory_bytes() const;

    // Whether batches go to Embree's stream kernels, as measured when the scene was built;
    // set_kernels overrides the measurement (tests of both kernels).
    const RayKernels& kernels() const;
    void set_kernels(const RayKernels& k);

    // Raw Embree handles, for the benchmark that compares against rtcIntersect1.
    void* raw_scene() const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    const Scene& scene_;
};

} // namespace gilab
