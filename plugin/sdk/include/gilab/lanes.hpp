// SPDX-License-Identifier: Apache-2.0
// The lanes queries of interfaces v10 to v13 for plugins: up to GL_LANES paths in lockstep, their
// state as structure of arrays, each query answered over all active lanes at once.
#pragma once

#include "plugin.hpp"

#include <cmath>
#include <utility>

namespace gilab {

class LaneQueries {
  public:
    // For a host whose has_lanes() is true.
    explicit LaneQueries(const Host& host) : a_(*host.api()), ctx_(host.ctx()) {}

    // v11: the camera rays of a batch, and their values into the film.
    void camera(gl_pixel_lanes& px, gl_sampler* s, gl_lanes& l) const {
        a_.camera_lanes(ctx_, &px, s, &l);
    }
    void film_add(const gl_tile& tile, const gl_pixel_lanes& px, const float* r, const float* g,
                  const float* b, uint32_t n) const {
        a_.film_add_lanes(ctx_, &tile, &px, r, g, b, n);
    }

    void trace(gl_lanes& l, bool coherent) const { a_.trace_lanes(ctx_, &l, coherent ? 1 : 0); }
    void next_1d(gl_sampler* s, const int32_t* active, uint32_t n, float* u) const {
        a_.sampler_next_lanes(ctx_, s, active, n, u, nullptr);
    }
    void next_2d(gl_sampler* s, const int32_t* active, uint32_t n, float* u1, float* u2) const {
        a_.sampler_next_lanes(ctx_, s, active, n, u1, u2);
    }
    void sample_emitter(const gl_lanes& at, const float* u_pick, const float* u1, const float* u2,
                        gl_light_lanes& out) const {
        a_.emitter_sample_lanes(ctx_, &at, u_pick, u1, u2, &out);
    }
    void emitter_hit(const gl_lanes& at, const float* px, const float* py, const float* pz,
                     float* le_rgb, float* pdf) const {
        a_.emitter_hit_lanes(ctx_, &at, px, py, pz, le_rgb, pdf);
    }
    void bsdf_eval_pdf(const gl_lanes& at, const float* wix, const float* wiy, const float* wiz,
                       int mode, float* f_rgb, float* pdf) const {
        a_.bsdf_eval_pdf_lanes(ctx_, &at, wix, wiy, wiz, mode, f_rgb, pdf);
    }
    void bsdf_sample(const gl_lanes& at, const float* u_lobe, const float* u1, const float* u2,
                     int mode, gl_bsdf_lanes& out) const {
        a_.bsdf_sample_lanes(ctx_, &at, u_lobe, u1, u2, mode, &out);
    }
    void occluded(const gl_lanes& from, const gl_light_lanes& to, int32_t* occ) const {
        a_.occluded_lanes(ctx_, &from, &to, occ);
    }

    // v13: media (Host::has_medium_lanes).
    void medium_sample(const gl_lanes& l, gl_sampler* s, gl_medium_lanes& m) const {
        a_.medium_sample_lanes(ctx_, &l, s, &m);
    }
    void phase_sample(const gl_lanes& at, const gl_medium_lanes& m, const float* u_lobe,
                      const float* u1, const float* u2, gl_bsdf_lanes& out) const {
        a_.phase_sample_lanes(ctx_, &at, &m, u_lobe, u1, u2, &out);
    }
    void phase_eval(const gl_lanes& at, const gl_medium_lanes& m, const float* wix,
                    const float* wiy, const float* wiz, float* value) const {
        a_.phase_eval_lanes(ctx_, &at, &m, wix, wiy, wiz, value);
    }
    void transmittance(const gl_lanes& from, const gl_light_lanes& to, const int32_t* medium,
                       gl_sampler* s, float* tr_rgb) const {
        a_.transmittance_lanes(ctx_, &from, &to, medium, s, tr_rgb);
    }

