// Checks the report folder that the `compare_report_run` CTest fixture wrote with
//   gilab compare scenes/cornell-box.xml --integrator clamped_ir:vpl_count=8,64,512
//     --integrator bdpt --integrator ir:vpl_count=-1 (refused: a failed row) ...
// and the second run that must take the reference from the cache.
#include "io/image_io.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <tinyxml2.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

namespace fs = std::filesystem;
using gilab::Image;

namespace {

const fs::path kReport = GILAB_COMPARE_REPORT;
const fs::path kCachedReport = GILAB_COMPARE_REPORT_CACHED;

nlohmann::json load_json(const fs::path& p) {
    std::ifstream in(p);
    EXPECT_TRUE(in) << p;
    return nlohmann::json::parse(in);
}

std::vector<std::string> lines(const fs::path& p) {
    std::ifstream in(p);
    std::vector<std::string> out;
    for (std::string l; std::getline(in, l);)
        out.push_back(l);
    return out;
}

} // namespace

TEST(CompareReport, JsonAndCsvHoldEveryConfiguration) {
    nlohmann::json j = load_json(kReport / "results.json");
    const auto& rows = j["results"];
    ASSERT_EQ(rows.size(), 5u);
    std::vector<std::string> specs;
    for (const auto& r : rows)
        specs.push_back(r["integrator"]);
    EXPECT_EQ(specs, (std::vector<std::string>{"clamped_ir:vpl_count=8,max_depth=8",
                                               "clamped_ir:vpl_count=64,max_depth=8",
                                               "clamped_ir:vpl_count=512,max_depth=8",
                                               "bdpt:max_depth=8", "ir:vpl_count=-1"}));
    for (size_t i = 0; i < 4; ++i) {
        ASSERT_EQ(rows[i]["status"], "ok") << specs[i];
        EXPECT_GT(rows[i]["render_s"]["median"].get<double>(), 0);
        EXPECT_GT(rows[i]["cpu_s"]["median"].get<double>(), 0);
        EXPECT_GT(rows[i]["rays"].get<double>(), 0);
        EXPECT_GT(rows[i]["peak_rss_mib"].get<double>(), 1);
        EXPECT_GE(rows[i]["error"]["z_fail"].get<double>(), 0); // both variances exist
        EXPECT_TRUE(fs::exists(kReport / rows[i]["image"].get<std::string>()));
        EXPECT_TRUE(fs::exists(kReport / rows[i]["error_image"].get<std::string>()));
    }
    // the refused configuration is a row with the plugin's message; the run went on after it
    EXPECT_EQ(rows[4]["status"], "failed");
    EXPECT_NE(rows[4]["failure"].get<std::string>().find("vpl_count"), std::string::npos)
        << rows[4]["failure"];
    EXPECT_EQ(j["reference"]["source"], "rendered");
    EXPECT_EQ(j["reference"]["has_variance"], true);
    // the reference draws other samples than the runs (the box's seed, 0): sharing theirs, it
    // would be correlated with them and understate their error
    EXPECT_EQ(j["reference"]["seed"], 1000003);
    std::map<std::string, std::string> meta;
    fs::path bdpt_exr = kReport / rows[3]["image"].get<std::string>();
    bdpt_exr.replace_extension(".exr");
    gilab::read_image(bdpt_exr.string(), &meta);
    EXPECT_EQ(meta["seed"], "0");
    EXPECT_FALSE(j["equal_error"]["summary"].empty());

    std::vector<std::string> csv = lines(kReport / "results.csv");
    ASSERT_EQ(csv.size(), 6u); // header + 5
    EXPECT_EQ(csv[0].substr(0, 20), "id,family,integrator");
    EXPECT_NE(csv[5].find("failed"), std::string::npos);
}

TEST(CompareReport, ErrorFallsAsVplCountRises) {
    nlohmann::json j = load_json(kReport / "results.json");
    double e8 = j["results"][0]["error"]["rel_mse"], e64 = j["results"][1]["error"]["rel_mse"],
           e512 = j["results"][2]["error"]["rel_mse"];
    EXPECT_GT(e8, e64);
    EXPECT_GT(e64, e512);
    // and the unbiased bdpt against its own kind of reference: few pixels fail the z-test
    EXPECT_LT(j["results"][3]["error"]["z_fail"].get<double>(), 0.05);
    EXPECT_LT(std::abs(j["results"][3]["error"]["bias"].get<double>()), 0.05);
}

