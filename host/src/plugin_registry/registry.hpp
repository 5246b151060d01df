// Plugin libraries: found on a search path, version-checked before anything else is called,
// and registered by name. A mismatched or broken library is refused loudly, never skipped.
#pragma once

#include "plugin_registry/integrator_desc.hpp"

#include <gilab/gilab_api.h>

#include <deque>
#include <memory>
#include <string>
#include <vector>

namespace gilab {

struct RegisteredIntegrator {
    const gl_integrator_desc* desc;
    std::string library;      // file it came from
    uint32_t api_version = 0; // the plugin's; fields of newer versions are not read
    // the v3 entry point, or null (older plugins' descriptors end before it)
    auto scene_changed() const { return api_version >= 3 ? desc->scene_changed : nullptr; }
};

class PluginRegistry {
  public:
    PluginRegistry() = default;
    ~PluginRegistry();
    PluginRegistry(const PluginRegistry&) = delete;
    PluginRegistry& operator=(const PluginRegistry&) = delete;

    // Next to the executable (plugins/ and the folder itself), then $GILAB_PLUGIN_PATH, then
    // the given extra folders (--plugin-path).
    static std::vector<std::string> search_path(const std::vector<std::string>& extra);
    // Loads every gilab_*.so found in the folders; errors name the file.
    void load_all(const std::vector<std::string>& dirs);
    void load_library(const std::string& path);

    const RegisteredIntegrator* find(const std::string& name) const;
    // On demand: gilab_<name>.so first, then every library of the folders.
    const RegisteredIntegrator* find_or_load(const std::string& name,
                                             const std::vector<std::string>& dirs);
    const std::vector<RegisteredIntegrator>& integrators() const { return integrators_; }

  private:
    std::vector<void*> handles_;
    std::vector<RegisteredIntegrator> integrators_;
    std::vector<std::string> loaded_paths_;
};

// Integrator parameters checked against a plugin's schema, in the C form the plugin reads.
class ParamBlock {
  public:
    ParamBlock(const gl_integrator_desc& desc, const IntegratorDesc& scene_params,
               bool allow_unused);
    const gl_param_set* set() const { return &set_; }
    // name=value pairs for metadata and reports
    std::vector<std::pair<std::string, std::string>> describe() const;

  private:
    std::vector<gl_param_value> values_;
    std::deque<std::string> strings_;
    gl_param_set set_{};
};

std::string format_schema(const gl_integrator_desc& desc);          // for `gilab plugins`
std::string format_schema_markdown(const gl_integrator_desc& desc); // docs/integrators.md

} // namespace gilab
