#include "renderer.hpp"

#include "dist/cluster.hpp"
#include "render/accel.hpp"
#include "render/context.hpp"
#include "render/ray_kernels.hpp"
#include "render/sampler.hpp"
#include "util/error.hpp"
#include "util/log.hpp"

#include "util/parallel.hpp"
#include <tbb/global_control.h>

#include <unistd.h>
#include <xmmintrin.h>

#include <chrono>
#include <cstdio>
#include <new>

namespace gilab {

namespace {

using Clock = std::chrono::steady_clock;

double available_memory_bytes() {
    long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGE_SIZE);
    return pages > 0 && size > 0 ? double(pages) * double(size) : 1e12;
}

struct ErrorSink {
    std::mutex mutex;
    std::string message;
    gl_error_sink sink{this, [](void* c, const char* msg) {
                           auto* self = static_cast<ErrorSink*>(c);
                           std::lock_guard<std::mutex> lock(self->mutex);
                           if (self->message.empty()) self->message = msg ? msg : "error";
                       }};
};

class Progress {
  public:
    Progress(bool enabled, uint32_t spp, size_t tiles, double budget)
        : on_(enabled), spp_(spp), tiles_(tiles), budget_(budget) {}
    void tile_done(uint32_t spp_before, uint32_t pass_spp, uint64_t rays) {
        if (!on_) return;
        size_t done = ++done_tiles_;
        auto now = Clock::now();
        std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
        if (!lock.owns_lock() || now - last_ < std::chrono::milliseconds(200)) return;
        last_ = now;
        double elapsed = std::chrono::duration<double>(now - start_).count();
        double frac =
            budget_ > 0
                ? std::min(1.0, elapsed / budget_)
                : (spp_before + pass_spp * double(done % (tiles_ + 1)) / double(tiles_)) / spp_;
        double eta = frac > 0 ? elapsed * (1 - frac) / frac : 0;
        int width = 30, fill = int(frac * width);
        std::fprintf(stderr, "\r[%.*s%*s] %5.1f%%  spp %u/%u  %.1f Mrays/s  ETA %.0fs ", fill,
                     "##############################", width - fill, "", 100 * frac, spp_before,
                     spp_, elapsed > 0 ? rays / elapsed * 1e-6 : 0.0, eta);
    }
    void pass_done() { done_tiles_ = 0; }
    void finish() {
        if (on_) std::fprintf(stderr, "\r%*s\r", 90, "");
    }

  private:
    bool on_;
    uint32_t spp_;
    size_t tiles_;
    double budget_;
    std::atomic<size_t> done_tiles_{0};
    std::mutex mutex_;
    Clock::time_point start_ = Clock::now(), last_ = Clock::now() - std::chrono::seconds(1);
};

const RegisteredIntegrator& find_integrator(const Scene& scene, const IntegratorDesc& integrator,
                                            const PluginRegistry& plugins) {
    const RegisteredIntegrator* reg = plugins.find(integrator.type);
    if (!reg) {
        std::string names;
        for (const RegisteredIntegrator& r : plugins.integrators())
            names += std::string(names.empty() ? "" : ", ") + r.desc->name;
        throw SceneError(integrator.loc, "integrator \"" + integrator.type +
                                             "\" is not provided by any plugin (found: " +
                                             (names.empty() ? "none; check --plugin-path" : names) +
                                             "); --integrator TYPE overrides the scene's choice");
    }
    // Before interface 8, plugins took every sensor for a pinhole.
    if (reg->api_version < 8 && scene.camera.kind != Camera::Kind::Perspective)
        throw SceneError(integrator.loc,
                         "integrator \"" + integrator.type + "\" (from '" + reg->library +
                             "') was built for host interface " + std::to_string(reg->api_version) +
                             ", which knows pinhole sensors only; rebuild it to render a "
                             "thinlens or orthographic sensor");
    // Before interface 12, plugins could not see media: they would render them as vacuum.
    if (reg->api_version < 12 && !scene.media.empty())
        throw SceneError(integrator.loc,
                         "integrator \"" + integrator.type + "\" (from '" + reg->library +
                             "') was built for host interface " + std::to_string(reg->api_version) +
                             ", which knows no participating media; rebuild it to render a "
                             "scene with a <medium>");
    return *reg;
}

} // namespace

namespace {
std::atomic<int> g_live_sessions{0}, g_live_instances{0};
} // namespace

LiveCounts live_counts() { return {g_live_sessions.load(), g_live_instances.load()}; }

RenderSession::RenderSession(const PluginRegistry& plugins, const RenderOptions& opts)
    : plugins_(plugins), opts_(opts) {
    ++g_live_sessions;
}

RenderSession::~RenderSession() {
    destroy_instance();
    if (ctx_) ctx_->~RenderContext();
    --g_live_sessions;
}

void RenderSession::destroy_instance() {
    if (self_) {
        reg_->desc->destroy(self_);
        --g_live_instances;
    }
    self_ = nullptr;
}

