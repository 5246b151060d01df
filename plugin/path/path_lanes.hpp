// `path` over lanes (interface v10): the samples of a tile in batches of GL_LANES paths that
// step through their vertices together, every query answered for the whole batch. Each lane
// draws its random numbers in the per-path order and adds to the film in the per-path order,
// so that the image equals PathTracer::radiance's to float rounding.
#pragma once

#include <gilab/lanes.hpp>
#include <gilab/mis.hpp>
#include <gilab/scratch.hpp>

namespace gilab {

class PathLanes {
    struct State;

  public:
    // The batches' state, kept by the integrator from tile to tile.
    using Scratch = ScratchPool<State>;

    PathLanes(const Host& host, PathSettings p, Scratch& scratch)
        : host_(host), q_(host), p_(p), scratch_(scratch) {}

    void render_tile(const gl_tile& tile, uint32_t first, uint32_t count) {
        Scratch::Lease state = scratch_.take();
        State& s = *state;
        for_each_lane_batch(tile, first, count, s.pix, [&](uint32_t n) { batch(s, tile, n); });
    }

  private:
    struct State {
        gl_lanes l;
        gl_light_lanes ls;
        gl_bsdf_lanes bs;
        gl_sampler smp[GL_LANES];
        gl_pixel_lanes pix; // the pixels, film positions and camera rays' weights
        float rr[GL_LANES], rg[GL_LANES], rb[GL_LANES]; // the radiance so far
        float tr[GL_LANES], tg[GL_LANES], tb[GL_LANES]; // the throughput
        float eta[GL_LANES]; // the relative IORs crossed: the roulette sees throughput * eta^2
        float cr[GL_LANES], cg[GL_LANES], cb[GL_LANES]; // this step's contribution
        float prev_pdf[GL_LANES], prev_x[GL_LANES], prev_y[GL_LANES], prev_z[GL_LANES];
        int32_t prev_delta[GL_LANES], occ[GL_LANES], query[GL_LANES];
        float u0[GL_LANES], u1[GL_LANES], u2[GL_LANES], pdf[GL_LANES], f[3 * GL_LANES];
    };

    void batch(State& s, const gl_tile& tile, uint32_t n) {
        gl_lanes& l = s.l;
        l.n = n;
        q_.camera(s.pix, s.smp, l);
        start(s, n);
        for (int depth = 1;; ++depth) {
            bool visible_emitter = !(depth == 1 && p_.hide_emitters);
            q_.trace(l, depth == 1);
            escaped(s, n, depth, visible_emitter);
            if (visible_emitter) {
                q_.emitter_hit(l, s.prev_x, s.prev_y, s.prev_z, s.f, s.pdf);
                emitter_hits(s, n);
                add(s, n, s.query, depth, "emitter hit");
            }
            if (p_.max_depth >= 0 && depth >= p_.max_depth) break;
            // Russian roulette on the way out of a vertex past rr_depth, once the light that
            // the last BSDF sample found is in (Mitsuba 0.6's order): the same depth in every
            // sample, so dimensions stay aligned.
            if (depth > p_.rr_depth) {
                q_.next_1d(s.smp, l.active, n, s.u0);
                roulette(s, n);
            }
            if (!any_lane(l.active, n)) break;

            // Next-event estimation, with the per-path draws: u_pick, then u_light.
            q_.next_1d(s.smp, l.active, n, s.u0);
            q_.next_2d(s.smp, l.active, n, s.u1, s.u2);
            if (host_.emitter_count() > 0) {
                q_.sample_emitter(l, s.u0, s.u1, s.u2, s.ls);
                for (uint32_t i = 0; i < n; ++i)
                    s.query[i] = (l.active[i] != 0 ? 1 : 0) & (s.ls.ok[i] != 0 ? 1 : 0) &
                                 (s.ls.pdf[i] > 0.f ? 1 : 0);
                with_active(l, s.query, n, [&] {
                    q_.bsdf_eval_pdf(l, s.ls.wix, s.ls.wiy, s.ls.wiz, GL_MODE_RADIANCE, s.f, s.pdf);
                });
                for (uint32_t i = 0; i < n; ++i)
                    s.query[i] &= lane_not_black(s.f[3 * i], s.f[3 * i + 1], s.f[3 * i + 2]);
                with_active(l, s.query, n, [&] { q_.occluded(l, s.ls, s.occ); });
                for (uint32_t i = 0; i < n; ++i)
                    s.query[i] &= s.occ[i] == 0 ? 1 : 0;
                light_samples(s, n);
                add(s, n, s.query, depth + 1, "next-event estimation");
            }

            // The BSDF sample: u_lobe, then u_dir.
            q_.next_1d(s.smp, l.active, n, s.u0);
            q_.next_2d(s.smp, l.active, n, s.u1, s.u2);
            q_.bsdf_sample(l, s.u0, s.u1, s.u2, GL_MODE_RADIANCE, s.bs);
            refractions(s, n);
            continue_paths(s, n);
            if (!any_lane(l.active, n)) break;
        }
        film(s, tile, n);
    }

