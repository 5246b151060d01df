#include "dist/agreement.hpp"

#include "util/digest.hpp"
#include "util/error.hpp"

#include <cstdio>
#include <cstdlib>

namespace gilab {

std::string error_line(const std::exception& e) {
    if (dynamic_cast<const SceneError*>(&e)) return e.what();
    return std::string("gilab: error: ") + e.what();
}

std::string inputs_digest(const std::vector<std::string>& args,
                          const std::vector<std::string>& files) {
    Digest d;
    const std::string end(1, '\xff'); // no argument or path holds it: ends each string
    for (const std::string& a : args)
        d.add(a).add(end);
    for (const std::string& f : files)
        d.add(f).add(end).add_file(f).add(end);
    return d.hex();
}

bool agree_on_setup(Cluster& cluster, const std::function<std::string()>& setup) {
    std::string mine; // "ok DIGEST" or "failed LINE"
    try {
        mine = "ok " + setup();
    } catch (const std::exception& e) {
        mine = "failed " + error_line(e);
    }
    if (cluster.size() < 2) {
        if (mine.rfind("failed ", 0) == 0) std::fprintf(stderr, "%s\n", mine.c_str() + 7);
        return mine.rfind("ok ", 0) == 0;
    }
    std::vector<std::string> all = cluster.gather(mine);
    std::string verdict; // empty: go on
    if (cluster.root()) {
        auto failed = [](const std::string& s) { return s.rfind("failed ", 0) == 0; };
        bool alike = true;
        for (const std::string& s : all)
            alike = alike && s == all[0];
        if (alike && failed(all[0])) verdict = all[0].substr(7) + "\n";
        for (size_t q = 0; q < all.size() && !alike; ++q) {
            std::string who =
                "gilab: rank " + std::to_string(q) + " of " + std::to_string(all.size()) + ": ";
            if (failed(all[q]))
                verdict += who + all[q].substr(7) + "\n";
            else if (!failed(all[0]) && all[q] != all[0])
                verdict += who + "was started with other arguments or scene files than rank 0 "
                                 "(every rank must render the same scene)\n";
        }
        std::fprintf(stderr, "%s", verdict.c_str());
    }
    cluster.broadcast(verdict);
    return verdict.empty();
}

void fail_run(Cluster& cluster, const std::string& line) {
    std::fprintf(stderr, "gilab: %s: %s\n", cluster.describe().c_str(), line.c_str());
    cluster.abort(1);
    std::abort(); // abort() does not return; for compilers that do not see it
}

} // namespace gilab
