// Shadow-map visibility for VPLs (seed section 2.4): each VPL's depth map over its hemisphere,
// in the dual-paraboloid parametrization (one paraboloid: a VPL lights one side). Exact maps
// are made by casting one ray per texel through the host; imperfect ones (seed section 3.3,
// Ritschel et al. 2008) by splatting a random subset of points on the scene's surfaces and
// filling the holes by pull-push. A point x is lit when its distance to the VPL is not larger
// than the stored depth plus a bias.
#pragma once

#include "pull_push.hpp"
#include "vpl.hpp"

#include <atomic>
#include <stdexcept>
#include <vector>

// The parameters of exact shadow maps, in every VPL integrator's schema that offers them.
#define GILAB_SHADOW_MAP_PARAMS                                                                    \
    {"shadow_map_resolution",                                                                      \
     GL_PARAM_INT,                                                                                 \
     "64",                                                                                         \
     4,                                                                                            \
     4096,                                                                                         \
     "visibility=shadowmap: texels per side of each VPL's map."},                                  \
    {                                                                                              \
        "shadow_bias", GL_PARAM_FLOAT, "0.01", 0, 1,                                               \
            "visibility=shadowmap: depth bias, relative to the distance (a slope-scaled term is "  \
            "added)."                                                                              \
    }

namespace gilab::vpl {

// Imperfect shadow maps: the point set and how each VPL uses it.
struct IsmSettings {
    uint32_t points = 100000; // area-uniform points on the scene's surfaces
    uint32_t per_vpl = 4096;  // each VPL's map splats this many of them, a random subset
    uint32_t seed = 0;
};

// Area-uniform points on the scene's surfaces, from a sampler row no pixel uses.
inline std::vector<Vec3> surface_points(const Host& host, uint32_t count, uint32_t seed) {
    std::vector<Vec3> pts;
    pts.reserve(count);
    gl_sampler smp;
    for (uint32_t i = 0; i < count; ++i) {
        host.sampler_start(smp, i, 0xfffffff0u - seed, 0);
        float u_pick = host.next_1d(smp);
        Vec2 u = host.next_2d(smp);
        gl_point p;
        if (!host.surface_sample(u_pick, u, p)) break;
        pts.push_back(to_vec(p.p));
    }
    return pts;
}

// One VPL's depth map, with everything a lookup needs.
struct MapView {
    const float* depth; // res * res texels
    Vec3 s, t, n;       // the VPL's frame
    int res;
    float bias, slope;
};

// A lookup in two steps, so that a loop over receivers can vectorize the first and keep the
// loads of the second scalar. Step 1: the texel that a point at offset d from the VPL
// (unnormalized, |d| = dist) falls in, -1 behind the VPL, and the slack the depth test allows
// besides the relative bias. `cos_receiver`: the cosine between the receiver's normal and the
// direction to the VPL. An exact map holds the depth at the texel's centre, an imperfect one
// the nearest point that fell in the texel: on the receiver's own surface either is nearer
// than the receiver by up to dist * (half or whole texel angle) * tan(theta_receiver), hence
// the slope-scaled term. No branches.
struct MapProbe {
    int texel;
    float slack;
};
// The paraboloid texel of local offset (lx, ly, lz) at distance dist: (u, v) = (lx, ly) /
// (dist + lz), clamped into the map as floats (no overflowing casts). dist + lz >= 0, and 0
// only straight behind the VPL, which callers reject by lz <= 0 anyway.
inline int paraboloid_texel(float lx, float ly, float lz, float dist, int res) {
    float inv = 1.f / (dist + lz + 1e-30f);
    float top = float(res - 1);
    float fx = (lx * inv * 0.5f + 0.5f) * float(res), fy = (ly * inv * 0.5f + 0.5f) * float(res);
    fx = fx < 0.f ? 0.f : (fx > top ? top : fx);
    fy = fy < 0.f ? 0.f : (fy > top ? top : fy);
    return int(fy) * res + int(fx);
}

inline MapProbe map_probe(const MapView& m, Vec3 d, float dist, float cos_receiver) {
    float lx = glm::dot(d, m.s), ly = glm::dot(d, m.t), lz = glm::dot(d, m.n);
    int texel = paraboloid_texel(lx, ly, lz, dist, m.res);
    float c = std::min(std::max(cos_receiver, 0.1f), 1.f);
    return {lz > 0.f ? texel : -1, 1e-6f * dist + m.slope * dist * std::sqrt(1.f - c * c) / c};
}
// Step 2: the depth test against the texel's stored depth. dist <= stored first: an empty
// texel (infinite depth) is lit even where the slack is NaN.
inline bool map_test(const MapView& m, const MapProbe& q, float dist) {
    if (q.texel < 0) return false;
    float stored = m.depth[q.texel];
    return dist <= stored || dist <= stored + (stored * m.bias + q.slack);
}
inline bool map_lit(const MapView& m, Vec3 d, float dist, float cos_receiver) {
    return map_test(m, map_probe(m, d, dist, cos_receiver), dist);
}

class ShadowMaps {
  public:
    // `resolution` texels per side for each VPL; `bias` is relative to the distance.
    ShadowMaps(const Host& host, const std::vector<Vpl>& vpls, int resolution, float bias)
        : res_(resolution), bias_(bias),
          depth_(vpls.size() * size_t(resolution) * resolution, 0.f) {
        slope_ = 2.f / float(resolution); // half a texel: the depth is sampled at its centre
        frames_.reserve(vpls.size());
        for (const Vpl& v : vpls)
            frames_.emplace_back(v.n);
        host.parallel_for(vpls.size(), [&](uint64_t begin, uint64_t end) {
            for (uint64_t i = begin; i < end; ++i)
                render(host, vpls[i], i);
        });
    }

