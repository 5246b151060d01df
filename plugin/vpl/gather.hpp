// The light a VPL sends to a receiving point, shared by the VPL integrators. They model diffuse
// transport: fr = albedo / pi on the side the viewer is on, evaluated here rather than through
// the host for each VPL; one host call tells whether that side reflects at all (a one-sided
// BSDF seen from behind does not).
#pragma once

#include "cube_map.hpp"
#include "vpl.hpp"

#include <memory>

namespace gilab::vpl {

// The camera ray's first hit: false when the ray escapes. `seen` gets what the camera sees
// directly there (environment or emission), unless emitters are hidden.
inline bool first_hit(const Host& host, const Ray& ray, bool hide_emitters, gl_hit& hit,
                      Color& seen) {
    seen = Color(0.f);
    if (!host.intersect(ray, hit)) {
        int32_t env;
        if (!hide_emitters) seen = host.environment(ray.dir, &env);
        return false;
    }
    if (hit.emitter >= 0 && !hide_emitters) seen = host.emitter_eval(hit, -ray.dir);
    return true;
}

// Light from the real emitters at hit toward wo: one emitter sample and its shadow ray, or,
// where `cubes` has a depth cube for the sampled point-like emitter, a lookup in it.
inline Color direct_light(const Host& host, const gl_hit& hit, Vec3 wo, gl_sampler& smp,
                          const std::vector<std::unique_ptr<DepthCube>>* cubes = nullptr) {
    float u_pick = host.next_1d(smp);
    Vec2 u = host.next_2d(smp);
    gl_emitter_sample ls;
    if (host.emitter_count() == 0 || !host.sample_emitter(point_of(hit), u_pick, u, ls) ||
        !(ls.pdf > 0.f))
        return Color(0.f);
    Color f = host.bsdf_eval(hit, wo, to_vec(ls.wi));
    if (is_black(f)) return Color(0.f);
    const DepthCube* cube =
        cubes && size_t(ls.emitter) < cubes->size() ? (*cubes)[ls.emitter].get() : nullptr;
    bool lit = cube ? cube->visible(to_vec(hit.p)) : !host.occluded(point_of(hit), ls.at);
    return lit ? f * to_color(ls.weight) : Color(0.f);
}

struct Receiver {
    Vec3 x{0.f}, ng{0.f}, ns{0.f};
    Color fr{0.f};
    bool reflects = false;
    int max_bounce = 0; // VPLs at bounces above this would make paths longer than max_depth
};

inline Receiver make_receiver(const Host& host, const gl_hit& hit, Vec3 wo, int max_bounce) {
    Receiver r;
    r.x = to_vec(hit.p);
    r.ng = to_vec(hit.ng);
    r.ns = to_vec(hit.ns);
    if (glm::dot(r.ng, wo) < 0.f) {
        r.ng = -r.ng;
        r.ns = -r.ns;
    }
    r.reflects = !is_black(host.bsdf_eval(hit, wo, r.ns));
    r.fr = host.bsdf_albedo(hit) * kInvPi;
    r.max_bounce = max_bounce;
    return r;
}

// Unclamped light of v at r before visibility: t = I_v cos_y fr cos_x / d^2. Also returns the
// direction toward v, the distance, and G fr (what clamping bounds). False: v sends nothing.
struct VplTerm {
    Color t{0.f};
    Vec3 wi{0.f};
    float dist = 0.f, d2 = 0.f, g_fr = 0.f;
};
inline bool vpl_term(const Vpl& v, const Receiver& r, VplTerm& out) {
    if (v.bounce > r.max_bounce) return false;
    Vec3 d = v.p - r.x;
    out.d2 = glm::dot(d, d);
    if (!(out.d2 > 0.f)) return false;
    out.dist = std::sqrt(out.d2);
    out.wi = d / out.dist;
    float cos_y = -glm::dot(v.n, out.wi);
    float cos_x = glm::dot(r.ns, out.wi);
    if (cos_y <= 0.f || cos_x <= 0.f || glm::dot(r.ng, out.wi) <= 0.f) return false;
    Color f = r.fr * cos_x;
    out.g_fr = max_component(f) * cos_y / out.d2;
    out.t = v.intensity * f * (cos_y / out.d2);
    return true;
}

} // namespace gilab::vpl
