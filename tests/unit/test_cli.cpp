// The gilab executable end to end: outputs, errors, exit codes, atomic writes, interruption.
#include "compare/metrics.hpp"
#include "io/image_io.hpp"

#include "scene_helpers.hpp"
#include <gilab/gilab_api.h>

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

using namespace gilab;
using namespace gilab::test;

namespace {

// Waits until process `pid` has used `cpu` seconds of CPU time (all threads), at most `wall`.
void wait_for_cpu_seconds(pid_t pid, double cpu, double wall) {
    auto start = std::chrono::steady_clock::now();
    double tick = double(sysconf(_SC_CLK_TCK));
    while (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < wall) {
        std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
        std::string text((std::istreambuf_iterator<char>(stat)), {});
        size_t close = text.rfind(')'); // fields after the command name: state is field 3
        if (close != std::string::npos) {
            std::istringstream rest(text.substr(close + 2));
            std::string field;
            double utime = 0, stime = 0;
            for (int f = 3; f <= 15 && rest >> field; ++f) {
                if (f == 14) utime = std::stod(field);
                if (f == 15) stime = std::stod(field);
            }
            if ((utime + stime) / tick >= cpu) return;
        }
        usleep(50000);
    }
}

struct CliRun {
    int code;
    std::string output;
};

CliRun run(const std::string& args) {
    std::string cmd = std::string(GILAB_BINARY) + " " + args + " 2>&1";
    FILE* p = popen(cmd.c_str(), "r");
    std::string out;
    char buf[4096];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, p)) > 0)
        out.append(buf, n);
    int status = pclose(p);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), out};
}

std::string tmp(const std::string& name) { return ::testing::TempDir() + "/" + name; }
bool exists(const std::string& p) { return std::filesystem::exists(p); }
std::string box() { return std::string(GILAB_SOURCE_DIR) + "/scenes/cornell-box.xml"; }

} // namespace

TEST(Cli, RendersDefaultSceneToExrAndPng) {
    std::string out = tmp("cli_box.exr");
    std::filesystem::remove(out);
    CliRun r = run("render " + box() + " -o " + out + " -D res=32 --spp 4 -q");
    ASSERT_EQ(r.code, 0) << r.output;
    ASSERT_TRUE(exists(out));
    ASSERT_TRUE(exists(tmp("cli_box.png")));
    auto in = OIIO::ImageInput::open(out);
    ASSERT_TRUE(in);
    EXPECT_EQ(in->spec().width, 32);
    EXPECT_EQ(in->spec().get_string_attribute("gilab:integrator"), "path");
    EXPECT_EQ(in->spec().get_string_attribute("gilab:spp"), "4");
    EXPECT_NE(in->spec().get_string_attribute("gilab:parameters").find("max_depth=8"),
              std::string::npos);
    EXPECT_EQ(in->spec().format, OIIO::TypeDesc::HALF);
    EXPECT_NE(in->spec().find_attribute("chromaticities"), nullptr);
}

// -a DIR adds a folder that relative file names are searched in, after the scene's own.
TEST(Cli, SearchFolderOptionFindsAMeshElsewhere) {
    std::filesystem::create_directories(tmp("cli_a/meshes"));
    std::ofstream(tmp("cli_a/meshes/tri.obj")) << "v -1 -1 0\nv 1 -1 0\nv 0 1 0\nf 1 2 3\n";
    std::string scene =
        write_temp("cli_a_scene.xml",
                   "<scene version=\"3.0.0\">\n  <shape type=\"obj\"><string name=\"filename\" "
                   "value=\"tri.obj\"/></shape>\n</scene>\n");
    std::string out = tmp("cli_a.exr");
    CliRun missing = run("render " + scene + " -o " + out + " -D res=8 --spp 1 -q");
    EXPECT_NE(missing.code, 0);
    EXPECT_NE(missing.output.find("does not exist in any folder searched"), std::string::npos)
        << missing.output;
    CliRun found = run("render " + scene + " -a " + tmp("cli_a/meshes") + " -o " + out +
                       " -D res=8 --spp 1 -q");
    EXPECT_EQ(found.code, 0) << found.output;
    EXPECT_TRUE(exists(out));
}

