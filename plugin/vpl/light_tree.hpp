// Lightcuts (Walter et al. 2005) over VPLs: a binary tree whose nodes bound a cluster of
// Lambertian VPLs (positions in a box, normals in a cone, summed luminance) and name one of them
// as its representative; a receiver sums a cut through the tree, each node standing in for its
// cluster by its representative's light, and refines the nodes whose error bound is above a
// fraction of the total. Point-like real emitters are leaves too (light on every side). VPLs on
// other BSDFs have no cheap bound on the light they send and are gathered one by one beside the
// cut.
//
// The representative of a node is drawn at build time from its children's with probability
// proportional to luminance, and the node's estimate is its representative's term scaled by
// lum(cluster) / lum(representative). Over that draw the estimate's expectation is the exact
// cluster sum (sum_j p_j * term_j / p_j), whatever the receiver: clamping applied to the
// representative's term and bias compensation's residual weights keep their expectations, so a
// compensated clamped gather over a cut stays unbiased.
#pragma once

#include "vpl.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace gilab::vpl {

struct LightNode {
    Vec3 lo{0.f}, hi{0.f};         // bounds of the cluster's positions
    Vec3 axis{0.f};                // every normal is within `half_angle` of axis
    Vec3 axis_s{0.f}, axis_t{0.f}; // a frame about it, kept for the bound
    float half_angle = 0.f;
    float cos_half = 1.f, sin_half = 0.f; // of half_angle, for the bound
    float lum = 0.f;                      // summed luminance of the intensities
    float rep_lum = 0.f;                  // the representative's luminance
    uint32_t rep = 0;                     // representative: an index into the VPL array
    uint32_t right = 0;                   // the left child is the next node; 0: a leaf
    uint32_t lights = 0; // 1: a real point-like emitter below (no clamp, light on every side)
    bool leaf() const { return right == 0; }
};

// A normal cone holding both (Kulla & Conty 2017's union of cones).
inline void merge_cones(const LightNode& a, const LightNode& b, LightNode& out) {
    const LightNode* wide = a.half_angle >= b.half_angle ? &a : &b;
    const LightNode* narrow = wide == &a ? &b : &a;
    float between = std::acos(std::clamp(glm::dot(wide->axis, narrow->axis), -1.f, 1.f));
    if (std::min(between + narrow->half_angle, kPi) <= wide->half_angle) {
        out.axis = wide->axis;
        out.half_angle = wide->half_angle;
        return;
    }
    float half = 0.5f * (wide->half_angle + between + narrow->half_angle);
    Vec3 ortho = narrow->axis - wide->axis * glm::dot(wide->axis, narrow->axis);
    float len = glm::length(ortho);
    if (half >= kPi || !(len > 1e-7f)) { // opposite axes: every direction
        out.axis = wide->axis;
        out.half_angle = kPi;
        return;
    }
    float turn = half - wide->half_angle; // rotate wide's axis toward narrow's by this
    out.axis = glm::normalize(wide->axis * std::cos(turn) + (ortho / len) * std::sin(turn));
    out.half_angle = half;
}

inline float hash_unit(uint64_t x) { // splitmix64's finaliser, to [0, 1)
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    x ^= x >> 31;
    return float(x >> 40) * (1.f / 16777216.f);
}

// A point-like real emitter (point, spot, projector) in the tree: its position and the
// luminance of its largest intensity. Its index in the tree is the VPL count plus its own.
struct TreeLight {
    Vec3 p{0.f};
    float lum = 0.f;
};

class LightTree {
  public:
    LightTree() = default;

