// How the ranks of a distributed run agree before they render: each runs the same set-up (load
// the scene, the plugin, check the output), and they go on only if it worked on all of them
// and all were started with the same inputs; otherwise rank 0 says which rank failed and why,
// and every rank exits. After this point a failure on one rank ends the run (fail_run).
#pragma once

#include "dist/cluster.hpp"

#include <functional>
#include <string>
#include <vector>

namespace gilab {

// The line a command prints for an exception: a SceneError as "file:line: error: ...", any
// other as "gilab: error: ...".
std::string error_line(const std::exception& e);

// A digest of what a rank renders: its arguments and the content of the given files.
std::string inputs_digest(const std::vector<std::string>& args,
                          const std::vector<std::string>& files);
// What a set-up returns to agree on: the inputs' digest when there are ranks to compare it
// with; a single process does not read the scene's files again (110 MB for a kitchen).
inline std::string setup_digest(const Cluster& cluster, const std::vector<std::string>& args,
                                const std::vector<std::string>& files) {
    return cluster.size() > 1 ? inputs_digest(args, files) : std::string();
}

// Runs `setup`, then agrees: true on every rank when it returned on every rank with the same
// digest; false on every rank otherwise, rank 0 having printed the failures (once when every
// rank failed alike, else each with the rank named). The digest is what `setup` returns.
bool agree_on_setup(Cluster& cluster, const std::function<std::string()>& setup);

// After the set-up of a distributed run: prints the failure with this rank named, and ends
// every rank of the run.
[[noreturn]] void fail_run(Cluster& cluster, const std::string& line);

} // namespace gilab
