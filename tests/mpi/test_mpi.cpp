// gilab under mpirun (Open MPI, 2 and 3 ranks on this machine): renders, animations and
// comparisons equal a single process's, and a rank that fails, is killed or is interrupted ends
// the run as the docs say (docs/distributed.md).
#include "io/image_io.hpp"

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>

namespace fs = std::filesystem;
using namespace gilab;

namespace {

const std::string kGilab = GILAB_BINARY;
const std::string kBox = std::string(GILAB_SOURCE_DIR) + "/scenes/cornell-box.xml";

std::string tmp(const std::string& name) {
    fs::path dir = fs::temp_directory_path() / ("gilab-mpi-tests-" + std::to_string(getpid()));
    fs::create_directories(dir);
    return (dir / name).string();
}

std::string mpirun(int ranks) {
    // Root may run ranks only when told so twice (CI runs as root); more ranks than cores.
    return "env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " + std::string(MPIEXEC) +
           " --oversubscribe -np " + std::to_string(ranks) + " ";
}

struct Shell {
    int code = -1;
    std::string output;
    double seconds = 0;
};

Shell shell(const std::string& cmd) {
    auto t0 = std::chrono::steady_clock::now();
    FILE* p = popen((cmd + " 2>&1").c_str(), "r");
    Shell r;
    char buf[4096];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, p)) > 0)
        r.output.append(buf, n);
    int status = pclose(p);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
}

std::string read_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

// Renders the box with `args`, once as one process and once under mpirun with `ranks` ranks.
std::pair<std::string, std::string> render_both(const std::string& args, int ranks,
                                                const std::string& name, bool variance = true) {
    std::string one = tmp(name + "-1.exr"), many = tmp(name + "-" + std::to_string(ranks) + ".exr");
    std::string common =
        " render " + kBox + " " + args + " -q --no-png" + (variance ? " --variance" : "") + " -o ";
    Shell a = shell(kGilab + common + one);
    Shell b = shell(mpirun(ranks) + kGilab + common + many);
    EXPECT_EQ(a.code, 0) << a.output;
    EXPECT_EQ(b.code, 0) << b.output;
    return {one, many};
}

// The largest difference between two images relative to the first's value (floor 1e-3 of its
// mean, so that black pixels do not divide by zero); 0 means bit-identical values.
double max_relative_difference(const Image& a, const Image& b) {
    double mean = 0;
    for (float v : a.data)
        mean += v;
    mean /= double(a.data.size());
    double worst = 0;
    for (size_t i = 0; i < a.data.size(); ++i)
        worst = std::max(worst, std::abs(double(a.data[i]) - double(b.data[i])) /
                                    std::max(double(std::abs(a.data[i])), 1e-3 * mean));
    return worst;
}

std::string variance_of(const std::string& exr) {
    return exr.substr(0, exr.size() - 4) + ".variance.exr";
}

// Integrators without splats: the image and its variance are bit-identical to one process's,
// whatever the number of ranks. The VPL integrators each trace their VPL set on every rank from
// the same seed; a rank with another set would render its tiles differently.
class BitIdentical : public ::testing::TestWithParam<std::string> {};

TEST_P(BitIdentical, ToOneProcessOnTwoAndThreeRanks) {
    for (int ranks : {2, 3}) {
        std::string name = GetParam().substr(0, GetParam().find(':'));
        auto [one, many] =
            render_both("-D res=72 -D rfilter=gaussian --spp 8 --integrator " + GetParam(), ranks,
                        "bit-" + name);
        Image a = read_image(one), b = read_image(many);
        ASSERT_EQ(a.data.size(), b.data.size());
        EXPECT_EQ(max_relative_difference(a, b), 0.0) << GetParam() << " on " << ranks << " ranks";
        Image va = read_image(variance_of(one)), vb = read_image(variance_of(many));
        EXPECT_EQ(max_relative_difference(va, vb), 0.0) << "variance, " << ranks << " ranks";
    }
}

