// gilab command line: `gilab render`, `gilab animate`, `gilab compare`, `gilab diff`,
// `gilab plugins`.
#include "animate/animate.hpp"
#include "compare/compare.hpp"
#include "compare/metrics.hpp"
#include "dist/agreement.hpp"
#include "io/image_io.hpp"
#include "load/element_types.hpp"
#include "load/loader.hpp"
#include "plugin_registry/registry.hpp"
#include "render/renderer.hpp"
#include "util/error.hpp"
#include "util/log.hpp"

#include <CLI/CLI.hpp>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>
#include <sstream>

namespace fs = std::filesystem;
using namespace gilab;

namespace {

std::atomic<bool> g_cancel{false};
std::atomic<int> g_signal{0};

extern "C" void on_signal(int sig) {
    g_signal = sig;
    g_cancel = true;
}

// A render process ends as soon as its images are written: exit() would go on to run the
// static destructors of the image module's 260 libraries (OIIO's, gdcm's dictionaries,
// OpenVDB's registries), 11 ms of a 0.9 s render of peer-cbox, with nothing left to flush or
// close. Under MPI the process still finalizes, and sanitizer builds exit normally so that
// LeakSanitizer checks the whole run.
int end_render_process(int exit_code) {
#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
    if (launcher_world_size() < 1) {
        std::fflush(nullptr);
        std::_Exit(exit_code);
    }
#endif
    return exit_code;
}

struct RenderArgs {
    std::string scene;
    std::string output;
    std::vector<std::string> defines;
    std::vector<std::string> search_dirs; // -a
    int spp = 0;
    int threads = 0;
    int64_t seed = -1;
    std::string integrator;
    bool allow_unused = false;
    bool approximate_unsupported = false;
    bool quiet = false;
    bool no_png = false;
    double time_budget = 0;
    bool variance = false;
    bool debug_nan = false;
    std::vector<std::string> plugin_paths;
    DisplayOptions display;
};

// The options render, animate and compare share, declared once: the scene's -D values and
// search folders, sampling, threads, plugins, the display images, quiet. Only the meaning of
// -D and --spp differs between the commands.
struct SharedOptions {
    std::vector<std::string>& defines;
    std::vector<std::string>& search_dirs;
    int& spp;
    int& threads;
    int64_t& seed;
    std::vector<std::string>& plugin_paths;
    DisplayOptions& display;
    bool& quiet;
};

void add_shared_options(CLI::App* cmd, SharedOptions o, const char* defines_doc,
                        const char* spp_doc) {
    cmd->add_option("-D", o.defines, defines_doc);
    cmd->add_option("-a", o.search_dirs,
                    "Add a folder to search for the scene's relative file names, after the "
                    "scene's own and its <path>s (as Mitsuba's -a; repeatable)");
    cmd->add_option("--spp", o.spp, spp_doc)->check(CLI::Range(1, 1 << 30));
    cmd->add_option("--threads", o.threads, "Worker threads (default: all cores)")
        ->check(CLI::Range(1, 1024));
    cmd->add_option("--seed", o.seed, "Sampler seed (overrides the scene's)")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--plugin-path", o.plugin_paths, "Extra folder to search for plugins");
    cmd->add_option("--ocio-config", o.display.config,
                    "OCIO config for the display images (default: $OCIO, else gilab's)");
    cmd->add_option("--display", o.display.display, "OCIO display (default: the config's default)");
    cmd->add_option("--view", o.display.view, "OCIO view (default: the display's default)");
    cmd->add_option("--exposure", o.display.exposure, "Exposure in stops for the display images");
    cmd->add_flag("-q,--quiet", o.quiet, "No progress bar or summary");
}

// The options of render and animate that choose how the scene is read and what is written.
void add_scene_choice_options(CLI::App* cmd, RenderArgs& a) {
    cmd->add_option("--integrator", a.integrator, "Replace the scene's integrator: TYPE[:k=v,...]");
    cmd->add_flag("--allow-unused", a.allow_unused,
                  "Unused scene parameters are warnings, not errors");
    cmd->add_flag("--approximate-unsupported", a.approximate_unsupported,
                  "Render BSDFs gilab does not model as diffuse (one warning per type) instead of "
                  "failing");
    cmd->add_flag("--no-png", a.no_png, "Write only the EXR");
}

std::string join_params(const RenderResult& r) {
    std::string s;
    for (const auto& [k, v] : r.params)
        s += (s.empty() ? "" : ",") + k + "=" + v;
    return s;
}

// Writes the EXR and (unless disabled) the display image beside it.
void write_outputs(const std::string& base, const RenderResult& r, const Scene& scene,
                   const RenderArgs& a) {
    ExrOptions eo;
    eo.half = scene.film.component_format == "float16";
    eo.channels = scene.film.pixel_format;
    eo.metadata = {{"integrator", r.integrator},
                   {"parameters", join_params(r)},
                   {"spp", std::to_string(r.spp_done)},
                   {"seed", std::to_string(scene.sampler.seed)},
                   {"seconds", std::to_string(r.seconds)},
                   {"rays", std::to_string(r.rays)},
                   {"nonfinite_samples", std::to_string(r.nonfinite)},
                   {"scene", scene.path},
                   {"version", GILAB_VERSION}};
    for (const auto& [k, v] : r.stats)
        eo.metadata["stat:" + k] = std::to_string(v);
    fs::path p(base);
    fs::path stem = p;
    stem.replace_extension();
    std::string exr = is_display_format(base) ? stem.string() + ".exr" : base;
    std::string png = is_display_format(base) ? base : stem.string() + ".png";
    write_exr(exr, r.image, eo);
    if (!a.quiet) info("wrote " + exr);
    ExrOptions aux = eo;
    aux.half = false;
    aux.channels = "rgb";
    if (a.variance || a.time_budget > 0) {
        std::string path = stem.string() + ".variance.exr";
        aux.metadata["content"] = "per-pixel variance of the mean";
        write_exr(path, r.variance, aux);
        if (!a.quiet) info("wrote " + path);
    }
    for (const auto& [name, img] : r.aux) {
        std::string path = stem.string() + "." + name + ".exr";
        aux.metadata["content"] = name;
        write_exr(path, img, aux);
        if (!a.quiet) info("wrote " + path);
    }
    if (!a.no_png) {
        write_display(png, r.image, a.display);
        if (!a.quiet) info("wrote " + png);
    }
}

bool user_display(const DisplayOptions& d) {
    const char* env = std::getenv("OCIO");
    return !d.config.empty() || !d.display.empty() || !d.view.empty() || (env && *env);
}

// The scene-loading options of render and animate, with the given -D values.
LoadOptions load_options(const RenderArgs& a, std::map<std::string, std::string> defines) {
    LoadOptions lo;
    lo.defines = std::move(defines);
    lo.allow_unused = a.allow_unused;
    lo.approximate_unsupported = a.approximate_unsupported;
    lo.search_dirs = a.search_dirs;
    if (!a.integrator.empty()) lo.integrator = a.integrator;
    if (a.spp > 0) lo.spp = a.spp;
    if (a.seed >= 0) lo.seed = uint64_t(a.seed);
    return lo;
}

// Under mpirun every rank runs this: they render disjoint tiles (RenderOptions::cluster) and
// rank 0 alone writes the image.
int cmd_render(const RenderArgs& a, Cluster& cluster, const std::vector<std::string>& argv) {
    bool root = cluster.root();
    if (a.quiet || !root) set_log_verbosity(root ? LogLevel::Warn : LogLevel::Error);
    Scene scene;
    PluginRegistry plugins;
    std::string out = a.output.empty() ? fs::path(a.scene).stem().string() + ".exr" : a.output;
    bool ready = agree_on_setup(cluster, [&] {
        scene = load_scene(a.scene, load_options(a, parse_defines(a.defines)));
        plugins.find_or_load(scene.integrator.type, PluginRegistry::search_path(a.plugin_paths));
        if (!root) return setup_digest(cluster, argv, scene.source_files);
        // OIIO loads while the scene renders. Its 260 libraries hold the dynamic loader's lock
        // for 0.3 s, so the plugin is loaded first (and TBB's libraries, by the call). A scene
        // with textures has loaded OIIO already.
        start_loading_image_io();
        // gilab compare's rows: the render's time is the integrator's alone, not shared with
        // the loader's 0.15 s of CPU (a fifth of a half-second render on two cores)
        if (const char* alone = std::getenv("GILAB_RENDER_TIME_ALONE"); alone && *alone == '1')
            wait_for_image_io();
        // Refuse an unwritable output before spending the render time.
        fs::path dir = fs::path(out).parent_path();
        std::error_code ec;
        if (!dir.empty() && !fs::is_directory(dir, ec))
            throw Error("output folder '" + dir.string() + "' does not exist");
        if (!dir.empty() ? access(dir.c_str(), W_OK) != 0 : access(".", W_OK) != 0)
            throw Error("cannot write into the output folder of '" + out + "'");
        // A display the user chose must be usable before the render is spent on it; gilab's
        // own config is checked when the image is written, not to wait for OCIO here.
        if (!a.no_png && user_display(a.display)) check_display(a.display);
        return setup_digest(cluster, argv, scene.source_files);
    });
    if (!ready) return 1;
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    RenderOptions ro;
    ro.threads = a.threads;
    ro.allow_unused = a.allow_unused;
    ro.progress = root && !a.quiet && isatty(STDERR_FILENO);
    ro.cancel = &g_cancel;
    ro.time_budget = a.time_budget;
    ro.debug_nan = a.debug_nan;
    ro.cluster = &cluster;
    ro.variance = a.variance || a.time_budget > 0; // written only then
    RenderResult r = render(scene, plugins, ro);
    int interrupted = 128 + (g_signal ? g_signal.load() : SIGINT);
    if (!root) return r.cancelled ? interrupted : 0;
    if (r.cancelled) {
        fs::path p(out);
        std::string partial =
            (p.parent_path() / p.stem()).string() + ".partial" + p.extension().string();
        write_outputs(partial, r, scene, a);
        std::fprintf(stderr, "gilab: interrupted after %u of %d spp; partial image in %s\n",
                     r.spp_done, scene.sampler.sample_count, partial.c_str());
        return interrupted;
    }
    if (a.debug_nan && (r.nonfinite || !r.nonfinite_samples.empty())) {
        std::fprintf(stderr,
                     "gilab: --debug-nan: %llu non-finite samples (dropped); no output written\n",
                     static_cast<unsigned long long>(
                         std::max<uint64_t>(r.nonfinite, r.nonfinite_samples.size())));
        return 3;
    }
    write_outputs(out, r, scene, a);
    for (const auto& [k, v] : r.stats)
        info(r.integrator + ": " + k + " = " + std::to_string(v));
    if (!a.quiet)
        info(r.integrator + ": " + std::to_string(r.spp_done) + " spp in " +
             std::to_string(r.seconds) + " s, " +
             std::to_string(r.rays / std::max(r.seconds, 1e-9) * 1e-6) + " Mrays/s; " +
             r.ray_kernels +
             (cluster.size() > 1 ? "; " + std::to_string(cluster.size()) + " ranks" : ""));
    return 0;
}

// Frames of a scene whose defaults change over time; one integrator instance for the run.
// Under mpirun each frame is rendered by all ranks, tile by tile, as `render` does: the
// integrator instance carries state from frame to frame (incremental IR), which every rank
// keeps alike, so that the frames equal a single process's.
int cmd_animate(const RenderArgs& a, int frames, Cluster& cluster,
                const std::vector<std::string>& argv) {
    bool root = cluster.root();
    if (a.quiet || !root) set_log_verbosity(root ? LogLevel::Warn : LogLevel::Error);
    FrameDefines defines(a.defines);
    PluginRegistry plugins;
    std::optional<Scene> first;
    bool ready = agree_on_setup(cluster, [&] {
        first = load_scene(a.scene, load_options(a, defines.at(0, frames)));
        plugins.find_or_load(first->integrator.type, PluginRegistry::search_path(a.plugin_paths));
        if (root && !a.no_png) check_display(a.display);
        return setup_digest(cluster, argv, first->source_files);
    });
    if (!ready) return 1;
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    RenderOptions ro;
    ro.threads = a.threads;
    ro.allow_unused = a.allow_unused;
    ro.cancel = &g_cancel;
    ro.cluster = &cluster;
    ro.variance = false; // animate writes none
    RenderSession session(plugins, ro);
    std::optional<Scene> previous;
    for (int f = 0; f < frames; ++f) {
        Scene scene = f == 0 ? std::move(*first)
                             : load_scene(a.scene, load_options(a, defines.at(f, frames)));
        std::optional<SceneChange> change;
        if (previous) change = emitters_only_change(*previous, scene);
        if (change) change->frame = uint32_t(f);
        RenderResult r = session.render_frame(scene, change ? &*change : nullptr);
        if (r.cancelled) {
            if (root)
                std::fprintf(stderr,
                             "gilab: interrupted in frame %d of %d; frames before it are "
                             "written\n",
                             f, frames);
            return 128 + (g_signal ? g_signal.load() : SIGINT);
        }
        if (root) {
            std::string out = frame_path(a.output, f);
            write_outputs(out, r, scene, a);
            if (!a.quiet)
                info("frame " + std::to_string(f + 1) + "/" + std::to_string(frames) + ": " +
                     std::to_string(r.seconds) + " s, " +
                     (session.kept_instance()
                          ? "instance updated (" + std::to_string(change->moved_emitters.size()) +
                                " emitters moved)"
                          : "new instance"));
        }
        previous = std::move(scene);
    }
    return 0;
}

// One image against a reference, with the metrics of `gilab compare`, on one line.
int cmd_diff(const std::string& image, const std::string& reference, const std::string& variance) {
    Image a = read_image(image), r = read_image(reference);
    std::optional<Image> v;
    if (!variance.empty()) v = read_image(variance);
    ImageError e = compare_images(a, r, v ? &*v : nullptr);
    std::printf("relMSE %.4g  RMSE %.4g  bias %+.4f  SSIM %.4f", e.rel_mse, e.rmse, e.bias, e.ssim);
    if (e.z_fail >= 0) std::printf("  z-test failures %.4g", e.z_fail);
    if (e.nonfinite > 0) std::printf("  non-finite values %zu", e.nonfinite);
    std::printf("\n");
    return 0;
}

// An image's size, per-channel mean, range and non-finite count: for scripts that check an
// image against an analytic value.
int cmd_stats(const std::string& image) {
    Image a = read_image(image);
    double sum[3] = {0, 0, 0};
    size_t finite[3] = {0, 0, 0}, nonfinite = 0, n = size_t(a.width) * a.height;
    float lo = std::numeric_limits<float>::infinity(), hi = -lo;
    for (size_t i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c) {
            float v = a.data[i * 3 + c];
            if (!std::isfinite(v)) {
                ++nonfinite;
                continue;
            }
            sum[c] += v;
            ++finite[c];
            lo = std::min(lo, v);
            hi = std::max(hi, v);
        }
    auto mean = [&](int c) { return finite[c] > 0 ? sum[c] / double(finite[c]) : 0.0; };
    // the mean and range are over the finite values; the non-finite ones are only counted
    std::printf("%dx%d  mean %.6g %.6g %.6g  min %.6g  max %.6g  non-finite %zu\n", a.width,
                a.height, mean(0), mean(1), mean(2), double(lo), double(hi), nonfinite);
    return 0;
}

int cmd_plugins(const std::vector<std::string>& paths, bool markdown) {
    PluginRegistry plugins;
    plugins.load_all(PluginRegistry::search_path(paths));
    if (plugins.integrators().empty()) {
        std::fprintf(stderr, "gilab: no plugins found (searched next to the binary, "
                             "$GILAB_PLUGIN_PATH, --plugin-path)\n");
        return 1;
    }
    if (markdown) {
        std::printf("# Integrator parameters\n\nGenerated by `gilab plugins --markdown` from each "
                    "plugin's schema; "
                    "a test keeps this file equal to that output.\n");
        for (const RegisteredIntegrator& r : plugins.integrators())
            std::printf("\n%s", format_schema_markdown(*r.desc).c_str());
        return 0;
    }
    for (const RegisteredIntegrator& r : plugins.integrators())
        std::printf("%s  [%s]\n", format_schema(*r.desc).c_str(), r.library.c_str());
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    std::unique_ptr<Cluster> cluster;
    try {
        cluster = join_cluster(argc, argv);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "gilab: error: %s\n", e.what());
        return 1;
    }
    std::vector<std::string> args(argv, argv + argc);
    CLI::App app{"gilab: a global-illumination renderer for comparing light-transport algorithms"};
    app.require_subcommand(1);
    app.set_version_flag("--version", GILAB_VERSION);

