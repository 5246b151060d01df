// `path`: unidirectional path tracing with next-event estimation and MIS (power heuristic).
// max_depth counts path segments as Mitsuba does: 1 = emitters seen directly, 2 = direct light.
#include "path_lanes.hpp"

#include <gilab/plugin.hpp>
#include <gilab/scatter_vertex.hpp>

namespace gilab {
namespace {

const gl_param_def kParams[] = {
    {"max_depth", GL_PARAM_INT, "-1", -1, 1e9,
     "Longest path, in segments (1: visible emitters only, 2: direct light); -1 = unbounded."},
    {"rr_depth", GL_PARAM_INT, "5", 1, 1e9,
     "Russian roulette may end paths from vertex rr_depth + 1 on, once the light that vertex "
     "emits is counted (Mitsuba 0.6's order)."},
    {"hide_emitters", GL_PARAM_BOOL, "false", 0, 1,
     "Hide emitters that the camera sees directly (their light still reaches the scene)."},
    {"lanes", GL_PARAM_BOOL, "true", 0, 1,
     "Trace a tile's samples in batches of 256 paths in lockstep, through the host's lanes "
     "queries (interfaces 10 and 11, vectorized), where the host offers them; false: path by "
     "path. "
     "The image is the same to float rounding."},
};

class PathTracer final : public Integrator {
  public:
    PathTracer(Host host, Params p)
        : host_(host), max_depth_(int(p.get_int("max_depth"))),
          rr_depth_(int(p.get_int("rr_depth"))), hide_emitters_(p.get_bool("hide_emitters")),
          lanes_(p.get_bool("lanes") && host_.has_lanes()) {
        // Mitsuba 3's path renders media as vacuum; gilab refuses rather than do that silently
        refuse_media(host_, "path");
    }

    void render_tile(const gl_tile& tile, uint32_t first, uint32_t count) override {
        if (lanes_) {
            PathLanes(host_, {max_depth_, rr_depth_, hide_emitters_}, lane_scratch_)
                .render_tile(tile, first, count);
            return;
        }
        render_pixels_from_hits(
            host_, tile, first, count,
            [&](const Ray& ray, Color weight, const gl_hit& hit, bool found, gl_sampler& smp,
                Vec2 film) { return weight * radiance(ray, hit, found, smp, film); });
    }

  private:
    // The radiance along the camera ray `ray`, whose closest hit is given.
    Color radiance(Ray ray, gl_hit hit, bool found, gl_sampler& smp, Vec2 film) const {
        Color result(0.f), throughput(1.f);
        float eta = 1.f;    // the relative IORs crossed: the roulette sees throughput * eta^2
        ScatterVertex prev; // the last BSDF sample's vertex; camera rays and delta lobes: no MIS
        for (int depth = 1;; ++depth) {
            bool visible_emitter = !(depth == 1 && hide_emitters_);
            if (depth > 1) found = host_.intersect(ray, hit);
            if (!found) {
                int32_t env = -1;
                Color le = host_.environment(ray.dir, &env);
                if (env >= 0 && visible_emitter) {
                    float w = prev.environment_weight(host_, env, ray.dir);
                    result += host_.checked(throughput * le * w, film, depth, "environment");
                }
                break;
            }
            Vec3 wo = -ray.dir;
            gl_point here = point_of(hit);
            if (hit.emitter >= 0 && visible_emitter) {
                Color le = host_.emitter_eval(hit, wo);
                if (!is_black(le)) {
                    float w = prev.emitter_hit_weight(host_, hit.emitter, here);
                    result += host_.checked(throughput * le * w, film, depth, "emitter hit");
                }
            }
            if (max_depth_ >= 0 && depth >= max_depth_) break;
            // Russian roulette on the way out of a vertex past rr_depth, once the light that
            // the last BSDF sample found is in (Mitsuba 0.6's order): the same depth in every
            // sample, so dimensions stay aligned.
            if (depth > rr_depth_) {
                float q = std::min(max_component(throughput) * eta * eta, 0.95f);
                if (!(host_.next_1d(smp) < q)) break;
                throughput /= q;
            }

            // Next-event estimation. Always draw the same number of dimensions.
            float u_pick = host_.next_1d(smp);
            Vec2 u_light = host_.next_2d(smp);
            gl_emitter_sample ls;
            if (host_.emitter_count() > 0 && host_.sample_emitter(here, u_pick, u_light, ls) &&
                ls.pdf > 0.f) {
                float bsdf_pdf;
                Color f = host_.bsdf_eval_pdf(hit, wo, to_vec(ls.wi), GL_MODE_RADIANCE, bsdf_pdf);
                if (!is_black(f) && !host_.occluded(here, ls.at)) {
                    bool delta =
                        ls.flags & (GL_EMITTER_DELTA_POSITION | GL_EMITTER_DELTA_DIRECTION);
                    float w = delta ? 1.f : power_heuristic(ls.pdf, bsdf_pdf);
                    result += host_.checked(throughput * f * to_color(ls.weight) * w, film,
                                            depth + 1, "next-event estimation");
                }
            }

            float u_lobe = host_.next_1d(smp);
            Vec2 u_dir = host_.next_2d(smp);
            gl_bsdf_sample bs;
            if (!host_.bsdf_sample(hit, wo, u_lobe, u_dir, bs)) break;
            throughput *= to_color(bs.weight);
            if (glm::dot(wo, to_vec(hit.ng)) * glm::dot(to_vec(bs.wi), to_vec(hit.ng)) < 0.f)
                eta *= host_.bsdf_eta(hit, wo, to_vec(bs.wi)); // refracted (or passed)
            prev = {here, bs.pdf, (bs.flags & GL_BSDF_DELTA) != 0};
            ray = host_.spawn(hit, to_vec(bs.wi));

            if (is_black(throughput)) break;
        }
        return result;
    }

    Host host_;
    int max_depth_, rr_depth_;
    bool hide_emitters_, lanes_;
    PathLanes::Scratch lane_scratch_;
};

} // namespace
} // namespace gilab

GILAB_PLUGIN(gilab::describe<gilab::PathTracer>(
    "path", "Unidirectional path tracer with next-event estimation and MIS.", gilab::kParams))