  private:
    const gl_host_api& a_;
    void* ctx_;
};

// What the path-tracing lanes walks (path's, volpath's) take from their integrator's parameters.
struct PathSettings {
    int max_depth, rr_depth;
    bool hide_emitters;
};

// The samples `first` to `first + count` of every pixel of `tile`, in batches of up to GL_LANES:
// each batch's pixels and sample indices into px, then batch(n) (the integrators' lanes walks).
template <class F>
void for_each_lane_batch(const gl_tile& tile, uint32_t first, uint32_t count, gl_pixel_lanes& px,
                         F&& batch) {
    uint32_t n = 0;
    for (uint32_t y = tile.y0; y < tile.y1; ++y)
        for (uint32_t x = tile.x0; x < tile.x1; ++x)
            for (uint32_t k = first; k < first + count; ++k) {
                px.x[n] = x, px.y[n] = y, px.index[n] = k;
                if (++n == GL_LANES) {
                    batch(n);
                    n = 0;
                }
            }
    if (n > 0) batch(n);
}

// 1 where a colour is not black, without a branch (for loops the compiler vectorizes).
inline int lane_not_black(float r, float g, float b) {
    return (r != 0.f ? 1 : 0) | (g != 0.f ? 1 : 0) | (b != 0.f ? 1 : 0);
}
// Adds the contributions (cr, cg, cb) of the lanes in `on` to the radiance (rr, rg, rb)
// without a branch per lane; returns whether any of those contributions is not finite, for
// the caller to report lane by lane (Host::checked).
inline bool add_lane_contributions(const int32_t* on, uint32_t n, const float* cr, const float* cg,
                                   const float* cb, float* rr, float* rg, float* rb) {
    int bad = 0;
    for (uint32_t i = 0; i < n; ++i) {
        int finite = (std::abs(cr[i]) < kInfinity ? 1 : 0) & (std::abs(cg[i]) < kInfinity ? 1 : 0) &
                     (std::abs(cb[i]) < kInfinity ? 1 : 0);
        bad |= (on[i] != 0 ? 1 : 0) & (1 - finite);
        rr[i] += on[i] ? cr[i] : 0.f;
        rg[i] += on[i] ? cg[i] : 0.f;
        rb[i] += on[i] ? cb[i] : 0.f;
    }
    return bad != 0;
}
inline bool any_lane(const int32_t* a, uint32_t n) {
    int on = 0;
    for (uint32_t i = 0; i < n; ++i)
        on |= a[i];
    return on != 0;
}
// A query over the lanes of `mask` only: the lanes' active mask swapped for it meanwhile.
template <class F> void with_active(gl_lanes& l, int32_t* mask, uint32_t n, F&& query) {
    for (uint32_t i = 0; i < n; ++i)
        std::swap(l.active[i], mask[i]);
    query();
    for (uint32_t i = 0; i < n; ++i)
        std::swap(l.active[i], mask[i]);
}

// The lanes of `mask` as a list of indices (branch-free), for the queries asked lane by lane.
inline uint32_t lanes_of(const int32_t* mask, uint32_t n, uint32_t* index) {
    uint32_t k = 0;
    for (uint32_t i = 0; i < n; ++i) {
        index[k] = i;
        k += mask[i] != 0 ? 1u : 0u;
    }
    return k;
}

// Lane i's hit record as gl_hit, and its point (for the per-path queries a lane falls back to).
inline gl_hit lane_hit(const gl_lanes& l, uint32_t i) {
    gl_hit h;
    h.p = {l.px[i], l.py[i], l.pz[i]};
    h.p_error = {l.ex[i], l.ey[i], l.ez[i]};
    h.ng = {l.ngx[i], l.ngy[i], l.ngz[i]};
    h.ns = {l.nsx[i], l.nsy[i], l.nsz[i]};
    h.u = l.u[i], h.v = l.v[i], h.t = l.t[i];
    h.bsdf = l.bsdf[i], h.emitter = l.emitter[i];
    h.shape = l.shape[i], h.prim = l.prim[i];
    return h;
}

// Lane i's point (p, ng, p_error): what next-event queries start from; a medium point has a
// zero normal and error bound.
inline gl_point lane_point(const gl_lanes& l, uint32_t i) {
    return {
        {l.px[i], l.py[i], l.pz[i]}, {l.ngx[i], l.ngy[i], l.ngz[i]}, {l.ex[i], l.ey[i], l.ez[i]}};
}

// A hit record into lane i (what trace_lanes writes where it falls back to the per-hit code).
inline void put_lane_hit(gl_lanes& l, uint32_t i, const gl_hit& h) {
    l.px[i] = h.p.x, l.py[i] = h.p.y, l.pz[i] = h.p.z;
    l.ex[i] = h.p_error.x, l.ey[i] = h.p_error.y, l.ez[i] = h.p_error.z;
    l.ngx[i] = h.ng.x, l.ngy[i] = h.ng.y, l.ngz[i] = h.ng.z;
    l.nsx[i] = h.ns.x, l.nsy[i] = h.ns.y, l.nsz[i] = h.ns.z;
    l.u[i] = h.u, l.v[i] = h.v, l.t[i] = h.t;
    l.bsdf[i] = h.bsdf, l.emitter[i] = h.emitter;
    l.shape[i] = h.shape, l.prim[i] = h.prim;
}

} // namespace gilab
