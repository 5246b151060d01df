// The entry points of gilab's image I/O module (libgilab-image-io.so), the one part of the host
// that links OpenImageIO and OpenColorIO. Debian's OIIO pulls in some 260 shared libraries,
// whose loading and relocation take about 0.3 s of every run; as a module, it is loaded on a
// helper thread while the scene is parsed and rendered (io/image_io.cpp), not before main().
// Host and module are built together: the table is C++, checked by its version only.
#pragma once

#include "io/image_types.hpp"
#include "util/error.hpp"

#include <gilab/math.hpp>

#include <cstdint>

namespace gilab {

constexpr uint32_t kImageIoModuleVersion = 1;

struct ImageIoModule {
    uint32_t version;
    TexturePixels (*read_texture)(const std::string& path, const SourceLoc& loc);
    Image (*read_image)(const std::string& path, std::map<std::string, std::string>* metadata);
    void (*write_exr)(const std::string& path, const Image& img, const ExrOptions& opts);
    void (*check_display)(const DisplayOptions& opts);
    void (*write_display)(const std::string& path, const Image& img, const DisplayOptions& opts);
    void (*write_display_referred)(const std::string& path, const Image& img);
    std::string (*default_ocio_config)();
    Image (*color_map)(const Image& levels, const std::string& map);
    Image (*resize)(const Image& img, int width, int height);
    bool (*draw_text)(Image& img, int x, int y, const std::string& text, int size, Color color);
};

} // namespace gilab

extern "C" const gilab::ImageIoModule* gilab_image_io_module();