INSTANTIATE_TEST_SUITE_P(Integrators, BitIdentical,
                         ::testing::Values("path", "ir:vpl_count=64", "vpl",
                                           "clamped_ir:vpl_count=128,gather=lightcuts", "rsm",
                                           "iir:vpl_count=32", "ir:vpl_count=32,visibility=ism"),
                         [](const auto& info) {
                             std::string n = info.param;
                             for (char& c : n)
                                 if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                             return n;
                         });

// bdpt and ptracer splat light-tracing contributions anywhere in the image: each rank's splats
// are summed in float per pass and the ranks' sums in double at rank 0, so the order of the
// additions differs from one process's (where it already depends on the threads). Each pixel
// differs by at most a few units in the last place of float per pass: relative 1e-5 over these
// passes. A rank that rendered other samples would differ by the noise, 1e-1 here. The images
// are written in float32: in float16 a difference in float's last place that crosses a rounding
// boundary of half is one unit of half, 1e-3 relative.
TEST(Splatting, BdptAndPtracerEqualOneProcessToFloatRounding) {
    for (std::string integrator : {"bdpt", "ptracer"})
        for (bool variance : {true, false}) {
            // With --variance rank 0 sums every pass's estimates and splats; without, each rank
            // keeps its own splat total until the end.
            auto [one, many] =
                render_both("-D res=72 -D rfilter=gaussian -D component_format=float32 --spp 16 "
                            "--integrator " +
                                integrator,
                            3, "splat-" + integrator, variance);
            Image a = read_image(one), b = read_image(many);
            EXPECT_LE(max_relative_difference(a, b), 1e-5) << integrator << " " << variance;
            if (!variance) continue;
            // The variance comes from the passes' spread: rank 0 sums the ranks' estimates.
            Image va = read_image(variance_of(one)), vb = read_image(variance_of(many));
            EXPECT_LE(max_relative_difference(va, vb), 1e-4) << integrator;
        }
}

// --time: rank 0's clock decides when the passes stop, so every rank renders the same passes;
// a rank that rendered more or fewer would have its tiles at another sample count, and the
// image would differ from a single process's render of that many passes by the noise.
TEST(TimeBudget, EveryRankRendersThePassesRankZeroCounts) {
    std::string out = tmp("timed.exr");
    Shell r =
        shell(mpirun(2) + kGilab + " render " + kBox + " -D res=64 --time 1 -q --no-png -o " + out);
    ASSERT_EQ(r.code, 0) << r.output;
    std::map<std::string, std::string> meta;
    Image timed = read_image(out, &meta);
    int spp = std::stoi(meta.at("spp"));
    ASSERT_GE(spp, 2);
    EXPECT_TRUE(fs::exists(variance_of(out))) << "--time writes the variance";
    std::string ref = tmp("timed-ref.exr");
    // One process, the same samples: its passes group them differently (16 a pass where --time
    // renders passes of 1), which changes the float sums' rounding alone. The box's film is
    // half-float (Mitsuba's hdrfilm default), so a rounding difference can move a value by one
    // half-float step: 2^-10 relative at most (seen: 7e-4 to 8.4e-4 in a few pixels). A rank
    // that rendered other passes would differ by the noise, 1e-1 here.
    Shell s = shell(kGilab + " render " + kBox + " -D res=64 --spp " + std::to_string(spp) +
                    " -q --no-png -o " + ref);
    ASSERT_EQ(s.code, 0) << s.output;
    EXPECT_LE(max_relative_difference(read_image(ref), timed), 0x1p-10) << spp << " spp";
}

// Frames of an animation: incremental IR keeps its VPLs from frame to frame, on every rank alike.
TEST(Animate, FramesEqualOneProcessOnTwoAndThreeRanks) {
    std::string common = " animate " + kBox +
                         " --frames 3 -D res=48 -D light_x=-0.4:0.4 --spp 4 --integrator "
                         "iir:vpl_count=32 -q --no-png -o ";
    std::string one = tmp("frames1");
    fs::create_directories(one);
    Shell a = shell(kGilab + common + one + "/f_####.exr");
    ASSERT_EQ(a.code, 0) << a.output;
    for (int ranks : {2, 3}) {
        std::string many = tmp("frames" + std::to_string(ranks));
        fs::create_directories(many);
        Shell b = shell(mpirun(ranks) + kGilab + common + many + "/f_####.exr");
        ASSERT_EQ(b.code, 0) << b.output;
        for (int f = 0; f < 3; ++f) {
            char name[32];
            std::snprintf(name, sizeof name, "/f_%04d.exr", f);
            EXPECT_EQ(max_relative_difference(read_image(one + name), read_image(many + name)), 0.0)
                << "frame " << f << " on " << ranks << " ranks";
        }
    }
}

