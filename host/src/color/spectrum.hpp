// Spectra given as wavelength:value lists become linear Rec.709 RGB: integrate against the CIE
// 1931 observer (equal-energy white, as Mitsuba does in RGB mode), then XYZ -> sRGB primaries.
#pragma once

#include <gilab/math.hpp>

#include <utility>
#include <vector>

namespace gilab {

// Samples sorted by wavelength (nm); the spectrum is linear in between and zero outside.
Color spectrum_to_rgb(const std::vector<std::pair<float, float>>& samples);

// sRGB transfer function, decoded (for <srgb> and 8-bit textures).
float srgb_to_linear(float v);

} // namespace gilab
