// The host's one parallel loop. Normally TBB; in ThreadSanitizer builds (GILAB_TSAN) plain
// std::threads, because TBB's own synchronization lives in libtbb.so, which is not
// instrumented: TSan would report its task handoffs as races and hide nothing of ours behind
// them. The bodies, and so every access of gilab's own code, are the same in both.
#pragma once

#include <cstddef>

#ifdef GILAB_TSAN
#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>
#else
#include <tbb/parallel_for.h>
#endif

namespace gilab {

// body(begin, end) over [0, count) in chunks; `max_threads` 0: all cores.
template <class Body> void parallel_for_chunks(size_t count, int max_threads, Body&& body) {
#ifdef GILAB_TSAN
    size_t workers = max_threads > 0 ? size_t(max_threads)
                                     : std::max<size_t>(1, std::thread::hardware_concurrency());
    std::atomic<size_t> next{0};
    auto run = [&] {
        for (size_t i; (i = next.fetch_add(1)) < count;)
            body(i, i + 1);
    };
    std::vector<std::thread> pool;
    for (size_t t = 1; t < std::min(workers, count); ++t)
        pool.emplace_back(run);
    run();
    for (std::thread& t : pool)
        t.join();
#else
    (void)max_threads; // TBB follows the render's tbb::global_control
    tbb::parallel_for(tbb::blocked_range<size_t>(0, count),
                      [&](const tbb::blocked_range<size_t>& r) { body(r.begin(), r.end()); });
#endif
}

// TBB opens libraries on its first parallel loop: tbbmalloc, its thread pool's libirml, and a
// look for OpenMP's libiomp5. Done before another thread loads libraries (the image module,
// beside the render), so that the render's first loop does not wait for the dynamic loader's
// lock that thread holds.
inline void open_parallel_runtime() {
    parallel_for_chunks(2, 0, [](size_t, size_t) {});
}

} // namespace gilab
