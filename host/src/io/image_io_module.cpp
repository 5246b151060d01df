// The image I/O module: files through OpenImageIO, display images through an OpenColorIO view
// transform, and the few image operations of the compare report. Everything here is internal
// but the table at the end.
#include "io/image_io_module.hpp"

#include "util/error.hpp"

#include <OpenColorIO/OpenColorIO.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace fs = std::filesystem;
namespace OCIO = OCIO_NAMESPACE;

namespace gilab {

namespace {

// Writes through OIIO into a temporary file next to `path`, then renames it over `path`.
void write_atomic(const std::string& path, const OIIO::ImageSpec& spec, OIIO::TypeDesc src_type,
                  const void* pixels) {
    auto out = OIIO::ImageOutput::create(path);
    if (!out) throw Error("cannot write '" + path + "': " + OIIO::geterror());
    std::string tmp = path + ".tmp-" + std::to_string(::getpid());
    if (!out->open(tmp, spec)) {
        std::string why = out->geterror();
        std::remove(tmp.c_str());
        throw Error("cannot write '" + path + "': " + why);
    }
    bool ok = out->write_image(src_type, pixels) && out->close();
    if (!ok) {
        std::string why = out->geterror();
        std::remove(tmp.c_str());
        throw Error("cannot write '" + path + "': " + why);
    }
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) {
        std::remove(tmp.c_str());
        throw Error("cannot move the finished image into '" + path + "': " + ec.message());
    }
}

std::string exe_dir() {
    std::error_code ec;
    fs::path p = fs::read_symlink("/proc/self/exe", ec);
    return ec ? std::string(".") : p.parent_path().string();
}

std::string default_ocio_config() {
    fs::path dir = exe_dir();
    for (fs::path c :
         {dir / "ocio" / "config.ocio", dir / ".." / "share" / "gilab" / "ocio" / "config.ocio",
          dir / ".." / "ocio" / "config.ocio"}) {
        std::error_code ec;
        if (fs::exists(c, ec)) return c.lexically_normal().string();
    }
#ifdef GILAB_SOURCE_OCIO_CONFIG
    return GILAB_SOURCE_OCIO_CONFIG;
#else
    return "";
#endif
}

TexturePixels read_texture(const std::string& path, const SourceLoc& loc) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec))
        throw SceneError(loc, "texture file '" + path + "' does not exist or is not a file");
    // The colours as stored: OIIO would multiply a PNG's or TIFF's by its alpha, and Mitsuba
    // (0.6 and 3) reads a bitmap's colour without its alpha.
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(path, &config);
    if (!in) throw SceneError(loc, "cannot read texture '" + path + "': " + OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0 ||
        double(spec.width) * spec.height > double(1 << 28))
        throw SceneError(loc, "texture '" + path + "' has unusable dimensions");
    TexturePixels t;
    t.width = spec.width;
    t.height = spec.height;
    t.channels = spec.nchannels;
    t.srgb = spec.format == OIIO::TypeDesc::UINT8 || spec.format == OIIO::TypeDesc::UINT16;
    t.data.resize(size_t(t.width) * t.height * t.channels);
    if (!in->read_image(0, 0, 0, t.channels, OIIO::TypeDesc::FLOAT, t.data.data()))
        throw SceneError(loc, "cannot read texture '" + path + "': " + in->geterror());
    in->close();
    return t;
}

