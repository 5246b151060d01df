// SPDX-License-Identifier: Apache-2.0
// `ao_cpp`: ambient occlusion with gilab's C++ SDK. A camera ray's hit is white where the
// cosine-weighted hemisphere around its shading normal is open: the value is the fraction of
// `samples` directions that travel `max_distance` (the scene's diameter by default) without
// hitting anything. Emitters and BSDFs play no part.
#include <gilab/plugin.hpp>
#include <gilab/sampling.hpp>

namespace {

using gilab::Color;
using gilab::Vec3;

const gl_param_def kParams[] = {
    {"samples", GL_PARAM_INT, "1", 1, 1e6, "Occlusion rays per camera ray."},
    {"max_distance", GL_PARAM_FLOAT, "-1", -1, 1e30,
     "Occluders farther than this do not count; -1: the scene's diameter."},
};

class AmbientOcclusion final : public gilab::Integrator {
  public:
    AmbientOcclusion(gilab::Host host, gilab::Params p)
        : host_(host), samples_(int(p.get_int("samples"))),
          max_distance_(float(p.get_float("max_distance"))) {
        if (max_distance_ <= 0.f) {
            gl_vec3 lo, hi;
            host_.api()->scene_bounds(host_.api()->ctx, &lo, &hi);
            max_distance_ = glm::length(gilab::to_vec(hi) - gilab::to_vec(lo));
        }
    }

    void render_tile(const gl_tile& tile, uint32_t first, uint32_t count) override {
        gilab::render_pixels_from_hits(
            host_, tile, first, count,
            [&](const gilab::Ray&, Color weight, const gl_hit& hit, bool found, gl_sampler& smp,
                gilab::Vec2) { return found ? weight * open_fraction(hit, smp) : Color(0.f); });
    }

  private:
    float open_fraction(const gl_hit& hit, gl_sampler& smp) const {
        gilab::Frame frame(gilab::to_vec(hit.ns));
        gl_point from = gilab::point_of(hit);
        int open = 0;
        for (int i = 0; i < samples_; ++i) {
            Vec3 w = frame.to_world(gilab::square_to_cosine_hemisphere(host_.next_2d(smp)));
            gl_point to{
                gilab::to_gl(gilab::to_vec(hit.p) + max_distance_ * w), {0, 0, 0}, {0, 0, 0}};
            if (!host_.occluded(from, to)) ++open;
        }
        return float(open) / float(samples_);
    }

    gilab::Host host_;
    int samples_;
    float max_distance_;
};

} // namespace

GILAB_PLUGIN(gilab::describe<AmbientOcclusion>("ao_cpp",
                                               "Ambient occlusion (the out-of-tree C++ example).",
                                               kParams))
