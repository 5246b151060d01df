#include "metrics.hpp"

#include "util/error.hpp"

#include <cmath>

namespace gilab {

namespace {

float tone(float v) { return v / (1.f + v); } // HDR to [0, 1) before SSIM

std::vector<float> luminance_map(const Image& img) {
    std::vector<float> y(size_t(img.width) * img.height);
    for (size_t i = 0; i < y.size(); ++i) {
        const float* p = &img.data[i * img.channels];
        float l = 0.2126f * p[0] + 0.7152f * p[1] + 0.0722f * p[2];
        y[i] = std::isfinite(l) ? tone(std::max(l, 0.f)) : 0.f;
    }
    return y;
}

// Mean SSIM over 8x8 windows, stride 4 (Wang et al. 2004; C1, C2 for a dynamic range of 1).
double ssim(const Image& a, const Image& r) {
    std::vector<float> ya = luminance_map(a), yr = luminance_map(r);
    const double c1 = 0.01 * 0.01, c2 = 0.03 * 0.03;
    int w = a.width, h = a.height, win = std::min({8, w, h});
    double sum = 0;
    int n = 0;
    for (int y0 = 0; y0 + win <= h; y0 += std::max(1, win / 2))
        for (int x0 = 0; x0 + win <= w; x0 += std::max(1, win / 2)) {
            double ma = 0, mr = 0;
            for (int y = y0; y < y0 + win; ++y)
                for (int x = x0; x < x0 + win; ++x) {
                    ma += ya[size_t(y) * w + x];
                    mr += yr[size_t(y) * w + x];
                }
            double k = double(win) * win;
            ma /= k;
            mr /= k;
            double va = 0, vr = 0, cov = 0;
            for (int y = y0; y < y0 + win; ++y)
                for (int x = x0; x < x0 + win; ++x) {
                    double da = ya[size_t(y) * w + x] - ma, dr = yr[size_t(y) * w + x] - mr;
                    va += da * da;
                    vr += dr * dr;
                    cov += da * dr;
                }
            va /= k - 1;
            vr /= k - 1;
            cov /= k - 1;
            sum +=
                ((2 * ma * mr + c1) * (2 * cov + c2)) / ((ma * ma + mr * mr + c1) * (va + vr + c2));
            ++n;
        }
    return n ? sum / n : 1.0;
}

} // namespace

ImageError compare_images(const Image& a, const Image& ref, const Image* variance) {
    if (a.width != ref.width || a.height != ref.height)
        throw Error("cannot compare a " + std::to_string(a.width) + "x" + std::to_string(a.height) +
                    " image with a " + std::to_string(ref.width) + "x" +
                    std::to_string(ref.height) + " reference");
    ImageError e;
    size_t n = size_t(a.width) * a.height * 3, used = 0;
    double se = 0, rel = 0, sa = 0, sr = 0;
    for (size_t i = 0; i < n; ++i) {
        double x = a.data[i], r = ref.data[i];
        if (!std::isfinite(x) || !std::isfinite(r)) {
            ++e.nonfinite;
            continue;
        }
        double d = x - r;
        se += d * d;
        rel += d * d / (r * r + kRelMseEpsilon);
        sa += x;
        sr += r;
        ++used;
    }
    if (used == 0) throw Error("no finite value to compare");
    e.rmse = std::sqrt(se / double(used));
    e.rel_mse = rel / double(used);
    e.bias = sr != 0 ? (sa - sr) / sr : 0.0;
    e.ssim = ssim(a, ref);
    if (variance) {
        double alpha_each = 1.0 - std::pow(1.0 - 0.01, 1.0 / double(n));
        size_t failed = 0, tested = 0;
        for (size_t i = 0; i < n; ++i) {
            double x = a.data[i], r = ref.data[i], v = variance->data[i];
            if (!std::isfinite(x) || !std::isfinite(r) || !std::isfinite(v)) continue;
            ++tested;
            double sd = std::sqrt(std::max(v, 1e-12));
            if (std::erfc(std::abs(x - r) / sd / std::sqrt(2.0)) < alpha_each) ++failed;
        }
        e.z_fail = tested ? double(failed) / double(tested) : 0.0;
    }
    return e;
}

} // namespace gilab
