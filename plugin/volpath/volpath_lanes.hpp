// `volpath` over lanes (interface v13): a tile's samples in batches of GL_LANES paths that step
// together, one segment a step, every query answered for the whole batch. A step's lanes are of
// three kinds: scattered in a medium, on a surface, or escaped. Each lane draws its random
// numbers in VolPath::radiance's order and adds to the film in its order, so that the image is
// radiance's to float rounding.
#pragma once

#include <gilab/lanes.hpp>
#include <gilab/media.hpp>
#include <gilab/mis.hpp>
#include <gilab/scratch.hpp>

namespace gilab {

class VolPathLanes {
    struct State;

  public:
    using Scratch = ScratchPool<State>;

    VolPathLanes(const Host& host, PathSettings p, Scratch& scratch)
        : host_(host), q_(host), p_(p), scratch_(scratch) {}

    void render_tile(const gl_tile& tile, uint32_t first, uint32_t count) {
        Scratch::Lease state = scratch_.take();
        State& s = *state;
        for_each_lane_batch(tile, first, count, s.pix, [&](uint32_t n) { batch(s, tile, n); });
    }

  private:
    struct State {
        gl_lanes l;
        gl_medium_lanes m; // m.medium: the medium each lane's ray travels in
        gl_light_lanes ls;
        gl_bsdf_lanes bs, ps; // BSDF and phase-function samples
        gl_sampler smp[GL_LANES];
        gl_pixel_lanes pix;
        float rr[GL_LANES], rg[GL_LANES], rb[GL_LANES]; // the radiance so far
        float tr[GL_LANES], tg[GL_LANES], tb[GL_LANES]; // the throughput
        float cr[GL_LANES], cg[GL_LANES], cb[GL_LANES]; // this step's contribution
        // the last scattering vertex, for MIS at light found by the sampled direction
        float prev_pdf[GL_LANES], prev_x[GL_LANES], prev_y[GL_LANES], prev_z[GL_LANES];
        int32_t prev_delta[GL_LANES];
        int32_t depth[GL_LANES]; // scattering events so far
        int32_t scat[GL_LANES], surf[GL_LANES], nee[GL_LANES], query[GL_LANES], mask[GL_LANES];
        int32_t expected[GL_LANES]; // the ray ends on an emitter in a medium (expected_light)
        int32_t light_medium[GL_LANES];
        uint32_t lobes[GL_LANES];
        float u0[GL_LANES], u1[GL_LANES], u2[GL_LANES], pdf[GL_LANES], phase[GL_LANES];
        float f[3 * GL_LANES], trn[3 * GL_LANES];
    };

    bool deeper_allowed(int depth) const { return p_.max_depth < 0 || depth < p_.max_depth; }

    void batch(State& s, const gl_tile& tile, uint32_t n) {
        gl_lanes& l = s.l;
        l.n = n;
        q_.camera(s.pix, s.smp, l);
        int32_t sensor = host_.sensor_medium();
        for (uint32_t i = 0; i < n; ++i) {
            s.rr[i] = s.rg[i] = s.rb[i] = 0.f;
            s.tr[i] = s.tg[i] = s.tb[i] = 1.f;
            s.prev_pdf[i] = 0.f, s.prev_delta[i] = 1;
            s.prev_x[i] = s.prev_y[i] = s.prev_z[i] = 0.f;
            s.depth[i] = 0;
            s.m.medium[i] = sensor;
        }
        uint32_t live = n; // lanes below it may be active; the others have ended
        for (bool first = true;; first = false) {
            l.n = live;
            roulette(s, live);
            if (!any_lane(l.active, live)) break;
            q_.trace(l, first);
            expected_light(s, live);
            track(s, live);
            escaped(s, live);
            emitter_hits(s, live);
            next_event(s, live);
            scatter(s, live);
            live = compact(s, live);
            if (live == 0) break;
        }
        l.n = n;
        for (uint32_t i = 0; i < n; ++i)
            s.rr[i] *= s.pix.wr[i], s.rg[i] *= s.pix.wg[i], s.rb[i] *= s.pix.wb[i];
        q_.film_add(tile, s.pix, s.rr, s.rg, s.rb, n);
    }

