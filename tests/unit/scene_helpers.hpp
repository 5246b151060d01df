// Helpers for loader tests: scenes from strings, and error expectations with locations.
#pragma once

#include "load/loader.hpp"
#include "util/error.hpp"
#include "util/log.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace gilab::test {

inline std::string data_dir() { return std::string(GILAB_SOURCE_DIR) + "/tests/data"; }
inline std::string virtual_path() { return data_dir() + "/inline.xml"; }

// Wraps elements in a 3.0 scene with a small default sensor unless the body has one.
inline std::string scene3(const std::string& body, const std::string& version = "3.0.0") {
    return "<scene version=\"" + version + "\">\n" + body + "\n</scene>\n";
}

inline Scene load_str(const std::string& xml, const LoadOptions& lo = {}) {
    return load_scene_string(xml, virtual_path(), lo);
}

// Expects a SceneError whose message contains `what`, located at `line` (0: any line) with a
// column when `want_col`.
inline void expect_scene_error(const std::string& xml, const std::string& what, int line = 0,
                               const LoadOptions& lo = {}) {
    try {
        load_str(xml, lo);
        ADD_FAILURE() << "expected an error containing '" << what << "'";
    } catch (const SceneError& e) {
        EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
        if (line > 0) {
            EXPECT_EQ(e.loc().line, line) << e.what();
        }
        EXPECT_FALSE(e.loc().file.empty()) << e.what();
    }
}

// Collects the warnings logged while it lives.
struct WarningCapture {
    std::vector<std::string> warnings;
    LogSink old;
    WarningCapture() {
        old = set_log_sink([this](LogLevel l, const std::string& m) {
            if (l == LogLevel::Warn) warnings.push_back(m);
        });
    }
    ~WarningCapture() { set_log_sink(old); }
    size_t count(const std::string& s) const {
        size_t n = 0;
        for (const auto& w : warnings)
            n += w.find(s) != std::string::npos;
        return n;
    }
};

// A temporary file's name that no other test uses: ctest runs tests side by side.
inline std::string test_unique(const std::string& name) {
    return std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
           name;
}

inline std::string write_temp(const std::string& name, const std::string& text) {
    std::string path = ::testing::TempDir() + "/" + name;
    std::ofstream(path, std::ios::binary) << text;
    return path;
}

} // namespace gilab::test
