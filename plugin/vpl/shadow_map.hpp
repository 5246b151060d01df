// Shadow-map visibility for VPLs (seed section 2.4): each VPL's depth map over its hemisphere,
// in the dual-paraboloid parametrization (one paraboloid: a VPL lights one side), made by
// casting rays through the host. A point x is lit when its distance to the VPL is not larger
// than the stored depth plus a bias.
#pragma once

#include "vpl.hpp"

#include <vector>

namespace gilab::vpl {

class ShadowMaps {
  public:
    // `resolution` texels per side for each VPL; `bias` is relative to the distance.
    ShadowMaps(const Host& host, const std::vector<Vpl>& vpls, int resolution, float bias)
        : res_(resolution), bias_(bias),
          depth_(vpls.size() * size_t(resolution) * resolution, 0.f) {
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
    // on its lit side) is visible from it.
    bool visible(size_t i, Vec3 dir, float dist) const {
        Vec3 l = frames_[i].to_local(dir);
        if (l.z <= 0.f) return false;
        float u = l.x / (1.f + l.z), v = l.y / (1.f + l.z);
        int tx = std::clamp(int((u * 0.5f + 0.5f) * res_), 0, res_ - 1);
        int ty = std::clamp(int((v * 0.5f + 0.5f) * res_), 0, res_ - 1);
        float stored = depth_[(i * res_ + size_t(ty)) * res_ + tx];
        return dist <= stored * (1.f + bias_) + 1e-6f * dist;
    }

    // The same test for an unnormalized direction d (from the VPL) of length dist.
    bool visible_unnormalized(size_t i, Vec3 d, float dist) const {
        Vec3 l = frames_[i].to_local(d);
        if (l.z <= 0.f) return false;
        float inv = 1.f / (dist + l.z);
        int tx = std::clamp(int((l.x * inv * 0.5f + 0.5f) * res_), 0, res_ - 1);
        int ty = std::clamp(int((l.y * inv * 0.5f + 0.5f) * res_), 0, res_ - 1);
        float stored = depth_[(i * res_ + size_t(ty)) * res_ + tx];
        return dist <= stored * (1.f + bias_) + 1e-6f * dist;
    }

  private:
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
};

} // namespace gilab::vpl