TEST(Cli, BadSceneGivesLocationAndWritesNothing) {
    std::string scene = write_temp(
        "cli_bad.xml", "<scene version=\"3.0.0\">\n  <shape type=\"sphere\">\n"
                       "    <float name=\"radius\" value=\"abc\"/>\n  </shape>\n</scene>\n");
    std::string out = tmp("cli_bad.exr");
    std::filesystem::remove(out);
    CliRun r = run("render " + scene + " -o " + out);
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("cli_bad.xml:3:5: error: expected a number"), std::string::npos)
        << r.output;
    EXPECT_FALSE(exists(out));
    EXPECT_FALSE(exists(tmp("cli_bad.png")));
}

TEST(Cli, FailedRenderKeepsAnEarlierResult) {
    std::string out = tmp("cli_keep.exr");
    { std::ofstream(out) << "earlier result"; }
    CliRun r = run("render " + box() + " -o " + out + " --integrator nosuch -q");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("integrator \"nosuch\" is not provided"), std::string::npos)
        << r.output;
    std::ifstream in(out);
    std::string content((std::istreambuf_iterator<char>(in)), {});
    EXPECT_EQ(content, "earlier result");
}

TEST(Cli, UnknownIntegratorParameterAndRange) {
    CliRun r = run("render " + box() + " -o " + tmp("x.exr") + " --integrator path:max_dept=3 -q");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("has no parameter 'max_dept'"), std::string::npos) << r.output;
    r = run("render " + box() + " -o " + tmp("x.exr") + " -D max_depth=-7 -q");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("cornell-box.xml:18:9: error: integrator 'path' parameter 'max_depth': "
                            "-7 is out of range"),
              std::string::npos)
        << r.output;
}

TEST(Cli, PluginsListsSchemas) {
    CliRun r = run("plugins");
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("path: "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("max_depth (integer, default -1"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("hide_emitters (boolean, default false)"), std::string::npos)
        << r.output;
}

TEST(Cli, MismatchedOrBrokenPluginsAreRefusedByName) {
    std::string dir = std::string(GILAB_BAD_PLUGIN_DIR);
    CliRun r = run("plugins --plugin-path " + dir + "/wrong_version");
    EXPECT_EQ(r.code, 1);
    std::string expected =
        "gilab_wrong_version.so' is refused: it was built for host interface version " +
        std::to_string(GILAB_API_VERSION + 41) + ", this host implements version " +
        std::to_string(GILAB_API_VERSION);
    EXPECT_NE(r.output.find(expected), std::string::npos) << r.output;
    r = run("plugins --plugin-path " + dir + "/no_entry");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("gilab_no_entry.so' is refused: it does not export"), std::string::npos)
        << r.output;
}

TEST(Cli, HelpEverywhere) {
    EXPECT_EQ(run("--help").code, 0);
    CliRun r = run("render --help");
    EXPECT_EQ(r.code, 0);
    EXPECT_NE(r.output.find("--integrator"), std::string::npos);
    EXPECT_NE(run("render").code, 0); // the scene is required
}

// SIGINT and SIGTERM: the passes done so far go to OUT.partial.exr, written atomically; the
// exit code is 128 + the signal; an earlier OUT.exr is left as it was.
TEST(Cli, InterruptWritesPartialImageUnderItsOwnName) {
    for (int sig : {SIGINT, SIGTERM}) {
        std::string out = tmp("cli_int.exr"), partial = tmp("cli_int.partial.exr");
        std::filesystem::remove(partial);
        std::ofstream(out) << "an earlier result";
        pid_t pid = fork();
        ASSERT_GE(pid, 0);
        if (pid == 0) {
            int devnull = open("/dev/null", O_WRONLY);
            dup2(devnull, 2);
            execl(GILAB_BINARY, GILAB_BINARY, "render", box().c_str(), "-o", out.c_str(), "-D",
                  "res=64", "--spp", "12800", "-q", (char*)nullptr);
            _exit(127);
        }
        // Not a fixed sleep: on a loaded machine start-up alone can take that long. Wait until
        // the child has spent 3 s of CPU time, by then well inside its passes.
        wait_for_cpu_seconds(pid, 3.0, 60.0);
        kill(pid, sig);
        int status = 0;
        waitpid(pid, &status, 0);
        ASSERT_TRUE(WIFEXITED(status)) << strsignal(sig);
        EXPECT_EQ(WEXITSTATUS(status), 128 + sig);
        std::ifstream earlier(out);
        std::string text((std::istreambuf_iterator<char>(earlier)), {});
        EXPECT_EQ(text, "an earlier result") << strsignal(sig);
        ASSERT_TRUE(exists(partial)) << strsignal(sig);
        Image img = read_image(partial);
        double sum = 0;
        for (float v : img.data)
            sum += v;
        EXPECT_GT(sum, 0.0) << "the partial image holds the passes done before the signal";
        EXPECT_EQ(std::count_if(std::filesystem::directory_iterator(tmp("")), {},
                                [](const auto& e) {
                                    return e.path().string().find(".tmp") != std::string::npos &&
                                           e.path().string().find("cli_int") != std::string::npos;
                                }),
                  0)
            << "no temporary file left behind";
    }
}

