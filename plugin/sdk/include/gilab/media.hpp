// SPDX-License-Identifier: Apache-2.0
// What integrators that render participating media need beyond the host's queries: the medium
// a light path starts in, and the light a ray finds first, seen through media and null
// boundaries.
#pragma once

#include "plugin.hpp"

#include <vector>

namespace gilab {

// Not a medium handle: passed to medium_after as `current`, it comes back unchanged exactly
// where the surface bounds no medium.
constexpr int32_t kNoBoundary = -2;

// One segment of a walk through media: the ray's closest hit and, where the ray travels in a
// medium, the host's delta tracking up to it; `beta` takes the tracking's weight either way.
struct Segment {
    gl_hit hit{};
    bool found = false;     // the ray meets a surface
    bool scattered = false; // the medium scattered it first, at `at` (its normal zero)
    gl_point at{};
};
// `known`: the ray's closest hit, where the caller has traced it already (`known_found`).
inline Segment trace_segment(const Host& host, const Ray& ray, int32_t medium, gl_sampler& smp,
                             Color& beta, const gl_hit* known = nullptr, bool known_found = false) {
    Segment s;
    if (known) {
        s.hit = *known;
        s.found = known_found;
    } else {
        s.found = host.intersect(ray, s.hit);
    }
    if (medium < 0) return s;
    Ray seg = ray;
    seg.tmax = s.found ? s.hit.t : kInfinity;
    gl_medium_sample ms;
    s.scattered = host.medium_sample(medium, seg, smp, ms);
    beta *= to_color(ms.weight);
    if (s.scattered) s.at = {ms.p, {0.f, 0.f, 0.f}, {0.f, 0.f, 0.f}};
    return s;
}

// The ray's closest hit (false: none), its transmittance up to it in `medium` multiplied into tr.
inline bool intersect_through(const Host& host, const Ray& ray, int32_t medium, gl_sampler& smp,
                              gl_hit& hit, Color& tr) {
    bool found = host.intersect(ray, hit);
    if (medium >= 0) {
        Ray seg = ray;
        seg.tmax = found ? hit.t : kInfinity;
        tr *= host.medium_transmittance(medium, seg, smp);
    }
    return found;
}

// The first light a ray finds: an area emitter's or the environment's.
struct LightFound {
    Color L{0.f};         // its radiance times what the ray passed (transmittance, null lobes)
    int32_t emitter = -1; // the emitter found, -1 none
    gl_point at{};        // where (area emitters); the ray's origin plus its direction (env)
};

// The first light along `ray`, which starts in `medium`: an emitter's radiance times the
// transmittance of the media and the null transmission of the boundaries on the way, or
// nothing where the ray meets a surface that is neither an emitter nor index-matched.
// Without `look_through`, the first surface ends the search (vacuum integrators, whose
// visibility treats null boundaries as opaque, stay consistent with themselves).
inline LightFound first_light(const Host& host, Ray ray, int32_t medium, gl_sampler& smp,
                              bool look_through = true) {
    constexpr int kMaxCrossings = 256;
    Color tr(1.f);
    LightFound out;
    for (int k = 0; k < kMaxCrossings; ++k) {
        gl_hit hit;
        bool found = intersect_through(host, ray, medium, smp, hit, tr);
        if (is_black(tr)) return out;
        if (!found) {
            out.L = tr * host.environment(ray.dir, &out.emitter);
            out.at = {to_gl(ray.org + ray.dir), {0.f, 0.f, 0.f}, {0.f, 0.f, 0.f}};
            return out;
        }
        if (hit.emitter >= 0) {
            out.L = tr * host.emitter_eval(hit, -ray.dir);
            out.emitter = hit.emitter;
            out.at = point_of(hit);
            return out;
        }
        if (!look_through) return out;
        tr *= host.bsdf_null_transmission(hit, -ray.dir);
        if (is_black(tr)) return out;
        medium = host.medium_after(hit, ray.dir, medium);
        ray = host.spawn(hit, ray.dir);
    }
    return out;
}

// Which shapes are medium boundaries, learned per shape the first time one is hit: whether a
// shape is one is a property of the shape (medium_after answers `current` off boundaries), so
// a walk in media asks the host for the medium after a surface only at boundaries.
class MediumBoundaries {
  public:
    explicit MediumBoundaries(const Host& host) : host_(host) {}
    // Whether `shape` is one; hit() gives a gl_hit on it, made only when the host is asked.
    template <class Hit> bool at(uint32_t shape, Hit&& hit) {
        if (shape >= kMaxShapes) return true; // not cached: the host is asked each time
        if (shape >= known_.size()) known_.resize(size_t(shape) + 1, kUnknown);
        int8_t& k = known_[shape];
        if (k == kUnknown) {
            gl_hit h = hit();
            k = host_.medium_after(h, to_vec(h.ng), kNoBoundary) != kNoBoundary ? 1 : 0;
        }
        return k != 0;
    }

  private:
    static constexpr int8_t kUnknown = -1;
    static constexpr uint32_t kMaxShapes = 1u << 20;
    const Host& host_;
    std::vector<int8_t> known_;
};

// The medium a light path leaving `emitter` along `ray` starts in: the emitter's own where the
// scene gives it one (a nested medium, an area emitter's exterior); otherwise the side facing
// the ray's origin of the first medium boundary along the ray (other surfaces are passed),
// which is where volpath, arriving along the reverse of this ray, finds the emitter: a light
// placed inside a medium, or across a boundary, starts in the medium around each of its points.
// Vacuum where no boundary is crossed. Where it had to look, the ray's closest hit is kept, for
// the walk's first segment (trace_segment's `known`), which then casts no ray of its own.
struct LightStart {
    int32_t medium = -1;
    bool traced = false; // `hit` and `found` are the ray's closest hit
    bool found = false;
    gl_hit hit{};
    const gl_hit* known() const { return traced ? &hit : nullptr; }
};
inline LightStart light_start_medium(const Host& host, int32_t emitter, Ray ray) {
    LightStart out;
    out.medium = host.emitter_medium(emitter);
    if (out.medium >= 0 || !host.has_media()) return out;
    constexpr int kMaxSurfaces = 64;
    for (int k = 0; k < kMaxSurfaces; ++k) {
        gl_hit hit;
        bool found = host.intersect(ray, hit);
        if (k == 0) {
            out.traced = true;
            out.found = found;
            out.hit = hit;
        }
        if (!found) return out;
        int32_t m = host.medium_after(hit, -ray.dir, kNoBoundary);
        if (m != kNoBoundary) {
            out.medium = m;
            return out;
        }
        ray = host.spawn(hit, ray.dir);
    }
    return out;
}

} // namespace gilab