    // Whether the point at distance `dist` from VPL i in unit direction `dir` (from the VPL,
    // on its lit side) is visible from it.
    bool visible(size_t i, Vec3 dir, float dist, float cos_receiver = 1.f) const {
        return map_lit(view(i), dir * dist, dist, cos_receiver);
    }
    MapView view(size_t i) const {
        const Frame& f = frames_[i];
        return {&depth_[i * size_t(res_) * res_], f.s, f.t, f.n, res_, bias_, slope_};
    }

    // Imperfect maps: `resolution` must be a power of two (pull-push works on a 2^n pyramid).
    ShadowMaps(const Host& host, const std::vector<Vpl>& vpls, int resolution, float bias,
               const std::vector<Vec3>& points, const IsmSettings& ism)
        : res_(resolution), bias_(bias),
          depth_(vpls.size() * size_t(resolution) * resolution, 0.f) {
        frames_.reserve(vpls.size());
        for (const Vpl& v : vpls)
            frames_.emplace_back(v.n);
        if (points.empty()) throw std::runtime_error("imperfect shadow maps need surface points");
        slope_ = 4.f / float(resolution); // theta = 2 atan(r), r from -1 to 1 over the side
        host.parallel_for(vpls.size(), [&](uint64_t begin, uint64_t end) {
            for (uint64_t i = begin; i < end; ++i)
                splat(vpls[i], i, points, ism);
        });
    }

    // Maps for vpls[i], i in `which`, keeping the others: incremental IR, where the VPLs that
    // survive a frame keep their maps (the scene does not move, only the lights).
    void update(const Host& host, const std::vector<Vpl>& vpls, const std::vector<size_t>& which) {
        depth_.resize(vpls.size() * size_t(res_) * res_, 0.f);
        while (frames_.size() < vpls.size())
            frames_.emplace_back(Vec3(0.f, 0.f, 1.f));
        for (size_t i : which)
            frames_[i] = Frame(vpls[i].n);
        host.parallel_for(which.size(), [&](uint64_t begin, uint64_t end) {
            for (uint64_t k = begin; k < end; ++k)
                render(host, vpls[which[k]], which[k]);
        });
    }

