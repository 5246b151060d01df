// MIS weight of strategy (s, t) by the power heuristic, computed as in Veach's thesis (10.2)
// by walking ratios of reverse to forward densities outward from the connection: no full path
// density is ever formed, so long paths do not underflow, and the walk runs in double.
// The walk takes the four reverse densities next to the connection (ConnectionPdfs): bdpt gets
// them with its BSDF values; connection_pdfs asks a model for them, which is how the unit tests
// state the densities of synthetic paths. A model answers three density queries (area
// measure, solid angle at infinite lights):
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

// The reverse densities that connecting q_{s-1} to p_{t-1} gives the four vertices nearest the
// connection (area measure; zero where a vertex does not exist).
struct ConnectionPdfs {
    float pt = 0.f, pt_minus = 0.f, qs = 0.f, qs_minus = 0.f;
};

template <class Model>
ConnectionPdfs connection_pdfs(const Model& m, const Vertex* qs, const Vertex* qs_minus,
                               const Vertex* pt, const Vertex* pt_minus) {
    ConnectionPdfs c;
    if (pt) c.pt = qs ? m.pdf(*qs, qs_minus, *pt) : m.pdf_light_origin(*pt, *pt_minus);
    if (pt_minus) c.pt_minus = qs ? m.pdf(*pt, qs, *pt_minus) : m.pdf_light(*pt, *pt_minus);
    if (qs) c.qs = m.pdf(*pt, pt_minus, *qs);
    if (qs_minus) c.qs_minus = m.pdf(*qs, pt, *qs_minus);
    return c;
}

// The weight, given the connection's reverse densities (which the caller may have obtained
// together with the BSDF values it needed anyway).
inline double mis_weight(const Vertex* light, const Vertex* cam, const Vertex& sampled, int s,
                         int t, const ConnectionPdfs& conn) {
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
    // The connection vertices are never delta; their reverse densities are the other side's.
    if (t > 0) {
        delta_c[t - 1] = false;
        rev_c[t - 1] = conn.pt;
    }
    if (t > 1) rev_c[t - 2] = conn.pt_minus;
    if (s > 0) {
        delta_l[s - 1] = false;
        rev_l[s - 1] = conn.qs;
    }
    if (s > 1) rev_l[s - 2] = conn.qs_minus;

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

// The weight with every density query answered by the model.
template <class Model>
double mis_weight(const Model& m, const Vertex* light, const Vertex* cam, const Vertex& sampled,
                  int s, int t) {
    auto vl = [&](int i) -> const Vertex* { return (s == 1 && i == 0) ? &sampled : &light[i]; };
    auto vc = [&](int i) -> const Vertex* { return (t == 1 && i == 0) ? &sampled : &cam[i]; };
    ConnectionPdfs c = connection_pdfs(m, s > 0 ? vl(s - 1) : nullptr, s > 1 ? vl(s - 2) : nullptr,
                                       t > 0 ? vc(t - 1) : nullptr, t > 1 ? vc(t - 2) : nullptr);
    return mis_weight(light, cam, sampled, s, t, c);
}

} // namespace gilab::bdpt