    // Long paths leave few lanes active (media scatter many times): once half of them have
    // ended, the active ones move to the front, so that every step costs what its active lanes
    // do. The film sums a pixel's samples in another order then: the same to float rounding.
    static uint32_t compact(State& s, uint32_t live) {
        gl_lanes& l = s.l;
        uint32_t active = 0;
        for (uint32_t i = 0; i < live; ++i)
            active += l.active[i] != 0 ? 1u : 0u;
        if (active == 0 || 2 * active > live || live < 32) return active == 0 ? 0 : live;
        uint32_t j = live;
        for (uint32_t i = 0; i < active; ++i) {
            if (l.active[i]) continue;
            do
                --j;
            while (!l.active[j]);
            swap_lanes(s, i, j);
        }
        return active;
    }
    static void swap_lanes(State& s, uint32_t i, uint32_t j) {
        auto sw = [&](auto* a) { std::swap(a[i], a[j]); };
        gl_lanes& l = s.l;
        sw(l.active), sw(l.ox), sw(l.oy), sw(l.oz), sw(l.dx), sw(l.dy), sw(l.dz);
        sw(l.tmin), sw(l.tmax), sw(s.m.medium), sw(s.smp);
        gl_pixel_lanes& p = s.pix;
        sw(p.x), sw(p.y), sw(p.index), sw(p.film_x), sw(p.film_y), sw(p.wr), sw(p.wg), sw(p.wb);
        sw(s.rr), sw(s.rg), sw(s.rb), sw(s.tr), sw(s.tg), sw(s.tb);
        sw(s.prev_pdf), sw(s.prev_x), sw(s.prev_y), sw(s.prev_z), sw(s.prev_delta), sw(s.depth);
    }

    // Russian roulette past rr_depth, then the lanes that may not go deeper end.
    void roulette(State& s, uint32_t n) const {
        gl_lanes& l = s.l;
        for (uint32_t i = 0; i < n; ++i)
            s.mask[i] = l.active[i] && s.depth[i] > p_.rr_depth;
        if (any_lane(s.mask, n)) {
            q_.next_1d(s.smp, s.mask, n, s.u0);
            for (uint32_t i = 0; i < n; ++i) {
                if (!s.mask[i]) continue;
                float qq = std::min(std::max(s.tr[i], std::max(s.tg[i], s.tb[i])), 0.95f);
                if (!(s.u0[i] < qq)) {
                    l.active[i] = 0;
                    continue;
                }
                s.tr[i] /= qq, s.tg[i] /= qq, s.tb[i] /= qq;
            }
        }
        for (uint32_t i = 0; i < n; ++i)
            l.active[i] = l.active[i] && deeper_allowed(s.depth[i]) &&
                          lane_not_black(s.tr[i], s.tg[i], s.tb[i]);
    }

    // Lanes whose ray ends on an emitter inside a medium: its light times the segment's
    // transmittance, which the tracking would draw as pass or not (radiance()'s order: before
    // the tracking; emitter_hits then leaves these lanes out).
    void expected_light(State& s, uint32_t n) const {
        gl_lanes& l = s.l;
        for (uint32_t i = 0; i < n; ++i) {
            s.expected[i] = l.active[i] && s.m.medium[i] >= 0 && l.found[i] && l.emitter[i] >= 0;
            s.mask[i] = s.expected[i] && visible(s, i);
        }
        emitter_light(s, n, true);
    }

