// `gilab compare`: renders a scene with several integrator configurations (sweeps, time
// budgets, repeats), measures each against a reference and writes a report folder.
#pragma once

#include "compare/metrics.hpp"
#include "compare/trade.hpp"
#include "io/image_io.hpp"

#include <atomic>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace gilab {

struct CompareArgs {
    std::string scene;
    std::vector<std::string> integrators; // sweeps, see sweep.hpp
    std::string reference;                // EXR; empty: render one (cached)
    std::string reference_variance;
    std::string reference_integrator = "bdpt";
    double reference_time = 60;
    std::string cache_dir;    // empty: $XDG_CACHE_HOME/gilab, else ~/.cache/gilab
    std::string time_budgets; // "1,2,4": each configuration once per budget
    int repeat = 1;
    double target_rel_mse = 0; // equal-error summary level; 0: the level every family reaches
    double equal_time = 0;     // equal-time summary time; 0: the time every family has a result
    std::string output;
    std::vector<std::string> defines;
    std::vector<std::string> search_dirs; // -a
    int spp = 0;
    int threads = 0;
    int64_t seed = -1;
    std::vector<std::string> plugin_paths;
    DisplayOptions display;
    bool quiet = false;
};

struct Spread {
    double median = 0, min = 0, max = 0;
};

struct CompareRow {
    std::string id;     // file stem in images/ and errors/
    std::string family; // integrator type
    std::string spec;   // --integrator value
    std::string label;
    double time_budget = 0; // seconds; 0: the scene's (or --spp) sample count
    bool ok = false;
    std::string failure;
    uint64_t spp = 0, rays = 0;
    Spread render_seconds, wall_seconds, cpu_seconds;
    double peak_rss_mib = 0;
    ImageError error;
    int rank = 0;     // of a distributed run (mpirun); 0 otherwise
    std::string host; // where it ran
};

struct ReferenceInfo {
    std::string source; // "file", "cache" or "rendered"
    std::string path;
    std::string integrator;
    double seconds = 0;
    uint64_t spp = 0;
    int64_t seed = -1; // its sampler's (-1: not recorded); never the measured renders'
    bool has_variance = false;
};

struct CompareReport {
    std::string scene;
    std::string command;
    ReferenceInfo reference;
    std::vector<CompareRow> rows;
    std::vector<TradeFamily> families;
    double target_rel_mse = 0, equal_time = 0;
    std::vector<std::string> equal_error_summary, equal_time_summary;
    bool interrupted = false;
};

class Cluster;

// Returns the process exit code: 0 when the report was written (even when some configurations
// failed; they are rows of the report), 130 when interrupted, 1 when the set-up failed (after
// printing why). Under mpirun the ranks share the rows out (row i on rank i mod N), rank 0
// renders the reference once, and the rows' images come back to rank 0, which writes the
// report: the folder needs to be on rank 0's host only.
int run_compare(const CompareArgs& args, const std::string& command_line,
                const std::atomic<bool>& cancel, Cluster& cluster);

// The cache key of a rendered reference: FNV-1a over the content of every scene file, the
// defines and the reference's integrator, time, and gilab's version.
std::string reference_cache_key(const std::vector<std::string>& files,
                                const std::map<std::string, std::string>& defines,
                                const std::string& integrator, double seconds);

} // namespace gilab
