// Discrete distributions for sampling: emitters, triangles, shapes and curve cells.
#pragma once

#include <cstddef>
#include <vector>

namespace gilab {

// Piecewise-constant 1D distribution over n items.
struct Distribution1D {
    std::vector<float> cdf; // n + 1 entries, cdf[0] = 0, cdf[n] = 1
    double total = 0;
    void build(const std::vector<double>& weights);
    size_t size() const { return cdf.empty() ? 0 : cdf.size() - 1; }
    // Index for u in [0,1); `u_remapped` gets u rescaled into [0,1) inside the chosen bin.
    size_t sample(float u, float* pmf, float* u_remapped = nullptr) const;
    float pmf(size_t i) const { return cdf[i + 1] - cdf[i]; }
};

} // namespace gilab
