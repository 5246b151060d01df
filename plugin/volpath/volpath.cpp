// `volpath`: volumetric path tracing, as Mitsuba 3's volpath: distances in media drawn by the
// host's delta tracking, next-event estimation at surface and medium vertices with
// transmittance through media and index-matched (null) boundaries, each weighed by MIS
// against BSDF or phase-function sampling. max_depth counts scattering events (surface and
// medium) as Mitsuba does; a null boundary is not one. `volpathmis` is the same estimator:
// gilab's host already samples distances in chromatic media with spectral MIS (one channel's
// exponential, weighed by the mean density of all three), which is what Mitsuba 3's
// volpathmis adds to its volpath.
// One estimate differs from Mitsuba's, not its expected value: an emitter at the end of a
// segment inside a medium gives its light times the segment's transmittance (exact where the
// medium is homogeneous), where the tracking would let it through or not; a visible light in
// fog is seen without that draw's noise.
#include "volpath_lanes.hpp"

#include <gilab/media.hpp>
#include <gilab/plugin.hpp>
#include <gilab/scatter_vertex.hpp>

namespace gilab {
namespace {

const gl_param_def kParams[] = {
    {"max_depth", GL_PARAM_INT, "-1", -1, 1e9,
     "Longest path, in scattering events (1: visible emitters only, 2: direct light); "
     "-1 = unbounded."},
    {"rr_depth", GL_PARAM_INT, "5", 1, 1e9,
     "Scattering events after which Russian roulette starts to terminate paths."},
    {"hide_emitters", GL_PARAM_BOOL, "false", 0, 1,
     "Hide emitters that the camera sees directly (through null boundaries too)."},
    {"lanes", GL_PARAM_BOOL, "true", 0, 1,
     "Trace a tile's samples in batches of 256 paths that step together, through the host's "
     "lanes queries (interfaces 10 to 13), where the host offers them; false: path by path. "
     "The image is the same to float rounding."},
};

class VolPath final : public Integrator {
  public:
    VolPath(Host host, Params p)
        : host_(host), max_depth_(int(p.get_int("max_depth"))),
          rr_depth_(int(p.get_int("rr_depth"))), hide_emitters_(p.get_bool("hide_emitters")),
          lanes_(p.get_bool("lanes") && host_.has_medium_lanes()) {}

    void render_tile(const gl_tile& tile, uint32_t first, uint32_t count) override {
        if (lanes_) {
            VolPathLanes(host_, {max_depth_, rr_depth_, hide_emitters_}, lane_scratch_)
                .render_tile(tile, first, count);
            return;
        }
        render_pixels(host_, tile, first, count, [&](const Ray& ray, gl_sampler& smp, Vec2 film) {
            return radiance(ray, smp, film);
        });
    }

  private:
    bool deeper_allowed(int depth) const { return max_depth_ < 0 || depth < max_depth_; }

    // Next-event estimation from `here` (in `medium` toward the light): the emitter's light
    // times f (the BSDF's f |cos| or the phase function's value) and the transmittance.
    template <class M, class F>
    Color direct(const gl_point& here, M&& medium_of_light, gl_sampler& smp, F&& f) const {
        float u_pick = host_.next_1d(smp);
        Vec2 u = host_.next_2d(smp);
        gl_emitter_sample ls;
        if (host_.emitter_count() == 0 || !host_.sample_emitter(here, u_pick, u, ls) ||
            !(ls.pdf > 0.f))
            return Color(0.f);
        Vec3 wi = to_vec(ls.wi);
        float pdf = 0.f;
        Color fv = f(wi, pdf);
        if (is_black(fv)) return Color(0.f);
        Color tr = host_.transmittance(here, ls.at, medium_of_light(wi), smp);
        if (is_black(tr)) return Color(0.f);
        bool delta = ls.flags & (GL_EMITTER_DELTA_POSITION | GL_EMITTER_DELTA_DIRECTION);
        return fv * tr * to_color(ls.weight) * (delta ? 1.f : power_heuristic(ls.pdf, pdf));
    }