// compare: the rows are shared out over the ranks; the report equals a single process's but
// for the timings, and says where each row ran (2 ranks: rows 0 and 2 on rank 0; 3 ranks: one
// row each and the fourth on rank 0).
// The rows of a report's results.csv, split at the commas outside quotes.
std::vector<std::vector<std::string>> csv_rows(const std::string& dir) {
    std::ifstream in(dir + "/results.csv");
    std::vector<std::vector<std::string>> out;
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
        std::vector<std::string> cells;
        bool quoted = false;
        std::string cell;
        for (char c : line) {
            if (c == '"')
                quoted = !quoted;
            else if (c == ',' && !quoted) {
                cells.push_back(cell);
                cell.clear();
            } else
                cell += c;
        }
        cells.push_back(cell);
        out.push_back(cells);
    }
    return out;
}

TEST(Compare, ReportEqualsOneProcessButForTimingsAndSaysWhereEachRowRan) {
    std::string cache = tmp("cache"), one = tmp("report1");
    std::string common = " compare " + kBox +
                         " -D res=40 --spp 8 --reference-time 2 --reference-integrator path "
                         "--integrator clamped_ir:vpl_count=8,64 --integrator path "
                         "--integrator bdpt:max_depth=6 -q -o ";
    Shell a = shell("XDG_CACHE_HOME=" + cache + " " + kGilab + common + one);
    ASSERT_EQ(a.code, 0) << a.output;
    auto r1 = csv_rows(one);
    ASSERT_EQ(r1.size(), 4u);
    for (int n : {2, 3}) {
        std::string many = tmp("report" + std::to_string(n));
        Shell b = shell("XDG_CACHE_HOME=" + cache + " " + mpirun(n) + kGilab + common + many);
        ASSERT_EQ(b.code, 0) << b.output;
        auto rn = csv_rows(many);
        ASSERT_EQ(rn.size(), 4u);
        std::set<std::string> ranks;
        for (size_t i = 0; i < r1.size(); ++i) {
            ASSERT_EQ(r1[i].size(), rn[i].size());
            for (size_t c : {0, 1, 2, 5, 7}) // id, family, integrator, status, spp
                EXPECT_EQ(r1[i][c], rn[i][c]) << "row " << i << ", " << n << " ranks";
            // the errors against the same cached reference: equal, bdpt to float rounding
            for (size_t c : {15, 16}) { // rmse, rel_mse
                double x = std::stod(r1[i][c]), y = std::stod(rn[i][c]);
                EXPECT_NEAR(x, y, r1[i][1] == "bdpt" ? 1e-5 * x : 1e-12 * x) << "row " << i;
            }
            EXPECT_EQ(rn[i][21], std::to_string(i % size_t(n)))
                << "row " << i << " on rank i mod n";
            EXPECT_FALSE(rn[i][22].empty()) << "the host of row " << i;
            ranks.insert(rn[i][21]);
            EXPECT_TRUE(fs::exists(many + "/images/" + rn[i][0] + ".png")) << rn[i][0];
        }
        EXPECT_EQ(ranks.size(), size_t(n));
        std::string html = read_file(many + "/report.html");
        EXPECT_NE(html.find("rank " + std::to_string(n - 1) + " on "), std::string::npos);
    }
}

