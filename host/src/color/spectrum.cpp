#include "spectrum.hpp"

#include <cmath>

namespace gilab {
namespace {

// Multi-lobe Gaussian fit of the CIE 1931 2-degree observer (Wyman, Sloan, Shirley, JCGT 2013).
double lobe(double x, double mu, double s_lo, double s_hi) {
    double s = x < mu ? s_lo : s_hi;
    double t = (x - mu) / s;
    return std::exp(-0.5 * t * t);
}
void cie_xyz(double l, double& x, double& y, double& z) {
    x = 1.056 * lobe(l, 599.8, 37.9, 31.0) + 0.362 * lobe(l, 442.0, 16.0, 26.7) -
        0.065 * lobe(l, 501.1, 20.4, 26.2);
    y = 0.821 * lobe(l, 568.8, 46.9, 40.5) + 0.286 * lobe(l, 530.9, 16.3, 31.1);
    z = 1.217 * lobe(l, 437.0, 11.8, 36.0) + 0.681 * lobe(l, 459.0, 26.0, 13.8);
}

double interpolate(const std::vector<std::pair<float, float>>& s, double l) {
    if (s.empty() || l < s.front().first || l > s.back().first) return 0.0;
    for (size_t i = 1; i < s.size(); ++i)
        if (l <= s[i].first) {
            double a = s[i - 1].first, b = s[i].first;
            double t = b > a ? (l - a) / (b - a) : 0.0;
            return s[i - 1].second + t * (s[i].second - s[i - 1].second);
        }
    return s.back().second;
}

} // namespace

Color spectrum_to_rgb(const std::vector<std::pair<float, float>>& samples) {
    double X = 0, Y = 0, Z = 0, y_integral = 0;
    for (int l = 360; l <= 830; ++l) {
        double x, y, z;
        cie_xyz(l, x, y, z);
        double v = interpolate(samples, l);
        X += v * x;
        Y += v * y;
        Z += v * z;
        y_integral += y;
    }
    X /= y_integral;
    Y /= y_integral;
    Z /= y_integral;
    return {float(3.2404542 * X - 1.5371385 * Y - 0.4985314 * Z),
            float(-0.9692660 * X + 1.8760108 * Y + 0.0415560 * Z),
            float(0.0556434 * X - 0.2040259 * Y + 1.0572252 * Z)};
}

float srgb_to_linear(float v) {
    return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}

} // namespace gilab