    RenderArgs ra;
    CLI::App* render_cmd =
        app.add_subcommand("render", "Render a Mitsuba scene to EXR (linear) and PNG (display)");
    render_cmd->add_option("scene", ra.scene, "Scene file (Mitsuba XML)")->required();
    render_cmd->add_option("-o,--output", ra.output,
                           "Output image (.exr; a .png display image is written beside it)");
    add_shared_options(render_cmd,
                       {ra.defines, ra.search_dirs, ra.spp, ra.threads, ra.seed, ra.plugin_paths,
                        ra.display, ra.quiet},
                       "Set a scene parameter: -D name=value (overrides <default>)",
                       "Samples per pixel (overrides the scene's sampler)");
    add_scene_choice_options(render_cmd, ra);
    render_cmd
        ->add_option(
            "--time", ra.time_budget,
            "Render passes until SECONDS are spent (instead of the scene's spp); also writes "
            "OUT.variance.exr")
        ->check(CLI::PositiveNumber);
    render_cmd->add_flag("--variance", ra.variance,
                         "Also write the per-pixel variance of the mean (OUT.variance.exr)");
    render_cmd->add_flag("--debug-nan", ra.debug_nan,
                         "Report the first non-finite samples (pixel, integrator, path depth, "
                         "term) and fail, writing nothing, if there were any");

