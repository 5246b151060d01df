// MIS weight of strategy (s, t) by the power heuristic, computed as in Veach's thesis (10.2)
// by walking ratios of reverse to forward densities outward from the connection: no full path
// density is ever formed, so long paths do not underflow, and the walk runs in double.
// Model answers three density queries (all in area measure, solid angle at infinite lights):
//   pdf(cur, prev, next):      density that `cur`, reached from `prev`, scatters to `next`
//                              (emission or camera density when `cur` is an endpoint)
//   pdf_light(cur, next):      density that the light at `cur` emits toward `next`
//   pdf_light_origin(cur, next): density of `cur` as the start of a light path toward `next`
#pragma once

#include "vertex.hpp"

#include <gilab/mis.hpp>

#include <cmath>
#include <vector>

namespace gilab::bdpt {

template <class Model>
double mis_weight(const Model& m, const Vertex* light, const Vertex* cam, const Vertex& sampled,
                  int s, int t) {
    if (s + t == 2) return 1.0;
    // Local copies of what the connection changes; the subpaths themselves stay untouched.
    constexpr int kStack = 64;
    double fwd_l_buf[kStack], rev_l_buf[kStack], fwd_c_buf[kStack], rev_c_buf[kStack];
    uint8_t delta_l_buf[kStack], delta_c_buf[kStack];
    std::vector<double> heap;
    std::vector<uint8_t> heap_b;
    double *fwd_l = fwd_l_buf, *rev_l = rev_l_buf, *fwd_c = fwd_c_buf, *rev_c = rev_c_buf;
    uint8_t *delta_l = delta_l_buf, *delta_c = delta_c_buf;
    if (s > kStack || t > kStack) {
        heap.assign(size_t(2 * s + 2 * t), 0.0);
        heap_b.assign(size_t(s + t), 0);
        fwd_l = heap.data();
        rev_l = fwd_l + s;
        fwd_c = rev_l + s;
        rev_c = fwd_c + t;
        delta_l = heap_b.data();
        delta_c = delta_l + s;
    }
    auto vl = [&](int i) -> const Vertex& { return (s == 1 && i == 0) ? sampled : light[i]; };
    auto vc = [&](int i) -> const Vertex& { return (t == 1 && i == 0) ? sampled : cam[i]; };
    for (int i = 0; i < s; ++i) {
        fwd_l[i] = vl(i).pdf_fwd;
        rev_l[i] = vl(i).pdf_rev;
        delta_l[i] = vl(i).delta;
    }
    for (int i = 0; i < t; ++i) {
        fwd_c[i] = vc(i).pdf_fwd;
        rev_c[i] = vc(i).pdf_rev;
        delta_c[i] = vc(i).delta;
    }
    const Vertex* qs = s > 0 ? &vl(s - 1) : nullptr;
    const Vertex* pt = t > 0 ? &vc(t - 1) : nullptr;
    const Vertex* qs_minus = s > 1 ? &vl(s - 2) : nullptr;
    const Vertex* pt_minus = t > 1 ? &vc(t - 2) : nullptr;

    // The connection vertices are never delta; their reverse densities are the other side's.
    if (pt) delta_c[t - 1] = false;
    if (qs) delta_l[s - 1] = false;
    if (pt) rev_c[t - 1] = s > 0 ? m.pdf(*qs, qs_minus, *pt) : m.pdf_light_origin(*pt, *pt_minus);
    if (pt_minus) rev_c[t - 2] = s > 0 ? m.pdf(*pt, qs, *pt_minus) : m.pdf_light(*pt, *pt_minus);
    if (qs) rev_l[s - 1] = m.pdf(*pt, pt_minus, *qs);
    if (qs_minus) rev_l[s - 2] = m.pdf(*qs, pt, *qs_minus);

    auto remap0 = [](double x) { return x != 0.0 ? x : 1.0; }; // delta densities stay out of ratios
    double sum = 0.0, r = 1.0;
    for (int i = t - 1; i > 0; --i) {
        r *= mis_power(remap0(rev_c[i]) / remap0(fwd_c[i]));
        if (!delta_c[i] && !delta_c[i - 1]) sum += r;
    }
    r = 1.0;
    bool first_is_delta_light = s > 0 && vl(0).is_delta_light();
    for (int i = s - 1; i >= 0; --i) {
        r *= mis_power(remap0(rev_l[i]) / remap0(fwd_l[i]));
        bool delta_before = i > 0 ? delta_l[i - 1] : first_is_delta_light;
        if (!delta_l[i] && !delta_before) sum += r;
    }
    double w = 1.0 / (1.0 + sum);
    return std::isfinite(w) ? w : 0.0;
}

} // namespace gilab::bdpt
