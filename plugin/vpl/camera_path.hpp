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
#pragma once

#include <gilab/plugin.hpp>

namespace gilab::vpl {

// Smooth is callable as Color(const gl_hit& hit, Vec3 wo, int segments, Color throughput,
// gl_sampler&): what leaves hit toward wo through its smooth lobes from direct light and VPLs,
// `segments` from the camera, reached with `throughput` (for integrators that defer the sum).
template <class Smooth> class CameraPath {
  public:
    CameraPath(const Host& host, int max_depth, bool hide_emitters, const Smooth& smooth)
        : host_(host), max_depth_(max_depth < 0 ? kUnbounded : max_depth),
          hide_emitters_(hide_emitters), smooth_(smooth) {}

    // All light arriving along `ray`, whose end is `segments` - 1 segments from the camera
    // (1: a camera ray), reached with `throughput`.
    Color incident(const Ray& ray, int segments, Color throughput, gl_sampler& smp) const {
        gl_hit hit;
        bool hidden = hide_emitters_ && segments == 1; // what the camera sees directly
        if (!host_.intersect(ray, hit)) {
            int32_t env;
            return hidden ? Color(0.f) : host_.environment(ray.dir, &env);
        }
        Vec3 wo = -ray.dir;
        Color L(0.f);
        if (hit.emitter >= 0 && !hidden) L += host_.emitter_eval(hit, wo);
        uint32_t flags = host_.bsdf_flags(hit);
        if (flags & GL_BSDF_SMOOTH) {
            L += smooth_(hit, wo, segments, throughput, smp);
            L += caustic(hit, wo, segments, throughput, smp);
        }
        if (flags & GL_BSDF_DELTA) L += delta(hit, wo, segments, throughput, smp);
        return L;
    }

    // Light leaving hit toward wo through its delta lobes: one sample of the BSDF, which counts
    // when it picks a delta lobe (its weight is that lobe's over the probability of picking it).
    Color delta(const gl_hit& hit, Vec3 wo, int segments, Color throughput, gl_sampler& smp) const {
        float u_lobe = host_.next_1d(smp);
        Vec2 u = host_.next_2d(smp);
        if (segments + 1 > max_depth_ || segments >= kChainLimit) return Color(0.f);
        gl_bsdf_sample bs;
        if (!host_.bsdf_sample(hit, wo, u_lobe, u, bs) || !(bs.flags & GL_BSDF_DELTA))
            return Color(0.f);
        Color w = to_color(bs.weight);
        // Russian roulette on long chains (a ray trapped in glass), on the path's throughput
        if (segments >= kRouletteFrom) {
            float q = std::min(max_component(throughput * w), 0.95f);
            if (!(host_.next_1d(smp) < q)) return Color(0.f);
            w /= q;
        }
        if (is_black(w)) return Color(0.f);
        return w * incident(host_.spawn(hit, to_vec(bs.wi)), segments + 1, throughput * w, smp);
    }

    // Light reaching hit through a delta lobe of the next surface: one sample of hit's smooth
    // lobes (a delta one is delta()'s part); `wi` receives the sampled direction, zero if none.
    Color caustic(const gl_hit& hit, Vec3 wo, int segments, Color throughput, gl_sampler& smp,
                  Vec3* wi = nullptr) const {
        float u_lobe = host_.next_1d(smp);
        Vec2 u = host_.next_2d(smp);
        if (wi) *wi = Vec3(0.f);
        // x -> y (delta) -> at least one more segment
        if (segments + 2 > max_depth_ || segments >= kChainLimit) return Color(0.f);
        gl_bsdf_sample bs;
        if (!host_.bsdf_sample(hit, wo, u_lobe, u, bs) || (bs.flags & GL_BSDF_DELTA))
            return Color(0.f);
        gl_hit y;
        if (!host_.intersect(host_.spawn(hit, to_vec(bs.wi)), y) ||
            !(host_.bsdf_flags(y) & GL_BSDF_DELTA))
            return Color(0.f);
        if (wi) *wi = to_vec(bs.wi);
        Color w = to_color(bs.weight);
        return w * delta(y, -to_vec(bs.wi), segments + 1, throughput * w, smp);
    }

  private:
    static constexpr int kUnbounded = 1 << 30;
    static constexpr int kRouletteFrom = 8;
    static constexpr int kChainLimit = 256; // no unbounded recursion, whatever the throughput
    const Host& host_;
    int max_depth_;
    bool hide_emitters_;
    const Smooth& smooth_;
};

} // namespace gilab::vpl