    Color radiance(Ray ray, gl_sampler& smp, Vec2 film) const {
        Color result(0.f), throughput(1.f);
        float eta = 1.f; // the relative IORs crossed: the roulette sees throughput * eta^2
        int32_t medium = host_.sensor_medium();
        int depth = 0;      // scattering events so far
        ScatterVertex last; // the last one, for MIS at emitters hit
        for (;;) {
            if (depth > rr_depth_) { // Russian roulette
                float q = std::min(max_component(throughput) * eta * eta, 0.95f);
                if (!(host_.next_1d(smp) < q)) break;
                throughput /= q;
            }
            if (!deeper_allowed(depth) || is_black(throughput)) break;
            bool visible = !(depth == 0 && hide_emitters_);
            gl_hit first;
            bool first_found = host_.intersect(ray, first);
            // An emitter at the end of a segment in a medium: its light times the segment's
            // transmittance, which the tracking below would have drawn as pass or not.
            bool expected_light = medium >= 0 && first_found && first.emitter >= 0;
            if (expected_light && visible) {
                Color le = host_.emitter_eval(first, -ray.dir);
                if (!is_black(le)) {
                    Ray r = ray;
                    r.tmax = first.t;
                    Color tr = host_.medium_transmittance(medium, r, smp);
                    float w = last.emitter_hit_weight(host_, first.emitter, point_of(first));
                    result += host_.checked(throughput * tr * le * w, film, depth + 1,
                                            "emitter hit through a medium");
                }
            }
            Segment seg = trace_segment(host_, ray, medium, smp, throughput, &first, first_found);
            const gl_hit& hit = seg.hit;
            bool found = seg.found;
            if (seg.scattered) {
                if (!deeper_allowed(++depth)) break;
                Vec3 wo = -ray.dir;
                gl_point here = seg.at;
                int32_t m = medium;
                bool nee = host_.medium_flags(m) & GL_MEDIUM_SAMPLE_EMITTERS;
                if (nee)
                    result += host_.checked(throughput * direct(
                                                             here, [m](Vec3) { return m; }, smp,
                                                             [&](Vec3 wi, float& pdf) {
                                                                 pdf = host_.phase_eval(m, wo, wi);
                                                                 return Color(pdf);
                                                             }),
                                            film, depth + 1, "medium next-event estimation");
                float u_lobe = host_.next_1d(smp);
                Vec2 u = host_.next_2d(smp);
                Vec3 wi;
                float pdf;
                if (!host_.phase_sample(m, wo, u_lobe, u, wi, pdf)) break;
                last = {here, pdf, !nee};
                ray = {to_vec(here.p), wi, 0.f, kInfinity};
                continue;
            }
            if (!found) {
                int32_t env = -1;
                Color le = host_.environment(ray.dir, &env);
                if (env >= 0 && visible) {
                    float w = last.environment_weight(host_, env, ray.dir);
                    result += host_.checked(throughput * le * w, film, depth + 1, "environment");
                }
                break;
            }
            Vec3 wo = -ray.dir;
            gl_point here = point_of(hit);
            if (hit.emitter >= 0 && visible && !expected_light) {
                Color le = host_.emitter_eval(hit, wo);
                if (!is_black(le)) {
                    float w = last.emitter_hit_weight(host_, hit.emitter, here);
                    result += host_.checked(throughput * le * w, film, depth + 1, "emitter hit");
                }
            }
            uint32_t lobes = host_.bsdf_flags(hit);
            if ((lobes & GL_BSDF_SMOOTH) && deeper_allowed(depth + 1)) {
                int32_t m = medium;
                auto side = [&](Vec3 wi) { return host_.medium_after(hit, wi, m); };
                result +=
                    host_.checked(throughput * direct(here, side, smp,
                                                      [&](Vec3 wi, float& pdf) {
                                                          return host_.bsdf_eval_pdf(
                                                              hit, wo, wi, GL_MODE_RADIANCE, pdf);
                                                      }),
                                  film, depth + 2, "next-event estimation");
            }
            float u_lobe = host_.next_1d(smp);
            Vec2 u = host_.next_2d(smp);
            gl_bsdf_sample bs;
            if (!host_.bsdf_sample(hit, wo, u_lobe, u, bs)) break;
            throughput *= to_color(bs.weight);
            Vec3 wi = to_vec(bs.wi);
            if (glm::dot(wo, to_vec(hit.ng)) * glm::dot(wi, to_vec(hit.ng)) < 0.f)
                eta *= host_.bsdf_eta(hit, wo, wi); // refracted (or passed)
            if (!(bs.flags & GL_BSDF_NULL)) {       // a scattering event; a null boundary is none
                ++depth;
                last = {here, bs.pdf, (bs.flags & GL_BSDF_DELTA) != 0};
            }
            medium = host_.medium_after(hit, wi, medium);
            ray = host_.spawn(hit, wi);
        }
        return result;
    }

    Host host_;
    int max_depth_, rr_depth_;
    bool hide_emitters_, lanes_;
    VolPathLanes::Scratch lane_scratch_;
};

} // namespace
} // namespace gilab

GILAB_PLUGIN(gilab::describe<gilab::VolPath>(
                 "volpath",
                 "Volumetric path tracer (Mitsuba 3's volpath): media by delta tracking, "
                 "next-event estimation through media and null boundaries, MIS.",
                 gilab::kParams),
             gilab::describe<gilab::VolPath>(
                 "volpathmis",
                 "Mitsuba 3's volpathmis: gilab's volpath, whose distance sampling in chromatic "
                 "media already weighs the colour channels by spectral MIS.",
                 gilab::kParams))
