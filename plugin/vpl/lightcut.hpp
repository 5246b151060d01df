// A lightcut at one receiver (Walter et al. 2005): from the root, every node of the cut whose
// error bound exceeds `error` times the cut's total estimate is replaced by its children, until
// none is or the cut has `max_cut` nodes. A round refines all such nodes at once, so that the
// shadow rays of the new representatives go to the host in one batch; a child whose
// representative is its parent's reuses the parent's term and visibility.
#pragma once

#include "light_tree.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

namespace gilab::vpl {

// A VPL's light at the receiver before visibility, as the integrator weighs it (clamped,
// compensated), with the luminance before and after the clamp for its energy statistics.
struct CutTerm {
    Color t{0.f};
    gl_point to{};      // the shadow ray's end
    float lum_all = 0;  // luminance before clamping
    float lum_kept = 0; // and after
};

struct CutResult {
    Color L{0.f};
    uint32_t size = 0;                // nodes in the final cut
    bool capped = false;              // max_cut stopped the refinement
    double lum_all = 0, lum_kept = 0; // scaled to the clusters
};

// `term(k, out)`: VPL k's term, false when it sends nothing. `known`: luminance already gathered
// beside the cut (its VPLs not in the tree), part of the total the error is relative to.
// sqrt(ln(2 / 0.01) / 2): Hoeffding's deviation, in units of sqrt(sum of squared ranges), that
// a sum of independent zero-mean terms exceeds with probability 1 %.
constexpr float kHoeffding99 = 1.6276f;

template <class Term>
CutResult lightcut(const Host& host, const LightTree& tree, const CutReceiver& r, gl_point here,
                   float error, uint32_t max_cut, float known, Term&& term) {
    struct Entry {
        uint32_t node;
        float bound;     // 0 for a leaf: its term is exact
        Color unit{0.f}; // the representative's visible term
        CutTerm rep{};
    };
    thread_local std::vector<Entry> cut, next;
    thread_local std::vector<uint32_t> pend;
    thread_local std::vector<float> order;
    thread_local std::vector<gl_point> from, to;
    thread_local std::vector<int32_t> occ;

    // Appends node to `next`, with its representative's term (the parent's when it is the same).
    auto add = [&](uint32_t node, const Entry* parent) {
        const LightNode& n = tree.node(node);
        Entry e{node, n.leaf() ? 0.f : cluster_bound(n, r)};
        if (!n.leaf() && e.bound == 0.f) { // nothing in the cluster reaches r
        } else if (parent && tree.node(parent->node).rep == n.rep) {
            e.unit = parent->unit;
            e.rep = parent->rep;
        } else if (term(n.rep, e.rep)) {
            pend.push_back(uint32_t(next.size()));
        }
        next.push_back(e);
    };
    auto estimate = [&](const Entry& e) {
        const LightNode& n = tree.node(e.node);
        return e.unit * (n.lum / n.rep_lum);
    };

    CutResult res;
    next.clear();
    pend.clear();
    add(0, nullptr);
    for (;;) {
        std::swap(cut, next);
        // this round's shadow rays, in one batch
        uint32_t m = uint32_t(pend.size());
        from.assign(m, here);
        to.resize(m);
        occ.resize(m);
        for (uint32_t i = 0; i < m; ++i)
            to[i] = cut[pend[i]].rep.to;
        if (m > 0) host.occluded_n(from.data(), to.data(), occ.data(), m);
        for (uint32_t i = 0; i < m; ++i)
            cut[pend[i]].unit = occ[i] ? Color(0.f) : cut[pend[i]].rep.t;
        pend.clear();

        float total = known;
        for (const Entry& e : cut)
            total += luminance(estimate(e));
        float threshold = error * total;
        size_t over = 0;
        for (const Entry& e : cut)
            over += e.bound > threshold;
        if (over == 0) break;
        size_t room = max_cut > cut.size() ? max_cut - cut.size() : 0;
        size_t ties = 0; // how many nodes at exactly the threshold are still refined
        if (over > room) {
            res.capped = true;
            if (room == 0) break;
            order.clear();
            for (const Entry& e : cut)
                if (e.bound > threshold) order.push_back(e.bound);
            std::nth_element(order.begin(), order.begin() + (room - 1), order.end(),
                             std::greater<float>());
            threshold = order[room - 1];
            ties = room;
            for (const Entry& e : cut)
                ties -= e.bound > threshold;
        }
        next.clear();
        for (const Entry& e : cut) {
            bool split = e.bound > threshold || (ties > 0 && e.bound == threshold && ties--);
            if (!split) {
                next.push_back(e);
                continue;
            }
            add(e.node + 1, &e);
            add(tree.node(e.node).right, &e);
        }
    }
    for (const Entry& e : cut) {
        res.L += estimate(e);
        const LightNode& n = tree.node(e.node);
        double scale = n.lum / n.rep_lum;
        res.lum_all += e.rep.lum_all * scale;
        res.lum_kept += e.rep.lum_kept * scale;
    }
    res.size = uint32_t(cut.size());
    return res;
}

} // namespace gilab::vpl
