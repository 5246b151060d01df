// The light a VPL sends to a receiving point, shared by the VPL integrators. Between
// Lambertian senders and receivers it needs no host query per pair (fr = albedo / pi on the
// side the viewer is on; one query tells whether that side reflects at all); any other BSDF,
// sending or receiving, is evaluated by the host.
#pragma once

#include "cube_map.hpp"
#include "vpl.hpp"

#include <memory>

namespace gilab::vpl {

// Light from the real emitters at hit toward wo: one emitter sample and its shadow ray, or,
// where `cubes` has a depth cube for the sampled point-like emitter, a lookup in it. `wl`
// receives the direction the light comes from. `only`: emitter flags a sampled emitter must
// have to count (0: any), `skip` flags it must not have (emitters gathered elsewhere); dropping
// the others' samples leaves an unbiased estimate of theirs.
inline Color direct_light(const Host& host, const gl_hit& hit, Vec3 wo, gl_sampler& smp,
                          const std::vector<std::unique_ptr<DepthCube>>* cubes = nullptr,
                          Vec3* wl = nullptr, uint32_t only = 0, uint32_t skip = 0) {
    float u_pick = host.next_1d(smp);
    Vec2 u = host.next_2d(smp);
    gl_emitter_sample ls;
    if (host.emitter_count() == 0 || !host.sample_emitter(point_of(hit), u_pick, u, ls) ||
        !(ls.pdf > 0.f) || (only && !(ls.flags & only)) || (ls.flags & skip))
        return Color(0.f);
    Color f = host.bsdf_eval(hit, wo, to_vec(ls.wi));
    if (is_black(f)) return Color(0.f);
    if (wl) *wl = to_vec(ls.wi);
    const DepthCube* cube =
        cubes && size_t(ls.emitter) < cubes->size() ? (*cubes)[ls.emitter].get() : nullptr;
    bool lit = cube ? cube->visible(to_vec(hit.p)) : !host.occluded(point_of(hit), ls.at);
    return lit ? f * to_color(ls.weight) : Color(0.f);
}

// A point that gathers VPL light: on a Lambertian surface fr = albedo / pi, evaluated here for
// each VPL; on any other one the host's BSDF toward the viewer wo.
struct Receiver {
    Vec3 x{0.f}, ng{0.f}, ns{0.f};
    Color fr{0.f};
    bool reflects = false;
    bool lambert = true;
    int max_bounce = 0; // VPLs at bounces above this would make paths longer than max_depth
    Vec3 wo{0.f};
    gl_hit hit{};
};

inline Receiver make_receiver(const Host& host, const gl_hit& hit, Vec3 wo, int max_bounce) {
    Receiver r;
    r.x = to_vec(hit.p);
    r.ng = to_vec(hit.ng);
    r.ns = to_vec(hit.ns);
    r.wo = wo;
    r.hit = hit;
    r.max_bounce = max_bounce;
    r.lambert = host.bsdf_is_diffuse(hit.bsdf);
    if (!r.lambert) { // the BSDF decides which sides it reflects and transmits on
        r.reflects = (host.bsdf_flags(hit) & GL_BSDF_SMOOTH) != 0;
        return r;
    }
    if (glm::dot(r.ng, wo) < 0.f) {
        r.ng = -r.ng;
        r.ns = -r.ns;
    }
    r.reflects = !is_black(host.bsdf_eval(hit, wo, r.ns));
    r.fr = host.bsdf_albedo(hit) * kInvPi;
    return r;
}

// What clamping measures of a sender y lighting direction wx (unit, from y) with light that
// came from wl: cos_y for a Lambertian sender; for any other one, the largest channel of
// f(y; wl -> wx) |cos_y| against a Lambertian sender of the same albedo (max(rho) / pi). So
// G fr keeps its meaning on diffuse scenes, and a glossy lobe's peak counts as the spike it
// makes. `e` receives f |cos_y| in importance mode (Lambertian: not computed).
inline float sender_factor(const Host& host, const Vpl& v, Vec3 wl, Vec3 wx, Color* e = nullptr) {
    float cos_y = glm::dot(v.n, wx);
    if (cos_y <= 0.f) return 0.f; // the other side has its own VPL, if it is lit at all
    if (v.lambert()) return cos_y;
    Color f = host.bsdf_eval(v.bsdf->hit, wl, wx, GL_MODE_IMPORTANCE);
    if (e) *e = f;
    return max_component(f) / v.bsdf->lobe_norm;
}

// Unclamped light of v at r before visibility: t = (VPL's intensity toward x) fr cos_x / d^2.
// Also returns the direction toward v, the distance, and G fr (what clamping bounds). False: v
// sends nothing.
struct VplTerm {
    Color t{0.f};
    Vec3 wi{0.f};
    float dist = 0.f, d2 = 0.f, g_fr = 0.f;
};
inline bool vpl_term(const Host& host, const Vpl& v, const Receiver& r, VplTerm& out) {
    if (v.bounce > r.max_bounce) return false;
    Vec3 d = v.p - r.x;
    out.d2 = glm::dot(d, d);
    if (!(out.d2 > 0.f)) return false;
    out.dist = std::sqrt(out.d2);
    out.wi = d / out.dist;
    Color fx;
    if (r.lambert) {
        float cos_x = glm::dot(r.ns, out.wi);
        if (cos_x <= 0.f || glm::dot(r.ng, out.wi) <= 0.f) return false;
        fx = r.fr * cos_x;
    } else {
        if (glm::dot(v.n, out.wi) >= 0.f) return false; // before the BSDF query
        fx = host.bsdf_eval(r.hit, r.wo, out.wi);
        if (is_black(fx)) return false;
    }
    Color e;
    float s = sender_factor(host, v, v.lambert() ? Vec3(0.f) : v.bsdf->wl, -out.wi, &e);
    if (!(s > 0.f)) return false;
    out.g_fr = max_component(fx) * s / out.d2;
    out.t = v.intensity * fx * ((v.lambert() ? s : 1.f) / out.d2);
    if (!v.lambert()) out.t *= e;
    return true;
}

} // namespace gilab::vpl
