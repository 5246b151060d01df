// Runs an integrator plugin over a scene: validates its parameters against its schema, builds
// the acceleration structure and film, schedules tiles in passes, reports progress.
#pragma once

#include "model/scene.hpp"
#include "plugin_registry/registry.hpp"
#include "render/film.hpp"

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace gilab {

class Cluster;

struct RenderOptions {
    int threads = 0; // 0: all cores
    bool allow_unused = false;
    bool progress = false; // draw a progress bar on stderr
    const std::atomic<bool>* cancel = nullptr;
    double time_budget = 0; // > 0: render passes until this many seconds are spent
    bool debug_nan = false; // print every kept report of a non-finite sample
    // A distributed render: every rank renders its own tiles of every pass (Cluster::share_owner)
    // and the result is whole at rank 0 alone. Null or one rank: this process renders it all.
    Cluster* cluster = nullptr;
    // Whether RenderResult::variance is wanted; without it, it is left empty, an integrator
    // that does not splat renders in fewer, longer passes (the splats' batch variance needs
    // 64), and a distributed render with splats skips the reduction at rank 0 after every pass.
    bool variance = true;
    // What a caller renders differently from the scene, without loading it again (the Python
    // module): the integrator (checked by the caller with check_integrator_fits), spp, seed.
    const IntegratorDesc* integrator = nullptr;
    std::optional<int> spp;
    std::optional<uint64_t> seed;
    // Called on the rendering thread after each pass of a render in one process: the spp done,
    // the spp asked for (0 under a time budget) and a function that develops the image so far.
    std::function<void(uint32_t done, uint32_t total, const std::function<Image()>& develop)>
        on_pass;
};

struct RenderResult {
    Image image;
    Image variance; // per-pixel variance of the mean (RenderOptions::variance)
    double seconds = 0;
    uint64_t rays = 0;
    uint32_t spp_done = 0;
    uint32_t passes = 0;    // film passes rendered (RenderOptions::variance decides their length)
    bool cancelled = false; // by this process, or in a distributed render by any rank
    uint64_t nonfinite = 0;
    std::string nonfinite_report;
    std::vector<std::string> nonfinite_samples; // the first ones the integrator reported
    std::map<std::string, double> stats;        // reported by the integrator
    std::vector<std::pair<std::string, std::string>> params; // effective integrator parameters
    std::string integrator;
    std::string ray_kernels; // which Embree kernels the batches went to (RayKernels::describe)
    std::vector<std::pair<std::string, Image>> aux; // auxiliary images by name
};

// One frame with a new integrator instance.
RenderResult render(const Scene& scene, const PluginRegistry& plugins, const RenderOptions& opts);

// What differs from the previous frame of an animation: only these emitters (anything else
// differing makes the host start over with a new instance).
struct SceneChange {
    uint32_t frame = 1;
    std::vector<int32_t> moved_emitters;
};

struct RenderContext;
class Accel;
class Sampler;

// An integrator instance that lives across the frames of an animation (gilab animate): each
// frame gets a new acceleration structure, film and context, and the instance is told what
// changed (gl_integrator_desc.scene_changed) when it can take it, else created anew.
// Render sessions and integrator instances alive in this process: for tests that a cancelled
// or failed render (from Python, say) leaves nothing behind.
struct LiveCounts {
    int sessions = 0, instances = 0;
};
LiveCounts live_counts();

class RenderSession {
  public:
    RenderSession(const PluginRegistry& plugins, const RenderOptions& opts);
    ~RenderSession();
    RenderSession(const RenderSession&) = delete;
    RenderSession& operator=(const RenderSession&) = delete;

    // change: null for a first (or independent) frame.
    RenderResult render_frame(const Scene& scene, const SceneChange* change);
    bool kept_instance() const { return kept_; } // the last frame updated the instance

  private:
    void destroy_instance();

    const PluginRegistry& plugins_;
    RenderOptions opts_;
    const RegisteredIntegrator* reg_ = nullptr;
    void* self_ = nullptr;
    bool kept_ = false;
    std::unique_ptr<Accel> accel_;
    std::unique_ptr<Film> film_;
    std::unique_ptr<Sampler> sampler_;
    RenderContext* ctx_ = nullptr; // lives in ctx_storage_, at a fixed address
    alignas(64) unsigned char ctx_storage_[4096];
};

} // namespace gilab
