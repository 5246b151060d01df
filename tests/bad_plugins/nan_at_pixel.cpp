// An integrator whose estimate is NaN at pixel (3, 2), at path depth 4: what --debug-nan must
// find and name. Every other pixel gets 1.
#include <gilab/plugin.hpp>

#include <limits>

namespace {
const gl_param_def kNoParams[] = {{"unused", GL_PARAM_BOOL, "false", 0, 1, "no meaning"}};
class NanAtPixel final : public gilab::Integrator {
  public:
    NanAtPixel(gilab::Host host, gilab::Params) : host_(host) {}
    void render_tile(const gl_tile& tile, uint32_t first, uint32_t count) override {
        gilab::render_pixels(
            host_, tile, first, count, [&](const gilab::Ray&, gl_sampler&, gilab::Vec2 film) {
                bool bad = int(film.x) == 3 && int(film.y) == 2;
                gilab::Color c(bad ? std::numeric_limits<float>::quiet_NaN() : 1.f);
                return host_.checked(c, film, 4, "made-up term");
            });
    }

  private:
    gilab::Host host_;
};
} // namespace

GILAB_PLUGIN(gilab::describe<NanAtPixel>("nan_at_pixel", "NaN at pixel (3, 2), depth 4.",
                                         kNoParams))