// --debug-nan names the pixel, the integrator, the path depth and the term of the first
// non-finite samples, and writes nothing; without it the sample is dropped, counted, and the
// first report is in the warning.
TEST(Cli, DebugNanNamesPixelIntegratorAndDepth) {
    std::string out = tmp("cli_nan.exr");
    std::filesystem::remove(out);
    std::string cmd = "render " + box() + " -o " + out +
                      " -D res=8 --spp 2 --integrator nan_at_pixel --plugin-path " +
                      std::string(GILAB_BAD_PLUGIN_DIR) + "/nan_at_pixel -q";
    CliRun r = run(cmd + " --debug-nan");
    EXPECT_EQ(r.code, 3) << r.output;
    EXPECT_NE(r.output.find("non-finite sample at pixel (3, 2): integrator 'nan_at_pixel', path "
                            "depth 4, term 'made-up term'"),
              std::string::npos)
        << r.output;
    EXPECT_FALSE(exists(out));

    r = run(cmd);
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("the first: non-finite sample at pixel (3, 2)"), std::string::npos)
        << r.output;
    Image img = read_image(out);
    for (float v : img.data)
        ASSERT_TRUE(std::isfinite(v));
    EXPECT_EQ(img.at(3, 2)[0], 0.f); // both samples dropped: nothing left in the pixel
    EXPECT_EQ(img.at(4, 2)[0], 1.f);
}

TEST(Cli, IntegratorDocsAreGeneratedFromTheSchemas) {
    CliRun r = run("plugins --markdown");
    ASSERT_EQ(r.code, 0) << r.output;
    std::ifstream in(std::string(GILAB_SOURCE_DIR) + "/docs/integrators.md");
    std::string doc((std::istreambuf_iterator<char>(in)), {});
    EXPECT_EQ(doc, r.output) << "regenerate: build/gilab plugins --markdown > docs/integrators.md";
}

TEST(Cli, SceneFormatDocsAreGeneratedFromTheRegistries) {
    CliRun r = run("elements --markdown");
    ASSERT_EQ(r.code, 0) << r.output;
    std::ifstream in(std::string(GILAB_SOURCE_DIR) + "/docs/scene-format.md");
    std::string doc((std::istreambuf_iterator<char>(in)), {});
    EXPECT_EQ(doc, r.output)
        << "regenerate: build/gilab elements --markdown > docs/scene-format.md";
}

TEST(Cli, TimeBudgetWritesImageAndVariance) {
    std::string out = tmp("cli_time.exr"), var = tmp("cli_time.variance.exr");
    std::filesystem::remove(out);
    std::filesystem::remove(var);
    CliRun r = run("render " + box() + " -o " + out + " -D res=16 --time 0.3 --no-png -q");
    ASSERT_EQ(r.code, 0) << r.output;
    ASSERT_TRUE(exists(out));
    ASSERT_TRUE(exists(var));
    auto in = OIIO::ImageInput::open(out);
    EXPECT_GE(std::stoi(in->spec().get_string_attribute("gilab:spp")), 1);
    // a budget far below one pass still renders one pass
    r = run("render " + box() + " -o " + out + " -D res=16 --time 0.000001 --no-png -q");
    ASSERT_EQ(r.code, 0) << r.output;
    auto tiny = OIIO::ImageInput::open(out);
    EXPECT_GE(std::stoi(tiny->spec().get_string_attribute("gilab:spp")), 1);
    Image img = read_image(out);
    double sum = 0;
    for (float x : img.data)
        sum += x;
    EXPECT_GT(sum, 0.0);
}

