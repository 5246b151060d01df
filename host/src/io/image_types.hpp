// Images, and what image I/O takes besides pixels: the options of linear and display-referred
// files. Shared by the host's image_io.hpp and the module (image_io_module.hpp), which must not
// see the host's functions of the same names.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace gilab {

struct Image {
    int width = 0, height = 0, channels = 3;
    std::vector<float> data; // row-major, interleaved
    float* at(int x, int y) { return &data[(size_t(y) * width + x) * channels]; }
    const float* at(int x, int y) const { return &data[(size_t(y) * width + x) * channels]; }
};

// A texture file's pixels as stored, converted to float; `srgb`: 8- or 16-bit data.
struct TexturePixels {
    int width = 0, height = 0, channels = 0;
    bool srgb = false;
    std::vector<float> data;
};

// Linear image with metadata (string attributes "gilab:<key>").
struct ExrOptions {
    bool half = true;
    std::string channels = "rgb"; // rgb, rgba, luminance
    std::map<std::string, std::string> metadata;
};

struct DisplayOptions {
    std::string config;   // path of an OCIO config; empty: $OCIO, else the one installed with gilab
    std::string display;  // empty: the config's default
    std::string view;     // empty: the display's default
    float exposure = 0.f; // stops
};

} // namespace gilab