RenderResult RenderSession::render_frame(const Scene& scene, const SceneChange* change) {
    const IntegratorDesc& integrator = opts_.integrator ? *opts_.integrator : scene.integrator;
    const RegisteredIntegrator& reg = find_integrator(scene, integrator, plugins_);
    ParamBlock params(*reg.desc, integrator, opts_.allow_unused);

    double need = Film::bytes_needed(scene.film);
    if (need > 0.8 * available_memory_bytes())
        throw Error("the film (" + std::to_string(scene.film.width) + "x" +
                    std::to_string(scene.film.height) + ") needs " +
                    std::to_string(int64_t(need / (1 << 20))) + " MiB, more than this machine has");

    std::optional<tbb::global_control> threads;
    if (opts_.threads > 0)
        threads.emplace(tbb::global_control::max_allowed_parallelism, size_t(opts_.threads));

    // An instance carries over only when it can be told what changed; otherwise a new one.
    bool keep = self_ && change && &reg == reg_ && reg.scene_changed();
    if (!keep) destroy_instance();
    reg_ = &reg;
    kept_ = keep;

    auto t0 = Clock::now();
    // The context is rebuilt in place: the instance keeps pointers to its api table.
    if (ctx_) ctx_->~RenderContext();
    ctx_ = nullptr;
    accel_ = std::make_unique<Accel>(scene);
    film_ = std::make_unique<Film>(scene.film);
    SamplerDesc sampling = scene.sampler;
    if (opts_.spp) sampling.sample_count = *opts_.spp;
    if (opts_.seed) sampling.seed = *opts_.seed;
    sampler_ = std::make_unique<Sampler>(sampling);
    uint32_t spp = uint32_t(sampling.sample_count);
    static_assert(sizeof(RenderContext) <= sizeof(ctx_storage_));
    ctx_ = new (ctx_storage_) RenderContext(scene, *accel_, *film_, *sampler_, spp, opts_.cancel);
    RenderContext& ctx = *ctx_;
    Film& film = *film_;
    ctx.integrator = reg.desc->name;
    ctx.max_threads = opts_.threads;

    ErrorSink err;
    const gl_integrator_desc& d = *reg.desc;
    if (keep) {
        gl_scene_change c{change->frame, uint32_t(change->moved_emitters.size()),
                          change->moved_emitters.data()};
        if (reg.scene_changed()(self_, &c, &err.sink) != GL_OK)
            throw Error("integrator '" + std::string(d.name) + "' failed to update for frame " +
                        std::to_string(change->frame) + ": " + err.message);
    } else {
        self_ = d.create(&ctx.api, params.set(), &err.sink);
        if (!self_) { // located at the scene's <integrator> when the scene chose it
            std::string m =
                "integrator '" + std::string(d.name) + "' could not be created: " + err.message;
            if (integrator.loc.file.empty()) throw Error(m);
            throw SceneError(integrator.loc, m);
        }
        ++g_live_instances;
        if (d.preprocess && d.preprocess(self_, &err.sink) != GL_OK)
            throw Error("integrator '" + std::string(d.name) +
                        "' failed in preprocess: " + err.message);
    }
    const RenderOptions& opts = opts_;
    void* self = self_;

    RenderResult res;
    res.integrator = d.name;
    res.params = params.describe();
    Cluster* cluster = opts.cluster && opts.cluster->size() > 1 ? opts.cluster : nullptr;
    auto mine = [&](size_t tile) {
        return !cluster || cluster->share_owner(tile) == cluster->rank();
    };
    size_t my_tiles = 0;
    for (size_t i = 0; i < film.tile_count(); ++i)
        my_tiles += mine(i);
    Progress progress(opts.progress, spp, my_tiles, opts.time_budget);
    // At least 64 passes when spp allows: the batch variance of splatting integrators needs
    // them, and their float splat buffers are summed into double after each. At most 16 spp a
    // pass: cancelling (Ctrl-C) waits for the tiles being rendered, which a 1M-spp render's
    // 15,625-spp passes made minutes. A time budget renders 1-spp passes until spent.
    bool timed = opts.time_budget > 0;
    uint32_t pass_spp = timed ? 1 : std::clamp<uint32_t>(spp / 64, 1, 16);
    // An integrator that did not splat in its first pass, when no variance is wanted, takes
    // 16-spp passes from then on: each pass ends at a barrier where a core idles, and merges the
    // film (64 1-spp passes cost 5 % of a 64-spp path render on peer-cbox).
    bool may_lengthen = !timed && !opts.variance && pass_spp < 16;
    uint32_t done = 0;
    bool cancelled = false;
    double pass_end_seconds = 0; // the film's pass merges (with a cluster, its reductions too)
    double wait_seconds = 0;     // waiting for the other ranks to finish their tiles
    // Whether to render another pass. Ranks decide together: any rank's cancel stops them all,
    // and a time budget is rank 0's clock, so that every rank renders the same passes.
    auto another_pass = [&] {
        bool more = !timed ? done < spp
                           : done == 0 || std::chrono::duration<double>(Clock::now() - t0).count() <
                                              opts.time_budget; // timed: at least one pass
        bool stop = ctx.api.cancelled(&ctx);
        if (cluster) {
            int64_t vote = stop ? 2 : cluster->root() && !more ? 1 : 0;
            vote = cluster->max_all(vote);
            stop = vote == 2;
            more = vote == 0;
        }
        cancelled = cancelled || stop;
        return more && !stop;
    };
    while (another_pass()) {
        uint32_t count = timed ? pass_spp : std::min(pass_spp, spp - done);
        parallel_for_chunks(film.tile_count(), opts.threads, [&](size_t begin, size_t end) {
            for (size_t i = begin; i < end; ++i) {
                if (!mine(i)) continue;
                if (ctx.api.cancelled(&ctx)) return;
                _mm_setcsr(_mm_getcsr() | 0x8040); // flush denormals to zero on every worker
                const Film::Tile& t = film.tile(i);
                gl_tile tile{uint32_t(t.x0), uint32_t(t.y0), uint32_t(t.x1),
                             uint32_t(t.y1), uint32_t(i),    t.block};
                uint64_t before = thread_ray_count();
                if (d.render_tile(self, &tile, done, count, &err.sink) != GL_OK) ctx.failed = true;
                ctx.rays += thread_ray_count() - before;
                progress.tile_done(done, count, ctx.rays.load());
            }
        });
        if (ctx.failed) break;
        if (cluster) { // the ranks meet: the time rank 0 waits is the others' extra work
            auto wait_start = Clock::now();
            cluster->max_all(0);
            wait_seconds += std::chrono::duration<double>(Clock::now() - wait_start).count();
        }
        auto end_pass_start = Clock::now();
        film.end_pass(count, cluster, opts.variance);
        pass_end_seconds += std::chrono::duration<double>(Clock::now() - end_pass_start).count();
        progress.pass_done();
        done += count;
        ++res.passes;
        if (opts.on_pass && !cluster)
            opts.on_pass(done, timed ? 0 : spp, [&] { return film.develop(done); });
        if (may_lengthen) {
            may_lengthen = false;
            bool splats = film.splats_used();
            if (cluster) splats = cluster->max_all(splats ? 1 : 0) > 0; // every rank alike
            if (!splats) pass_spp = 16;
        }
        // After a partial pass, each pixel is still normalized by its own weights.
        if (!cluster && ctx.api.cancelled(&ctx)) {
            cancelled = true;
            break;
        }
    }
    progress.finish();
    if (ctx.failed) throw Error("integrator '" + std::string(d.name) + "' failed: " + err.message);

    if (cluster) {
        auto wait_start = Clock::now();
        cluster->max_all(0);
        wait_seconds += std::chrono::duration<double>(Clock::now() - wait_start).count();
        auto merge_start = Clock::now();
        film.merge_ranks(*cluster);
        double rays = double(ctx.rays.load());
        cluster->sum_to_root(&rays, 1);
        ctx.rays = uint64_t(rays);
        // What distribution costs, in the image's metadata (docs/distributed.md).
        ctx.stats["mpi_ranks"] = cluster->size();
        ctx.stats["mpi_pass_end_seconds"] = pass_end_seconds;
        ctx.stats["mpi_wait_seconds"] = wait_seconds;
        ctx.stats["mpi_final_merge_seconds"] =
            std::chrono::duration<double>(Clock::now() - merge_start).count();
    }
    res.cancelled = cancelled;
    res.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    res.spp_done = done;
    res.rays = ctx.rays.load();
    res.image = film.develop(std::max<uint32_t>(done, 1));
    if (opts.variance) res.variance = film.variance(); // 4 MB of sums at 256²: only when wanted
    res.nonfinite = film.nonfinite_count();
    res.nonfinite_samples = ctx.nonfinite_samples;
    if (opts.debug_nan)
        for (const std::string& s : res.nonfinite_samples)
            warn(s);
    if (res.nonfinite) {
        res.nonfinite_report = film.nonfinite_report();
        warn(std::string(d.name) + ": " + res.nonfinite_report +
             (res.nonfinite_samples.empty() || opts.debug_nan
                  ? ""
                  : "; the first: " + res.nonfinite_samples.front() + " (--debug-nan lists more)"));
    }
    res.stats = ctx.stats;
    res.ray_kernels = accel_->kernels().describe();
    res.aux = film.develop_aux(std::max<uint32_t>(done, 1));
    return res;
}

RenderResult render(const Scene& scene, const PluginRegistry& plugins, const RenderOptions& opts) {
    RenderSession session(plugins, opts);
    return session.render_frame(scene, nullptr);
}

} // namespace gilab