// `gilab diff`: an image against itself has no error, a 4-spp render against a 64-spp one has
// the error metrics.cpp computes for the pair, and a missing file is an error naming it.
TEST(Cli, DiffPrintsTheMetricsOfCompare) {
    std::string a = tmp("cli_diff_a.exr"), b = tmp("cli_diff_b.exr");
    ASSERT_EQ(run("render " + box() + " -o " + a + " -D res=16 --spp 4 --no-png -q").code, 0);
    ASSERT_EQ(run("render " + box() + " -o " + b + " -D res=16 --spp 64 --no-png -q").code, 0);
    CliRun same = run("diff " + a + " " + a);
    ASSERT_EQ(same.code, 0) << same.output;
    EXPECT_EQ(same.output.rfind("relMSE 0  RMSE 0  bias +0.0000  SSIM 1.0000", 0), 0u)
        << same.output;
    CliRun pair = run("diff " + a + " " + b);
    ASSERT_EQ(pair.code, 0) << pair.output;
    ImageError e = compare_images(read_image(a), read_image(b));
    char want[64];
    std::snprintf(want, sizeof want, "relMSE %.4g ", e.rel_mse);
    EXPECT_EQ(pair.output.rfind(want, 0), 0u) << pair.output << " (want " << want << ")";
    EXPECT_GT(e.rel_mse, 1e-3);
    CliRun missing = run("diff " + a + " " + tmp("no_such.exr"));
    EXPECT_EQ(missing.code, 1);
    EXPECT_NE(missing.output.find("no_such.exr"), std::string::npos) << missing.output;
}

TEST(Cli, StatsPrintsSizeMeanAndRange) {
    std::string path = tmp("cli_stats.exr");
    Image img;
    img.width = 2;
    img.height = 1;
    img.data = {0.5f, 1.f, 2.f, 1.5f, 3.f, 4.f}; // exact in half precision
    write_exr(path, img, ExrOptions{});
    CliRun r = run("stats " + path);
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(r.output.rfind("2x1  mean 1 2 3  min 0.5  max 4  non-finite 0", 0), 0u) << r.output;
    CliRun missing = run("stats " + tmp("no_such_stats.exr"));
    EXPECT_EQ(missing.code, 1);
    EXPECT_NE(missing.output.find("no_such_stats.exr"), std::string::npos) << missing.output;
}

TEST(Cli, JpegOutputAndDisplayOptions) {
    std::string out = tmp("cli_disp.jpg");
    std::filesystem::remove(out);
    std::filesystem::remove(tmp("cli_disp.exr"));
    CliRun r = run("render " + box() + " -o " + out + " -D res=16 --spp 2 --threads 1 --seed 3 " +
                   "--view \"ACES 1.0 - SDR Video\" --exposure 1 -q");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_TRUE(exists(out));
    EXPECT_TRUE(exists(tmp("cli_disp.exr")));
    std::string bad = tmp("cli_baddisp.exr");
    std::filesystem::remove(bad);
    r = run("render " + box() + " -o " + bad + " -D res=16 --spp 2 --display nope -q");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("has no display 'nope'"), std::string::npos) << r.output;
    EXPECT_FALSE(exists(bad)) << "refused before rendering: nothing written";
}

TEST(Cli, PluginThatThrowsIsReportedByName) {
    std::string out = tmp("cli_throws.exr");
    std::filesystem::remove(out);
    CliRun r =
        run("render " + box() + " -o " + out + " -D res=8 --integrator throws --plugin-path " +
            std::string(GILAB_BAD_PLUGIN_DIR) + "/throws -q");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("integrator 'throws' failed: boom in render_tile"), std::string::npos)
        << r.output;
    EXPECT_FALSE(exists(out));
}

