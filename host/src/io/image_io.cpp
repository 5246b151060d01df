// The host's side of image I/O: finds and loads the module that links OIIO and OCIO, on a
// helper thread (started by `gilab render` once its plugin is loaded, else by the first image
// call), and forwards every call to it. The module's 260 libraries keep the dynamic loader's
// lock for most of the load, so what the render itself opens goes before it: the plugin (by
// the caller) and TBB's libraries (here).
#include "io/image_io.hpp"
#include "io/image_io_module.hpp"

#include "color/spectrum.hpp"
#include "util/error.hpp"
#include "util/parallel.hpp"

#include <dlfcn.h>

#include <array>

#include <filesystem>
#include <fstream>
#include <future>
#include <mutex>

namespace fs = std::filesystem;

namespace gilab {

namespace {

constexpr const char* kModuleFile = "libgilab-image-io.so";

// Next to the executable (the build tree's gilab), in the installed lib/gilab, or where this
// build put it (tests and benchmarks, which live in other folders of the build tree).
std::vector<std::string> module_candidates() {
    std::vector<std::string> c;
    std::error_code ec;
    fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        c.push_back((exe.parent_path() / kModuleFile).string());
        c.push_back((exe.parent_path() / ".." / "lib" / "gilab" / kModuleFile).string());
    }
    // The binary this code is in, when it is not the executable: the Python module, installed
    // in lib/gilab/python beside the image module's lib/gilab.
    Dl_info self{};
    if (dladdr(reinterpret_cast<void*>(&module_candidates), &self) && self.dli_fname) {
        fs::path dir = fs::path(self.dli_fname).parent_path();
        c.push_back((dir / kModuleFile).string());
        c.push_back((dir / ".." / kModuleFile).string());
    }
#ifdef GILAB_IMAGE_IO_MODULE_PATH
    c.push_back(GILAB_IMAGE_IO_MODULE_PATH);
#endif
    return c;
}

// Opened as the module's dependencies, each of OIIO's 260 libraries resolves its symbols in
// the module's whole scope, in breadth-first order: OpenVDB, deep in it, binds 57,000 of its own
// symbols, each found after most of the other libraries. Opened first, on its own, a library
// finds its own symbols and its dependencies' near the front of its scope. The order comes from
// the build (tools/load-order.sh); a library that fails to open here is left to the module's
// own load, which reports what is missing. Loading took 0.40 s of CPU, and 0.28 s this way.
void open_dependencies_first(const std::string& module) {
    std::ifstream in(module + ".load-order");
    for (std::string lib; std::getline(in, lib);)
        if (!lib.empty()) dlopen(lib.c_str(), RTLD_LAZY | RTLD_LOCAL); // kept open, as the module
}

const ImageIoModule* load_module() {
    std::string tried, why;
    for (const std::string& path : module_candidates()) {
        std::error_code ec;
        if (!fs::exists(path, ec)) {
            tried += (tried.empty() ? "" : ", ") + path;
            continue;
        }
        open_dependencies_first(path);
        // Lazy binding: the 260 libraries' functions are bound when first called, not all
        // of them now (a tenth of the load time).
        void* h = dlopen(path.c_str(), RTLD_LAZY | RTLD_LOCAL);
        if (!h) throw Error("cannot load gilab's image I/O module '" + path + "': " + dlerror());
        auto get = reinterpret_cast<const ImageIoModule* (*)()>(dlsym(h, "gilab_image_io_module"));
        const ImageIoModule* m = get ? get() : nullptr;
        if (!m || m->version != kImageIoModuleVersion)
            throw Error("'" + path + "' is not this build's image I/O module");
        return m; // never unloaded: OIIO keeps threads and caches until exit
    }
    throw Error("gilab's image I/O module (" + std::string(kModuleFile) +
                ") is missing; looked for " + tried);
}

std::once_flag g_started;
std::shared_future<const ImageIoModule*> g_module;

const ImageIoModule& io() {
    start_loading_image_io();
    return *g_module.get(); // rethrows the loader's error to every caller
}

} // namespace

void start_loading_image_io() {
    std::call_once(g_started, [] {
        open_parallel_runtime();
        g_module = std::async(std::launch::async, load_module).share();
    });
}

void wait_for_image_io() { io(); }

TexturePixels read_texture_pixels(const std::string& path, const SourceLoc& loc) {
    return io().read_texture(path, loc);
}

