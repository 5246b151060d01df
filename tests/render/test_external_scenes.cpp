// The real-scene corpus: public Mitsuba scenes that nobody here wrote, laid out outside the
// repository from fetched sources by tools/layout-external-scenes.sh (never committed), found at
// $GILAB_EXTERNAL_SCENES or $HOME/.cache/gilab/external-scenes, skipped when absent. Every scene
// renders with its own integrator and no non-finite pixel, or is refused with its location for
// a reason listed here; a scene with Mitsuba 3's reference mean and variance passes Mitsuba's
// z-test (../shared/scenes/README.md).
#include "io/image_io.hpp"
#include "render_util.hpp"
#include "stats.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>

using namespace gilab;
using namespace gilab::test;
namespace fs = std::filesystem;

namespace {

std::string corpus_dir() {
    if (const char* d = std::getenv("GILAB_EXTERNAL_SCENES")) return d;
    const char* home = std::getenv("HOME");
    return std::string(home ? home : ".") + "/.cache/gilab/external-scenes";
}

#define REQUIRE_CORPUS()                                                                           \
    if (!fs::exists(corpus_dir()))                                                                 \
    GTEST_SKIP() << corpus_dir()                                                                   \
                 << " is absent: lay the real-scene corpus out with "                              \
                    "tools/layout-external-scenes.sh to test it"

// What gilab refuses, and why: a refusal whose message matches none of these fails the test.
struct Refusal {
    const char* message; // a fragment of the error
    const char* reason;
};
const Refusal kRefusals[] = {
    {"shape type \"ellipsoids", "Mitsuba 3's volumetric primitives: not modelled"},
    {"polariz", "polarization: refused on purpose"},
    {"emitter type \"sunsky\"", "Mitsuba's sun and sky model: not modelled yet"},
};

// The files that tools/layout-external-scenes.sh left out (objects the fetched copy lacks), as
// its LEFT_OUT.txt lists them beside the files it laid out: a scene that needs one cannot load,
// for that reason alone.
std::vector<fs::path> left_out_files(const std::string& dir) {
    std::vector<fs::path> out;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
        if (e.path().filename() != "LEFT_OUT.txt") continue;
        std::ifstream in(e.path());
        for (std::string line; std::getline(in, line);)
            if (!line.empty()) out.push_back((e.path().parent_path() / line).lexically_normal());
    }
    return out;
}

// The message says that `scene` names a file, relative to its own folder, that the layout left
// out.
bool needs_left_out_file(const std::string& scene, const std::string& m,
                         const std::vector<fs::path>& left_out) {
    size_t at = m.find("' does not exist in any folder searched");
    if (at == std::string::npos) return false;
    size_t start = m.rfind('\'', at - 1);
    if (start == std::string::npos) return false;
    fs::path wanted =
        (fs::path(scene).parent_path() / m.substr(start + 1, at - start - 1)).lexically_normal();
    return std::find(left_out.begin(), left_out.end(), wanted) != left_out.end();
}

// Mitsuba 3's reference of a test scene: refs/<name without its integrator>_ref_rgb.exr.
std::string reference_of(const std::string& scene) {
    fs::path p(scene);
    std::string stem = p.stem().string();
    size_t cut = stem.rfind('_');
    if (cut == std::string::npos) return "";
    fs::path ref = p.parent_path() / "refs" / (stem.substr(0, cut) + "_ref_rgb.exr");
    return fs::exists(ref) ? ref.string() : "";
}

} // namespace

