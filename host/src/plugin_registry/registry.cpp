#include "registry.hpp"

#include "util/error.hpp"
#include "util/log.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace fs = std::filesystem;

namespace gilab {

PluginRegistry::~PluginRegistry() {
    // Libraries stay mapped until exit: descriptors point into them.
}

std::vector<std::string> PluginRegistry::search_path(const std::vector<std::string>& extra) {
    std::vector<std::string> dirs;
    std::error_code ec;
    fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        dirs.push_back((exe.parent_path() / "plugins").string());
        dirs.push_back(exe.parent_path().string());
        dirs.push_back((exe.parent_path() / ".." / "lib" / "gilab").lexically_normal().string());
    }
    if (const char* env = std::getenv("GILAB_PLUGIN_PATH")) {
        std::stringstream ss(env);
        std::string d;
        while (std::getline(ss, d, ':'))
            if (!d.empty()) dirs.push_back(d);
    }
    for (const std::string& d : extra)
        dirs.push_back(d);
    return dirs;
}

void PluginRegistry::load_all(const std::vector<std::string>& dirs) {
    for (const std::string& d : dirs) {
        std::error_code ec;
        if (!fs::is_directory(d, ec)) continue;
        std::vector<std::string> files;
        for (const auto& entry : fs::directory_iterator(d, ec)) {
            std::string name = entry.path().filename().string();
            if (name.rfind("gilab_", 0) == 0 && entry.path().extension() == ".so")
                files.push_back(entry.path().string());
        }
        std::sort(files.begin(), files.end());
        for (const std::string& f : files)
            load_library(f);
    }
}

namespace {
struct RegisterCtx {
    PluginRegistry* self;
    std::vector<RegisteredIntegrator>* list;
    std::string library;
    std::string error;
    uint32_t version = 0;
};
} // namespace

void PluginRegistry::load_library(const std::string& path) {
    std::string canon = fs::weakly_canonical(path).string();
    if (std::find(loaded_paths_.begin(), loaded_paths_.end(), canon) != loaded_paths_.end()) return;
    void* h = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!h) throw Error("plugin '" + path + "' cannot be loaded: " + dlerror());
    auto version_fn =
        reinterpret_cast<gl_plugin_api_version_fn>(dlsym(h, "gilab_plugin_api_version"));
    auto register_fn = reinterpret_cast<gl_plugin_register_fn>(dlsym(h, "gilab_plugin_register"));
    if (!version_fn || !register_fn) {
        dlclose(h);
        throw Error("plugin '" + path +
                    "' is refused: it does not export gilab_plugin_api_version "
                    "and gilab_plugin_register");
    }
    uint32_t v = version_fn();
    if (v < 1 || v > GILAB_API_VERSION) { // older plugins see a prefix of today's table
        dlclose(h);
        throw Error("plugin '" + path + "' is refused: it was built for host interface version " +
                    std::to_string(v) + ", this host implements version " +
                    std::to_string(GILAB_API_VERSION));
    }
    RegisterCtx ctx{this, &integrators_, path, "", v};
    gl_registry reg;
    reg.ctx = &ctx;
    reg.register_integrator = [](void* c, const gl_integrator_desc* d) -> int {
        auto* rc = static_cast<RegisterCtx*>(c);
        if (!d || !d->name || !d->create || !d->render_tile || !d->destroy) {
            rc->error = "an integrator descriptor is incomplete";
            return GL_ERROR;
        }
        for (const RegisteredIntegrator& r : *rc->list)
            if (std::string(r.desc->name) == d->name) {
                rc->error = std::string("integrator '") + d->name + "' is already registered by '" +
                            r.library + "'";
                return GL_ERROR;
            }
        rc->list->push_back({d, rc->library, rc->version});
        return GL_OK;
    };
    int status = register_fn(&reg);
    if (status != GL_OK) {
        // Registered entries of this library point into it: drop them before unloading.
        integrators_.erase(
            std::remove_if(integrators_.begin(), integrators_.end(),
                           [&](const RegisteredIntegrator& r) { return r.library == path; }),
            integrators_.end());
        dlclose(h);
        throw Error("plugin '" + path +
                    "' failed to register: " + (ctx.error.empty() ? "error status" : ctx.error));
    }
    handles_.push_back(h);
    loaded_paths_.push_back(canon);
}

const RegisteredIntegrator* PluginRegistry::find_or_load(const std::string& name,
                                                         const std::vector<std::string>& dirs) {
    if (const RegisteredIntegrator* r = find(name)) return r;
    for (const std::string& d : dirs) {
        std::error_code ec;
        fs::path candidate = fs::path(d) / ("gilab_" + name + ".so");
        if (fs::exists(candidate, ec)) {
            load_library(candidate.string());
            if (const RegisteredIntegrator* r = find(name)) return r;
        }
    }
    load_all(dirs);
    return find(name);
}

const RegisteredIntegrator* PluginRegistry::find(const std::string& name) const {
    for (const RegisteredIntegrator& r : integrators_)
        if (name == r.desc->name) return &r;
    return nullptr;
}

namespace {
const char* type_name(int t) {
    switch (t) {
    case GL_PARAM_BOOL:
        return "boolean";
    case GL_PARAM_INT:
        return "integer";
    case GL_PARAM_FLOAT:
        return "float";
    case GL_PARAM_STRING:
        return "string";
    }
    return "?";
}

std::string fmt_num(double v) {
    std::ostringstream ss;
    ss << v;
    return ss.str();
}
} // namespace

