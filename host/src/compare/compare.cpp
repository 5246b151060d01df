#include "compare.hpp"

#include "compare/child.hpp"
#include "compare/report.hpp"
#include "compare/sweep.hpp"
#include "dist/agreement.hpp"
#include "load/loader.hpp"
#include "util/digest.hpp"
#include "util/error.hpp"
#include "util/log.hpp"

#include <nlohmann/json.hpp>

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

// How far the reference's seed is from the measured renders': a reference that shared their
// samples would be correlated with them and understate their error (bdpt in the fog at 64
// spp against a 1024-spp reference of the same seed: by 15 %).
constexpr uint64_t kReferenceSeedOffset = 1000003;

// The arguments every child render shares (the seed: the runs'; the reference adds its own).
std::vector<std::string> common_render_args(const CompareArgs& a, bool with_seed = true) {
    std::vector<std::string> v = {"render", a.scene, "-q"};
    for (const std::string& d : a.defines)
        v.insert(v.end(), {"-D", d});
    for (const std::string& d : a.search_dirs)
        v.insert(v.end(), {"-a", d});
    if (a.threads > 0) v.insert(v.end(), {"--threads", std::to_string(a.threads)});
    if (a.seed >= 0 && with_seed) v.insert(v.end(), {"--seed", std::to_string(a.seed)});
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
        uint64_t base = a.seed >= 0 ? uint64_t(a.seed) : scene.sampler.seed;
        // within --seed's range (an int), and never the runs' own
        uint64_t seed = (base + kReferenceSeedOffset) % (uint64_t(INT32_MAX) + 1);
        std::string key = reference_cache_key(
            scene.source_files, parse_defines(a.defines),
            a.reference_integrator + " seed " + std::to_string(seed), a.reference_time);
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
            std::vector<std::string> args = common_render_args(a, false);
            args.insert(args.end(),
                        {"--seed", std::to_string(seed), "--integrator", a.reference_integrator,
                         "--time", std::to_string(a.reference_time), "--no-png", "-o",
                         exr.string()});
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
    ref.seed = meta.count("seed") ? std::stoll(meta["seed"]) : -1;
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
    Digest d;
    d.add(std::string(GILAB_VERSION) + "\n" + integrator + "\n" + std::to_string(seconds));
    for (const auto& [k, v] : defines)
        d.add("\n-D" + k + "=" + v);
    for (const std::string& f : files)
        d.add("\nfile " + fs::path(f).filename().string() + "\n").add_file(f);
    return d.hex();
}

