// What image I/O takes besides pixels: the options of linear and display-referred files. Shared
// by the host's image_io.hpp and the module (image_io_module.hpp), which must not see the
// host's functions of the same names.
#pragma once

#include "render/film.hpp"

#include <map>
#include <string>

namespace gilab {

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
