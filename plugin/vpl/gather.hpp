// The light a VPL sends to a receiving point, shared by the VPL integrators. Between
// Lambertian senders and receivers it needs no host query per pair (fr = albedo / pi on the
// side the viewer is on; one query tells whether that side reflects at all); any other BSDF,
// sending or receiving, is evaluated by the host. In a medium, senders and receivers scatter
// by the medium's phase function, which stands for f |cos| (there is no cosine), and every
// connection carries the transmittance of its segment.
#pragma once

#include "cube_map.hpp"
#include "vpl.hpp"

#include <memory>

namespace gilab::vpl {

// Where a camera path gathers light: a surface hit, or a point in a medium.
struct Site {
    gl_hit hit{};           // a medium point: its position alone
    int32_t medium = -1;    // the medium the path arrived in (a medium point's own)
    bool in_medium = false; // scatters by `medium`'s phase function
    static Site surface(const gl_hit& h, int32_t medium) { return {h, medium, false}; }
    static Site medium_point(const gl_point& at, int32_t medium) {
        Site s;
        s.hit.p = at.p;
        s.hit.shape = ~0u;
        s.hit.bsdf = s.hit.emitter = -1;
        s.medium = medium;
        s.in_medium = true;
        return s;
    }
    gl_point point() const {
        return in_medium ? gl_point{hit.p, {0.f, 0.f, 0.f}, {0.f, 0.f, 0.f}} : point_of(hit);
    }
    // The medium a segment from here in direction w starts in.
    int32_t medium_toward(const Host& host, Vec3 w) const {
        return in_medium ? medium : host.medium_after(hit, w, medium);
    }
    // A direction by the smooth lobes (the phase function in a medium): false where none, or
    // where a delta lobe was drawn. `weight` receives f |cos| / pdf (1 for a phase function),
    // `ray` the ray leaving here along wi.
    bool sample_smooth(const Host& host, Vec3 wo, float u_lobe, Vec2 u, Vec3& wi, Color& weight,
                       Ray& ray) const {
        if (in_medium) {
            float pdf;
            if (!host.phase_sample(medium, wo, u_lobe, u, wi, pdf)) return false;
            weight = Color(1.f);
            ray = {to_vec(hit.p), wi, 0.f, kInfinity};
            return true;
        }
        gl_bsdf_sample bs;
        if (!host.bsdf_sample(hit, wo, u_lobe, u, bs) || (bs.flags & GL_BSDF_DELTA)) return false;
        wi = to_vec(bs.wi);
        weight = to_color(bs.weight);
        ray = host.spawn(hit, wi);
        return true;
    }
    // f |cos| toward the viewer wo of light from wi (radiance mode), or the phase function.
    Color scatter(const Host& host, Vec3 wo, Vec3 wi) const {
        return in_medium ? Color(host.phase_eval(medium, wo, wi)) : host.bsdf_eval(hit, wo, wi);
    }
};

// Light from the real emitters at hit toward wo: one emitter sample and its shadow ray, or,
// where `cubes` has a depth cube for the sampled point-like emitter, a lookup in it. `wl`
// receives the direction the light comes from. `only`: emitter flags a sampled emitter must
// have to count (0: any), `skip` flags it must not have (emitters gathered elsewhere); dropping
// the others' samples leaves an unbiased estimate of theirs.
// In media (at a Site): the transmittance of the shadow ray, and the phase function at a
// medium point; the depth cubes are vacuum's.
inline Color direct_light(const Host& host, const Site& at, Vec3 wo, gl_sampler& smp,
                          const std::vector<std::unique_ptr<DepthCube>>* cubes = nullptr,
                          Vec3* wl = nullptr, uint32_t only = 0, uint32_t skip = 0) {
    float u_pick = host.next_1d(smp);
    Vec2 u = host.next_2d(smp);
    gl_emitter_sample ls;
    gl_point here = at.point();
    if (host.emitter_count() == 0 || !host.sample_emitter(here, u_pick, u, ls) || !(ls.pdf > 0.f) ||
        (only && !(ls.flags & only)) || (ls.flags & skip))
        return Color(0.f);
    Vec3 wi = to_vec(ls.wi);
    Color f = at.scatter(host, wo, wi);
    if (is_black(f)) return Color(0.f);
    if (wl) *wl = wi;
    const DepthCube* cube =
        cubes && size_t(ls.emitter) < cubes->size() ? (*cubes)[ls.emitter].get() : nullptr;
    if (cube) return cube->visible(to_vec(here.p)) ? f * to_color(ls.weight) : Color(0.f);
    return f * to_color(ls.weight) *
           host.transmittance(here, ls.at, at.medium_toward(host, wi), smp);
}
inline Color direct_light(const Host& host, const gl_hit& hit, Vec3 wo, gl_sampler& smp,
                          const std::vector<std::unique_ptr<DepthCube>>* cubes = nullptr,
                          Vec3* wl = nullptr, uint32_t only = 0, uint32_t skip = 0) {
    return direct_light(host, Site::surface(hit, -1), wo, smp, cubes, wl, only, skip);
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
    int32_t medium = -1;    // the medium the camera path arrived in
    bool in_medium = false; // a medium point: receives by `medium`'s phase function
    int32_t medium_toward(const Host& host, Vec3 w) const {
        return in_medium ? medium : host.medium_after(hit, w, medium);
    }
};

inline Receiver make_receiver(const Host& host, const Site& at, Vec3 wo, int max_bounce) {
    const gl_hit& hit = at.hit;
    Receiver r;
    r.medium = at.medium;
    if (at.in_medium) {
        r.x = to_vec(hit.p);
        r.wo = wo;
        r.hit = hit;
        r.max_bounce = max_bounce;
        r.lambert = false;
        r.reflects = true;
        r.in_medium = true;
        return r;
    }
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
inline Receiver make_receiver(const Host& host, const gl_hit& hit, Vec3 wo, int max_bounce) {
    return make_receiver(host, Site::surface(hit, -1), wo, max_bounce);
}

// What clamping measures of a sender y lighting direction wx (unit, from y) with light that
// came from wl: cos_y for a Lambertian sender; for any other one, the largest channel of
// f(y; wl -> wx) |cos_y| against a Lambertian sender of the same albedo (max(rho) / pi). So
// G fr keeps its meaning on diffuse scenes, and a glossy lobe's peak counts as the spike it
// makes. A medium VPL's is its phase function against the isotropic one (1 / (4 pi)). `e`
// receives f |cos_y| in importance mode, or the phase function (Lambertian: not computed).
inline float sender_factor(const Host& host, const Vpl& v, Vec3 wl, Vec3 wx, Color* e = nullptr) {
    if (v.in_medium()) {
        float p = host.phase_eval(v.medium, wx, wl);
        if (e) *e = Color(p);
        return p / v.bsdf->lobe_norm;
    }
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
    if (!v.in_medium() && glm::dot(v.n, out.wi) >= 0.f) return false; // v faces away
    if (r.lambert) {
        float cos_x = glm::dot(r.ns, out.wi);
        if (cos_x <= 0.f || glm::dot(r.ng, out.wi) <= 0.f) return false;
        fx = r.fr * cos_x;
    } else if (r.in_medium) {
        fx = Color(host.phase_eval(r.medium, r.wo, out.wi));
    } else {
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
