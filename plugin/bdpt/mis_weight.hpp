// MIS weight of strategy (s, t) by the power heuristic, computed as in Veach's thesis (10.2)
// from ratios of reverse to forward densities outward from the connection: no full path
// density is ever formed, so long paths do not underflow, and the sums run in double. The
// ratio sums that a connection leaves unchanged are accumulated once per subpath, as in
// Georgiev's recursive formulation for vertex connection and merging.
// The walk takes the four reverse densities next to the connection (ConnectionPdfs): bdpt gets
// them with its BSDF values; connection_pdfs asks a model for them, which is how the unit tests
// state the densities of synthetic paths. A model answers three density queries (area
// measure, solid angle at infinite lights):
//   pdf(cur, prev, next):      density that `cur`, reached from `prev`, scatters to `next`
//                              (emission or camera density when `cur` is an endpoint)
//   pdf_light(cur, next):      density that the light at `cur` emits toward `next`
//   pdf_light_origin(cur, next): density of `cur` as the start of a light path toward `next`
// In media, the densities include the distances that delta tracking drew only where the
// model gives them in closed form (grey homogeneous media, host_model.hpp), and never the null
// boundaries a walk passed. Elsewhere the weights are the heuristic's over other functions of
// the path, which still sum to 1 over the strategies that can make it: each strategy's
// contribution stays unbiased, and only how well the weights choose suffers (as in pbrt-v3).
#pragma once

#include "vertex.hpp"

#include <gilab/mis.hpp>

#include <cmath>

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

// Ratio of a vertex's reverse to its forward density, to the heuristic's power; delta
// densities (stored as 0) stay out of the ratios.
inline double mis_ratio(double rev, double fwd) {
    return mis_power((rev != 0.0 ? rev : 1.0) / (fwd != 0.0 ? fwd : 1.0));
}

// Once a subpath is complete, each vertex i stores the part of the ratio sum that no connection
// at a later vertex changes: S(i) = ratio(i) * ([i may be sampled by the other side] + S(i-1)),
// over vertices 1.. of a camera subpath (0 is the camera) and 0.. of a light subpath. A
// connection at vertex j changes the densities of j and j-1 only, so its weight reads S(j-2)
// and needs no walk: O(1) per strategy instead of O(s + t).
inline void accumulate_mis_sums(Vertex* path, int n, bool light_path) {
    double sum = 0.0;
    if (!light_path && n > 0) path[0].mis_sum = 0.0; // the camera: never sampled from the light
    for (int i = light_path ? 0 : 1; i < n; ++i) {
        bool delta_before = i > 0 ? path[i - 1].delta : path[0].is_delta_light();
        double counted = !path[i].delta && !delta_before ? 1.0 : 0.0;
        sum = mis_ratio(path[i].pdf_rev, path[i].pdf_fwd) * (counted + sum);
        path[i].mis_sum = sum;
    }
}

// The weight, given the connection's reverse densities (which the caller may have obtained
// together with the BSDF values it needed anyway) and subpaths whose sums are accumulated.
// The connection vertices are never delta; their reverse densities are the other side's.
// An emitter seen by the camera is the camera's hit (0, 2) alone, unless `lens_to_light`: then
// (1, 1), the light's own point connected to the lens, competes (bdpt.cpp says where).
inline double mis_weight(const Vertex* light, const Vertex* cam, const Vertex& sampled, int s,
                         int t, const ConnectionPdfs& conn, bool lens_to_light = false) {
    if (s + t == 2 && !lens_to_light) return 1.0;
    // the sampled vertex: the light's where s = 1 (but for (1, 1)), the camera's where t = 1
    auto vl = [&](int i) -> const Vertex& {
        return (s == 1 && t > 1 && i == 0) ? sampled : light[i];
    };
    auto vc = [&](int i) -> const Vertex& { return (t == 1 && i == 0) ? sampled : cam[i]; };
    double sum = 0.0;
    if (t > 1) { // camera vertices t-1 down to 1
        double r = mis_ratio(conn.pt, vc(t - 1).pdf_fwd);
        if (!vc(t - 2).delta) sum += r;
        if (t > 2) {
            r *= mis_ratio(conn.pt_minus, vc(t - 2).pdf_fwd);
            if (!vc(t - 2).delta && !vc(t - 3).delta) sum += r;
            if (t > 3) sum += r * vc(t - 3).mis_sum;
        }
    }
    if (s > 0) { // light vertices s-1 down to 0
        auto delta_before = [&](int i) { return i > 0 ? vl(i - 1).delta : vl(0).is_delta_light(); };
        double r = mis_ratio(conn.qs, vl(s - 1).pdf_fwd);
        if (!delta_before(s - 1)) sum += r;
        if (s > 1) {
            r *= mis_ratio(conn.qs_minus, vl(s - 2).pdf_fwd);
            if (!vl(s - 2).delta && !delta_before(s - 2)) sum += r;
            if (s > 2) sum += r * vl(s - 3).mis_sum;
        }
    }
    double w = 1.0 / (1.0 + sum);
    return std::isfinite(w) ? w : 0.0;
}

// The weight with every density query answered by the model.
template <class Model>
double mis_weight(const Model& m, const Vertex* light, const Vertex* cam, const Vertex& sampled,
                  int s, int t, bool lens_to_light = false) {
    auto vl = [&](int i) -> const Vertex* {
        return (s == 1 && t > 1 && i == 0) ? &sampled : &light[i];
    };
    auto vc = [&](int i) -> const Vertex* { return (t == 1 && i == 0) ? &sampled : &cam[i]; };
    ConnectionPdfs c = connection_pdfs(m, s > 0 ? vl(s - 1) : nullptr, s > 1 ? vl(s - 2) : nullptr,
                                       t > 0 ? vc(t - 1) : nullptr, t > 1 ? vc(t - 2) : nullptr);
    return mis_weight(light, cam, sampled, s, t, c, lens_to_light);
}

} // namespace gilab::bdpt
