// Mitsuba 0.6's vpl clamps each VPL's 1 / d^2 at its own distance: 250 rays from the VPL
// (cosine-distributed about its normal, a (0,2)-sequence), through up to five transmitting
// surfaces each, give the nearest and farthest hits; the depth range [near / 1.5, far * 1.5]
// (or, with no hit, one from the scene's bounding sphere) is what its shadow map would use, and
// the clamping distance is near + (far - near) * clamping. Read from Mitsuba 0.6's
// src/libhw/vpl.cpp (setVPL, setGPUProgram); the numbers are its.
#pragma once

#include "vpl.hpp"

#include <gilab/low_discrepancy.hpp>
#include <gilab/sampling.hpp>

#include <algorithm>
#include <cmath>

namespace gilab::vpl {

// Squared clamping distance of every VPL, for relative clamping `clamping` (0: none).
inline void set_clamp_distances(const Host& host, std::vector<Vpl>& vpls, float clamping,
                                Vec3 scene_lo, Vec3 scene_hi) {
    if (!(clamping > 0.f)) return;
    Vec3 center = 0.5f * (scene_lo + scene_hi);
    float radius = 0.5f * glm::length(scene_hi - scene_lo);
    host.parallel_for(vpls.size(), [&](uint64_t b, uint64_t e) {
        for (uint64_t k = b; k < e; ++k) {
            Vpl& v = vpls[k];
            Frame frame(v.in_medium() ? Vec3(0.f, 0.f, 1.f) : v.n);
            float near = kInfinity, far = -kInfinity;
            for (uint32_t i = 0; i < 250; ++i) {
                Vec2 u = scrambled_sobol_2d(i, 0, 0); // unscrambled
                // a medium VPL lights every direction: the sphere's, uniformly
                Vec3 dir = v.in_medium() ? square_to_uniform_sphere(u)
                                         : frame.to_world(square_to_cosine_hemisphere(u));
                Ray ray{v.in_medium() ? v.p : offset_ray_origin(v.p, v.p_error, v.n, dir), dir, 0.f,
                        kInfinity};
                float travelled = 0.f;
                bool hit_opaque = false;
                for (int it = 0; it < 5; ++it) {
                    gl_hit hit;
                    if (!host.intersect(ray, hit)) break;
                    travelled += glm::length(to_vec(hit.p) - ray.org);
                    if (!(host.bsdf_flags(hit) & GL_BSDF_TRANSMISSION)) {
                        hit_opaque = true;
                        break;
                    }
                    ray = host.spawn(hit, dir);
                }
                if (hit_opaque && travelled > 0.f) {
                    near = std::min(near, travelled);
                    far = std::max(far, travelled);
                }
            }
            if (near >= far) {
                float outside = std::max(0.f, glm::length(center - v.p) - radius);
                far = outside + 2.25f * radius;
                near = std::max(outside - 0.25f * radius, far * 1e-5f);
            } else {
                near = std::max(near / 1.5f, far * 1e-5f);
                far *= 1.5f;
            }
            float d = near + (far - near) * clamping;
            v.clamp_dist2 = d * d;
        }
    });
}

} // namespace gilab::vpl
