// An integrator that throws inside render_tile: the host must report it by name and exit
// cleanly, writing nothing. `only_tile` makes it throw on that tile alone: under mpirun, on the
// one rank that renders it.
#include <gilab/plugin.hpp>

#include <stdexcept>

namespace {
const gl_param_def kParams[] = {
    {"only_tile", GL_PARAM_INT, "-1", -1, 1 << 20, "throw on this tile only (-1: every tile)"}};
class Throws final : public gilab::Integrator {
  public:
    Throws(gilab::Host, gilab::Params p) : only_tile_(int(p.get_int("only_tile"))) {}
    void render_tile(const gl_tile& tile, uint32_t, uint32_t) override {
        if (only_tile_ < 0 || tile.index == uint32_t(only_tile_))
            throw std::runtime_error("boom in render_tile");
    }

  private:
    int only_tile_;
};
} // namespace

GILAB_PLUGIN(gilab::describe<Throws>("throws", "Throws while rendering.", kParams))
