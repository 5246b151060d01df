// Each configuration of a comparison renders in its own `gilab render` process: a crash or an
// error in one is a row of the report, not the end of the run, and the kernel measures its
// CPU time and peak memory exactly.
#pragma once

#include <string>
#include <vector>

namespace gilab {

struct ChildResult {
    int exit_code = -1; // 128 + N when killed by signal N
    double wall_seconds = 0;
    double cpu_seconds = 0; // user + system, all threads
    double peak_rss_mib = 0;
    std::string last_error; // the last line of its stderr, when it failed
};

// Runs this executable with `args`, stdout and stderr into `log_path`.
ChildResult run_self(const std::vector<std::string>& args, const std::string& log_path);

} // namespace gilab