namespace {

// A row as its rank ran it: the timings of its runs and, from a rank other than 0, the files
// of its first run, which rank 0 writes into the report folder.
struct RowRun {
    CompareRow row;
    std::vector<double> render_s, wall_s, cpu_s;
    std::vector<std::pair<std::string, std::string>> files; // report-relative path, bytes
};

std::string read_bytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

// What a rank sends rank 0: its rows, as JSON, then the files' bytes.
std::string pack(const std::vector<RowRun>& runs, bool interrupted) {
    nlohmann::json j = {{"interrupted", interrupted}, {"rows", nlohmann::json::array()}};
    std::string blobs;
    for (const RowRun& r : runs) {
        nlohmann::json files = nlohmann::json::array();
        for (const auto& [path, bytes] : r.files) {
            files.push_back({{"path", path}, {"size", bytes.size()}});
            blobs += bytes;
        }
        j["rows"].push_back({{"index", std::stoi(r.row.id)},
                             {"failure", r.row.failure},
                             {"spp", r.row.spp},
                             {"rays", r.row.rays},
                             {"peak_rss_mib", r.row.peak_rss_mib},
                             {"host", r.row.host},
                             {"rank", r.row.rank},
                             {"render_s", r.render_s},
                             {"wall_s", r.wall_s},
                             {"cpu_s", r.cpu_s},
                             {"files", files}});
    }
    std::string head = j.dump();
    return std::to_string(head.size()) + "\n" + head + blobs;
}

void unpack(const std::string& bytes, std::vector<RowRun>& rows, bool& interrupted,
            const fs::path& out) {
    size_t nl = bytes.find('\n');
    size_t n = std::stoull(bytes.substr(0, nl));
    nlohmann::json j = nlohmann::json::parse(bytes.substr(nl + 1, n));
    interrupted = interrupted || j["interrupted"].get<bool>();
    size_t at = nl + 1 + n;
    for (const nlohmann::json& r : j["rows"]) {
        RowRun& run = rows[size_t(r["index"].get<int>() - 1)];
        run.row.failure = r["failure"];
        run.row.spp = r["spp"];
        run.row.rays = r["rays"];
        run.row.peak_rss_mib = r["peak_rss_mib"];
        run.row.host = r["host"];
        run.row.rank = r["rank"];
        run.render_s = r["render_s"].get<std::vector<double>>();
        run.wall_s = r["wall_s"].get<std::vector<double>>();
        run.cpu_s = r["cpu_s"].get<std::vector<double>>();
        for (const nlohmann::json& f : r["files"]) {
            size_t size = f["size"];
            std::ofstream o(out / f["path"].get<std::string>(), std::ios::binary);
            o.write(bytes.data() + at, std::streamsize(size));
            if (!o) throw Error("cannot write into the report folder '" + out.string() + "'");
            at += size;
        }
    }
}

// Renders one row's runs in `dir` (the report folder, or a rank's own scratch folder).
void run_row(RowRun& run, const CompareArgs& a, const fs::path& dir,
             const std::atomic<bool>& cancel) {
    CompareRow& row = run.row;
    for (int rep = 0; rep < a.repeat && !cancel; ++rep) {
        // The first run's image is the row's; the repeats only measure time.
        fs::path exr =
            rep == 0 ? dir / "images" / (row.id + ".exr") : dir / "logs" / (row.id + ".repeat.exr");
        std::vector<std::string> args = common_render_args(a);
        args.insert(args.end(), {"--integrator", row.spec, "--variance", "-o", exr.string()});
        if (row.time_budget > 0)
            args.insert(args.end(), {"--time", std::to_string(row.time_budget)});
        else if (a.spp > 0)
            args.insert(args.end(), {"--spp", std::to_string(a.spp)});
        if (rep > 0) args.push_back("--no-png");
        ChildResult c = run_self(args, (dir / "logs" / (row.id + ".log")).string());
        if (c.exit_code != 0) {
            row.failure =
                c.last_error.empty() ? "exit code " + std::to_string(c.exit_code) : c.last_error;
            return;
        }
        std::map<std::string, std::string> meta;
        read_image(exr.string(), &meta);
        run.render_s.push_back(number(meta, "seconds"));
        run.wall_s.push_back(c.wall_seconds);
        run.cpu_s.push_back(c.cpu_seconds);
        row.peak_rss_mib = std::max(row.peak_rss_mib, c.peak_rss_mib);
        if (rep == 0) {
            row.spp = uint64_t(number(meta, "spp"));
            row.rays = uint64_t(number(meta, "rays"));
        } else {
            fs::remove(exr);
            fs::path v = exr;
            fs::remove(v.replace_extension(".variance.exr"));
        }
    }
}

} // namespace

