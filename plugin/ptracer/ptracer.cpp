// `ptracer`: Mitsuba 3's particle tracer. Light paths leave the emitters; at every surface hit
// with a smooth lobe the path is connected to the sensor and splatted to the film. Emitters
// the camera sees directly (paths of one segment, which no particle can reach the lens by)
// come from the camera ray instead, which Mitsuba gets by connecting an emitter sample to the
// sensor: the same light, less noise. As in any light tracer, what the camera sees through a
// delta lobe (a mirror, glass) is left out; path and bdpt render it.
// In participating media, light paths scatter in media by the host's delta tracking and are
// connected to the sensor from medium vertices too (the phase function for the BSDF); they pass
// null boundaries without a vertex, and every connection carries its segment's transmittance.
// max_depth counts segments; a null boundary does not end one.
#include <gilab/media.hpp>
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
          rr_depth_(int(p.get_int("rr_depth"))), hide_emitters_(p.get_bool("hide_emitters")),
          media_(host_.has_media()) {}

    // One camera ray (emitters seen directly) and one light path per pixel sample: as many
    // light paths as the image has samples, which the film's division by the samples per pixel
    // expects of splats.
    void render_tile(const gl_tile& tile, uint32_t first, uint32_t count) override {
        render_pixels(
            host_, tile, first, count,
            [&](const Ray& ray, gl_sampler& smp, Vec2 film) {
                if (max_depth_ == 0 || hide_emitters_) return Color(0.f);
                Color le = first_light(host_, ray, host_.sensor_medium(), smp, media_).L;
                return host_.checked(le, film, 1, "visible emitter");
            },
            [&](gl_sampler& smp) { light_path(smp); });
    }

  private:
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
        LightStart start;
        if (media_) start = light_start_medium(host_, er.emitter, ray);
        int32_t medium = start.medium;
        const gl_hit* known = start.known(); // the first segment's hit, where it was traced
        int nulls = 0;
        // a connection at the depth-th vertex makes a path of depth + 1 segments
        for (int depth = 1; max_depth_ < 0 || depth < max_depth_;) {
            if (is_black(beta)) break;
            Segment seg = trace_segment(host_, ray, medium, smp, beta, known, start.found);
            known = nullptr;
            const gl_hit& hit = seg.hit;
            Vec3 wo = -ray.dir;
            if (seg.scattered) {
                Vec2 u_sensor = host_.next_2d(smp);
                int32_t m = medium;
                connect(
                    seg.at, [&](Vec3 wi) { return Color(host_.phase_eval(m, wo, wi)); },
                    [m](Vec3) { return m; }, beta, u_sensor, depth, smp);
                float u_lobe = host_.next_1d(smp);
                Vec2 u = host_.next_2d(smp);
                Vec3 wi;
                float pdf;
                if (!host_.phase_sample(medium, wo, u_lobe, u, wi, pdf)) break;
                ray = {to_vec(seg.at.p), wi, 0.f, kInfinity};
                if (!survives(beta, depth++, smp)) break;
                continue;
            }
            if (!seg.found) break;
            Vec2 u_sensor = host_.next_2d(smp);
            if (host_.bsdf_flags(hit) & GL_BSDF_SMOOTH) {
                int32_t m = medium;
                connect(
                    point_of(hit),
                    [&](Vec3 wi) { return host_.bsdf_eval(hit, wo, wi, GL_MODE_IMPORTANCE); },
                    [&](Vec3 wi) { return host_.medium_after(hit, wi, m); }, beta, u_sensor, depth,
                    smp);
            }
            float u_lobe = host_.next_1d(smp);
            Vec2 u = host_.next_2d(smp);
            gl_bsdf_sample bs;
            if (!host_.bsdf_sample(hit, wo, u_lobe, u, bs, GL_MODE_IMPORTANCE)) break;
            beta *= to_color(bs.weight);
            Vec3 wi = to_vec(bs.wi);
            medium = host_.medium_after(hit, wi, medium);
            ray = host_.spawn(hit, wi);
            if (media_ && (bs.flags & GL_BSDF_NULL)) { // a boundary: the segment goes on
                if (++nulls > kMaxNullCrossings) break;
                continue;
            }
            if (!survives(beta, depth++, smp)) break;
        }
    }

    // Russian roulette after the depth-th vertex (the same depth in every path: dimensions
    // stay aligned); beta grows by the survival odds.
    bool survives(Color& beta, int depth, gl_sampler& smp) const {
        if (depth < rr_depth_) return true;
        float q = std::min(max_component(beta), 0.95f);
        if (!(host_.next_1d(smp) < q)) return false;
        beta /= q;
        return true;
    }

    // The light path's vertex `here`, seen by the sensor: splatted where it projects. f(wi) is
    // the vertex's BSDF f |cos| or phase function toward the sensor, medium(wi) the medium the
    // segment to it starts in.
    template <class F, class M>
    void connect(const gl_point& here, F&& f_of, M&& medium_of, Color beta, Vec2 u, int depth,
                 gl_sampler& smp) const {
        gl_sensor_sample ss;
        if (!host_.sample_sensor(here, u, ss) || !(ss.pdf > 0.f)) return;
        Vec3 wi = to_vec(ss.wi);
        Color f = f_of(wi);
        if (is_black(f)) return;
        Color tr = media_ ? host_.transmittance(here, ss.at, medium_of(wi), smp)
                          : Color(host_.occluded(here, ss.at) ? 0.f : 1.f);
        if (is_black(tr)) return;
        Vec2 film(ss.film_x, ss.film_y);
        host_.film_splat(film, host_.checked(beta * f * tr * to_color(ss.weight), film, depth + 1,
                                             "sensor connection"));
    }

    Host host_;
    int max_depth_, rr_depth_;
    bool hide_emitters_;
    bool media_; // the scene has participating media
    static constexpr int kMaxNullCrossings = 256;
};

} // namespace
} // namespace gilab

GILAB_PLUGIN(gilab::describe<gilab::ParticleTracer>(
    "ptracer",
    "Mitsuba 3's particle tracer: light paths connected to the sensor at every smooth hit.",
    gilab::kParams))
