// `direct`: Mitsuba 3's direct illumination integrator. At the camera ray's first hit it takes
// emitter_samples samples of the emitters and bsdf_samples samples of the BSDF, combined by the
// power heuristic for those counts; emitters seen directly are added unless hidden, and hidden
// area emitters are looked through, as Mitsuba does. No indirect light.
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
    Direct(Host host, Params p) : host_(host), hide_emitters_(p.get_bool("hide_emitters")) {
        refuse_media(host_, "direct");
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
    static constexpr int kMaxSkipped = 64; // hidden area emitters looked through, at most

    Color radiance(Ray ray, gl_sampler& smp, Vec2 film) const {
        gl_hit hit;
        bool found = host_.intersect(ray, hit);
        for (int k = 0; found && hide_emitters_ && hit.emitter >= 0 && k < kMaxSkipped; ++k) {
            ray = host_.spawn(hit, ray.dir);
            found = host_.intersect(ray, hit);
        }
        if (!found) {
            int32_t env;
            return hide_emitters_ ? Color(0.f) : host_.environment(ray.dir, &env);
        }
        Vec3 wo = -ray.dir;
        Color L(0.f);
        if (hit.emitter >= 0 && !hide_emitters_) L += host_.emitter_eval(hit, wo);
        if (host_.bsdf_flags(hit) & GL_BSDF_SMOOTH)
            for (int i = 0; i < n_emitter_; ++i)
                L += host_.checked(emitter_sample(hit, wo, smp), film, 2, "emitter sample");
        for (int i = 0; i < n_bsdf_; ++i)
            L += host_.checked(bsdf_sample(hit, wo, smp), film, 2, "bsdf sample");
        return L;
    }

    Color emitter_sample(const gl_hit& hit, Vec3 wo, gl_sampler& smp) const {
        float u_pick = host_.next_1d(smp);
        Vec2 u = host_.next_2d(smp);
        gl_point here = point_of(hit);
        gl_emitter_sample ls;
        if (host_.emitter_count() == 0 || !host_.sample_emitter(here, u_pick, u, ls) ||
            !(ls.pdf > 0.f))
            return Color(0.f);
        float bsdf_pdf;
        Color f = host_.bsdf_eval_pdf(hit, wo, to_vec(ls.wi), GL_MODE_RADIANCE, bsdf_pdf);
        if (is_black(f) || host_.occluded(here, ls.at)) return Color(0.f);
        bool delta = ls.flags & (GL_EMITTER_DELTA_POSITION | GL_EMITTER_DELTA_DIRECTION);
        // a delta emitter is reached by this strategy only: each of the n samples counts 1/n
        float w = delta ? 1.f : power_heuristic(n_emitter_, ls.pdf, n_bsdf_, bsdf_pdf);
        return f * to_color(ls.weight) * (w / float(n_emitter_));
    }

    Color bsdf_sample(const gl_hit& hit, Vec3 wo, gl_sampler& smp) const {
        float u_lobe = host_.next_1d(smp);
        Vec2 u = host_.next_2d(smp);
        gl_bsdf_sample bs;
        if (!host_.bsdf_sample(hit, wo, u_lobe, u, bs)) return Color(0.f);
        bool delta = (bs.flags & GL_BSDF_DELTA) != 0;
        Ray ray = host_.spawn(hit, to_vec(bs.wi));
        gl_point here = point_of(hit);
        gl_hit next;
        Color le;
        float em_pdf = 0.f;
        if (host_.intersect(ray, next)) {
            if (next.emitter < 0) return Color(0.f);
            le = host_.emitter_eval(next, -ray.dir);
            if (!delta) em_pdf = host_.emitter_pdf(next.emitter, here, point_of(next));
        } else {
            int32_t env = -1;
            le = host_.environment(ray.dir, &env);
            if (env < 0) return Color(0.f);
            gl_point far{to_gl(to_vec(here.p) + ray.dir), {0, 0, 0}, {0, 0, 0}};
            if (!delta) em_pdf = host_.emitter_pdf(env, here, far);
        }
        float w = delta ? 1.f : power_heuristic(n_bsdf_, bs.pdf, n_emitter_, em_pdf);
        return to_color(bs.weight) * le * (w / float(n_bsdf_));
    }

    Host host_;
    bool hide_emitters_;
    int n_emitter_ = 1, n_bsdf_ = 1;
};

} // namespace
} // namespace gilab

GILAB_PLUGIN(gilab::describe<gilab::Direct>(
    "direct",
    "Mitsuba 3's direct illumination: emitter and BSDF samples at the first hit, combined by MIS.",
    gilab::kParams))