TEST(ExternalScenes, EveryFileRendersOrIsRefusedForAListedReason) {
    REQUIRE_CORPUS();
    std::vector<std::string> files = scene_files_under(corpus_dir());
    ASSERT_GE(files.size(), 10u) << corpus_dir();
    std::vector<fs::path> left_out = left_out_files(corpus_dir());
    int rendered = 0, replaced = 0, refused = 0;
    for (const std::string& f : files) {
        std::optional<std::string> refused_by = refusal_of(f);
        // another renderer's integrator (guided_path, restirpt): the rest of the scene with path
        if (refused_by && refused_by->find("is not provided by any plugin") != std::string::npos) {
            LoadOptions lo;
            lo.integrator = "path";
            refused_by = refusal_of(f, lo);
            if (!refused_by) {
                std::printf("renders with path in place of its own integrator: %s\n", f.c_str());
                ++replaced;
                continue;
            }
        }
        if (!refused_by) {
            ++rendered;
            continue;
        }
        const std::string& m = *refused_by;
        // located in the scene or in a file it includes
        EXPECT_NE(m.find(".xml:"), std::string::npos) << "refused without a location: " << m;
        const char* why = nullptr;
        for (const Refusal& r : kRefusals)
            if (m.find(r.message) != std::string::npos) why = r.reason;
        if (needs_left_out_file(f, m, left_out)) why = "a file the fetched copy lacks";
        EXPECT_TRUE(why) << "refused for no listed reason: " << m;
        std::printf("refused (%s): %s\n", why ? why : "?", m.substr(0, 200).c_str());
        ++refused;
    }
    std::printf("%d corpus scenes render with their own integrator, %d with path in place of "
                "another renderer's, %d are refused\n",
                rendered, replaced, refused);
}

// Mitsuba's test: spp = 2e6 / pixels, the variance the larger of Mitsuba's per-sample variance
// over spp and the render's own variance of its mean. False where the scene is refused (the
// test above lists why).
bool passes_reference(const std::string& f, const std::string& ref_path, LoadOptions lo) {
    std::string var_path = ref_path.substr(0, ref_path.size() - 4) + "_var.exr";
    try {
        load_scene(f, lo);
    } catch (const std::exception&) {
        return false;
    }
    Image ref = read_image(ref_path), ref_var = read_image(var_path);
    lo.spp = std::max(1, int(2e6 / (double(ref.width) * ref.height)));
    RenderResult r = render_file(f, lo);
    EXPECT_EQ(r.image.width, ref.width) << f;
    EXPECT_EQ(r.image.height, ref.height) << f;
    if (r.image.data.size() != ref.data.size()) return true;
    std::vector<float> var(ref.data.size()), zero(ref.data.size(), 0.f);
    for (size_t i = 0; i < var.size(); ++i)
        var[i] = std::max(r.variance.data[i], std::max(ref_var.data[i], 1e-4f) / float(r.spp_done));
    ZTestResult z = z_test(r.image.data, var, ref.data, zero);
    std::printf("%s with %s at %s spp: %s\n", fs::path(f).filename().c_str(), r.integrator.c_str(),
                std::to_string(r.spp_done).c_str(), z.summary().c_str());
    EXPECT_GE(z.pass_fraction(), 0.9975) << f << ": " << z.summary();
    EXPECT_EQ(r.nonfinite, 0u) << f;
    return true;
}

TEST(ExternalScenes, ScenesWithMitsubaReferencesPassItsZTest) {
    REQUIRE_CORPUS();
    int tested = 0;
    for (const std::string& f : scene_files_under(corpus_dir())) {
        std::string ref_path = reference_of(f);
        if (!ref_path.empty()) tested += passes_reference(f, ref_path, {});
    }
    std::printf("%d corpus scenes compared with Mitsuba 3's references\n", tested);
}

// bdpt in Mitsuba 3's participating-media scenes (their files take the integrator as
// $integrator), against the references their volpath made: medium vertices in every strategy,
// emitters inside media and across boundaries, chromatic and heterogeneous extinction.
TEST(ExternalScenes, BdptPassesMitsubasMediaReferences) {
    REQUIRE_CORPUS();
    int tested = 0;
    for (const std::string& f : scene_files_under(corpus_dir())) {
        std::string ref_path = reference_of(f);
        if (ref_path.empty() || f.find("/participating_media/") == std::string::npos) continue;
        LoadOptions lo;
        lo.defines = {{"integrator", "bdpt"}};
        tested += passes_reference(f, ref_path, lo);
    }
    EXPECT_GE(tested, 12);
}