ParamBlock::ParamBlock(const gl_integrator_desc& desc, const IntegratorDesc& given,
                       bool allow_unused) {
    std::string who = std::string("integrator '") + desc.name + "'";
    for (const auto& [name, prop] : given.params) {
        bool known = false;
        for (uint32_t i = 0; i < desc.param_count; ++i)
            known = known || name == desc.params[i].name;
        if (known) continue;
        std::string names;
        for (uint32_t i = 0; i < desc.param_count; ++i)
            names += std::string(i ? ", " : "") + desc.params[i].name;
        std::string msg = who + " has no parameter '" + name +
                          "' (it has: " + (names.empty() ? "none" : names) + ")";
        if (!allow_unused)
            throw SceneError(prop.loc, msg + "; --allow-unused makes this a warning");
        warn(prop.loc.str() + ": " + msg + "; ignored");
    }
    values_.resize(desc.param_count);
    for (uint32_t i = 0; i < desc.param_count; ++i) {
        const gl_param_def& d = desc.params[i];
        gl_param_value& v = values_[i];
        v.name = d.name;
        v.type = d.type;
        const ParamValue* p = nullptr;
        for (const auto& [name, prop] : given.params)
            if (name == d.name) p = &prop;
        SourceLoc loc = p ? p->loc : given.loc;
        std::string text = d.default_value ? d.default_value : "";
        auto bad = [&](const std::string& why) {
            throw SceneError(loc, who + " parameter '" + d.name + "': " + why);
        };
        switch (d.type) {
        case GL_PARAM_BOOL:
            if (p && p->kind != ParamValue::Kind::Bool)
                bad(std::string("expected a boolean, got ") + p->written_as);
            v.i = p ? p->b : (text == "true" || text == "1");
            break;
        case GL_PARAM_INT:
            if (p && p->kind != ParamValue::Kind::Int)
                bad(std::string("expected an integer, got ") + p->written_as);
            v.i = p ? p->i : std::strtoll(text.c_str(), nullptr, 10);
            if (double(v.i) < d.min || double(v.i) > d.max)
                bad(std::to_string(v.i) + " is out of range [" + fmt_num(d.min) + ", " +
                    fmt_num(d.max) + "]");
            break;
        case GL_PARAM_FLOAT:
            if (p && p->kind != ParamValue::Kind::Float && p->kind != ParamValue::Kind::Int)
                bad(std::string("expected a float, got ") + p->written_as);
            v.f = p ? (p->kind == ParamValue::Kind::Int ? double(p->i) : p->f)
                    : std::strtod(text.c_str(), nullptr);
            if (!std::isfinite(v.f) || v.f < d.min || v.f > d.max)
                bad(fmt_num(v.f) + " is out of range [" + fmt_num(d.min) + ", " + fmt_num(d.max) +
                    "]");
            break;
        case GL_PARAM_STRING:
            if (p && p->kind != ParamValue::Kind::String)
                bad(std::string("expected a string, got ") + p->written_as);
            strings_.push_back(p ? p->s : text);
            v.s = strings_.back().c_str();
            break;
        default:
            bad("the plugin declares an unknown parameter type");
        }
    }
    set_.values = values_.data();
    set_.count = uint32_t(values_.size());
}

std::vector<std::pair<std::string, std::string>> ParamBlock::describe() const {
    std::vector<std::pair<std::string, std::string>> out;
    for (const gl_param_value& v : values_) {
        std::string s;
        switch (v.type) {
        case GL_PARAM_BOOL:
            s = v.i ? "true" : "false";
            break;
        case GL_PARAM_INT:
            s = std::to_string(v.i);
            break;
        case GL_PARAM_FLOAT:
            s = fmt_num(v.f);
            break;
        default:
            s = v.s ? v.s : "";
            break;
        }
        out.emplace_back(v.name, s);
    }
    return out;
}

std::string format_schema(const gl_integrator_desc& d) {
    std::ostringstream ss;
    ss << d.name << ": " << (d.doc ? d.doc : "") << "\n";
    for (uint32_t i = 0; i < d.param_count; ++i) {
        const gl_param_def& p = d.params[i];
        ss << "  " << p.name << " (" << type_name(p.type) << ", default " << p.default_value;
        if (p.type == GL_PARAM_INT || p.type == GL_PARAM_FLOAT)
            ss << ", range [" << fmt_num(p.min) << ", " << fmt_num(p.max) << "]";
        ss << "): " << (p.doc ? p.doc : "") << "\n";
    }
    return ss.str();
}

} // namespace gilab

namespace gilab {

std::string format_schema_markdown(const gl_integrator_desc& d) {
    std::ostringstream ss;
    ss << "## `" << d.name << "`\n\n" << (d.doc ? d.doc : "") << "\n\n";
    ss << "| parameter | type | default | range | meaning |\n|---|---|---|---|---|\n";
    for (uint32_t i = 0; i < d.param_count; ++i) {
        const gl_param_def& p = d.params[i];
        ss << "| `" << p.name << "` | " << type_name(p.type) << " | " << p.default_value << " | ";
        if (p.type == GL_PARAM_INT || p.type == GL_PARAM_FLOAT)
            ss << "[" << fmt_num(p.min) << ", " << fmt_num(p.max) << "]";
        ss << " | " << (p.doc ? p.doc : "") << " |\n";
    }
    return ss.str();
}

} // namespace gilab