    RenderArgs aa;
    int frames = 60;
    CLI::App* animate_cmd = app.add_subcommand(
        "animate", "Render a sequence: scene defaults interpolated over the frames "
                   "(-D name=A:B), one integrator instance told what moved");
    animate_cmd->add_option("scene", aa.scene, "Scene file (Mitsuba XML)")->required();
    animate_cmd->add_option("--frames", frames, "Number of frames")->check(CLI::Range(1, 1000000));
    animate_cmd
        ->add_option("-o,--output", aa.output,
                     "Frame file pattern, #### for the frame number (frames/f_####.exr)")
        ->required();
    add_shared_options(animate_cmd,
                       {aa.defines, aa.search_dirs, aa.spp, aa.threads, aa.seed, aa.plugin_paths,
                        aa.display, aa.quiet},
                       "name=value for all frames, name=A:B from A (first frame) to B (last); "
                       "A, B numbers or comma lists",
                       "Samples per pixel (overrides the scene's sampler)");
    add_scene_choice_options(animate_cmd, aa);

    CompareArgs ca;
    CLI::App* compare_cmd = app.add_subcommand(
        "compare", "Render a scene with several integrator configurations and measure each "
                   "against a reference: a report folder with the error-versus-time trade");
    compare_cmd->add_option("scene", ca.scene, "Scene file (Mitsuba XML)")->required();
    compare_cmd
        ->add_option(
            "--integrator", ca.integrators,
            "A configuration or sweep: TYPE[:name=v1,v2,...][@SECONDS,...]; repeat for more")
        ->required();
    compare_cmd->add_option("-o,--output", ca.output, "Report folder (created)")->required();
    compare_cmd->add_option("--reference", ca.reference,
                            "Reference EXR (default: render one, cached)");
    compare_cmd->add_option("--reference-variance", ca.reference_variance,
                            "Per-pixel variance of the reference's mean (EXR)");
    compare_cmd->add_option("--reference-integrator", ca.reference_integrator,
                            "Integrator of a rendered reference (default bdpt)");
    compare_cmd
        ->add_option("--reference-time", ca.reference_time,
                     "Seconds for a rendered reference (default 60)")
        ->check(CLI::PositiveNumber);
    compare_cmd->add_option("--cache", ca.cache_dir,
                            "Reference cache folder (default $XDG_CACHE_HOME/gilab)");
    compare_cmd->add_option("--time-budgets", ca.time_budgets,
                            "Render each configuration for each of these seconds: 1,2,4");
    compare_cmd->add_option("--repeat", ca.repeat, "Runs per configuration for the timings")
        ->check(CLI::Range(1, 100));
    compare_cmd
        ->add_option("--target-rel-mse", ca.target_rel_mse,
                     "Error level of the equal-error summary (default: one all reach)")
        ->check(CLI::PositiveNumber);
    compare_cmd
        ->add_option("--equal-time", ca.equal_time,
                     "Seconds of the equal-time summary (default: one all have a result by)")
        ->check(CLI::PositiveNumber);
    add_shared_options(compare_cmd,
                       {ca.defines, ca.search_dirs, ca.spp, ca.threads, ca.seed, ca.plugin_paths,
                        ca.display, ca.quiet},
                       "Set a scene parameter: -D name=value (overrides <default>)",
                       "Samples per pixel when no time budget is given");
    app.set_config("--config", "", "Read options from a TOML file ([compare] section)");

