// Runs an integrator plugin over a scene: validates its parameters against its schema, builds
// the acceleration structure and film, schedules tiles in passes, reports progress.
#pragma once

#include "plugins/registry.hpp"
#include "render/film.hpp"
#include "render/scene.hpp"

#include <atomic>
#include <map>
#include <memory>
#include <optional>
#include <string>

namespace gilab {

struct RenderOptions {
    int threads = 0; // 0: all cores
    bool allow_unused = false;
    bool progress = false; // draw a progress bar on stderr
    const std::atomic<bool>* cancel = nullptr;
    double time_budget = 0; // > 0: render passes until this many seconds are spent
    bool debug_nan = false; // print every kept report of a non-finite sample
};

struct RenderResult {
    Image image;
    Image variance; // per-pixel variance of the mean
    double seconds = 0;
    uint64_t rays = 0;
    uint32_t spp_done = 0;
    bool cancelled = false;
    uint64_t nonfinite = 0;
    std::string nonfinite_report;
    std::vector<std::string> nonfinite_samples; // the first ones the integrator reported
    std::map<std::string, double> stats;        // reported by the integrator
    std::vector<std::pair<std::string, std::string>> params; // effective integrator parameters
    std::string integrator;
    std::vector<std::pair<std::string, Image>> aux; // auxiliary images by name
};

RenderResult render(const Scene& scene, const PluginRegistry& plugins, const RenderOptions& opts);

} // namespace gilab