    // Over the Lambertian VPLs of `vpls`; `extent` (the scene's diagonal) weighs normals against
    // positions when a cluster is split, as Walter's metric does. Deterministic for `seed`.
    // `lights` join the VPLs as leaves whose light goes every way (half-angle pi).
    LightTree(const Host& host, const std::vector<Vpl>& vpls, float extent, uint32_t seed,
              const std::vector<TreeLight>& lights = {})
        : seed_(seed), extent_(extent) {
        for (uint32_t j = 0; j < lights.size(); ++j)
            if (lights[j].lum > 0.f)
                items_.push_back({lights[j].p, Vec3(0.f, 0.f, 1.f), lights[j].lum,
                                  uint32_t(vpls.size()) + j, true});
        for (uint32_t i = 0; i < vpls.size(); ++i) {
            if (!vpls[i].lambert()) {
                singles_.push_back(i);
                continue;
            }
            Item it;
            it.vpl = i;
            it.p = vpls[i].p;
            it.n = vpls[i].n;
            it.lum = luminance(vpls[i].intensity);
            if (!(it.lum > 0.f)) continue;
            items_.push_back(it);
            max_bounce_ = std::max(max_bounce_, vpls[i].bounce);
        }
        if (items_.empty()) return;
        nodes_.resize(2 * items_.size() - 1);
        // The top levels are split here, each range's node index known from its size (a range
        // of n leaves takes 2n - 1 nodes, left subtree first); the subtrees below are built in
        // parallel, then the top nodes are joined from their children.
        std::vector<Range> tasks, top;
        split_top({0, uint32_t(items_.size()), 0, 0}, 6, tasks, top);
        std::vector<uint32_t> depth(tasks.size());
        host.parallel_for(tasks.size(), [&](uint64_t b, uint64_t e) {
            for (uint64_t t = b; t < e; ++t)
                depth[t] = build(tasks[t]);
        });
        depth_ = *std::max_element(depth.begin(), depth.end());
        for (auto it = top.rbegin(); it != top.rend(); ++it)
            join(it->node);
    }

    bool empty() const { return nodes_.empty(); }
    const LightNode& node(uint32_t i) const { return nodes_[i]; }
    size_t size() const { return nodes_.size(); }
    int max_bounce() const { return max_bounce_; }
    uint32_t depth() const { return depth_; } // of the deepest leaf
    // VPLs not in the tree (not Lambertian): gathered one by one.
    const std::vector<uint32_t>& singles() const { return singles_; }
    size_t bytes() const {
        return nodes_.capacity() * sizeof(LightNode) + singles_.capacity() * sizeof(uint32_t);
    }

  private:
    struct Item {
        Vec3 p{0.f}, n{0.f};
        float lum = 0.f;
        uint32_t vpl = 0;
        bool light = false; // a TreeLight, not a VPL
    };
    struct Range {
        uint32_t begin, end, node, depth = 0;
    };

    // Walter's cluster metric, with the normals' spread measured by their bounding box: the
    // summed luminance times (diagonal^2 + (extent * normal spread / 2)^2).
    struct Bin {
        Vec3 plo{kInfinity}, phi{-kInfinity}, nlo{kInfinity}, nhi{-kInfinity};
        float lum = 0.f;
        uint32_t count = 0;
        void add(const Item& it) { add(Bin{it.p, it.p, it.n, it.n, it.lum, 1}); }
        void add(const Bin& b) {
            plo = glm::min(plo, b.plo);
            phi = glm::max(phi, b.phi);
            nlo = glm::min(nlo, b.nlo);
            nhi = glm::max(nhi, b.nhi);
            lum += b.lum;
            count += b.count;
        }
        float cost(float extent) const {
            if (count == 0) return 0.f;
            Vec3 d = phi - plo, s = (nhi - nlo) * (0.5f * extent);
            return lum * (glm::dot(d, d) + glm::dot(s, s));
        }
    };

    static int bin_of(float k, float lo, float scale) {
        return std::clamp(int((k - lo) * scale), 0, 15);
    }