    // The samples into the film, in render_pixels' order: the camera weight times the radiance.
    void film(State& s, const gl_tile& tile, uint32_t n) const {
        const gl_pixel_lanes& p = s.pix;
        for (uint32_t i = 0; i < n; ++i)
            s.rr[i] *= p.wr[i], s.rg[i] *= p.wg[i], s.rb[i] *= p.wb[i];
        q_.film_add(tile, p, s.rr, s.rg, s.rb, n);
    }

    // The steps over the lanes, one loop each, written for GCC's vectorizer: arrays of floats,
    // selects instead of branches.
    static void start(State& s, uint32_t n) {
        for (uint32_t i = 0; i < n; ++i) {
            s.rr[i] = s.rg[i] = s.rb[i] = 0.f;
            s.tr[i] = s.tg[i] = s.tb[i] = 1.f;
            s.eta[i] = 1.f;
            s.prev_pdf[i] = 0.f;
            s.prev_delta[i] = 1;
            s.prev_x[i] = s.prev_y[i] = s.prev_z[i] = 0.f;
        }
    }

    // Lanes whose ray escaped: the environment, as radiance() weights it (per lane: rare).
    void escaped(State& s, uint32_t n, int depth, bool visible_emitter) const {
        gl_lanes& l = s.l;
        // Without a branch per lane (which lanes escape is unpredictable): a vectorized loop
        // for the masks, then the escaped lanes' indices.
        int32_t escapes[GL_LANES];
        for (uint32_t i = 0; i < n; ++i) {
            int on = l.active[i] != 0 ? 1 : 0, hit = l.found[i] != 0 ? 1 : 0;
            escapes[i] = on & (1 - hit);
            l.active[i] = on & hit;
        }
        uint32_t out[GL_LANES], m = lanes_of(escapes, n, out);
        for (uint32_t k = 0; k < m; ++k) {
            uint32_t i = out[k];
            int32_t env = -1;
            Vec3 dir(l.dx[i], l.dy[i], l.dz[i]);
            Color le = host_.environment(dir, &env);
            if (env < 0 || !visible_emitter) continue;
            Vec3 prev(s.prev_x[i], s.prev_y[i], s.prev_z[i]);
            gl_point from{to_gl(prev), {0, 0, 0}, {0, 0, 0}};
            gl_point far{to_gl(prev + dir), {0, 0, 0}, {0, 0, 0}};
            float w = s.prev_delta[i]
                          ? 1.f
                          : power_heuristic(s.prev_pdf[i], host_.emitter_pdf(env, from, far));
            Color c = host_.checked(Color(s.tr[i], s.tg[i], s.tb[i]) * le * w,
                                    Vec2(s.pix.film_x[i], s.pix.film_y[i]), depth, "environment");
            s.rr[i] += c.x, s.rg[i] += c.y, s.rb[i] += c.z;
        }
    }

    // Emitters hit (radiance in f, the light sample's density of the hit in pdf): the
    // contribution, MIS-weighted against next-event estimation, and its lanes in query.
    __attribute__((target_clones("avx512f", "avx2", "default"))) static void
    emitter_hits(State& __restrict s, uint32_t n) {
        for (uint32_t i = 0; i < n; ++i) {
            float ler = s.f[3 * i], leg = s.f[3 * i + 1], leb = s.f[3 * i + 2];
            int on = (s.l.active[i] != 0) & (s.l.emitter[i] >= 0);
            on = on & lane_not_black(ler, leg, leb);
            float w = s.prev_delta[i] ? 1.f : power_heuristic_lanes(s.prev_pdf[i], s.pdf[i]);
            s.cr[i] = s.tr[i] * ler * w, s.cg[i] = s.tg[i] * leg * w, s.cb[i] = s.tb[i] * leb * w;
            s.query[i] = on;
        }
    }

    // Light samples seen (query): f * weight, MIS-weighted against the BSDF sample.
    __attribute__((target_clones("avx512f", "avx2", "default"))) static void
    light_samples(State& __restrict s, uint32_t n) {
        for (uint32_t i = 0; i < n; ++i) {
            bool delta =
                (s.ls.flags[i] & (GL_EMITTER_DELTA_POSITION | GL_EMITTER_DELTA_DIRECTION)) != 0;
            float w = delta ? 1.f : power_heuristic_lanes(s.ls.pdf[i], s.pdf[i]);
            s.cr[i] = s.tr[i] * s.f[3 * i] * s.ls.wr[i] * w;
            s.cg[i] = s.tg[i] * s.f[3 * i + 1] * s.ls.wg[i] * w;
            s.cb[i] = s.tb[i] * s.f[3 * i + 2] * s.ls.wb[i] * w;
        }
    }