    int resolution() const { return res_; }
    size_t undefined_maps() const { return undefined_maps_.load(); }

  private:
    bool in_disk(int tx, int ty) const {
        float u = ((tx + 0.5f) / res_) * 2.f - 1.f, w = ((ty + 0.5f) / res_) * 2.f - 1.f;
        return u * u + w * w < 1.f;
    }

    void splat(const Vpl& v, size_t i, const std::vector<Vec3>& points, const IsmSettings& ism) {
        float* map = &depth_[i * size_t(res_) * res_];
        std::fill(map, map + size_t(res_) * res_, kUndefined);
        // a random window of the (independent, uniform) points is a random subset of them
        uint64_t h = (uint64_t(i) + 1) * 0x9E3779B97F4A7C15ull ^ (uint64_t(ism.seed) << 32);
        h ^= h >> 31;
        size_t start = size_t(h % points.size());
        size_t n = std::min<size_t>(ism.per_vpl, points.size());
        const Frame& f = frames_[i];
        for (size_t k = 0; k < n; ++k) {
            Vec3 d = points[(start + k) % points.size()] - v.p;
            float dist = glm::length(d);
            if (!(dist > 0.f)) continue;
            Vec3 l = f.to_local(d);
            if (l.z <= 0.f) continue;
            float& t = map[paraboloid_texel(l.x, l.y, l.z, dist, res_)];
            if (t == kUndefined || dist < t) t = dist;
        }
        // outside the disk: no texel of the hemisphere, kept out of the pull
        std::vector<float> m(map, map + size_t(res_) * res_);
        if (!pull_push(m, res_).filled) ++undefined_maps_;
        for (int ty = 0; ty < res_; ++ty)
            for (int tx = 0; tx < res_; ++tx) {
                float d = m[size_t(ty) * res_ + tx];
                map[size_t(ty) * res_ + tx] = !in_disk(tx, ty) || d == kUndefined ? kInfinity : d;
            }
    }

    // One batched closest-hit query per row of texels, traced as coherent packets: a row's
    // rays share their origin and sweep one arc of directions.
    void render(const Host& host, const Vpl& v, size_t i) {
        const Frame& f = frames_[i];
        std::vector<gl_ray> rays(res_);
        std::vector<gl_hit> hits(res_);
        std::vector<int32_t> hit(res_);
        std::vector<int> texel(res_);
        for (int ty = 0; ty < res_; ++ty) {
            float* row = &depth_[(i * res_ + size_t(ty)) * res_];
            uint32_t n = 0;
            for (int tx = 0; tx < res_; ++tx) {
                float u = ((tx + 0.5f) / res_) * 2.f - 1.f, w = ((ty + 0.5f) / res_) * 2.f - 1.f;
                float r2 = u * u + w * w;
                row[tx] = kInfinity; // outside the paraboloid's disk: the horizon, kept lit
                if (r2 >= 1.f) continue;
                Vec3 local(2.f * u, 2.f * w, 1.f - r2);
                Vec3 dir = f.to_world(local / (1.f + r2));
                rays[n] = {to_gl(offset_ray_origin(v.p, v.p_error, v.n, dir)), to_gl(dir), 0.f,
                           kInfinity};
                texel[n++] = tx;
            }
            if (n == 0) continue;
            host.intersect_coherent_n(rays.data(), hits.data(), hit.data(), n);
            for (uint32_t k = 0; k < n; ++k)
                if (hit[k]) row[texel[k]] = hits[k].t;
        }
    }

    int res_;
    float bias_;
    std::vector<float> depth_;
    std::vector<Frame> frames_;
    std::atomic<size_t> undefined_maps_{0}; // ISM: maps no point reached (all lit)
    float slope_ = 0.f; // ISM: angular size of a texel at the map's centre (radians)
};

} // namespace gilab::vpl