DecodedTexture load_texture_image(const std::string& path, const TextureDecode& decode,
                                  const SourceLoc& loc) {
    return decode_texture(read_texture_pixels(path, loc), decode, path, loc);
}

DecodedTexture decode_texture(const TexturePixels& px, const TextureDecode& decode,
                              const std::string& path, const SourceLoc& loc) {
    // The channel's index as 0.6 finds it by name: a grey image has y (and a), a colour image
    // r, g, b (or x, y, z) and a; alpha comes last
    int channel = -1;
    if (decode.channel) {
        bool grey = px.channels <= 2;
        switch (decode.channel) {
        case 'a':
            channel = px.channels % 2 == 0 ? px.channels - 1 : -1;
            break;
        case 'y':
            channel = grey ? 0 : 1;
            break;
        case 'r':
        case 'x':
            channel = grey ? -1 : 0;
            break;
        case 'g':
            channel = grey ? -1 : 1;
            break;
        case 'b':
        case 'z':
            channel = grey ? -1 : 2;
            break;
        }
        if (channel < 0)
            throw SceneError(loc, "texture '" + path + "' has " + std::to_string(px.channels) +
                                      " channels: it has no channel " +
                                      std::string(1, decode.channel));
    }
    DecodedTexture t;
    t.width = px.width;
    t.height = px.height;
    t.pixels.resize(size_t(t.width) * t.height);
    using Curve = TextureDecode::Curve;
    Curve curve =
        decode.curve == Curve::FromFile ? (px.srgb ? Curve::Srgb : Curve::Linear) : decode.curve;
    // 8-bit files hold 256 values: their sRGB decoding from a table, the very floats that
    // srgb_to_linear gives (a value the table does not hold, 16-bit data, is computed).
    static const std::array<std::pair<float, float>, 256> k8bit = [] {
        std::array<std::pair<float, float>, 256> t;
        for (int k = 0; k < 256; ++k)
            t[k] = {float(k) / 255.f, srgb_to_linear(float(k) / 255.f)};
        return t;
    }();
    auto linear = [&](float v) {
        if (curve == Curve::Srgb) {
            float k = v * 255.f + 0.5f;
            if (k >= 0.f && k < 256.f && k8bit[int(k)].first == v) return k8bit[int(k)].second;
            return srgb_to_linear(v);
        }
        if (curve == Curve::Power) return std::copysign(std::pow(std::abs(v), decode.gamma), v);
        return v;
    };
    Color sum(0.f);
    for (size_t i = 0; i < t.pixels.size(); ++i) {
        const float* p = &px.data[i * size_t(px.channels)];
        Color c = channel >= 0       ? Color(p[channel])
                  : px.channels >= 3 ? Color(p[0], p[1], p[2])
                                     : Color(p[0]);
        // alpha is stored linearly whatever the colour's curve
        if (decode.channel != 'a') c = Color(linear(c.x), linear(c.y), linear(c.z));
        if (!is_finite(c))
            throw SceneError(loc, "texture '" + path + "' contains non-finite values");
        t.pixels[i] = c;
        sum += c;
    }
    t.mean = sum / float(t.pixels.size());
    return t;
}

bool is_display_format(const std::string& path) {
    std::string e = fs::path(path).extension().string();
    for (char& c : e)
        c = char(std::tolower(static_cast<unsigned char>(c)));
    return e == ".png" || e == ".jpg" || e == ".jpeg";
}

Image read_image(const std::string& path, std::map<std::string, std::string>* metadata) {
    return io().read_image(path, metadata);
}
void write_exr(const std::string& path, const Image& img, const ExrOptions& opts) {
    io().write_exr(path, img, opts);
}
void check_display(const DisplayOptions& opts) { io().check_display(opts); }
void write_display(const std::string& path, const Image& img, const DisplayOptions& opts) {
    io().write_display(path, img, opts);
}
void write_display_referred(const std::string& path, const Image& img) {
    io().write_display_referred(path, img);
}
std::string default_ocio_config() { return io().default_ocio_config(); }
Image color_map(const Image& levels, const std::string& map) { return io().color_map(levels, map); }
Image resize_image(const Image& img, int width, int height) {
    return io().resize(img, width, height);
}
bool draw_text(Image& img, int x, int y, const std::string& text, int size, Color color) {
    return io().draw_text(img, x, y, text, size, color);
}

} // namespace gilab