    // Delta tracking up to each lane's hit; the lanes that scattered become medium points.
    void track(State& s, uint32_t n) const {
        gl_lanes& l = s.l;
        gl_medium_lanes& m = s.m;
        for (uint32_t i = 0; i < n; ++i)
            s.mask[i] = l.active[i] && m.medium[i] >= 0;
        if (any_lane(s.mask, n)) with_active(l, s.mask, n, [&] { q_.medium_sample(l, s.smp, m); });
        for (uint32_t i = 0; i < n; ++i) {
            s.scat[i] = s.surf[i] = 0;
            if (!l.active[i]) continue;
            if (m.medium[i] >= 0) {
                s.tr[i] *= m.wr[i], s.tg[i] *= m.wg[i], s.tb[i] *= m.wb[i];
                s.scat[i] = m.scattered[i] != 0;
            }
            s.surf[i] = !s.scat[i] && l.found[i];
            if (!s.scat[i]) continue;
            if (!deeper_allowed(++s.depth[i])) {
                l.active[i] = s.scat[i] = 0;
                continue;
            }
            // a medium point: no normal, no error bound, no BSDF
            l.px[i] = m.px[i], l.py[i] = m.py[i], l.pz[i] = m.pz[i];
            l.ngx[i] = l.ngy[i] = l.ngz[i] = l.nsx[i] = l.nsy[i] = l.nsz[i] = 0.f;
            l.ex[i] = l.ey[i] = l.ez[i] = 0.f;
            l.bsdf[i] = l.emitter[i] = -1;
        }
    }

    bool visible(const State& s, uint32_t i) const {
        return !(s.depth[i] == 0 && p_.hide_emitters);
    }

    // Lanes whose ray left the scene: the environment, MIS-weighted, and the lane ends.
    void escaped(State& s, uint32_t n) const {
        gl_lanes& l = s.l;
        for (uint32_t i = 0; i < n; ++i) {
            if (!l.active[i] || s.scat[i] || s.surf[i]) continue;
            l.active[i] = 0;
            int32_t env = -1;
            Vec3 dir(l.dx[i], l.dy[i], l.dz[i]);
            Color le = host_.environment(dir, &env);
            if (env < 0 || !visible(s, i)) continue;
            Vec3 prev(s.prev_x[i], s.prev_y[i], s.prev_z[i]);
            gl_point from{to_gl(prev), {0, 0, 0}, {0, 0, 0}};
            gl_point far{to_gl(prev + dir), {0, 0, 0}, {0, 0, 0}};
            float w = s.prev_delta[i]
                          ? 1.f
                          : power_heuristic(s.prev_pdf[i], host_.emitter_pdf(env, from, far));
            Color c = host_.checked(Color(s.tr[i], s.tg[i], s.tb[i]) * le * w, film(s, i),
                                    s.depth[i] + 1, "environment");
            s.rr[i] += c.x, s.rg[i] += c.y, s.rb[i] += c.z;
        }
    }

    // Surface lanes on an emitter: its radiance, MIS-weighted against next-event estimation.
    void emitter_hits(State& s, uint32_t n) const {
        for (uint32_t i = 0; i < n; ++i)
            s.mask[i] = s.surf[i] && s.l.emitter[i] >= 0 && visible(s, i) && !s.expected[i];
        emitter_light(s, n, false);
    }

    // The light of the emitters the lanes in s.mask hit, MIS-weighted against next-event
    // estimation; `through_medium`: times the transmittance up to them (expected_light).
    void emitter_light(State& s, uint32_t n, bool through_medium) const {
        if (!any_lane(s.mask, n)) return;
        gl_lanes& l = s.l;
        with_active(l, s.mask, n,
                    [&] { q_.emitter_hit(l, s.prev_x, s.prev_y, s.prev_z, s.f, s.pdf); });
        for (uint32_t i = 0; i < n; ++i) {
            if (!s.mask[i]) continue;
            Color le(s.f[3 * i], s.f[3 * i + 1], s.f[3 * i + 2]);
            if (is_black(le)) continue;
            if (through_medium) {
                Ray r{{l.ox[i], l.oy[i], l.oz[i]}, {l.dx[i], l.dy[i], l.dz[i]}, l.tmin[i], l.t[i]};
                le *= host_.medium_transmittance(s.m.medium[i], r, s.smp[i]);
            }
            float w = s.prev_delta[i] ? 1.f : power_heuristic(s.prev_pdf[i], s.pdf[i]);
            add(s, i, Color(s.tr[i], s.tg[i], s.tb[i]) * le * w, s.depth[i] + 1,
                through_medium ? "emitter hit through a medium" : "emitter hit");
        }
    }