void write_exr(const std::string& path, const Image& img, const ExrOptions& opts) {
    int nch = opts.channels == "luminance" ? 1 : opts.channels == "rgba" ? 4 : 3;
    std::vector<float> data(size_t(img.width) * img.height * nch);
    for (size_t i = 0; i < size_t(img.width) * img.height; ++i) {
        const float* s = &img.data[i * img.channels];
        float* d = &data[i * nch];
        auto clean = [](float v) { return std::isfinite(v) ? v : 0.f; };
        if (nch == 1)
            d[0] = clean(luminance(Color(s[0], s[1], s[2])));
        else {
            for (int c = 0; c < 3; ++c)
                d[c] = clean(s[c]);
            if (nch == 4) d[3] = 1.f;
        }
    }
    OIIO::ImageSpec spec(img.width, img.height, nch,
                         opts.half ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT);
    if (nch == 1) spec.channelnames = {"Y"};
    static const float rec709[8] = {0.64f, 0.33f, 0.30f, 0.60f, 0.15f, 0.06f, 0.3127f, 0.3290f};
    spec.attribute("chromaticities", OIIO::TypeDesc(OIIO::TypeDesc::FLOAT, 8), rec709);
    spec.attribute("compression", "zip");
    for (const auto& [k, v] : opts.metadata)
        spec.attribute("gilab:" + k, v);
    write_atomic(path, spec, OIIO::TypeDesc::FLOAT, data.data());
}

// The CPU processor for the options' display and view; errors name what is missing.
OCIO::ConstCPUProcessorRcPtr display_processor(const DisplayOptions& opts) {
    std::string cfg_path = opts.config;
    if (cfg_path.empty()) {
        const char* env = std::getenv("OCIO");
        cfg_path = env && *env ? env : default_ocio_config();
    }
    if (cfg_path.empty()) throw Error("no OCIO config: set $OCIO or pass --ocio-config");
    try {
        OCIO::ConstConfigRcPtr config = OCIO::Config::CreateFromFile(cfg_path.c_str());
        std::string display = opts.display.empty() ? config->getDefaultDisplay() : opts.display;
        bool found = false;
        for (int i = 0; i < config->getNumDisplays(); ++i)
            found = found || display == config->getDisplay(i);
        if (!found) throw Error("OCIO config '" + cfg_path + "' has no display '" + display + "'");
        std::string view = opts.view.empty() ? config->getDefaultView(display.c_str()) : opts.view;
        found = false;
        for (int i = 0; i < config->getNumViews(display.c_str()); ++i)
            found = found || view == config->getView(display.c_str(), i);
        if (!found) throw Error("OCIO display '" + display + "' has no view '" + view + "'");
        auto t = OCIO::DisplayViewTransform::Create();
        t->setSrc(OCIO::ROLE_SCENE_LINEAR);
        t->setDisplay(display.c_str());
        t->setView(view.c_str());
        return config->getProcessor(t)->getDefaultCPUProcessor();
    } catch (const OCIO::Exception& e) {
        throw Error("OCIO (" + cfg_path + "): " + e.what());
    }
}

void check_display(const DisplayOptions& opts) { display_processor(opts); }

void write_display_referred(const std::string& path, const Image& img);

void write_display(const std::string& path, const Image& img, const DisplayOptions& opts) {
    OCIO::ConstCPUProcessorRcPtr cpu = display_processor(opts);
    std::vector<float> px(size_t(img.width) * img.height * 3);
    float scale = std::exp2(opts.exposure);
    for (size_t i = 0; i < size_t(img.width) * img.height; ++i)
        for (int c = 0; c < 3; ++c) {
            float v = img.data[i * img.channels + c] * scale;
            px[i * 3 + c] = std::isfinite(v) ? v : 0.f;
        }
    try {
        OCIO::PackedImageDesc desc(px.data(), img.width, img.height, 3);
        cpu->apply(desc);
    } catch (const OCIO::Exception& e) {
        throw Error(std::string("OCIO: ") + e.what());
    }
    Image encoded{img.width, img.height, 3, std::move(px)};
    write_display_referred(path, encoded);
}