// The PID of the given rank of the gilab run whose command line contains `marker`.
pid_t find_rank(int rank, const std::string& marker, double wait_s) {
    auto t0 = std::chrono::steady_clock::now();
    while (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < wait_s) {
        for (const auto& e : fs::directory_iterator("/proc")) {
            std::string name = e.path().filename().string();
            if (name.find_first_not_of("0123456789") != std::string::npos) continue;
            std::string cmd = read_file(e.path().string() + "/cmdline");
            std::string env = read_file(e.path().string() + "/environ");
            if (cmd.rfind(kGilab, 0) == 0 && cmd.find(marker) != std::string::npos &&
                env.find(std::string("OMPI_COMM_WORLD_RANK=") + std::to_string(rank) + '\0') !=
                    std::string::npos)
                return pid_t(std::stol(name));
        }
        usleep(50000);
    }
    return 0;
}

// Waits until process `pid` has used `cpu_s` seconds of CPU (its setup done, under a sanitizer
// or on a busy machine too); false after `wait_s` of waiting or once it is gone.
bool wait_for_cpu(pid_t pid, double cpu_s, double wait_s) {
    auto t0 = std::chrono::steady_clock::now();
    while (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < wait_s) {
        std::string stat = read_file("/proc/" + std::to_string(pid) + "/stat");
        size_t close = stat.rfind(')');
        if (close == std::string::npos) return false;
        std::istringstream in(stat.substr(close + 2));
        std::string field;
        double ticks = 0;
        for (int i = 3; i <= 15 && in >> field; ++i) // utime and stime are fields 14 and 15
            if (i >= 14) ticks += std::stod(field);
        if (ticks / double(sysconf(_SC_CLK_TCK)) >= cpu_s) return true;
        usleep(50000);
    }
    return false;
}

// Starts `cmd` in the background with its output into `log`; returns the shell's PID.
pid_t start(const std::string& cmd, const std::string& log) {
    pid_t pid = fork();
    if (pid == 0) {
        setpgid(0, 0);
        execl("/bin/sh", "sh", "-c", ("exec " + cmd + " > " + log + " 2>&1").c_str(), nullptr);
        _exit(127);
    }
    return pid;
}

