// Camera paths of the VPL integrators. VPLs carry light between smooth (non-delta) lobes only,
// so a camera path goes on through delta lobes (mirrors, glass, a plastic's coat) and gathers
// at every vertex with a smooth lobe, as Mitsuba 0.6's vpl does. What VPLs cannot carry either
// is light that reaches a gathering point x through a delta lobe of the surface y next to it
// (a caustic: light -> glass -> x): one smooth BSDF sample at x finds it, by following y's delta
// lobes; y's smooth lobes toward x are the VPLs' part. With both, every path is counted once:
//   incident(ray)   = emission at the hit + smooth(hit) + caustic(hit) + delta(hit)
//   delta(hit)      = delta lobe sample * incident(the ray it continues)
//   caustic(hit)    = smooth lobe sample to y * delta(y)
// where smooth(hit) is the integrator's: direct light and VPLs through the smooth lobes.
// In participating media the host's delta tracking draws where incident's ray scatters first;
// a point in a medium is a smooth vertex (its phase function for the BSDF, a caustic sample
// too) with neither emission nor delta lobes. Null boundaries are no vertices: the ray goes on
// through them, and caustic's segment to y passes them (and the media on the way, by their
// transmittance: light that scatters on the way is the VPLs' part), y being the first surface whose
// sampled lobe is not null.
#pragma once

#include "gather.hpp"

#include <gilab/media.hpp>
#include <gilab/plugin.hpp>

namespace gilab::vpl {

// Smooth is callable as Color(const Site& at, Vec3 wo, int segments, Color throughput,
// gl_sampler&): what leaves `at` toward wo through its smooth lobes from direct light and VPLs,
// `segments` from the camera, reached with `throughput` (for integrators that defer the sum).
template <class Smooth> class CameraPath {
  public:
    CameraPath(const Host& host, int max_depth, bool hide_emitters, const Smooth& smooth)
        : host_(host), max_depth_(max_depth < 0 ? kUnbounded : max_depth),
          hide_emitters_(hide_emitters), media_(host.has_media()), smooth_(smooth) {}

    // All light arriving along `ray`, which travels in `medium` and whose end is
    // `segments` - 1 segments from the camera (1: a camera ray), reached with `throughput`.
    Color incident(const Ray& ray, int segments, Color throughput, gl_sampler& smp,
                   int32_t medium = kSensorMedium) const {
        if (medium == kSensorMedium) medium = host_.sensor_medium();
        Color w(1.f);
        Segment seg = trace_segment(host_, ray, medium, smp, w);
        if (is_black(w)) return Color(0.f);
        Vec3 wo = -ray.dir;
        if (seg.scattered) {
            Site at = Site::medium_point(seg.at, medium);
            return w * (smooth_(at, wo, segments, throughput * w, smp) +
                        caustic(at, wo, segments, throughput * w, smp));
        }
        bool hidden = hide_emitters_ && segments == 1; // what the camera sees directly
        if (!seg.found) {
            int32_t env;
            return hidden ? Color(0.f) : w * host_.environment(ray.dir, &env);
        }
        const gl_hit& hit = seg.hit;
        Site at = Site::surface(hit, medium);
        Color L(0.f);
        if (hit.emitter >= 0 && !hidden) L += host_.emitter_eval(hit, wo);
        uint32_t flags = host_.bsdf_flags(hit);
        if (flags & GL_BSDF_SMOOTH) {
            L += smooth_(at, wo, segments, throughput * w, smp);
            L += caustic(at, wo, segments, throughput * w, smp);
        }
        if (flags & GL_BSDF_DELTA) L += delta(at, wo, segments, throughput * w, smp);
        return w * L;
    }

    // Light leaving `at` toward wo through its delta lobes: one sample of the BSDF, which counts
    // when it picks a delta lobe (its weight is that lobe's over the probability of picking it).
    // In media a null lobe passes the ray on without a segment.
    Color delta(const Site& at, Vec3 wo, int segments, Color throughput, gl_sampler& smp) const {
        float u_lobe = host_.next_1d(smp);
        Vec2 u = host_.next_2d(smp);
        if (segments + 1 > max_depth_ || segments >= kChainLimit) return Color(0.f);
        gl_bsdf_sample bs;
        if (!host_.bsdf_sample(at.hit, wo, u_lobe, u, bs) || !(bs.flags & GL_BSDF_DELTA))
            return Color(0.f);
        return go_on(at, bs, segments, throughput, smp);
    }

    // Light reaching `at` through a delta lobe of the next surface: one sample of at's smooth
    // lobes (a delta one is delta()'s part); `wi` receives the sampled direction, zero if none.
    Color caustic(const Site& at, Vec3 wo, int segments, Color throughput, gl_sampler& smp,
                  Vec3* wi = nullptr) const {
        float u_lobe = host_.next_1d(smp);
        Vec2 u = host_.next_2d(smp);
        if (wi) *wi = Vec3(0.f);
        // x -> y (delta) -> at least one more segment
        if (segments + 2 > max_depth_ || segments >= kChainLimit) return Color(0.f);
        Vec3 dir;
        Color w;
        Ray ray;
        if (!at.sample_smooth(host_, wo, u_lobe, u, dir, w, ray)) return Color(0.f);
        int32_t medium = at.medium_toward(host_, dir);
        for (int k = 0; k < kChainLimit; ++k) {
            gl_hit y;
            bool found = intersect_through(host_, ray, medium, smp, y, w);
            if (!found || is_black(w) || !(host_.bsdf_flags(y) & GL_BSDF_DELTA)) return Color(0.f);
            float u_lobe_y = host_.next_1d(smp);
            Vec2 u_y = host_.next_2d(smp);
            gl_bsdf_sample bs;
            if (!host_.bsdf_sample(y, -dir, u_lobe_y, u_y, bs) || !(bs.flags & GL_BSDF_DELTA))
                return Color(0.f);
            if (media_ && (bs.flags & GL_BSDF_NULL)) { // not y: a boundary on the way to it
                w *= to_color(bs.weight);
                medium = host_.medium_after(y, dir, medium);
                ray = host_.spawn(y, dir);
                continue;
            }
            if (wi) *wi = dir;
            return w * go_on(Site::surface(y, medium), bs, segments + 1, throughput * w, smp);
        }
        return Color(0.f);
    }

  private:
    // A sampled delta lobe bs at `at`: its weight times the light along the ray it continues
    // (a null lobe in media: no new segment).
    Color go_on(const Site& at, const gl_bsdf_sample& bs, int segments, Color throughput,
                gl_sampler& smp) const {
        Color w = to_color(bs.weight);
        // Russian roulette on long chains (a ray trapped in glass), on the path's throughput
        if (segments >= kRouletteFrom) {
            float q = std::min(max_component(throughput * w), 0.95f);
            if (!(host_.next_1d(smp) < q)) return Color(0.f);
            w /= q;
        }
        if (is_black(w)) return Color(0.f);
        Vec3 dir = to_vec(bs.wi);
        bool boundary = media_ && (bs.flags & GL_BSDF_NULL);
        return w * incident(host_.spawn(at.hit, dir), boundary ? segments : segments + 1,
                            throughput * w, smp, at.medium_toward(host_, dir));
    }

    static constexpr int kUnbounded = 1 << 30;
    static constexpr int kRouletteFrom = 8;
    static constexpr int kChainLimit = 256; // no unbounded recursion, whatever the throughput
    static constexpr int32_t kSensorMedium = -2;
    const Host& host_;
    int max_depth_;
    bool hide_emitters_;
    bool media_;
    const Smooth& smooth_;
};

} // namespace gilab::vpl
