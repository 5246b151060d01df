// `direct`: Mitsuba 3's direct illumination integrator. At the camera ray's first hit it takes
// emitter_samples samples of the emitters and bsdf_samples samples of the BSDF, combined by the
// power heuristic for those counts; emitters seen directly are added unless hidden, and hidden
// area emitters are looked through, as Mitsuba does. No indirect light.
// In participating media the camera ray's first scattering event is drawn by the host's delta
// tracking and may be a medium vertex, shaded the same way with its phase function; every
// segment carries its transmittance. Null boundaries are looked through: the light the camera
// sees through one is the next event's direct light times its null transmission, and a BSDF
// sample of a null lobe is that light, already counted, so it adds nothing. This is volpath
// with max_depth 2.
#include <gilab/media.hpp>
#include <gilab/mis.hpp>
#include <gilab/plugin.hpp>

#include <stdexcept>

namespace gilab {
namespace {

const gl_param_def kParams[] = {
    {"shading_samples", GL_PARAM_INT, "1", 0, 1e6,
     "Sets both emitter_samples and bsdf_samples where they are not given."},
    {"emitter_samples", GL_PARAM_INT, "-1", -1, 1e6,
     "Samples of the emitters per camera sample; -1: shading_samples."},
    {"bsdf_samples", GL_PARAM_INT, "-1", -1, 1e6,
     "Samples of the BSDF per camera sample; -1: shading_samples."},
    {"hide_emitters", GL_PARAM_BOOL, "false", 0, 1,
     "Hide emitters that the camera sees directly (area emitters are looked through)."},
};

class Direct final : public Integrator {
  public:
    Direct(Host host, Params p)
        : host_(host), hide_emitters_(p.get_bool("hide_emitters")), media_(host_.has_media()) {
        int shading = int(p.get_int("shading_samples"));
        n_emitter_ = int(p.get_int("emitter_samples"));
        n_bsdf_ = int(p.get_int("bsdf_samples"));
        if (n_emitter_ < 0) n_emitter_ = shading;
        if (n_bsdf_ < 0) n_bsdf_ = shading;
        if (n_emitter_ + n_bsdf_ == 0)
            throw std::runtime_error("direct needs at least one emitter or BSDF sample");
    }

    void render_tile(const gl_tile& tile, uint32_t first, uint32_t count) override {
        render_pixels(host_, tile, first, count, [&](const Ray& ray, gl_sampler& smp, Vec2 film) {
            return radiance(ray, smp, film);
        });
    }

  private:
    static constexpr int kMaxSkipped = 64;    // hidden area emitters looked through, at most
    static constexpr int kMaxCrossings = 256; // null boundaries looked through, at most

    // Where the direct light is gathered: a surface hit, or a point in a medium.
    struct Shading {
        gl_point here;
        const gl_hit* hit; // null in a medium
        int32_t medium;    // the medium the ray arrived in
        Vec3 wo;
    };
    int32_t medium_toward(const Shading& sh, Vec3 wi) const {
        return sh.hit ? host_.medium_after(*sh.hit, wi, sh.medium) : sh.medium;
    }

    Color radiance(Ray ray, gl_sampler& smp, Vec2 film) const {
        Color L(0.f), beta(1.f);
        int32_t medium = host_.sensor_medium();
        for (int k = 0, skipped = 0; k < kMaxCrossings; ++k) {
            Segment seg = trace_segment(host_, ray, medium, smp, beta);
            if (seg.scattered) {
                Shading sh{seg.at, nullptr, medium, -ray.dir};
                return L + beta * shade(sh, true, smp, film);
            }
            const gl_hit& hit = seg.hit;
            if (is_black(beta)) break;
            if (!seg.found) {
                int32_t env;
                if (!hide_emitters_) L += beta * host_.environment(ray.dir, &env);
                break;
            }
            if (hide_emitters_ && hit.emitter >= 0 && skipped++ < kMaxSkipped) {
                ray = host_.spawn(hit, ray.dir); // looked through, as Mitsuba does
                continue;
            }
            Vec3 wo = -ray.dir;
            if (hit.emitter >= 0 && !hide_emitters_) L += beta * host_.emitter_eval(hit, wo);
            Shading sh{point_of(hit), &hit, medium, wo};
            L += beta * shade(sh, (host_.bsdf_flags(hit) & GL_BSDF_SMOOTH) != 0, smp, film);
            if (!media_) break;
            beta *= host_.bsdf_null_transmission(hit, wo);
            if (is_black(beta)) break;
            medium = host_.medium_after(hit, ray.dir, medium);
            ray = host_.spawn(hit, ray.dir);
        }
        return L;
    }