int wait_exit(pid_t pid, double& seconds) {
    auto t0 = std::chrono::steady_clock::now();
    int status = 0;
    waitpid(pid, &status, 0);
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// A long render whose output file already holds an earlier result.
struct LongRender {
    std::string out, log, marker;
    std::string earlier = "an earlier result";
    explicit LongRender(const std::string& name)
        : out(tmp(name + ".exr")), log(tmp(name + ".log")) {
        marker = out;
        std::ofstream(out) << earlier;
    }
    std::string command(int ranks, const std::string& extra = "") const {
        return mpirun(ranks) + kGilab + " render " + kBox + " -D res=96 --spp 1000000 --no-png " +
               extra + " -o " + out;
    }
    std::string partial() const { return out.substr(0, out.size() - 4) + ".partial.exr"; }
};

TEST(Faults, AKilledRankEndsTheRunWithinSecondsNamingItAndWritingNothing) {
    LongRender r("killed");
    pid_t mpi = start(r.command(2), r.log);
    pid_t victim = find_rank(1, r.marker, 30);
    ASSERT_GT(victim, 0) << read_file(r.log);
    usleep(500000); // rendering
    kill(victim, SIGKILL);
    double seconds = 0;
    int code = wait_exit(mpi, seconds);
    std::string log = read_file(r.log);
    EXPECT_NE(code, 0) << log;
    EXPECT_LT(seconds, 10.0) << log;
    EXPECT_NE(log.find("rank 1"), std::string::npos) << log;
    EXPECT_NE(log.find("signal 9"), std::string::npos) << log;
    EXPECT_EQ(read_file(r.out), r.earlier) << "the earlier output is untouched";
    EXPECT_FALSE(fs::exists(r.partial()));
}

TEST(Faults, ARankThatFailsMidRenderIsNamedAndEndsTheRun) {
    // Tile 1 is rank 1's: it throws there alone while rank 0 renders on.
    std::string out = tmp("fails.exr");
    std::ofstream(out) << "an earlier result";
    Shell r =
        shell(mpirun(2) + kGilab + " render " + kBox +
              " -D res=96 --spp 64 -q --no-png --integrator throws:only_tile=1 --plugin-path " +
              std::string(GILAB_BAD_PLUGIN_DIR) + "/throws -o " + out);
    EXPECT_NE(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("gilab: rank 1 (of 2) on "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("boom in render_tile"), std::string::npos) << r.output;
    EXPECT_LT(r.seconds, 30.0);
    EXPECT_EQ(read_file(out), "an earlier result");
}

TEST(Faults, ASetUpThatFailsOnOneRankIsNamedOnce) {
    std::string out = tmp("setup.exr");
    std::string base = kGilab + " render " + kBox + " -D res=16 --spp 1 -q --no-png -o " + out;
    // MPMD: rank 1 is given a scene that does not exist.
    Shell r = shell(mpirun(1) + base + " : -np 1 " + kGilab +
                    " render /nonexistent/scene.xml -q -o " + out);
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("gilab: rank 1 of 2: "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("/nonexistent/scene.xml"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out));
    // The same failure on every rank is said once, as one process says it.
    Shell all = shell(mpirun(3) + kGilab + " render /nonexistent/scene.xml -q -o " + out);
    EXPECT_EQ(all.code, 1);
    Shell single = shell(kGilab + " render /nonexistent/scene.xml -q -o " + out);
    EXPECT_NE(all.output.find(single.output), std::string::npos) << all.output;
    EXPECT_EQ(all.output.find(single.output), all.output.rfind(single.output)) << all.output;
}

TEST(Faults, RanksStartedWithOtherInputsAreRefused) {
    std::string out = tmp("mismatch.exr");
    std::string base = kGilab + " render " + kBox + " -D res=16 -q --no-png -o " + out;
    Shell r = shell(mpirun(1) + base + " --spp 4 : -np 1 " + base + " --spp 8");
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("rank 1 of 2: was started with other arguments"), std::string::npos)
        << r.output;
    EXPECT_FALSE(fs::exists(out));
}

TEST(Faults, InterruptingMpirunWritesThePartialImageAsOneProcessDoes) {
    LongRender r("interrupted");
    pid_t mpi = start(r.command(2), r.log);
    ASSERT_GT(find_rank(1, r.marker, 30), 0) << read_file(r.log);
    pid_t root = find_rank(0, r.marker, 30);
    ASSERT_GT(root, 0) << read_file(r.log);
    // rendering: a set-up interrupted writes no partial image (an ASan build on a busy machine
    // took longer than the 1.5 s this test used to wait)
    ASSERT_TRUE(wait_for_cpu(root, 3.0, 60)) << read_file(r.log);
    usleep(500000);
    kill(mpi, SIGINT); // Ctrl-C: mpirun sends SIGTERM to every rank
    double seconds = 0;
    int code = wait_exit(mpi, seconds);
    std::string log = read_file(r.log);
    EXPECT_NE(code, 0) << log;
    EXPECT_NE(log.find("interrupted after"), std::string::npos) << log;
    EXPECT_EQ(read_file(r.out), r.earlier) << "the full-length output is not replaced";
    ASSERT_TRUE(fs::exists(r.partial())) << log;
    std::map<std::string, std::string> meta;
    Image partial = read_image(r.partial(), &meta);
    EXPECT_GE(std::stoi(meta.at("spp")), 1);
    // Both ranks' tiles came to rank 0: each has a lit tile in it (tiles the interrupt came
    // before, in the first pass, are black, as in one process's partial image).
    int tiles_x = (partial.width + 31) / 32;
    bool lit[2] = {false, false};
    for (int ty = 0; ty < partial.height; ty += 32)
        for (int tx = 0; tx < partial.width; tx += 32) {
            double sum = 0;
            for (int y = ty; y < std::min(ty + 32, partial.height); ++y)
                for (int x = tx; x < std::min(tx + 32, partial.width); ++x)
                    sum += partial.at(x, y)[0] + partial.at(x, y)[1] + partial.at(x, y)[2];
            if (sum > 0) lit[((ty / 32) * tiles_x + tx / 32) % 2] = true;
        }
    EXPECT_TRUE(lit[0]) << "a tile of rank 0";
    EXPECT_TRUE(lit[1]) << "a tile of rank 1";
}

} // namespace
