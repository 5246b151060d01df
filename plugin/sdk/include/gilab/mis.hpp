// The one home of multiple importance sampling weights for every gilab integrator.
#pragma once

#include <cmath>

namespace gilab {

// Power heuristic (beta = 2) for one sample of each of two strategies.
inline float power_heuristic(float pdf_a, float pdf_b) {
    if (std::isinf(pdf_a)) return 1.f; // a delta strategy wins outright
    double a = double(pdf_a) * pdf_a, b = double(pdf_b) * pdf_b;
    return (a + b) > 0.0 ? float(a / (a + b)) : 0.f;
}

// Power heuristic for n_a samples of strategy a against n_b samples of strategy b.
inline float power_heuristic(int n_a, float pdf_a, int n_b, float pdf_b) {
    return power_heuristic(n_a * pdf_a, n_b * pdf_b);
}

} // namespace gilab
