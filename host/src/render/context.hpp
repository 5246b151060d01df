// The host side of gl_host_api: one RenderContext per render, reached through api.ctx.
#pragma once

#include "model/scene.hpp"
#include "render/accel.hpp"
#include "render/film.hpp"
#include "render/lanes_api.hpp"
#include "render/sampler.hpp"

#include <gilab/gilab_api.h>

#include <atomic>
#include <map>
#include <mutex>
#include <string>

namespace gilab {

struct RenderContext {
    RenderContext(const Scene& scene, const Accel& accel, Film& film, const Sampler& sampler,
                  uint32_t spp, const std::atomic<bool>* cancel);

    const Scene& scene;
    const Accel& accel;
    Film& film;
    const Sampler& sampler;
    const std::atomic<bool>* cancel_flag;
    std::atomic<bool> failed{false};
    std::atomic<uint64_t> rays{0}; // folded in by the scheduler from thread_ray_count()
    int max_threads = 0;           // --threads (0: all cores)
    gl_host_api api{};
    LaneTables lanes; // what the vectorized lanes queries read

    std::mutex stats_mutex;
    std::map<std::string, double> stats;

    // report_nonfinite: the first few, described, in the order they arrived
    static constexpr size_t kNonfiniteKept = 10;
    std::string integrator;
    std::mutex nonfinite_mutex;
    std::vector<std::string> nonfinite_samples;
    uint64_t nonfinite_reports = 0;
};

// gl_host_api's media entries (medium_api.cpp), for the scene's media.
void install_medium_queries(gl_host_api& h, const Scene& scene);

// Rays cast by this thread so far; the scheduler folds the deltas into the render's total.
uint64_t& thread_ray_count();

} // namespace gilab
