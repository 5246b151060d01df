// A lightcut at one receiver (Walter et al. 2005): from the root, every node of the cut whose
// error bound exceeds a third of `error` times the cut's total estimate is replaced by its
// children, until none is or the cut has `max_cut` nodes. A round refines all such nodes at once,
// so that the shadow rays of the new representatives go to the host in one batch; a child whose
// representative is its parent's reuses the parent's term and visibility.
#pragma once

#include "light_tree.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace gilab::vpl {

// The share of `error` each node's bound may take. Walter's test bounds each node's error, but a
// point's error is the sum of its nodes' (zero-mean) errors: with the whole of `error` per node,
// 83-87 % of the box's pixels came within `error` of the full gather; with a half, 97 %; with a
// third, 99.4-99.8 % on the box and peer-cbox (docs/benchmarks-history.md), for 1.6-2.2x the nodes.
inline constexpr float kNodeErrorShare = 1.f / 3.f;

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

// What a cut works in, kept by the caller (one per tile) so that a cut per shading point does not
// allocate. Not thread_local: in a plugin, a thread's first touch of a thread_local waits for
// the dynamic loader's lock, which another thread loading a library (the host's image module)
// can hold for a third of a second.
struct CutScratch {
    struct Entry {
        uint32_t node;
        float bound; // 0 for a leaf: its term is exact
        float scale; // lum(cluster) / lum(representative)
        uint32_t rep_vpl;
        Color unit{0.f}; // the representative's visible term
        CutTerm rep{};
        bool live = true; // false once replaced by its children
    };
    struct Refinable { // a node of the cut that can be split, by its bound
        float bound;
        uint32_t entry;
        bool operator<(const Refinable& o) const { return bound < o.bound; }
    };
    std::vector<Entry> entries;
    std::vector<Refinable> heap; // max-heap over the live non-leaf entries
    std::vector<uint32_t> pend, fresh;
    std::vector<gl_point> from, to;
    std::vector<int32_t> occ;
};

// `term(k, out)`: VPL k's term, false when it sends nothing. `known`: luminance already gathered
// beside the cut (its VPLs not in the tree), part of the total the error is relative to.
template <class Term>
CutResult lightcut(const Host& host, const LightTree& tree, const CutReceiver& r, gl_point here,
                   float error, uint32_t max_cut, float known, CutScratch& sc, Term&& term) {
    using Entry = CutScratch::Entry;
    auto& entries = sc.entries;
    entries.clear();
    sc.heap.clear();
    sc.pend.clear();
    sc.fresh.clear();

    auto estimate = [](const Entry& e) { return e.unit * e.scale; };
    // Adds node to the cut, with its representative's term (the parent's when it is the same);
    // a term needing a shadow ray waits in `pend`.
    auto add = [&](uint32_t node, int64_t parent) {
        const LightNode& n = tree.node(node);
        Entry e{node, n.leaf() ? 0.f : cluster_bound(n, r), n.lum / n.rep_lum, n.rep};
        if (!n.leaf() && e.bound == 0.f) { // nothing in the cluster reaches r
        } else if (parent >= 0 && entries[size_t(parent)].rep_vpl == n.rep) {
            e.unit = entries[size_t(parent)].unit;
            e.rep = entries[size_t(parent)].rep;
        } else if (term(n.rep, e.rep)) {
            sc.pend.push_back(uint32_t(entries.size()));
        }
        sc.fresh.push_back(uint32_t(entries.size()));
        entries.push_back(e);
    };

    CutResult res;
    float total = known;
    uint32_t live = 1; // entries in the cut, children not yet traced included
    add(0, -1);
    for (;;) {
        // the new entries' shadow rays, in one batch; then they join the total and the heap
        uint32_t m = uint32_t(sc.pend.size());
        sc.from.assign(m, here);
        sc.to.resize(m);
        sc.occ.resize(m);
        for (uint32_t i = 0; i < m; ++i)
            sc.to[i] = entries[sc.pend[i]].rep.to;
        if (m > 0) host.occluded_n(sc.from.data(), sc.to.data(), sc.occ.data(), m);
        for (uint32_t i = 0; i < m; ++i) {
            Entry& e = entries[sc.pend[i]];
            e.unit = sc.occ[i] ? Color(0.f) : e.rep.t;
        }
        sc.pend.clear();
        for (uint32_t i : sc.fresh) {
            total += luminance(estimate(entries[i]));
            if (entries[i].bound > 0.f) {
                sc.heap.push_back({entries[i].bound, i});
                std::push_heap(sc.heap.begin(), sc.heap.end());
            }
        }
        sc.fresh.clear();
        // this round refines every node whose bound exceeds its share of error * total, the
        // largest first, as long as the cut stays within max_cut
        float threshold = kNodeErrorShare * error * std::max(total, 0.f);
        bool refined = false;
        while (!sc.heap.empty() && sc.heap.front().bound > threshold) {
            if (live + 1 > max_cut) {
                res.capped = true;
                break;
            }
            std::pop_heap(sc.heap.begin(), sc.heap.end());
            uint32_t i = sc.heap.back().entry;
            sc.heap.pop_back();
            entries[i].live = false;
            total -= luminance(estimate(entries[i]));
            uint32_t node = entries[i].node;
            add(node + 1, i);
            add(tree.node(node).right, i);
            ++live; // one node out, two in
            refined = true;
        }
        if (!refined) break;
    }
    for (const Entry& e : entries) {
        if (!e.live) continue;
        res.L += estimate(e);
        res.lum_all += double(e.rep.lum_all) * e.scale;
        res.lum_kept += double(e.rep.lum_kept) * e.scale;
        ++res.size;
    }
    return res;
}

} // namespace gilab::vpl
