#include "compare.hpp"

#include "compare/child.hpp"
#include "compare/report.hpp"
#include "compare/sweep.hpp"
#include "scene/loader.hpp"
#include "util/error.hpp"
#include "util/log.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace gilab {

namespace {

uint64_t fnv1a(uint64_t h, const std::string& bytes) {
    for (unsigned char c : bytes) {
        h ^= c;
        h *= 1099511628211ull;
    }
    return h;
}

std::string default_cache_dir() {
    if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x)
        return (fs::path(x) / "gilab").string();
    if (const char* home = std::getenv("HOME"); home && *home)
        return (fs::path(home) / ".cache" / "gilab").string();
    return (fs::temp_directory_path() / "gilab-cache").string();
}

Spread spread(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    Spread s;
    s.min = v.front();
    s.max = v.back();
    size_t n = v.size();
    s.median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    return s;
}

double number(const std::map<std::string, std::string>& meta, const std::string& key) {
    auto it = meta.find(key);
    if (it == meta.end()) throw Error("the render's EXR has no '" + key + "' entry");
    return std::stod(it->second);
}

// Draws "[####......] 3/12 label" on a terminal; a line per step elsewhere.
class RunProgress {
  public:
    RunProgress(size_t total, bool quiet)
        : total_(total), quiet_(quiet), tty_(isatty(STDERR_FILENO)) {}
    void start(size_t done, const std::string& what) {
        if (quiet_) return;
        const int width = 30;
        int filled = int(double(done) / double(std::max<size_t>(total_, 1)) * width);
        std::string bar(size_t(filled), '#');
        bar.resize(width, '.');
        std::fprintf(stderr, tty_ ? "\r\033[K[%s] %zu/%zu %s" : "[%s] %zu/%zu %s\n", bar.c_str(),
                     done + 1, total_, what.c_str());
    }
    void finish() {
        if (!quiet_ && tty_) std::fprintf(stderr, "\r\033[K");
    }

  private:
    size_t total_;
    bool quiet_, tty_;
};

// The arguments every child render shares.
std::vector<std::string> common_render_args(const CompareArgs& a) {
    std::vector<std::string> v = {"render", a.scene, "-q"};
    for (const std::string& d : a.defines)
        v.insert(v.end(), {"-D", d});
    for (const std::string& d : a.search_dirs)
        v.insert(v.end(), {"-a", d});
    if (a.threads > 0) v.insert(v.end(), {"--threads", std::to_string(a.threads)});
    if (a.seed >= 0) v.insert(v.end(), {"--seed", std::to_string(a.seed)});
    for (const std::string& p : a.plugin_paths)
        v.insert(v.end(), {"--plugin-path", p});
    if (!a.display.config.empty()) v.insert(v.end(), {"--ocio-config", a.display.config});
    if (!a.display.display.empty()) v.insert(v.end(), {"--display", a.display.display});
    if (!a.display.view.empty()) v.insert(v.end(), {"--view", a.display.view});
    if (a.display.exposure != 0.f)
        v.insert(v.end(), {"--exposure", std::to_string(a.display.exposure)});
    return v;
}

