// Image files through OpenImageIO; display images through an OpenColorIO view transform.
// Every write goes to a temporary file in the target's folder and is renamed into place, so a
// failure never leaves a half-written file or replaces an earlier result.
// The work is done by the image I/O module (io/image_io_module.hpp), loaded on first use or
// ahead of it by start_loading_image_io(); each function here waits for it.
#pragma once

#include "io/image_types.hpp"
#include "util/error.hpp"

#include <gilab/math.hpp>

#include <vector>

namespace gilab {

// Starts loading the image I/O module on a helper thread. Call it once nothing else needs the
// dynamic loader for a while (it holds the loader's lock for about 0.3 s): gilab render calls
// it after loading its plugin. TBB's libraries are opened first, by the call.
void start_loading_image_io();
// Waits until the module is loaded (throws its loading error).
void wait_for_image_io();

// How a texture file's values become linear ones. By default 8-bit data is sRGB-decoded and
// float data kept; Mitsuba 3's raw keeps every file's values, and 0.6's gamma names the curve
// (1 linear, -1 sRGB, else value^gamma). 0.6's channel makes a grey texture of one channel.
struct TextureDecode {
    enum class Curve { FromFile, Linear, Srgb, Power };
    Curve curve = Curve::FromFile;
    float gamma = 1.f; // Power
    char channel = 0;  // 0.6's channel name (r, g, b, a, x, y, z), 0: all channels
};
// A texture's texels, linear, row-major from the top row, and their mean.
struct DecodedTexture {
    int width = 0, height = 0;
    std::vector<Color> pixels;
    Color mean{0.f};
};
DecodedTexture load_texture_image(const std::string& path, const TextureDecode& decode,
                                  const SourceLoc& loc);
// The two halves of load_texture_image: the file's pixels as stored (what the loader reads
// ahead, load/prefetch.hpp), then made linear.
TexturePixels read_texture_pixels(const std::string& path, const SourceLoc& loc);
DecodedTexture decode_texture(const TexturePixels& px, const TextureDecode& decode,
                              const std::string& path, const SourceLoc& loc);

// Linear EXR of `img` with the options' channels, precision and metadata.
void write_exr(const std::string& path, const Image& img, const ExrOptions& opts);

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

// For the compare report: a one-channel image of values in [0, 1] through a colour map of
// OIIO's ("inferno", ...); an image resampled to width x height; text drawn in DejaVuSans
// (false when no such font is installed).
Image color_map(const Image& levels, const std::string& map);
Image resize_image(const Image& img, int width, int height);
bool draw_text(Image& img, int x, int y, const std::string& text, int size, Color color);

} // namespace gilab
