// SPDX-License-Identifier: Apache-2.0
// The one home of multiple importance sampling weights for every gilab integrator.
#pragma once

#include <cmath>
#include <limits>

namespace gilab {

// The heuristic's exponent applied to a density (or a ratio of densities): beta = 2.
inline double mis_power(double x) { return x * x; }

// Power heuristic (beta = 2) for one sample of each of two strategies.
inline float power_heuristic(float pdf_a, float pdf_b) {
    if (std::isinf(pdf_a)) return 1.f; // a delta strategy wins outright
    double a = mis_power(pdf_a), b = mis_power(pdf_b);
    return (a + b) > 0.0 ? float(a / (a + b)) : 0.f;
}

// The same weight in float without branches, for loops vectorized over lanes: with
// r = pdf_b / pdf_a, a^2 / (a^2 + b^2) = 1 / (1 + r^2), in float's range for any r.
inline float power_heuristic_lanes(float pdf_a, float pdf_b) {
    float r = pdf_b / pdf_a;
    float w = pdf_a > 0.f ? 1.f / (1.f + r * r) : 0.f;
    return pdf_a == std::numeric_limits<float>::infinity() ? 1.f : w;
}

// Power heuristic for n_a samples of strategy a against n_b samples of strategy b.
inline float power_heuristic(int n_a, float pdf_a, int n_b, float pdf_b) {
    return power_heuristic(n_a * pdf_a, n_b * pdf_b);
}

} // namespace gilab
