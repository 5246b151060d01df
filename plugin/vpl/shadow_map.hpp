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
        struct Ctx {
            const Host* host;
            const std::vector<Vpl>* vpls;
            ShadowMaps* self;
        } ctx{&host, &vpls, this};
        host.api()->parallel_for(
            host.api()->ctx, vpls.size(),
            [](void* user, uint64_t begin, uint64_t end) {
                Ctx& c = *static_cast<Ctx*>(user);
                for (uint64_t i = begin; i < end; ++i)
                    c.self->render(*c.host, (*c.vpls)[i], i);
            },
            &ctx);
    }

    // Whether the point at distance `dist` from VPL i in unit direction `dir` (from the VPL,
    // on its lit side) is visible from it. `cos_receiver`: the cosine between the receiver's
    // normal and the direction to the VPL, for the slope term of imperfect maps.
    bool visible(size_t i, Vec3 dir, float dist, float cos_receiver = 1.f) const {
        Vec3 l = frames_[i].to_local(dir);
        if (l.z <= 0.f) return false;
        float u = l.x / (1.f + l.z), v = l.y / (1.f + l.z);
        int tx = std::clamp(int((u * 0.5f + 0.5f) * res_), 0, res_ - 1);
        int ty = std::clamp(int((v * 0.5f + 0.5f) * res_), 0, res_ - 1);
        return lit(depth_[(i * res_ + size_t(ty)) * res_ + tx], dist, cos_receiver);
    }

    // The same test for an unnormalized direction d (from the VPL) of length dist.
    bool visible_unnormalized(size_t i, Vec3 d, float dist, float cos_receiver = 1.f) const {
        Vec3 l = frames_[i].to_local(d);
        if (l.z <= 0.f) return false;
        float inv = 1.f / (dist + l.z);
        int tx = std::clamp(int((l.x * inv * 0.5f + 0.5f) * res_), 0, res_ - 1);
        int ty = std::clamp(int((l.y * inv * 0.5f + 0.5f) * res_), 0, res_ - 1);
        return lit(depth_[(i * res_ + size_t(ty)) * res_ + tx], dist, cos_receiver);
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
        struct Ctx {
            const std::vector<Vpl>* vpls;
            const std::vector<Vec3>* points;
            const IsmSettings* ism;
            ShadowMaps* self;
        } ctx{&vpls, &points, &ism, this};
        host.api()->parallel_for(
            host.api()->ctx, vpls.size(),
            [](void* user, uint64_t begin, uint64_t end) {
                Ctx& c = *static_cast<Ctx*>(user);
                for (uint64_t i = begin; i < end; ++i)
                    c.self->splat((*c.vpls)[i], i, *c.points, *c.ism);
            },
            &ctx);
    }

    // Maps for vpls[i], i in `which`, keeping the others: incremental IR, where the VPLs that
    // survive a frame keep their maps (the scene does not move, only the lights).
    void update(const Host& host, const std::vector<Vpl>& vpls, const std::vector<size_t>& which) {
        depth_.resize(vpls.size() * size_t(res_) * res_, 0.f);
        while (frames_.size() < vpls.size())
            frames_.emplace_back(Vec3(0.f, 0.f, 1.f));
        for (size_t i : which)
            frames_[i] = Frame(vpls[i].n);
        struct Ctx {
            const Host* host;
            const std::vector<Vpl>* vpls;
            const std::vector<size_t>* which;
            ShadowMaps* self;
        } ctx{&host, &vpls, &which, this};
        host.api()->parallel_for(
            host.api()->ctx, which.size(),
            [](void* user, uint64_t begin, uint64_t end) {
                Ctx& c = *static_cast<Ctx*>(user);
                for (uint64_t k = begin; k < end; ++k) {
                    size_t i = (*c.which)[k];
                    c.self->render(*c.host, (*c.vpls)[i], i);
                }
            },
            &ctx);
    }

    int resolution() const { return res_; }
    size_t undefined_maps() const { return undefined_maps_.load(); }

  private:
    // An exact map holds the depth at the texel's centre, an imperfect one the nearest of the
    // points that fell in the texel. On the receiver's own surface either is nearer than the
    // receiver by up to dist * (half or whole texel angle) * tan(theta_receiver): a
    // slope-scaled bias on top of the relative one.
    bool lit(float stored, float dist, float cos_receiver) const {
        float slack = stored * bias_ + 1e-6f * dist;
        if (dist <= stored + slack) return true; // most lookups: no square root needed
        float c = std::clamp(cos_receiver, 0.1f, 1.f);
        return dist <= stored + slack + slope_ * dist * std::sqrt(1.f - c * c) / c;
    }

    // The texel of local direction l (l.z > 0), or -1 outside the paraboloid's disk.
    int texel(Vec3 l) const {
        float u = l.x / (1.f + l.z), v = l.y / (1.f + l.z);
        int tx = std::clamp(int((u * 0.5f + 0.5f) * res_), 0, res_ - 1);
        int ty = std::clamp(int((v * 0.5f + 0.5f) * res_), 0, res_ - 1);
        return ty * res_ + tx;
    }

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
            Vec3 l = f.to_local(d / dist);
            if (l.z <= 0.f) continue;
            float& t = map[texel(l)];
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

    void render(const Host& host, const Vpl& v, size_t i) {
        const Frame& f = frames_[i];
        for (int ty = 0; ty < res_; ++ty)
            for (int tx = 0; tx < res_; ++tx) {
                float u = ((tx + 0.5f) / res_) * 2.f - 1.f, w = ((ty + 0.5f) / res_) * 2.f - 1.f;
                float r2 = u * u + w * w;
                float& out = depth_[(i * res_ + size_t(ty)) * res_ + tx];
                if (r2 >= 1.f) { // outside the paraboloid's disk: the horizon, keep it lit
                    out = kInfinity;
                    continue;
                }
                Vec3 local(2.f * u, 2.f * w, 1.f - r2);
                Vec3 dir = f.to_world(local / (1.f + r2));
                Ray ray{offset_ray_origin(v.p, v.p_error, v.n, dir), dir, 0.f, kInfinity};
                gl_hit hit;
                out = host.intersect(ray, hit) ? hit.t : kInfinity;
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