    // Next-event estimation at medium points (the phase function) and surfaces (the BSDF),
    // with the transmittance toward the light, MIS-weighted against the sampled direction.
    void next_event(State& s, uint32_t n) const {
        gl_lanes& l = s.l;
        for (uint32_t i = 0; i < n; ++i) {
            s.nee[i] = 0;
            s.lobes[i] = 0u;
            if (s.scat[i]) {
                s.nee[i] = (host_.medium_flags(s.m.medium[i]) & GL_MEDIUM_SAMPLE_EMITTERS) != 0;
            } else if (s.surf[i]) {
                s.lobes[i] = host_.bsdf_flags(lane_hit(l, i));
                s.nee[i] = (s.lobes[i] & GL_BSDF_SMOOTH) && deeper_allowed(s.depth[i] + 1);
            }
        }
        if (!any_lane(s.nee, n)) return;
        q_.next_1d(s.smp, s.nee, n, s.u0);
        q_.next_2d(s.smp, s.nee, n, s.u1, s.u2);
        if (host_.emitter_count() == 0) return;
        with_active(l, s.nee, n, [&] { q_.sample_emitter(l, s.u0, s.u1, s.u2, s.ls); });
        for (uint32_t i = 0; i < n; ++i) {
            int on = s.nee[i] && s.ls.ok[i] && s.ls.pdf[i] > 0.f;
            s.query[i] = on && s.scat[i];
            s.mask[i] = on && s.surf[i];
        }
        // (a query may write any lane: the phase function's values go to their own array)
        with_active(l, s.query, n,
                    [&] { q_.phase_eval(l, s.m, s.ls.wix, s.ls.wiy, s.ls.wiz, s.phase); });
        with_active(l, s.mask, n, [&] {
            q_.bsdf_eval_pdf(l, s.ls.wix, s.ls.wiy, s.ls.wiz, GL_MODE_RADIANCE, s.f, s.pdf);
        });
        for (uint32_t i = 0; i < n; ++i)
            if (s.query[i]) s.f[3 * i] = s.f[3 * i + 1] = s.f[3 * i + 2] = s.pdf[i] = s.phase[i];
        for (uint32_t i = 0; i < n; ++i) {
            s.query[i] = (s.query[i] || s.mask[i]) &&
                         lane_not_black(s.f[3 * i], s.f[3 * i + 1], s.f[3 * i + 2]);
            if (!s.query[i]) continue;
            s.light_medium[i] = s.m.medium[i];
            if (s.surf[i] && boundary(l, i))
                s.light_medium[i] = host_.medium_after(
                    lane_hit(l, i), Vec3(s.ls.wix[i], s.ls.wiy[i], s.ls.wiz[i]), s.m.medium[i]);
        }
        with_active(l, s.query, n,
                    [&] { q_.transmittance(l, s.ls, s.light_medium, s.smp, s.trn); });
        for (uint32_t i = 0; i < n; ++i) {
            if (!s.query[i]) continue;
            Color tr(s.trn[3 * i], s.trn[3 * i + 1], s.trn[3 * i + 2]);
            if (is_black(tr)) continue;
            bool delta =
                (s.ls.flags[i] & (GL_EMITTER_DELTA_POSITION | GL_EMITTER_DELTA_DIRECTION)) != 0;
            float w = delta ? 1.f : power_heuristic(s.ls.pdf[i], s.pdf[i]);
            Color fv(s.f[3 * i], s.f[3 * i + 1], s.f[3 * i + 2]);
            Color c = Color(s.tr[i], s.tg[i], s.tb[i]) *
                      (fv * tr * Color(s.ls.wr[i], s.ls.wg[i], s.ls.wb[i]) * w);
            add(s, i, c, s.depth[i] + (s.scat[i] ? 1 : 2),
                s.scat[i] ? "medium next-event estimation" : "next-event estimation");
        }
    }

