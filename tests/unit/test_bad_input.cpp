// The bad-input corpus (tests/bad/, listed in EXPECTED.tsv): every file must be refused with
// a message that says what is wrong, and where (file, and line when EXPECTED.tsv gives one),
// without a crash. Scenes that load are also rendered, on a tiny film, so that integrator
// parameters meet their plugin's schema.
#include "render_util.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

using namespace gilab;
using namespace gilab::test;

namespace {

struct BadCase {
    std::string file, expect;
    int line = 0;
};

std::vector<BadCase> corpus() {
    std::vector<BadCase> out;
    std::ifstream in(std::string(GILAB_SOURCE_DIR) + "/tests/bad/EXPECTED.tsv");
    std::string row;
    while (std::getline(in, row)) {
        if (row.empty() || row[0] == '#') continue;
        std::stringstream ss(row);
        BadCase c;
        std::string line;
        std::getline(ss, c.file, '\t');
        std::getline(ss, c.expect, '\t');
        std::getline(ss, line, '\t');
        c.line = std::stoi(line);
        out.push_back(c);
    }
    return out;
}

} // namespace

TEST(BadInput, EveryCorpusFileIsRefusedClearly) {
    std::vector<BadCase> cases = corpus();
    ASSERT_GE(cases.size(), 100u);
    for (const BadCase& c : cases) {
        std::string path = std::string(GILAB_SOURCE_DIR) + "/tests/bad/" + c.file;
        try {
            Scene s = load_scene(path, {});
            s.film.width = s.film.height = 4;
            s.camera.width = s.camera.height = 4;
            s.sampler.sample_count = 1;
            render(s, plugins(), {});
            ADD_FAILURE() << c.file << " was accepted; expected: " << c.expect;
        } catch (const SceneError& e) {
            std::string msg = e.what();
            EXPECT_NE(msg.find(c.expect), std::string::npos) << c.file << ": " << msg;
            EXPECT_FALSE(e.loc().file.empty()) << c.file << ": " << msg;
            if (c.line > 0) {
                EXPECT_EQ(e.loc().line, c.line) << c.file << ": " << msg;
            }
        } catch (const std::exception& e) { // plugin and I/O errors name what failed
            std::string msg = e.what();
            EXPECT_NE(msg.find(c.expect), std::string::npos) << c.file << ": " << msg;
            EXPECT_EQ(c.line, 0) << c.file << " should carry a location: " << msg;
        }
    }
}