// The given reference, else the cached one, else a fresh render that is then cached.
ReferenceInfo obtain_reference(const CompareArgs& a, const Scene& scene, const fs::path& out,
                               Image& image, Image& variance) {
    ReferenceInfo ref;
    std::map<std::string, std::string> meta;
    if (!a.reference.empty()) {
        ref.source = "file";
        ref.path = a.reference;
        image = read_image(a.reference, &meta);
        if (!a.reference_variance.empty()) {
            variance = read_image(a.reference_variance);
            ref.has_variance = true;
        }
    } else {
        fs::path dir = a.cache_dir.empty() ? fs::path(default_cache_dir()) : fs::path(a.cache_dir);
        fs::create_directories(dir);
        std::string key = reference_cache_key(scene.source_files, parse_defines(a.defines),
                                              a.reference_integrator, a.reference_time);
        fs::path exr = dir / ("reference-" + key + ".exr");
        fs::path var = dir / ("reference-" + key + ".variance.exr");
        ref.path = exr.string();
        if (fs::exists(exr) && fs::exists(var)) {
            ref.source = "cache";
            info("compare: reference from the cache: " + exr.string());
        } else {
            ref.source = "rendered";
            info("compare: rendering the reference (" + a.reference_integrator + ", " +
                 format_seconds(a.reference_time) + "); it is cached as " + exr.string());
            std::vector<std::string> args = common_render_args(a);
            args.insert(args.end(),
                        {"--integrator", a.reference_integrator, "--time",
                         std::to_string(a.reference_time), "--no-png", "-o", exr.string()});
            ChildResult c = run_self(args, (out / "logs" / "reference.log").string());
            if (c.exit_code != 0)
                throw Error("the reference render failed: " + c.last_error +
                            " (log: " + (out / "logs" / "reference.log").string() + ")");
        }
        image = read_image(exr.string(), &meta);
        variance = read_image(var.string());
        ref.has_variance = true;
    }
    ref.integrator = meta.count("integrator") ? meta["integrator"] : "unknown";
    if (meta.count("parameters") && !meta["parameters"].empty())
        ref.integrator += ":" + meta["parameters"];
    ref.seconds = meta.count("seconds") ? std::stod(meta["seconds"]) : 0;
    ref.spp = meta.count("spp") ? std::stoull(meta["spp"]) : 0;
    if (image.width != scene.film.width || image.height != scene.film.height)
        throw Error("the reference is " + std::to_string(image.width) + "x" +
                    std::to_string(image.height) + ", the scene renders " +
                    std::to_string(scene.film.width) + "x" + std::to_string(scene.film.height));
    return ref;
}

Image add(const Image& a, const Image* b) {
    Image s = a;
    if (b)
        for (size_t i = 0; i < s.data.size(); ++i)
            s.data[i] += b->data[i];
    return s;
}

std::string row_id(int index, const std::string& family) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "%02d-", index + 1);
    return buf + family;
}

} // namespace

std::string reference_cache_key(const std::vector<std::string>& files,
                                const std::map<std::string, std::string>& defines,
                                const std::string& integrator, double seconds) {
    uint64_t h = 14695981039346656037ull;
    h = fnv1a(h, std::string(GILAB_VERSION) + "\n" + integrator + "\n" + std::to_string(seconds));
    for (const auto& [k, v] : defines)
        h = fnv1a(h, "\n-D" + k + "=" + v);
    for (const std::string& f : files) {
        std::ifstream in(f, std::ios::binary);
        std::ostringstream ss;
        ss << in.rdbuf();
        h = fnv1a(h, "\nfile " + fs::path(f).filename().string() + "\n" + ss.str());
    }
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
    return buf;
}