// gilab animate: one instance across frames, told which emitters moved (frame_counter shows
// its update count, the moved emitters and the frame in every pixel); a change beyond emitters
// (here the film) makes a new instance per frame.
TEST(Cli, AnimateKeepsTheInstanceWhileOnlyEmittersMove) {
    std::string dir = tmp("anim_counter");
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    std::string common = "animate " + box() + " --frames 3 --spp 1 --integrator frame_counter " +
                         "--plugin-path " + std::string(GILAB_BAD_PLUGIN_DIR) +
                         "/frame_counter --no-png -q";
    CliRun r = run(common + " -D res=8 -D light_x=-0.5:0.5 -o " + dir + "/f_####.exr");
    ASSERT_EQ(r.code, 0) << r.output;
    for (int f = 0; f < 3; ++f) {
        Image img = read_image(dir + "/f_000" + std::to_string(f) + ".exr");
        EXPECT_EQ(img.at(4, 4)[0], float(f)) << "updates before frame " << f;
        EXPECT_EQ(img.at(4, 4)[1], f > 0 ? 1.f : 0.f) << "one emitter moved";
        EXPECT_EQ(img.at(4, 4)[2], float(f)) << "the frame it was told";
    }
    r = run(common + " -D res=8:16 -o " + dir + "/g.exr");
    ASSERT_EQ(r.code, 0) << r.output;
    for (int f = 0; f < 3; ++f) {
        Image img = read_image(dir + "/g_000" + std::to_string(f) + ".exr");
        EXPECT_EQ(img.width, 8 + 4 * f);
        EXPECT_EQ(img.at(2, 2)[0], 0.f) << "a new instance for frame " << f;
    }
}

// Each frame of an animation is the render of the scene with that frame's defaults.
TEST(Cli, AnimateFramesEqualSingleRenders) {
    std::string dir = tmp("anim_path");
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    CliRun r = run("animate " + box() + " --frames 3 -D res=16 -D spp=4 -D light_x=-0.5:0.5 " +
                   "-D light_z=0 --no-png -q -o " + dir + "/frame_##.exr");
    ASSERT_EQ(r.code, 0) << r.output;
    for (const auto& [frame, x] : {std::pair{0, "-0.5"}, {1, "0"}, {2, "0.5"}}) {
        std::string single = dir + "/single_" + std::to_string(frame) + ".exr";
        ASSERT_EQ(run("render " + box() + " -D res=16 -D spp=4 -D light_x=" + x +
                      " --no-png -q -o " + single)
                      .code,
                  0);
        Image a = read_image(dir + "/frame_0" + std::to_string(frame) + ".exr"),
              b = read_image(single);
        EXPECT_EQ(a.data, b.data) << "frame " << frame;
    }
    EXPECT_FALSE(exists(dir + "/frame_03.exr"));
}

// A film whose buffers would not fit in memory is refused before anything is allocated (the
// loader's own limit, 65536 per side, is checked by the bad-input corpus).
TEST(Cli, FilmTooLargeForMemoryIsRefusedUpFront) {
    std::string out = tmp("cli_huge.exr");
    std::filesystem::remove(out);
    auto t0 = std::chrono::steady_clock::now();
    CliRun r = run("render " + box() + " -D res=65536 -o " + out + " -q");
    double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("the film (65536x65536) needs"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("more than this machine has"), std::string::npos) << r.output;
    EXPECT_FALSE(exists(out));
    EXPECT_LT(seconds, 30.0) << "refused before rendering or allocating";
}

// Malformed compare and animate options: a clear message, exit 1, no report folder.
TEST(Cli, CompareAndAnimateRefuseMalformedOptions) {
    std::string dir = tmp("cli_bad_compare");
    std::filesystem::remove_all(dir);
    CliRun r = run("compare " + box() + " --integrator ir:64 --reference-time 1 -o " + dir);
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("integrator sweep 'ir:64': '64' has no name="), std::string::npos)
        << r.output;
    r = run("compare " + box() + " --integrator bdpt --time-budgets 1,x -o " + dir);
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("'x' is not a positive number"), std::string::npos) << r.output;
    EXPECT_FALSE(exists(dir));

    r = run("animate " + box() + " --frames 2 -D light_x=0,1:1 -o " + tmp("cli_bad_anim.exr"));
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("both ends of a range need as many numbers"), std::string::npos)
        << r.output;
    EXPECT_FALSE(exists(tmp("cli_bad_anim_0000.exr")));
}
