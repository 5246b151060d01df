// An integrator that throws inside render_tile: the host must report it by name and exit
// cleanly, writing nothing.
#include <gilab/plugin.hpp>

#include <stdexcept>

namespace {
const gl_param_def kNoParams[] = {{"unused", GL_PARAM_BOOL, "false", 0, 1, "no meaning"}};
class Throws final : public gilab::Integrator {
  public:
    Throws(gilab::Host, gilab::Params) {}
    void render_tile(const gl_tile&, uint32_t, uint32_t) override {
        throw std::runtime_error("boom in render_tile");
    }
};
} // namespace

GILAB_PLUGIN(gilab::describe<Throws>("throws", "Throws while rendering.", kNoParams))
