// Renders scenes in-process through the real host and the built plugins.
#pragma once

#include "plugins/registry.hpp"
#include "render/renderer.hpp"
#include "scene/loader.hpp"

#include <string>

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

} // namespace gilab::test