    // Splits [begin, end) where the two halves' summed metric is least, over 16 bins along each
    // position axis and each normal component (the median when every item falls in one bin).
    uint32_t split(const Range& r) {
        constexpr int kBins = 16;
        Bin all;
        for (uint32_t i = r.begin; i < r.end; ++i)
            all.add(items_[i]);
        auto key = [](const Item& it, int d) { return d < 3 ? it.p[d] : it.n[d - 3]; };
        float best = kInfinity;
        int best_dim = -1, best_bin = 0;
        float best_lo = 0.f, best_scale = 0.f;
        for (int d = 0; d < 6; ++d) {
            float lo = d < 3 ? all.plo[d] : all.nlo[d - 3],
                  hi = d < 3 ? all.phi[d] : all.nhi[d - 3];
            if (!(hi > lo)) continue;
            float scale = kBins / (hi - lo);
            Bin bins[kBins];
            for (uint32_t i = r.begin; i < r.end; ++i)
                bins[bin_of(key(items_[i], d), lo, scale)].add(items_[i]);
            Bin right[kBins];
            for (int b = kBins - 1; b > 0; --b) {
                right[b - 1] = right[b];
                right[b - 1].add(bins[b]);
            }
            Bin left;
            for (int b = 0; b + 1 < kBins; ++b) {
                left.add(bins[b]);
                if (left.count == 0 || right[b].count == 0) continue;
                float c = left.cost(extent_) + right[b].cost(extent_);
                if (c < best) {
                    best = c;
                    best_dim = d;
                    best_bin = b;
                    best_lo = lo;
                    best_scale = scale;
                }
            }
        }
        if (best_dim >= 0) { // both sides hold items: the bins said so
            auto it = std::partition(
                items_.begin() + r.begin, items_.begin() + r.end, [&](const Item& x) {
                    return bin_of(key(x, best_dim), best_lo, best_scale) <= best_bin;
                });
            return uint32_t(it - items_.begin());
        }
        // every item at one position with one normal
        uint32_t mid = r.begin + (r.end - r.begin) / 2;
        std::nth_element(items_.begin() + r.begin, items_.begin() + mid, items_.begin() + r.end,
                         [](const Item& a, const Item& b) { return a.vpl < b.vpl; });
        return mid;
    }

    void split_top(const Range& r, int levels, std::vector<Range>& tasks, std::vector<Range>& top) {
        if (levels == 0 || r.end - r.begin < 64) {
            tasks.push_back(r);
            return;
        }
        top.push_back(r);
        uint32_t mid = split(r);
        uint32_t left = r.node + 1, right = left + 2 * (mid - r.begin) - 1;
        nodes_[r.node].right = right;
        split_top({r.begin, mid, left, r.depth + 1}, levels - 1, tasks, top);
        split_top({mid, r.end, right, r.depth + 1}, levels - 1, tasks, top);
    }

    // Builds the subtree of r; returns its deepest leaf's depth.
    uint32_t build(const Range& r) {
        if (r.end - r.begin == 1) {
            const Item& it = items_[r.begin];
            LightNode& n = nodes_[r.node];
            n.lo = n.hi = it.p;
            n.axis = it.n;
            set_frame(n);
            n.half_angle = it.light ? kPi : 0.f;
            n.cos_half = it.light ? -1.f : 1.f;
            n.sin_half = 0.f;
            n.lights = it.light;
            n.lum = n.rep_lum = it.lum;
            n.rep = it.vpl;
            n.right = 0;
            return r.depth;
        }
        uint32_t mid = split(r);
        uint32_t left = r.node + 1, right = left + 2 * (mid - r.begin) - 1;
        nodes_[r.node].right = right;
        uint32_t d = std::max(build({r.begin, mid, left, r.depth + 1}),
                              build({mid, r.end, right, r.depth + 1}));
        join(r.node);
        return d;
    }

    static void set_frame(LightNode& n) {
        Frame f(n.axis);
        n.axis_s = f.s;
        n.axis_t = f.t;
    }

    // A node from its two children: bounds, cone, luminance, and the representative drawn from
    // theirs in proportion to luminance.
    void join(uint32_t i) {
        LightNode& n = nodes_[i];
        const LightNode& a = nodes_[i + 1];
        const LightNode& b = nodes_[n.right];
        n.lo = glm::min(a.lo, b.lo);
        n.hi = glm::max(a.hi, b.hi);
        merge_cones(a, b, n);
        set_frame(n);
        n.lights = a.lights | b.lights;
        n.cos_half = std::cos(n.half_angle);
        n.sin_half = std::sin(n.half_angle);
        n.lum = a.lum + b.lum;
        float u = hash_unit((uint64_t(seed_) << 32) ^ i);
        const LightNode& pick = u * n.lum < a.lum ? a : b;
        n.rep = pick.rep;
        n.rep_lum = pick.rep_lum;
    }

    std::vector<Item> items_;
    std::vector<LightNode> nodes_;
    std::vector<uint32_t> singles_;
    uint32_t seed_ = 0;
    float extent_ = 1.f;
    int max_bounce_ = 0;
    uint32_t depth_ = 0;
};