int run_compare(const CompareArgs& a, const std::string& command_line,
                const std::atomic<bool>& cancel, Cluster& cluster) {
    bool root = cluster.root();
    std::vector<std::pair<SweepConfig, std::vector<double>>> configs;
    Scene scene;
    fs::path out(a.output);
    bool ready = agree_on_setup(cluster, [&] {
        if (a.integrators.empty()) throw Error("compare needs at least one --integrator");
        if (a.repeat < 1) throw Error("--repeat must be at least 1");
        std::vector<double> global_budgets = {0};
        if (!a.time_budgets.empty())
            global_budgets = parse_positive_list(a.time_budgets, "--time-budgets");
        // "SWEEP@1,2,4": time budgets for this sweep alone (a progressive integrator's curve)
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
        scene = load_scene(a.scene, lo); // fails early, with the file and line, on a bad scene
        if (root) {
            for (const char* sub : {"images", "errors", "logs"})
                fs::create_directories(out / sub);
            if (access(out.c_str(), W_OK) != 0)
                throw Error("cannot write into the report folder '" + out.string() + "'");
        }
        return setup_digest(cluster, {command_line}, scene.source_files);
    });
    if (!ready) return 1;

    std::vector<RowRun> runs; // the rows to be, filled in as they run
    for (const auto& [c, budgets] : configs)
        for (double b : budgets) {
            RowRun run;
            CompareRow& row = run.row;
            row.id = row_id(int(runs.size()), c.family);
            row.family = c.family;
            row.spec = c.spec;
            row.label = c.label + (b > 0 ? " @ " + format_seconds(b) : "");
            row.time_budget = b;
            row.rank = cluster.share_owner(runs.size());
            runs.push_back(run);
        }

    CompareReport report;
    report.scene = a.scene;
    report.command = command_line;
    Image ref, ref_var;
    if (root) {
        report.reference = obtain_reference(a, scene, out, ref, ref_var);
        write_display((out / "reference.png").string(), ref, a.display);
    }

    // This rank's rows; a rank other than 0 renders them in a scratch folder of its own.
    fs::path dir = out;
    if (!root) {
        dir = fs::temp_directory_path() / ("gilab-compare-" + std::to_string(getpid()));
        for (const char* sub : {"images", "logs"})
            fs::create_directories(dir / sub);
    }
    size_t mine = 0;
    for (const RowRun& r : runs)
        mine += r.row.rank == cluster.rank();
    RunProgress progress(mine * size_t(a.repeat), a.quiet || !root);
    size_t step = 0;
    std::vector<RowRun> done;
    for (RowRun& run : runs) {
        if (run.row.rank != cluster.rank()) continue;
        if (cancel) {
            report.interrupted = true;
            break;
        }
        progress.start(step, run.row.label);
        step += size_t(a.repeat);
        run.row.host = cluster.host();
        run_row(run, a, dir, cancel);
        if (cancel) report.interrupted = true;
        if (!root && !run.render_s.empty())
            for (const char* rel : {"images/%s.exr", "images/%s.variance.exr", "images/%s.png"}) {
                char buf[256];
                std::snprintf(buf, sizeof buf, rel, run.row.id.c_str());
                if (fs::exists(dir / buf)) run.files.push_back({buf, read_bytes(dir / buf)});
            }
        if (!root)
            run.files.push_back(
                {"logs/" + run.row.id + ".log", read_bytes(dir / "logs" / (run.row.id + ".log"))});
        done.push_back(run);
    }
    progress.finish();
    if (!root) fs::remove_all(dir);
    std::vector<std::string> parts = cluster.gather(pack(done, report.interrupted));
    if (!root) return report.interrupted ? 130 : 0;
    for (const RowRun& r : done)
        runs[size_t(std::stoi(r.row.id) - 1)] = r;
    for (size_t r = 1; r < parts.size(); ++r)
        unpack(parts[r], runs, report.interrupted, out);

    // The rows in their order, measured against the reference here on rank 0.
    for (RowRun& run : runs) {
        CompareRow& row = run.row;
        if (run.render_s.empty() && row.failure.empty()) continue; // not run: interrupted
        row.ok = row.failure.empty();
        if (row.ok) {
            row.render_seconds = spread(run.render_s);
            row.wall_seconds = spread(run.wall_s);
            row.cpu_seconds = spread(run.cpu_s);
            fs::path exr = out / "images" / (row.id + ".exr");
            Image img = read_image(exr.string());
            Image var = add(read_image(exr.replace_extension(".variance.exr").string()),
                            report.reference.has_variance ? &ref_var : nullptr);
            row.error = compare_images(img, ref, &var);
            write_error_image((out / "errors" / (row.id + ".png")).string(), img, ref);
        }
        report.rows.push_back(row);
    }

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
