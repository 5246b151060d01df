// Error metrics of an image against a reference: the measurements behind `gilab compare`.
// Non-finite values in either image are excluded from every metric and counted.
#pragma once

#include "render/film.hpp"

#include <string>

namespace gilab {

struct ImageError {
    double rmse = 0;      // sqrt(mean((a - r)^2)) over pixels and channels
    double rel_mse = 0;   // mean((a - r)^2 / (r^2 + eps)), eps = 1e-2 as in the literature's tables
    double bias = 0;      // (mean(a) - mean(r)) / mean(r): energy gained (> 0) or lost (< 0)
    double ssim = 0;      // structural similarity of the luminance after x / (1 + x)
    double z_fail = -1;   // fraction of values failing a per-pixel z-test; -1 without variance
    size_t nonfinite = 0; // values left out because a or r was NaN or infinite
};

constexpr double kRelMseEpsilon = 1e-2;

// `variance` (optional, may be null): per-pixel variance of the reference's mean, for z_fail
// (Sidak-corrected alpha 0.01 over all values, the render tests' criterion).
ImageError compare_images(const Image& a, const Image& ref, const Image* variance = nullptr);

} // namespace gilab