    std::vector<std::string> plugin_paths;
    CLI::App* plugins_cmd =
        app.add_subcommand("plugins", "List the integrator plugins found and their parameters");
    plugins_cmd->add_option("--plugin-path", plugin_paths, "Extra folder to search for plugins");
    bool markdown = false;
    plugins_cmd->add_flag("--markdown", markdown,
                          "Print the parameter tables as Markdown (docs/integrators.md)");

    CLI::App* elements_cmd = app.add_subcommand(
        "elements", "List the scene element types gilab loads (and the Mitsuba types it refuses), "
                    "with their parameters");
    bool elements_markdown = false;
    elements_cmd->add_flag("--markdown", elements_markdown,
                           "Print them as Markdown (docs/scene-format.md)");

    std::string diff_image, diff_reference, diff_variance;
    CLI::App* diff_cmd = app.add_subcommand(
        "diff", "Measure an image against a reference with gilab compare's metrics (relMSE with "
                "eps 1e-2, RMSE, relative bias, SSIM; z-test with the reference's variance)");
    diff_cmd->add_option("image", diff_image, "Image (EXR)")->required();
    diff_cmd->add_option("reference", diff_reference, "Reference (EXR)")->required();
    diff_cmd->add_option("--reference-variance", diff_variance,
                         "Per-pixel variance of the reference's mean (EXR)");