    // The contributions of the lanes in `on` into the radiance; non-finite ones also reported.
    void add(State& s, uint32_t n, const int32_t* on, int depth, const char* term) const {
        if (!add_lane_contributions(on, n, s.cr, s.cg, s.cb, s.rr, s.rg, s.rb)) return;
        for (uint32_t i = 0; i < n; ++i)
            if (on[i])
                host_.checked(Color(s.cr[i], s.cg[i], s.cb[i]),
                              Vec2(s.pix.film_x[i], s.pix.film_y[i]), depth, term);
    }

    // The BSDF samples: the throughput, what MIS needs of this vertex, and the next rays
    // (spawned past the hit's error bound on wi's side, as Host::spawn does).
    __attribute__((target_clones("avx512f", "avx2", "default"))) static void
    continue_paths(State& __restrict s, uint32_t n) {
        gl_lanes& l = s.l;
        const gl_bsdf_lanes& b = s.bs;
        for (uint32_t i = 0; i < n; ++i) {
            int on = (l.active[i] != 0 ? 1 : 0) & (b.ok[i] != 0 ? 1 : 0);
            l.active[i] = on;
            s.tr[i] *= on ? b.wr[i] : 1.f;
            s.tg[i] *= on ? b.wg[i] : 1.f;
            s.tb[i] *= on ? b.wb[i] : 1.f;
            s.prev_pdf[i] = b.pdf[i];
            s.prev_delta[i] = (b.flags[i] & GL_BSDF_DELTA) != 0;
            s.prev_x[i] = l.px[i], s.prev_y[i] = l.py[i], s.prev_z[i] = l.pz[i];
            Vec3 o = offset_ray_origin(
                Vec3(l.px[i], l.py[i], l.pz[i]), Vec3(l.ex[i], l.ey[i], l.ez[i]),
                Vec3(l.ngx[i], l.ngy[i], l.ngz[i]), Vec3(b.wix[i], b.wiy[i], b.wiz[i]));
            l.ox[i] = o.x, l.oy[i] = o.y, l.oz[i] = o.z;
            l.dx[i] = b.wix[i], l.dy[i] = b.wiy[i], l.dz[i] = b.wiz[i];
            l.tmin[i] = 0.f, l.tmax[i] = kInfinity;
            l.active[i] = on & lane_not_black(s.tr[i], s.tg[i], s.tb[i]);
        }
    }

    // The relative IOR of each lane whose BSDF sample crossed the surface, asked of the host
    // lane by lane (few lanes: those that refracted or passed through). Before continue_paths,
    // while the lanes hold the hit and the ray that reached it.
    void refractions(State& s, uint32_t n) const {
        gl_lanes& l = s.l;
        const gl_bsdf_lanes& b = s.bs;
        for (uint32_t i = 0; i < n; ++i) {
            float o = l.dx[i] * l.ngx[i] + l.dy[i] * l.ngy[i] + l.dz[i] * l.ngz[i];
            float w = b.wix[i] * l.ngx[i] + b.wiy[i] * l.ngy[i] + b.wiz[i] * l.ngz[i];
            s.query[i] =
                (l.active[i] != 0 ? 1 : 0) & (b.ok[i] != 0 ? 1 : 0) & (o * w > 0.f ? 1 : 0);
        }
        uint32_t index[GL_LANES], m = lanes_of(s.query, n, index);
        for (uint32_t k = 0; k < m; ++k) {
            uint32_t i = index[k];
            s.eta[i] *= host_.bsdf_eta(lane_hit(l, i), -Vec3(l.dx[i], l.dy[i], l.dz[i]),
                                       Vec3(b.wix[i], b.wiy[i], b.wiz[i]));
        }
    }

    // Russian roulette (u0: the draw): survivors' throughput divided by their chance.
    static void roulette(State& s, uint32_t n) {
        gl_lanes& l = s.l;
        for (uint32_t i = 0; i < n; ++i) {
            float qq = std::min(std::max(s.tr[i], std::max(s.tg[i], s.tb[i])) * s.eta[i] * s.eta[i],
                                0.95f);
            int on = (l.active[i] != 0 ? 1 : 0) & (s.u0[i] < qq ? 1 : 0);
            l.active[i] = on;
            float inv = on ? 1.f / qq : 1.f;
            s.tr[i] *= inv, s.tg[i] *= inv, s.tb[i] *= inv;
            l.active[i] = on & lane_not_black(s.tr[i], s.tg[i], s.tb[i]);
        }
    }

    const Host& host_;
    LaneQueries q_;
    PathSettings p_;
    Scratch& scratch_;
};

} // namespace gilab
