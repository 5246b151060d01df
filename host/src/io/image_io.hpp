// Image files through OpenImageIO; display images through an OpenColorIO view transform.
// Every write goes to a temporary file in the target's folder and is renamed into place, so a
// failure never leaves a half-written file or replaces an earlier result.
#pragma once

#include "render/film.hpp"
#include "render/scene.hpp"

#include <map>
#include <string>

namespace gilab {

// Texture from an image file; 8-bit data is sRGB-decoded unless raw.
Texture load_texture_image(const std::string& path, bool raw, const SourceLoc& loc);

// Linear image with metadata (string attributes "gilab:<key>").
struct ExrOptions {
    bool half = true;
    std::string channels = "rgb"; // rgb, rgba, luminance
    std::map<std::string, std::string> metadata;
};
void write_exr(const std::string& path, const Image& img, const ExrOptions& opts);

struct DisplayOptions {
    std::string config;   // path of an OCIO config; empty: $OCIO, else the one installed with gilab
    std::string display;  // empty: the config's default
    std::string view;     // empty: the display's default
    float exposure = 0.f; // stops
};
// Throws when the config, display or view cannot be used: checked before rendering.
void check_display(const DisplayOptions& opts);
// PNG or JPEG (by extension), scene-linear -> display through OCIO, 8 bits.
void write_display(const std::string& path, const Image& img, const DisplayOptions& opts);

// Writes any image by extension: .exr linear, .png/.jpg/.jpeg display-referred.
bool is_display_format(const std::string& path);

// The OCIO config gilab installs (next to the binary or in the source tree for the build).
std::string default_ocio_config();

// Reads an image as stored (EXR: linear; PNG: display values in [0, 1]). `metadata`, when
// given, receives the "gilab:<key>" attributes without their prefix.
Image read_image(const std::string& path, std::map<std::string, std::string>* metadata = nullptr);

// 8-bit PNG of values already display-referred (sRGB-encoded, in [0, 1]); no OCIO.
void write_display_referred(const std::string& path, const Image& img);

} // namespace gilab