    std::string stats_image;
    CLI::App* stats_cmd = app.add_subcommand(
        "stats", "Print an image's size, per-channel mean, minimum, maximum and non-finite count");
    stats_cmd->add_option("image", stats_image, "Image (EXR)")->required();

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        if (!cluster->root()) return e.get_exit_code(); // rank 0 says what was wrong
        return app.exit(e);
    }
    try {
        if (*render_cmd) return end_render_process(cmd_render(ra, *cluster, args));
        // The commands that only print: once, from rank 0, under mpirun.
        if ((*plugins_cmd || *diff_cmd || *stats_cmd) && !cluster->root()) return 0;
        if (*plugins_cmd) return cmd_plugins(plugin_paths, markdown);
        if (*elements_cmd) {
            std::fputs(
                (elements_markdown ? format_elements_markdown() : format_elements_text()).c_str(),
                stdout);
            return 0;
        }
        if (*diff_cmd) return cmd_diff(diff_image, diff_reference, diff_variance);
        if (*stats_cmd) return cmd_stats(stats_image);
        if (*animate_cmd) return cmd_animate(aa, frames, *cluster, args);
        if (*compare_cmd) {
            std::string command;
            for (int i = 0; i < argc; ++i)
                command += (i ? " " : "") + std::string(argv[i]);
            std::signal(SIGINT, on_signal);
            std::signal(SIGTERM, on_signal);
            if (ca.quiet) set_log_verbosity(LogLevel::Warn);
            return run_compare(ca, command, g_cancel, *cluster);
        }
    } catch (const std::exception& e) {
        // Past the ranks' agreement on the set-up: the others cannot know, so the run ends.
        if (cluster->size() > 1) fail_run(*cluster, error_line(e));
        std::fprintf(stderr, "%s\n", error_line(e).c_str());
        return 1;
    }
    return 0;
}
