// Renders scenes in-process through the real host and the built plugins.
#pragma once

#include "load/loader.hpp"
#include "plugin_registry/registry.hpp"
#include "render/renderer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <vector>

namespace gilab::test {

inline PluginRegistry& plugins() {
    static PluginRegistry reg;
    static bool loaded = (reg.load_all({GILAB_PLUGIN_DIR}), true);
    (void)loaded;
    return reg;
}

inline RenderResult render_xml(const std::string& xml, const LoadOptions& lo = {}) {
    Scene s = load_scene_string(xml, std::string(GILAB_SOURCE_DIR) + "/tests/data/inline.xml", lo);
    RenderOptions ro;
    return render(s, plugins(), ro);
}

inline RenderResult render_file(const std::string& path, const LoadOptions& lo = {}) {
    Scene s = load_scene(path, lo);
    RenderOptions ro;
    ro.allow_unused = lo.allow_unused;
    return render(s, plugins(), ro);
}

inline std::string shared_dir() { return GILAB_SHARED_DIR; }

// The scene files under `dir`, sorted: XML files with a <scene>, not the fragments, includes,
// common files or references beside them.
inline std::vector<std::string> scene_files_under(const std::string& dir) {
    std::vector<std::string> files;
    for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
        std::string p = e.path().string();
        if (e.path().extension() != ".xml") continue;
        bool aside = false;
        for (const char* part : {"/refs/", "/fragments/", "/common/", "/include/"})
            aside = aside || p.find(part) != std::string::npos;
        if (aside) continue;
        std::ifstream in(p);
        std::string text((std::istreambuf_iterator<char>(in)), {});
        if (text.find("<scene") != std::string::npos) files.push_back(p);
    }
    std::sort(files.begin(), files.end());
    return files;
}

// Renders a scene file at 1 spp with its own integrator, expecting no non-finite sample: the
// error message when it is refused, nothing when it renders.
inline std::optional<std::string> refusal_of(const std::string& file, LoadOptions lo = {}) {
    lo.spp = 1;
    try {
        RenderResult r = render_file(file, lo);
        EXPECT_EQ(r.nonfinite, 0u) << file;
        return std::nullopt;
    } catch (const std::exception& e) {
        return std::string(e.what());
    }
}

} // namespace gilab::test
