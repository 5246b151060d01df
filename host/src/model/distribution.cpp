#include "model/distribution.hpp"

#include <algorithm>

namespace gilab {

void Distribution1D::build(const std::vector<double>& weights) {
    cdf.assign(weights.size() + 1, 0.f);
    total = 0;
    for (double w : weights)
        total += std::max(0.0, w);
    double run = 0;
    for (size_t i = 0; i < weights.size(); ++i) {
        run += total > 0 ? std::max(0.0, weights[i]) : 1.0;
        cdf[i + 1] = float(run / (total > 0 ? total : double(weights.size())));
    }
    if (!weights.empty()) cdf.back() = 1.f;
}

size_t Distribution1D::sample(float u, float* pmf, float* u_remapped) const {
    size_t n = size();
    // First bin whose upper cdf exceeds u; empty bins are never chosen.
    size_t lo = 0, hi = n - 1;
    while (lo < hi) {
        size_t mid = (lo + hi) / 2;
        if (cdf[mid + 1] <= u)
            lo = mid + 1;
        else
            hi = mid;
    }
    float p = cdf[lo + 1] - cdf[lo];
    if (pmf) *pmf = p;
    if (u_remapped) *u_remapped = p > 0.f ? std::min((u - cdf[lo]) / p, 0x1.fffffep-1f) : 0.f;
    return lo;
}

} // namespace gilab
