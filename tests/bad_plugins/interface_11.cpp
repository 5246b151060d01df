// A plugin that says it was built for interface 11, before media: the host must refuse it a
// scene with a <medium> rather than let it render the medium as vacuum.
#include <gilab/plugin.hpp>

namespace {
const gl_param_def kNoParams[] = {{"unused", GL_PARAM_BOOL, "false", 0, 1, "no meaning"}};
class Black final : public gilab::Integrator {
  public:
    Black(gilab::Host host, gilab::Params) : host_(host) {}
    void render_tile(const gl_tile& tile, uint32_t first, uint32_t count) override {
        gilab::render_pixels(host_, tile, first, count, [](const gilab::Ray&, gl_sampler&, auto) {
            return gilab::Color(0.f);
        });
    }

  private:
    gilab::Host host_;
};
} // namespace

GILAB_EXPORT uint32_t gilab_plugin_api_version(void) { return 11u; }
GILAB_EXPORT int gilab_plugin_register(gl_registry* registry) {
    static const gl_integrator_desc desc =
        gilab::describe<Black>("interface_11", "Black, built for interface 11.", kNoParams);
    return registry->register_integrator(registry->ctx, &desc);
}