void write_display_referred(const std::string& path, const Image& img) {
    std::vector<unsigned char> bytes(size_t(img.width) * img.height * 3);
    for (size_t i = 0; i < size_t(img.width) * img.height; ++i)
        for (int c = 0; c < 3; ++c) {
            float v = img.data[i * img.channels + std::min(c, img.channels - 1)];
            v = std::isfinite(v) ? std::clamp(v, 0.f, 1.f) : 0.f;
            bytes[i * 3 + c] = static_cast<unsigned char>(std::lround(v * 255.f));
        }
    OIIO::ImageSpec spec(img.width, img.height, 3, OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:ColorSpace", "sRGB");
    write_atomic(path, spec, OIIO::TypeDesc::UINT8, bytes.data());
}

Image read_image(const std::string& path, std::map<std::string, std::string>* metadata) {
    auto in = OIIO::ImageInput::open(path);
    if (!in) throw Error("cannot read '" + path + "': " + OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    if (metadata)
        for (const OIIO::ParamValue& pv : spec.extra_attribs) {
            std::string name = pv.name().string();
            if (name.rfind("gilab:", 0) == 0 && pv.type() == OIIO::TypeDesc::STRING)
                (*metadata)[name.substr(6)] = pv.get_string();
        }
    Image img;
    img.width = spec.width;
    img.height = spec.height;
    img.channels = 3;
    std::vector<float> px(size_t(spec.width) * spec.height * spec.nchannels);
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, px.data()))
        throw Error("cannot read '" + path + "': " + in->geterror());
    img.data.resize(size_t(img.width) * img.height * 3);
    for (size_t i = 0; i < size_t(img.width) * img.height; ++i)
        for (int c = 0; c < 3; ++c)
            img.data[i * 3 + c] = px[i * spec.nchannels + std::min(c, spec.nchannels - 1)];
    return img;
}

Image from_buf(const OIIO::ImageBuf& b) {
    Image img;
    img.width = b.spec().width;
    img.height = b.spec().height;
    img.channels = 3;
    img.data.resize(size_t(img.width) * img.height * 3);
    b.get_pixels(OIIO::ROI(0, img.width, 0, img.height, 0, 1, 0, 3), OIIO::TypeDesc::FLOAT,
                 img.data.data());
    return img;
}

OIIO::ImageBuf to_buf(const Image& img) {
    OIIO::ImageBuf b(OIIO::ImageSpec(img.width, img.height, img.channels, OIIO::TypeDesc::FLOAT));
    b.set_pixels(OIIO::ROI(0, img.width, 0, img.height, 0, 1, 0, img.channels),
                 OIIO::TypeDesc::FLOAT, img.data.data());
    return b;
}

// A one-channel image of values in [0, 1] through one of OIIO's colour maps.
Image color_map(const Image& levels, const std::string& map) {
    OIIO::ImageBuf coloured = OIIO::ImageBufAlgo::color_map(to_buf(levels), 0, map);
    if (coloured.has_error()) throw Error("false-colour map: " + coloured.geterror());
    return from_buf(coloured);
}

Image resize(const Image& img, int width, int height) {
    return from_buf(
        OIIO::ImageBufAlgo::resize(to_buf(img), "", 0.f, OIIO::ROI(0, width, 0, height)));
}

// False when no font was found.
bool draw_text(Image& img, int x, int y, const std::string& text, int size, Color color) {
    OIIO::ImageBuf b = to_buf(img);
    const float c[3] = {color.x, color.y, color.z};
    if (!OIIO::ImageBufAlgo::render_text(b, x, y, text, size, "DejaVuSans", c)) return false;
    img = from_buf(b);
    return true;
}

// Inside the unnamed namespace, so that these names are the module's own functions and not
// the host's forwarding functions of the same names (io/image_io.hpp).
const ImageIoModule kTable{kImageIoModuleVersion,
                           read_texture,
                           read_image,
                           write_exr,
                           check_display,
                           write_display,
                           write_display_referred,
                           default_ocio_config,
                           color_map,
                           resize,
                           draw_text};

} // namespace
} // namespace gilab

extern "C" __attribute__((visibility("default"))) const gilab::ImageIoModule*
gilab_image_io_module() {
    return &gilab::kTable;
}