    // The next direction: the phase function at medium points, the BSDF at surfaces; the next
    // rays, and the media they travel in.
    void scatter(State& s, uint32_t n) const {
        gl_lanes& l = s.l;
        for (uint32_t i = 0; i < n; ++i)
            s.mask[i] = s.scat[i] || s.surf[i];
        if (!any_lane(s.mask, n)) return;
        q_.next_1d(s.smp, s.mask, n, s.u0);
        q_.next_2d(s.smp, s.mask, n, s.u1, s.u2);
        with_active(l, s.scat, n, [&] { q_.phase_sample(l, s.m, s.u0, s.u1, s.u2, s.ps); });
        with_active(l, s.surf, n,
                    [&] { q_.bsdf_sample(l, s.u0, s.u1, s.u2, GL_MODE_RADIANCE, s.bs); });
        for (uint32_t i = 0; i < n; ++i) {
            if (!s.mask[i]) continue;
            const gl_bsdf_lanes& b = s.scat[i] ? s.ps : s.bs;
            if (!b.ok[i]) {
                l.active[i] = 0;
                continue;
            }
            Vec3 wi(b.wix[i], b.wiy[i], b.wiz[i]), o(l.px[i], l.py[i], l.pz[i]);
            if (s.scat[i]) {
                s.prev_x[i] = o.x, s.prev_y[i] = o.y, s.prev_z[i] = o.z;
                s.prev_pdf[i] = b.pdf[i], s.prev_delta[i] = !s.nee[i];
            } else {
                s.tr[i] *= b.wr[i], s.tg[i] *= b.wg[i], s.tb[i] *= b.wb[i];
                if (!(b.flags[i] & GL_BSDF_NULL)) { // a scattering event; a null boundary is none
                    ++s.depth[i];
                    s.prev_x[i] = o.x, s.prev_y[i] = o.y, s.prev_z[i] = o.z;
                    s.prev_pdf[i] = b.pdf[i], s.prev_delta[i] = (b.flags[i] & GL_BSDF_DELTA) != 0;
                }
                if (boundary(l, i))
                    s.m.medium[i] = host_.medium_after(lane_hit(l, i), wi, s.m.medium[i]);
                o = offset_ray_origin(o, Vec3(l.ex[i], l.ey[i], l.ez[i]),
                                      Vec3(l.ngx[i], l.ngy[i], l.ngz[i]), wi); // as Host::spawn
            }
            l.ox[i] = o.x, l.oy[i] = o.y, l.oz[i] = o.z;
            l.dx[i] = wi.x, l.dy[i] = wi.y, l.dz[i] = wi.z;
            l.tmin[i] = 0.f, l.tmax[i] = kInfinity;
        }
    }

    // Whether lane i's surface is a medium boundary (the medium after it may differ).
    bool boundary(const gl_lanes& l, uint32_t i) const {
        return boundaries_.at(l.shape[i], [&] { return lane_hit(l, i); });
    }

    Vec2 film(const State& s, uint32_t i) const { return {s.pix.film_x[i], s.pix.film_y[i]}; }
    void add(State& s, uint32_t i, Color c, int depth, const char* term) const {
        c = host_.checked(c, film(s, i), depth, term);
        s.rr[i] += c.x, s.rg[i] += c.y, s.rb[i] += c.z;
    }

    const Host& host_;
    LaneQueries q_;
    PathSettings p_;
    Scratch& scratch_;
    mutable MediumBoundaries boundaries_{host_}; // learned over the tile
};

} // namespace gilab
