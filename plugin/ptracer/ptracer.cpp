// `ptracer`: Mitsuba 3's particle tracer. Light paths leave the emitters; at every surface hit
// with a smooth lobe the path is connected to the sensor and splatted to the film. Emitters
// the camera sees directly (paths of one segment, which no particle can reach the lens by)
// come from the camera ray instead, which Mitsuba gets by connecting an emitter sample to the
// sensor: the same light, less noise. As in any light tracer, what the camera sees through a
// delta lobe (a mirror, glass) is left out; path and bdpt render it.
#include <gilab/plugin.hpp>

namespace gilab {
namespace {

const gl_param_def kParams[] = {
    {"max_depth", GL_PARAM_INT, "-1", -1, 1e9,
     "Longest path, in segments (1: visible emitters only); -1 = unbounded."},
    {"rr_depth", GL_PARAM_INT, "5", 1, 1e9,
     "Path depth at which Russian roulette starts to terminate light paths."},
    {"hide_emitters", GL_PARAM_BOOL, "false", 0, 1, "Hide emitters that the camera sees directly."},
};

class ParticleTracer final : public Integrator {
  public:
    ParticleTracer(Host host, Params p)
        : host_(host), max_depth_(int(p.get_int("max_depth"))),
          rr_depth_(int(p.get_int("rr_depth"))), hide_emitters_(p.get_bool("hide_emitters")) {
        refuse_media(host_, "ptracer");
    }

    // One camera ray (emitters seen directly) and one light path per pixel sample: as many
    // light paths as the image has samples, which the film's division by the samples per pixel
    // expects of splats.
    void render_tile(const gl_tile& tile, uint32_t first, uint32_t count) override {
        render_pixels(
            host_, tile, first, count,
            [&](const Ray& ray, gl_sampler&, Vec2 film) {
                if (max_depth_ == 0 || hide_emitters_) return Color(0.f);
                return host_.checked(visible_emitter(ray), film, 1, "visible emitter");
            },
            [&](gl_sampler& smp) { light_path(smp); });
    }

  private:
    Color visible_emitter(const Ray& ray) const {
        gl_hit hit;
        if (!host_.intersect(ray, hit)) {
            int32_t env;
            return host_.environment(ray.dir, &env);
        }
        return hit.emitter >= 0 ? host_.emitter_eval(hit, -ray.dir) : Color(0.f);
    }

    void light_path(gl_sampler& smp) const {
        float u_pick = host_.next_1d(smp);
        Vec2 u_pos = host_.next_2d(smp), u_dir = host_.next_2d(smp);
        gl_emitter_ray er;
        if (host_.emitter_count() == 0 || !host_.sample_emitter_ray(u_pick, u_pos, u_dir, er))
            return;
        Color beta = to_color(er.weight);
        Ray ray{to_vec(er.origin.p), to_vec(er.dir), 0.f, kInfinity};
        Vec3 n0 = to_vec(er.origin.n);
        if ((er.flags & GL_EMITTER_SURFACE) && glm::dot(n0, n0) > 0.f)
            ray.org = offset_ray_origin(ray.org, to_vec(er.origin.p_error), n0, ray.dir);
        // a connection at the depth-th hit makes a path of depth + 1 segments
        for (int depth = 1; max_depth_ < 0 || depth < max_depth_; ++depth) {
            gl_hit hit;
            if (is_black(beta) || !host_.intersect(ray, hit)) break;
            Vec3 wo = -ray.dir;
            Vec2 u_sensor = host_.next_2d(smp);
            if (host_.bsdf_flags(hit) & GL_BSDF_SMOOTH) connect(hit, wo, beta, u_sensor, depth);
            float u_lobe = host_.next_1d(smp);
            Vec2 u = host_.next_2d(smp);
            gl_bsdf_sample bs;
            if (!host_.bsdf_sample(hit, wo, u_lobe, u, bs, GL_MODE_IMPORTANCE)) break;
            beta *= to_color(bs.weight);
            ray = host_.spawn(hit, to_vec(bs.wi));
            if (depth >= rr_depth_) { // the same depth in every path: dimensions stay aligned
                float q = std::min(max_component(beta), 0.95f);
                if (!(host_.next_1d(smp) < q)) break;
                beta /= q;
            }
        }
    }

    // The light path's vertex at hit, seen by the sensor: splatted where it projects.
    void connect(const gl_hit& hit, Vec3 wo, Color beta, Vec2 u, int depth) const {
        gl_point here = point_of(hit);
        gl_sensor_sample ss;
        if (!host_.sample_sensor(here, u, ss) || !(ss.pdf > 0.f)) return;
        Color f = host_.bsdf_eval(hit, wo, to_vec(ss.wi), GL_MODE_IMPORTANCE);
        if (is_black(f) || host_.occluded(here, ss.at)) return;
        Vec2 film(ss.film_x, ss.film_y);
        host_.film_splat(film, host_.checked(beta * f * to_color(ss.weight), film, depth + 1,
                                             "sensor connection"));
    }

    Host host_;
    int max_depth_, rr_depth_;
    bool hide_emitters_;
};

} // namespace
} // namespace gilab

GILAB_PLUGIN(gilab::describe<gilab::ParticleTracer>(
    "ptracer",
    "Mitsuba 3's particle tracer: light paths connected to the sensor at every smooth hit.",
    gilab::kParams))