    // The direct light at sh: emitter samples where a smooth lobe can take them, and BSDF or
    // phase-function samples.
    Color shade(const Shading& sh, bool smooth, gl_sampler& smp, Vec2 film) const {
        Color L(0.f);
        if (smooth)
            for (int i = 0; i < n_emitter_; ++i)
                L += host_.checked(emitter_sample(sh, smp), film, 2, "emitter sample");
        for (int i = 0; i < n_bsdf_; ++i)
            L += host_.checked(bsdf_sample(sh, smp), film, 2, "bsdf sample");
        return L;
    }

    Color emitter_sample(const Shading& sh, gl_sampler& smp) const {
        float u_pick = host_.next_1d(smp);
        Vec2 u = host_.next_2d(smp);
        gl_emitter_sample ls;
        if (host_.emitter_count() == 0 || !host_.sample_emitter(sh.here, u_pick, u, ls) ||
            !(ls.pdf > 0.f))
            return Color(0.f);
        Vec3 wi = to_vec(ls.wi);
        float pdf;
        Color f;
        if (sh.hit) {
            f = host_.bsdf_eval_pdf(*sh.hit, sh.wo, wi, GL_MODE_RADIANCE, pdf);
        } else {
            pdf = host_.phase_eval(sh.medium, sh.wo, wi);
            f = Color(pdf);
        }
        if (is_black(f)) return Color(0.f);
        Color tr = host_.transmittance(sh.here, ls.at, medium_toward(sh, wi), smp);
        if (is_black(tr)) return Color(0.f);
        bool delta = ls.flags & (GL_EMITTER_DELTA_POSITION | GL_EMITTER_DELTA_DIRECTION);
        // a delta emitter is reached by this strategy only: each of the n samples counts 1/n
        float w = delta ? 1.f : power_heuristic(n_emitter_, ls.pdf, n_bsdf_, pdf);
        return f * tr * to_color(ls.weight) * (w / float(n_emitter_));
    }

    Color bsdf_sample(const Shading& sh, gl_sampler& smp) const {
        float u_lobe = host_.next_1d(smp);
        Vec2 u = host_.next_2d(smp);
        Vec3 wi;
        Color weight(1.f);
        float pdf;
        bool delta = false;
        Ray ray;
        if (sh.hit) {
            gl_bsdf_sample bs;
            if (!host_.bsdf_sample(*sh.hit, sh.wo, u_lobe, u, bs)) return Color(0.f);
            if (media_ && (bs.flags & GL_BSDF_NULL)) return Color(0.f); // radiance() has it
            wi = to_vec(bs.wi);
            weight = to_color(bs.weight);
            pdf = bs.pdf;
            delta = (bs.flags & GL_BSDF_DELTA) != 0;
            ray = host_.spawn(*sh.hit, wi);
        } else {
            if (!host_.phase_sample(sh.medium, sh.wo, u_lobe, u, wi, pdf)) return Color(0.f);
            ray = {to_vec(sh.here.p), wi, 0.f, kInfinity};
        }
        LightFound lf = first_light(host_, ray, medium_toward(sh, wi), smp, media_);
        if (lf.emitter < 0 || is_black(lf.L)) return Color(0.f);
        float em_pdf = delta ? 0.f : host_.emitter_pdf(lf.emitter, sh.here, lf.at);
        float w = delta ? 1.f : power_heuristic(n_bsdf_, pdf, n_emitter_, em_pdf);
        return weight * lf.L * (w / float(n_bsdf_));
    }

    Host host_;
    bool hide_emitters_;
    bool media_; // the scene has participating media
    int n_emitter_ = 1, n_bsdf_ = 1;
};

} // namespace
} // namespace gilab

GILAB_PLUGIN(gilab::describe<gilab::Direct>(
    "direct",
    "Mitsuba 3's direct illumination: emitter and BSDF samples at the first hit, combined by MIS.",
    gilab::kParams))
