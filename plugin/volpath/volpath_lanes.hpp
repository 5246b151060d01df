// `volpath` over lanes (interface v13): a tile's samples in batches of GL_LANES paths that step
// together, one segment a step, every query answered for the whole batch. A step's lanes are of
// three kinds: scattered in a medium, on a surface, or escaped. Each lane draws its random
// numbers in VolPath::radiance's order and adds to the film in its order, so that the image is
// radiance's to float rounding.
// As in path_lanes.hpp, the steps between queries are loops over arrays with selects instead of
// branches, which the compiler vectorizes; the host is asked per lane only where a lane needs
// what no lanes query gives (the environment, a boundary's medium, an emitter's transmittance),
// and what depends on a handle alone (a medium's flags, a BSDF's lobes) is asked once a tile.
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
        : host_(host), q_(host), p_(p), scratch_(scratch) {
        uint32_t media = host_.has_media() ? host_.api()->medium_count : 0u;
        for (uint32_t k = 0; k < media; ++k)
            medium_nee_.push_back(
                (host_.medium_flags(int32_t(k)) & GL_MEDIUM_SAMPLE_EMITTERS) != 0 ? 1 : 0);
    }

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
        float eta[GL_LANES]; // the relative IORs crossed: the roulette sees throughput * eta^2
        float cr[GL_LANES], cg[GL_LANES], cb[GL_LANES]; // this step's contribution
        // the last scattering vertex, for MIS at light found by the sampled direction
        float prev_pdf[GL_LANES], prev_x[GL_LANES], prev_y[GL_LANES], prev_z[GL_LANES];
        int32_t prev_delta[GL_LANES];
        int32_t depth[GL_LANES]; // scattering events so far
        int32_t scat[GL_LANES], surf[GL_LANES], nee[GL_LANES], query[GL_LANES], mask[GL_LANES];
        int32_t expected[GL_LANES]; // the ray ends on an emitter in a medium (expected_light)
        int32_t light_medium[GL_LANES], smooth[GL_LANES];
        uint32_t index[GL_LANES]; // the lanes of a mask, for the per-lane host queries
        float u0[GL_LANES], u1[GL_LANES], u2[GL_LANES], pdf[GL_LANES], phase[GL_LANES];
        float f[3 * GL_LANES], trn[3 * GL_LANES];
    };

    // What the kernels need of the settings: max_depth < 0 is unbounded.
    static int deeper_allowed(int max_depth, int depth) {
        return (max_depth < 0 ? 1 : 0) | (depth < max_depth ? 1 : 0);
    }

    void batch(State& s, const gl_tile& tile, uint32_t n) {
        gl_lanes& l = s.l;
        l.n = n;
        q_.camera(s.pix, s.smp, l);
        start(s, n, host_.sensor_medium());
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

    static void start(State& s, uint32_t n, int32_t sensor_medium) {
        for (uint32_t i = 0; i < n; ++i) {
            s.rr[i] = s.rg[i] = s.rb[i] = 0.f;
            s.tr[i] = s.tg[i] = s.tb[i] = 1.f;
            s.eta[i] = 1.f;
            s.prev_pdf[i] = 0.f, s.prev_delta[i] = 1;
            s.prev_x[i] = s.prev_y[i] = s.prev_z[i] = 0.f;
            s.depth[i] = 0;
            s.m.medium[i] = sensor_medium;
        }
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
        sw(s.rr), sw(s.rg), sw(s.rb), sw(s.tr), sw(s.tg), sw(s.tb), sw(s.eta);
        sw(s.prev_pdf), sw(s.prev_x), sw(s.prev_y), sw(s.prev_z), sw(s.prev_delta), sw(s.depth);
    }

    // Russian roulette past rr_depth, then the lanes that may not go deeper end.
    void roulette(State& s, uint32_t n) const {
        for (uint32_t i = 0; i < n; ++i)
            s.mask[i] = (s.l.active[i] != 0 ? 1 : 0) & (s.depth[i] > p_.rr_depth ? 1 : 0);
        if (any_lane(s.mask, n)) q_.next_1d(s.smp, s.mask, n, s.u0);
        roulette_kernel(s, n, p_.max_depth);
    }
    __attribute__((target_clones("avx512f", "avx2", "default"))) static void
    roulette_kernel(State& __restrict s, uint32_t n, int max_depth) {
        gl_lanes& l = s.l;
        for (uint32_t i = 0; i < n; ++i) {
            float qq = std::min(std::max(s.tr[i], std::max(s.tg[i], s.tb[i])) * s.eta[i] * s.eta[i],
                                0.95f);
            int rolled = s.mask[i] != 0 ? 1 : 0;
            int on = (l.active[i] != 0 ? 1 : 0) & ((1 - rolled) | (s.u0[i] < qq ? 1 : 0));
            float inv = rolled & on ? 1.f / qq : 1.f;
            s.tr[i] *= inv, s.tg[i] *= inv, s.tb[i] *= inv;
            l.active[i] = on & deeper_allowed(max_depth, s.depth[i]) &
                          lane_not_black(s.tr[i], s.tg[i], s.tb[i]);
        }
    }

    int visible(int depth) const { return (depth != 0 ? 1 : 0) | (p_.hide_emitters ? 0 : 1); }

    // Lanes whose ray ends on an emitter inside a medium: its light times the segment's
    // transmittance, which the tracking would draw as pass or not (radiance()'s order: before
    // the tracking; emitter_hits then leaves these lanes out).
    void expected_light(State& s, uint32_t n) const {
        const gl_lanes& l = s.l;
        for (uint32_t i = 0; i < n; ++i) {
            s.expected[i] = (l.active[i] != 0 ? 1 : 0) & (s.m.medium[i] >= 0 ? 1 : 0) &
                            (l.found[i] != 0 ? 1 : 0) & (l.emitter[i] >= 0 ? 1 : 0);
            s.mask[i] = s.expected[i] & visible(s.depth[i]);
        }
        emitter_light(s, n, true);
    }

    // Delta tracking up to each lane's hit; the lanes that scattered become medium points.
    void track(State& s, uint32_t n) const {
        for (uint32_t i = 0; i < n; ++i)
            s.mask[i] = (s.l.active[i] != 0 ? 1 : 0) & (s.m.medium[i] >= 0 ? 1 : 0);
        if (any_lane(s.mask, n))
            with_active(s.l, s.mask, n, [&] { q_.medium_sample(s.l, s.smp, s.m); });
        track_kernel(s, n, p_.max_depth);
    }
    __attribute__((target_clones("avx512f", "avx2", "default"))) static void
    track_kernel(State& __restrict s, uint32_t n, int max_depth) {
        gl_lanes& l = s.l;
        const gl_medium_lanes& m = s.m;
        for (uint32_t i = 0; i < n; ++i) {
            int on = l.active[i] != 0 ? 1 : 0, in = on & (m.medium[i] >= 0 ? 1 : 0);
            s.tr[i] *= in ? m.wr[i] : 1.f;
            s.tg[i] *= in ? m.wg[i] : 1.f;
            s.tb[i] *= in ? m.wb[i] : 1.f;
            int scat = in & (m.scattered[i] != 0 ? 1 : 0);
            s.surf[i] = on & (1 - scat) & (l.found[i] != 0 ? 1 : 0);
            s.depth[i] += scat;
            int cut = scat & (1 - deeper_allowed(max_depth, s.depth[i]));
            l.active[i] = on & (1 - cut);
            scat = scat & (1 - cut);
            s.scat[i] = scat;
            // a medium point: no normal, no error bound, no BSDF
            l.px[i] = scat ? m.px[i] : l.px[i];
            l.py[i] = scat ? m.py[i] : l.py[i];
            l.pz[i] = scat ? m.pz[i] : l.pz[i];
            auto zero = [scat](float& v) { v = scat ? 0.f : v; }; // (a miss's may be NaN)
            zero(l.ngx[i]), zero(l.ngy[i]), zero(l.ngz[i]);
            zero(l.nsx[i]), zero(l.nsy[i]), zero(l.nsz[i]);
            zero(l.ex[i]), zero(l.ey[i]), zero(l.ez[i]);
            l.bsdf[i] = scat ? -1 : l.bsdf[i];
            l.emitter[i] = scat ? -1 : l.emitter[i];
        }
    }

    // Lanes whose ray left the scene: the environment, MIS-weighted, and the lane ends.
    void escaped(State& s, uint32_t n) const {
        gl_lanes& l = s.l;
        for (uint32_t i = 0; i < n; ++i) {
            int out = (l.active[i] != 0 ? 1 : 0) & (1 - s.scat[i]) & (1 - s.surf[i]);
            s.mask[i] = out;
            l.active[i] = l.active[i] & (1 - out);
        }
        uint32_t k = lanes_of(s.mask, n, s.index);
        for (uint32_t j = 0; j < k; ++j) {
            uint32_t i = s.index[j];
            int32_t env = -1;
            Vec3 dir(l.dx[i], l.dy[i], l.dz[i]);
            Color le = host_.environment(dir, &env);
            if (env < 0 || !visible(s.depth[i])) continue;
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
            s.mask[i] = s.surf[i] & (s.l.emitter[i] >= 0 ? 1 : 0) & visible(s.depth[i]) &
                        (1 - s.expected[i]);
        emitter_light(s, n, false);
    }

    // The light of the emitters the lanes in s.mask hit, MIS-weighted against next-event
    // estimation; `through_medium`: times the transmittance up to them (expected_light).
    void emitter_light(State& s, uint32_t n, bool through_medium) const {
        if (!any_lane(s.mask, n)) return;
        gl_lanes& l = s.l;
        with_active(l, s.mask, n,
                    [&] { q_.emitter_hit(l, s.prev_x, s.prev_y, s.prev_z, s.f, s.pdf); });
        for (uint32_t i = 0; i < n; ++i)
            s.mask[i] &= lane_not_black(s.f[3 * i], s.f[3 * i + 1], s.f[3 * i + 2]);
        if (through_medium) { // per lane: the host's transmittance draws in the lane's order
            uint32_t k = lanes_of(s.mask, n, s.index);
            for (uint32_t j = 0; j < k; ++j) {
                uint32_t i = s.index[j];
                Ray r{{l.ox[i], l.oy[i], l.oz[i]}, {l.dx[i], l.dy[i], l.dz[i]}, l.tmin[i], l.t[i]};
                Color tr = host_.medium_transmittance(s.m.medium[i], r, s.smp[i]);
                s.f[3 * i] *= tr.x, s.f[3 * i + 1] *= tr.y, s.f[3 * i + 2] *= tr.z;
            }
        }
        emitter_kernel(s, n);
        add(s, n, s.mask, [&](uint32_t i, Color c) {
            host_.checked(c, film(s, i), s.depth[i] + 1,
                          through_medium ? "emitter hit through a medium" : "emitter hit");
        });
    }
    __attribute__((target_clones("avx512f", "avx2", "default"))) static void
    emitter_kernel(State& __restrict s, uint32_t n) {
        for (uint32_t i = 0; i < n; ++i) {
            float w = s.prev_delta[i] ? 1.f : power_heuristic_lanes(s.prev_pdf[i], s.pdf[i]);
            s.cr[i] = s.tr[i] * s.f[3 * i] * w;
            s.cg[i] = s.tg[i] * s.f[3 * i + 1] * w;
            s.cb[i] = s.tb[i] * s.f[3 * i + 2] * w;
        }
    }

    // Next-event estimation at medium points (the phase function) and surfaces (the BSDF),
    // with the transmittance toward the light, MIS-weighted against the sampled direction.
    void next_event(State& s, uint32_t n) const {
        gl_lanes& l = s.l;
        learn_lobes(s, n);
        for (uint32_t i = 0; i < n; ++i) {
            size_t medium = size_t(uint32_t(s.m.medium[i])); // vacuum: past the table
            int in_nee = medium < medium_nee_.size() ? medium_nee_[medium] : 0;
            s.nee[i] = (s.scat[i] & in_nee) |
                       (s.surf[i] & s.smooth[i] & deeper_allowed(p_.max_depth, s.depth[i] + 1));
        }
        if (!any_lane(s.nee, n)) return;
        q_.next_1d(s.smp, s.nee, n, s.u0);
        q_.next_2d(s.smp, s.nee, n, s.u1, s.u2);
        if (host_.emitter_count() == 0) return;
        with_active(l, s.nee, n, [&] { q_.sample_emitter(l, s.u0, s.u1, s.u2, s.ls); });
        for (uint32_t i = 0; i < n; ++i) {
            int on = s.nee[i] & (s.ls.ok[i] != 0 ? 1 : 0) & (s.ls.pdf[i] > 0.f ? 1 : 0);
            s.query[i] = on & s.scat[i];
            s.mask[i] = on & s.surf[i];
        }
        // (a query may write any lane: the phase function's values go to their own array)
        if (any_lane(s.query, n))
            with_active(l, s.query, n,
                        [&] { q_.phase_eval(l, s.m, s.ls.wix, s.ls.wiy, s.ls.wiz, s.phase); });
        if (any_lane(s.mask, n))
            with_active(l, s.mask, n, [&] {
                q_.bsdf_eval_pdf(l, s.ls.wix, s.ls.wiy, s.ls.wiz, GL_MODE_RADIANCE, s.f, s.pdf);
            });
        for (uint32_t i = 0; i < n; ++i) {
            int in = s.query[i];
            float ph = s.phase[i];
            s.f[3 * i] = in ? ph : s.f[3 * i];
            s.f[3 * i + 1] = in ? ph : s.f[3 * i + 1];
            s.f[3 * i + 2] = in ? ph : s.f[3 * i + 2];
            s.pdf[i] = in ? ph : s.pdf[i];
            s.query[i] =
                (in | s.mask[i]) & lane_not_black(s.f[3 * i], s.f[3 * i + 1], s.f[3 * i + 2]);
            s.light_medium[i] = s.m.medium[i];
            s.mask[i] = s.query[i] & s.surf[i];
        }
        // the medium toward the light, where the surface is a medium boundary
        uint32_t k = lanes_of(s.mask, n, s.index);
        for (uint32_t j = 0; j < k; ++j) {
            uint32_t i = s.index[j];
            if (boundary(l, i))
                s.light_medium[i] = host_.medium_after(
                    lane_hit(l, i), Vec3(s.ls.wix[i], s.ls.wiy[i], s.ls.wiz[i]), s.m.medium[i]);
        }
        if (!any_lane(s.query, n)) return;
        with_active(l, s.query, n,
                    [&] { q_.transmittance(l, s.ls, s.light_medium, s.smp, s.trn); });
        light_kernel(s, n);
        add(s, n, s.query, [&](uint32_t i, Color c) {
            host_.checked(c, film(s, i), s.depth[i] + (s.scat[i] ? 1 : 2),
                          s.scat[i] ? "medium next-event estimation" : "next-event estimation");
        });
    }
    // Light samples seen through the media (query): f * transmittance * weight, MIS-weighted
    // against the sampled direction.
    __attribute__((target_clones("avx512f", "avx2", "default"))) static void
    light_kernel(State& __restrict s, uint32_t n) {
        for (uint32_t i = 0; i < n; ++i) {
            float trr = s.trn[3 * i], trg = s.trn[3 * i + 1], trb = s.trn[3 * i + 2];
            s.query[i] &= lane_not_black(trr, trg, trb);
            bool delta =
                (s.ls.flags[i] & (GL_EMITTER_DELTA_POSITION | GL_EMITTER_DELTA_DIRECTION)) != 0;
            float w = delta ? 1.f : power_heuristic_lanes(s.ls.pdf[i], s.pdf[i]);
            s.cr[i] = s.tr[i] * (s.f[3 * i] * trr * s.ls.wr[i] * w);
            s.cg[i] = s.tg[i] * (s.f[3 * i + 1] * trg * s.ls.wg[i] * w);
            s.cb[i] = s.tb[i] * (s.f[3 * i + 2] * trb * s.ls.wb[i] * w);
        }
    }

    // Whether each surface lane's BSDF has a smooth lobe (s.smooth): the lobes are a BSDF's
    // (gl_hit.bsdf's), learned from the host the first time a tile meets each.
    void learn_lobes(State& s, uint32_t n) const {
        const gl_lanes& l = s.l;
        const int32_t* known = smooth_.data();
        size_t size = smooth_.size();
        for (uint32_t i = 0; i < n; ++i) {
            size_t b = size_t(uint32_t(l.bsdf[i] + 1)); // (a medium point's -1 reads entry 0)
            int32_t smooth = b < size ? known[b] : -1;
            if (s.surf[i] && smooth < 0) { // a BSDF the tile has not met yet
                if (b >= size) smooth_.resize(b + 1, -1);
                smooth_[b] = (host_.bsdf_flags(lane_hit(l, i)) & GL_BSDF_SMOOTH) != 0 ? 1 : 0;
                known = smooth_.data(), size = smooth_.size(), smooth = smooth_[b];
            }
            s.smooth[i] = s.surf[i] & std::max(smooth, 0);
        }
    }

    // The next direction: the phase function at medium points, the BSDF at surfaces; the next
    // rays, and the media they travel in.
    void scatter(State& s, uint32_t n) const {
        gl_lanes& l = s.l;
        for (uint32_t i = 0; i < n; ++i)
            s.mask[i] = s.scat[i] | s.surf[i];
        if (!any_lane(s.mask, n)) return;
        q_.next_1d(s.smp, s.mask, n, s.u0);
        q_.next_2d(s.smp, s.mask, n, s.u1, s.u2);
        if (any_lane(s.scat, n))
            with_active(l, s.scat, n, [&] { q_.phase_sample(l, s.m, s.u0, s.u1, s.u2, s.ps); });
        if (any_lane(s.surf, n))
            with_active(l, s.surf, n,
                        [&] { q_.bsdf_sample(l, s.u0, s.u1, s.u2, GL_MODE_RADIANCE, s.bs); });
        // the medium after a surface, where it is a medium boundary, and the relative IOR
        // where the sample crossed it (before the rays move on)
        uint32_t k = lanes_of(s.surf, n, s.index);
        for (uint32_t j = 0; j < k; ++j) {
            uint32_t i = s.index[j];
            if (!s.bs.ok[i]) continue;
            Vec3 wi(s.bs.wix[i], s.bs.wiy[i], s.bs.wiz[i]), d(l.dx[i], l.dy[i], l.dz[i]),
                ng(l.ngx[i], l.ngy[i], l.ngz[i]);
            if (boundary(l, i))
                s.m.medium[i] = host_.medium_after(lane_hit(l, i), wi, s.m.medium[i]);
            if (glm::dot(d, ng) * glm::dot(wi, ng) > 0.f)
                s.eta[i] *= host_.bsdf_eta(lane_hit(l, i), -d, wi);
        }
        scatter_kernel(s, n);
    }
    __attribute__((target_clones("avx512f", "avx2", "default"))) static void
    scatter_kernel(State& __restrict s, uint32_t n) {
        gl_lanes& l = s.l;
        const gl_bsdf_lanes &ps = s.ps, &bs = s.bs;
        for (uint32_t i = 0; i < n; ++i) {
            int scat = s.scat[i], surf = s.surf[i];
            int ok = (scat & (ps.ok[i] != 0 ? 1 : 0)) | (surf & (bs.ok[i] != 0 ? 1 : 0));
            l.active[i] = (l.active[i] != 0 ? 1 : 0) & ((1 - (scat | surf)) | ok);
            float wix = scat ? ps.wix[i] : bs.wix[i], wiy = scat ? ps.wiy[i] : bs.wiy[i],
                  wiz = scat ? ps.wiz[i] : bs.wiz[i];
            // a surface scales the throughput; a null boundary is no scattering event
            int event = scat | (surf & ((bs.flags[i] & GL_BSDF_NULL) == 0 ? 1 : 0));
            s.tr[i] *= surf ? bs.wr[i] : 1.f;
            s.tg[i] *= surf ? bs.wg[i] : 1.f;
            s.tb[i] *= surf ? bs.wb[i] : 1.f;
            s.depth[i] += surf & event & ok;
            int last = event & ok;
            s.prev_x[i] = last ? l.px[i] : s.prev_x[i];
            s.prev_y[i] = last ? l.py[i] : s.prev_y[i];
            s.prev_z[i] = last ? l.pz[i] : s.prev_z[i];
            s.prev_pdf[i] = last ? (scat ? ps.pdf[i] : bs.pdf[i]) : s.prev_pdf[i];
            int delta = scat ? 1 - s.nee[i] : ((bs.flags[i] & GL_BSDF_DELTA) != 0 ? 1 : 0);
            s.prev_delta[i] = last ? delta : s.prev_delta[i];
            // spawned past the hit's error bound on wi's side, as Host::spawn does (a medium
            // point, with no normal and no bound, stays where it is)
            Vec3 o =
                offset_ray_origin(Vec3(l.px[i], l.py[i], l.pz[i]), Vec3(l.ex[i], l.ey[i], l.ez[i]),
                                  Vec3(l.ngx[i], l.ngy[i], l.ngz[i]), Vec3(wix, wiy, wiz));
            int move = ok;
            l.ox[i] = move ? o.x : l.ox[i], l.oy[i] = move ? o.y : l.oy[i];
            l.oz[i] = move ? o.z : l.oz[i];
            l.dx[i] = move ? wix : l.dx[i], l.dy[i] = move ? wiy : l.dy[i];
            l.dz[i] = move ? wiz : l.dz[i];
            l.tmin[i] = move ? 0.f : l.tmin[i];
            l.tmax[i] = move ? kInfinity : l.tmax[i];
        }
    }

    // Whether lane i's surface is a medium boundary (the medium after it may differ).
    bool boundary(const gl_lanes& l, uint32_t i) const {
        return boundaries_.at(l.shape[i], [&] { return lane_hit(l, i); });
    }

    // The contributions (cr, cg, cb) of the lanes in `on` into the radiance; non-finite ones
    // also reported, by report(lane, contribution).
    template <class Report>
    void add(State& s, uint32_t n, const int32_t* on, Report&& report) const {
        if (!add_lane_contributions(on, n, s.cr, s.cg, s.cb, s.rr, s.rg, s.rb)) return;
        for (uint32_t i = 0; i < n; ++i)
            if (on[i]) report(i, Color(s.cr[i], s.cg[i], s.cb[i]));
    }

    Vec2 film(const State& s, uint32_t i) const { return {s.pix.film_x[i], s.pix.film_y[i]}; }

    const Host& host_;
    LaneQueries q_;
    PathSettings p_;
    Scratch& scratch_;
    std::vector<int32_t> medium_nee_;     // per medium: whether it samples emitters
    mutable std::vector<int32_t> smooth_; // per BSDF + 1: a smooth lobe (1), none (0), unknown
    mutable MediumBoundaries boundaries_{host_}; // learned over the tile
};

} // namespace gilab