int run_compare(const CompareArgs& a, const std::string& command_line,
                const std::atomic<bool>& cancel) {
    if (a.integrators.empty()) throw Error("compare needs at least one --integrator");
    if (a.repeat < 1) throw Error("--repeat must be at least 1");
    std::vector<double> global_budgets = {0};
    if (!a.time_budgets.empty())
        global_budgets = parse_positive_list(a.time_budgets, "--time-budgets");
    // "SWEEP@1,2,4": time budgets for this sweep alone (a progressive integrator's curve)
    std::vector<std::pair<SweepConfig, std::vector<double>>> configs;
    for (const std::string& s : a.integrators) {
        size_t at = s.find('@');
        std::vector<double> budgets =
            at == std::string::npos
                ? global_budgets
                : parse_positive_list(s.substr(at + 1), "time budgets of '" + s + "'");
        for (const SweepConfig& c : expand_sweep(s.substr(0, at)))
            configs.push_back({c, budgets});
    }
    if (!a.display.config.empty() || !a.display.display.empty() || !a.display.view.empty())
        check_display(a.display);

    LoadOptions lo;
    lo.defines = parse_defines(a.defines);
    lo.integrator = a.reference_integrator; // the scene's own integrator is not compared
    lo.allow_unused = true;
    lo.search_dirs = a.search_dirs;
    Scene scene = load_scene(a.scene, lo); // fails early, with the file and line, on a bad scene

    fs::path out(a.output);
    for (const char* sub : {"images", "errors", "logs"})
        fs::create_directories(out / sub);
    if (access(out.c_str(), W_OK) != 0)
        throw Error("cannot write into the report folder '" + out.string() + "'");

    CompareReport report;
    report.scene = a.scene;
    report.command = command_line;
    Image ref, ref_var;
    report.reference = obtain_reference(a, scene, out, ref, ref_var);
    write_display((out / "reference.png").string(), ref, a.display);

    std::vector<CompareRow> jobs; // the rows to be, filled in as they run
    for (const auto& [c, budgets] : configs)
        for (double b : budgets) {
            CompareRow row;
            row.id = row_id(int(jobs.size()), c.family);
            row.family = c.family;
            row.spec = c.spec;
            row.label = c.label + (b > 0 ? " @ " + format_seconds(b) : "");
            row.time_budget = b;
            jobs.push_back(row);
        }

    RunProgress progress(jobs.size() * size_t(a.repeat), a.quiet);
    size_t step = 0;
    for (CompareRow& row : jobs) {
        std::vector<double> render_s, wall_s, cpu_s;
        for (int rep = 0; rep < a.repeat && !cancel; ++rep, ++step) {
            progress.start(step,
                           row.label + (a.repeat > 1 ? " (run " + std::to_string(rep + 1) + "/" +
                                                           std::to_string(a.repeat) + ")"
                                                     : ""));
            // The first run's image is the row's; the repeats only measure time.
            fs::path exr = rep == 0 ? out / "images" / (row.id + ".exr")
                                    : out / "logs" / (row.id + ".repeat.exr");
            std::vector<std::string> args = common_render_args(a);
            args.insert(args.end(), {"--integrator", row.spec, "--variance", "-o", exr.string()});
            if (row.time_budget > 0)
                args.insert(args.end(), {"--time", std::to_string(row.time_budget)});
            else if (a.spp > 0)
                args.insert(args.end(), {"--spp", std::to_string(a.spp)});
            if (rep > 0) args.push_back("--no-png");
            ChildResult c = run_self(args, (out / "logs" / (row.id + ".log")).string());
            if (c.exit_code != 0) {
                row.failure = c.last_error.empty() ? "exit code " + std::to_string(c.exit_code)
                                                   : c.last_error;
                break;
            }
            std::map<std::string, std::string> meta;
            Image img = read_image(exr.string(), &meta);
            render_s.push_back(number(meta, "seconds"));
            wall_s.push_back(c.wall_seconds);
            cpu_s.push_back(c.cpu_seconds);
            row.peak_rss_mib = std::max(row.peak_rss_mib, c.peak_rss_mib);
            if (rep == 0) {
                row.spp = uint64_t(number(meta, "spp"));
                row.rays = uint64_t(number(meta, "rays"));
                fs::path var_path = exr;
                var_path.replace_extension(".variance.exr");
                Image var = add(read_image(var_path.string()),
                                report.reference.has_variance ? &ref_var : nullptr);
                row.error = compare_images(img, ref, &var);
                write_error_image((out / "errors" / (row.id + ".png")).string(), img, ref);
            } else {
                fs::remove(exr);
                fs::path v = exr;
                fs::remove(v.replace_extension(".variance.exr"));
            }
        }
        if (cancel) {
            report.interrupted = true;
            if (render_s.empty()) break;
        }
        row.ok = row.failure.empty() && !render_s.empty();
        if (row.ok) {
            row.render_seconds = spread(render_s);
            row.wall_seconds = spread(wall_s);
            row.cpu_seconds = spread(cpu_s);
        }
        report.rows.push_back(row);
        if (report.interrupted) break;
    }
    progress.finish();

    summarize(report, a.target_rel_mse, a.equal_time);
    write_report(out.string(), report);
    if (!a.quiet) {
        for (const std::string& s : report.equal_error_summary)
            info("compare: " + s);
        for (const std::string& s : report.equal_time_summary)
            info("compare: " + s);
        info("compare: wrote " + (out / "report.html").string());
    }
    return report.interrupted ? 130 : 0;
}

} // namespace gilab
