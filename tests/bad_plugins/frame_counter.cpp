// Counts the scene_changed calls of its instance: every pixel is (updates, emitters moved in
// the last update, frame of the last update). For gilab animate's protocol tests.
#include <gilab/plugin.hpp>

namespace {
const gl_param_def kNoParams[] = {{"unused", GL_PARAM_BOOL, "false", 0, 1, "no meaning"}};
class FrameCounter final : public gilab::Integrator {
  public:
    FrameCounter(gilab::Host host, gilab::Params) : host_(host) {}
    void scene_changed(const gl_scene_change& c) {
        ++updates_;
        moved_ = float(c.moved_emitter_count);
        frame_ = float(c.frame);
    }
    void render_tile(const gl_tile& tile, uint32_t first, uint32_t count) override {
        gilab::render_pixels(host_, tile, first, count, [&](const gilab::Ray&, gl_sampler&, auto) {
            return gilab::Color(float(updates_), moved_, frame_);
        });
    }

  private:
    gilab::Host host_;
    int updates_ = 0;
    float moved_ = 0, frame_ = 0;
};
} // namespace

GILAB_PLUGIN(gilab::describe<FrameCounter>("frame_counter", "Counts scene_changed calls.",
                                           kNoParams))
