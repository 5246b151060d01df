// SPDX-License-Identifier: Apache-2.0
// The vertex a path last scattered at, for the MIS weight of light its sampled direction finds
// (an emitter hit, the environment) against next-event estimation from that vertex: the
// weight path-tracing integrators share.
#pragma once

#include "mis.hpp"
#include "plugin.hpp"

namespace gilab {

struct ScatterVertex {
    gl_point at{};     // where the direction was sampled
    float pdf = 0.f;   // its solid-angle density
    bool delta = true; // a camera ray, a delta lobe, or no light sampling there: no MIS

    // The weight of area emitter `emitter`'s light found at point `on`.
    float emitter_hit_weight(const Host& host, int32_t emitter, const gl_point& on) const {
        return delta ? 1.f : power_heuristic(pdf, host.emitter_pdf(emitter, at, on));
    }
    // The weight of environment `env`'s light found in direction dir.
    float environment_weight(const Host& host, int32_t env, Vec3 dir) const {
        gl_point far{to_gl(to_vec(at.p) + dir), {0.f, 0.f, 0.f}, {0.f, 0.f, 0.f}};
        return delta ? 1.f : power_heuristic(pdf, host.emitter_pdf(env, at, far));
    }
};

} // namespace gilab