TEST(CompareReport, SecondRunTakesTheReferenceFromTheCache) {
    nlohmann::json j = load_json(kCachedReport / "results.json");
    EXPECT_EQ(j["reference"]["source"], "cache");
    nlohmann::json first = load_json(kReport / "results.json");
    EXPECT_EQ(j["reference"]["path"], first["reference"]["path"]);
    EXPECT_EQ(j["reference"]["spp"], first["reference"]["spp"]);
    // its options came from tests/compare/cached-run.toml
    ASSERT_EQ(j["results"].size(), 1u);
    EXPECT_EQ(j["results"][0]["integrator"], "rsm");
    EXPECT_EQ(j["results"][0]["spp"], 1);
}

// Well-formed (XHTML) markup, and every src and href names a file in the folder.
TEST(CompareReport, HtmlParsesAndReferencesOnlyFilesInTheFolder) {
    tinyxml2::XMLDocument doc;
    ASSERT_EQ(doc.LoadFile((kReport / "report.html").c_str()), tinyxml2::XML_SUCCESS)
        << doc.ErrorStr();
    ASSERT_NE(doc.FirstChildElement("html"), nullptr);
    size_t refs = 0, images = 0, svgs = 0;
    std::function<void(const tinyxml2::XMLElement*)> walk = [&](const tinyxml2::XMLElement* e) {
        if (std::string(e->Name()) == "img") ++images;
        if (std::string(e->Name()) == "svg") ++svgs;
        for (const char* attr : {"src", "href"})
            if (const char* v = e->Attribute(attr)) {
                ++refs;
                std::string ref = v;
                EXPECT_EQ(ref.find("://"), std::string::npos) << ref;
                EXPECT_NE(ref.front(), '/') << ref;
                EXPECT_EQ(ref.find(".."), std::string::npos) << ref;
                EXPECT_TRUE(fs::is_regular_file(kReport / ref)) << ref;
            }
        for (auto* c = e->FirstChildElement(); c; c = c->NextSiblingElement())
            walk(c);
    };
    walk(doc.RootElement());
    EXPECT_EQ(images, 1u + 2u * 4u); // the reference, then image and error map of each result
    EXPECT_EQ(svgs, 1u);
    EXPECT_GE(refs, images + 3u); // and the links to contact.png, results.csv, results.json
}

TEST(CompareReport, RendersInHeadlessChromium) {
    if (std::system("command -v chromium > /dev/null 2>&1") != 0)
        GTEST_SKIP() << "chromium is not installed (tools/setup-debian.sh --test installs it)";
    fs::path shot = kReport.parent_path() / "report-screenshot.png";
    fs::remove(shot);
    std::string cmd = "chromium --headless --no-sandbox --disable-gpu --hide-scrollbars "
                      "--window-size=1200,1400 --screenshot=" +
                      shot.string() + " file://" + fs::absolute(kReport / "report.html").string() +
                      " > /dev/null 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    ASSERT_TRUE(fs::exists(shot));
    Image img = gilab::read_image(shot.string());
    ASSERT_EQ(img.width, 1200);
    // Not blank: a page of text, a plot and pictures has dark pixels and colours.
    size_t dark = 0, coloured = 0, n = size_t(img.width) * img.height;
    for (size_t i = 0; i < n; ++i) {
        const float* p = &img.data[i * 3];
        if (p[0] + p[1] + p[2] < 1.5f) ++dark;
        if (std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]}) > 0.3f) ++coloured;
    }
    EXPECT_GT(double(dark) / double(n), 0.01);
    EXPECT_GT(double(coloured) / double(n), 0.005);
}

TEST(CompareReport, ContactSheetHoldsEveryResult) {
    Image sheet = gilab::read_image((kReport / "contact.png").string());
    // five columns (the reference and four results) of 192-pixel thumbnails with 8-pixel gaps
    EXPECT_EQ(sheet.width, 5 * (192 + 8) + 8);
}