// The largest cosine between the axis z and the direction to any point of a box, the box given
// by its centre and half-extents in a frame whose third axis is z (Walter et al. 2005): cos =
// z / |p| grows with z and falls with |x| and |y|, so it is largest at the box's highest z and
// its x and y nearest the axis. 0 when the box lies wholly below the plane (the bound needs no
// less).
inline float box_cos_max(Vec3 c, Vec3 h) {
    float z = c.z + h.z;
    if (z <= 0.f) return 0.f;
    auto nearest = [](float m, float e) { return std::max(0.f, std::abs(m) - e); };
    float x = nearest(c.x, h.x), y = nearest(c.y, h.y);
    return z / std::sqrt(x * x + y * y + z * z);
}

// A box (centre, half-extents) in the frame f, as the box about it that its rotated copy fits in.
inline void box_to_local(const Frame& f, Vec3 c, Vec3 h, Vec3& lc, Vec3& lh) {
    lc = f.to_local(c);
    auto extent = [&](Vec3 a) {
        return std::abs(a.x) * h.x + std::abs(a.y) * h.y + std::abs(a.z) * h.z;
    };
    lh = Vec3(extent(f.s), extent(f.t), extent(f.n));
}

// What a receiver needs for the bound on a cluster's light: position, shading normal (on the
// viewer's side) and its frame, the largest channel of a Lambertian fr, and the clamp in force.
// Any other BSDF is bounded by the host (`glossy`: the hit and wo, for Host::bsdf_bound).
struct CutReceiver {
    Vec3 x{0.f};
    Frame frame{Vec3(0.f, 0.f, 1.f)}; // about the shading normal
    float fr_max = 0.f;
    const Host* host = nullptr;
    const gl_hit* glossy = nullptr; // set for a receiver the host bounds
    Vec3 wo{0.f};
    float clamp = 0.f;     // absolute bound on G fr (0: none)
    float min_dist2 = 0.f; // distance clamping: nearer counts as this far (0: none)
};

// An upper bound on the luminance of the light node n's cluster sends to r (visibility 1):
// lum * fr * cos_x * cos_y / d^2 with each factor at its largest over the cluster's box and cone.
// cos_x: the box in the receiver's frame (exact for a box aligned with it, as a wall's VPLs are
// to a floor point); at a glossy receiver, fr cos_x is the host's bound over the cone from x
// that holds the box's bounding sphere. cos_y: the smallest angle theta between the cone's axis and
// the directions from the box to x, less the cone's half-angle, cos(max(0, theta - half)).
inline float cluster_bound(const LightNode& n, const CutReceiver& r) {
    Vec3 nearest = glm::clamp(r.x, n.lo, n.hi);
    float d2 = glm::dot(nearest - r.x, nearest - r.x);
    Vec3 c = 0.5f * (n.lo + n.hi) - r.x, half = 0.5f * (n.hi - n.lo);
    Vec3 lc, lh;
    float fr_cos_x;
    if (r.glossy) {
        float dist2 = glm::dot(c, c), radius2 = glm::dot(half, half);
        float cos_a = -1.f; // x inside the sphere: every direction
        Vec3 axis = r.frame.n;
        if (dist2 > radius2) {
            axis = c / std::sqrt(dist2);
            cos_a = std::sqrt(1.f - radius2 / dist2);
        }
        fr_cos_x = std::max(0.f, r.host->bsdf_bound(*r.glossy, r.wo, axis, cos_a));
    } else {
        box_to_local(r.frame, c, half, lc, lh);
        fr_cos_x = r.fr_max * box_cos_max(lc, lh);
    }
    if (fr_cos_x == 0.f) return 0.f;
    float cos_y = 1.f;
    // past a half-angle of pi/2 the box's bound (theta >= pi/2 at best) leaves cos_y at 1
    if (n.half_angle < 0.5f * kPi) {
        box_to_local(Frame(n.axis_s, n.axis_t, n.axis), -c, half, lc, lh);
        float cos_t = box_cos_max(lc, lh);
        cos_y = cos_bound(cos_t, sin_of(cos_t), n.cos_half, n.sin_half);
    }
    if (cos_y == 0.f) return 0.f;
    if (!n.lights) d2 = std::max(d2, r.min_dist2); // real lights are not clamped
    float g_fr = d2 > 0.f ? fr_cos_x * cos_y / d2 : kInfinity;
    if (r.clamp > 0.f && !n.lights) g_fr = std::min(g_fr, r.clamp);
    return n.lum * g_fr;
}

} // namespace gilab::vpl
