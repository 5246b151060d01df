// gl_host_api's lanes queries (interfaces v10 and v11): a path vertex's queries over
// structure-of-arrays batches, and a batch's camera rays and film. Each lane is answered as the
// per-path query answers it; the common case (one area light on a triangle mesh, Lambert BSDFs with
// constant reflectance, the independent sampler) runs in loops vectorized over the lanes, every
// other lane through the per-hit code.
#include "render/lanes_api.hpp"

#include "model/bsdf/bsdf_node.hpp"
#include "model/shading.hpp"
#include "render/context.hpp"

#include <gilab/lanes.hpp>

namespace gilab {

namespace {

RenderContext& C(void* ctx) { return *static_cast<RenderContext*>(ctx); }

Vec3 wo_of(const gl_lanes& l, uint32_t i) { return -Vec3(l.dx[i], l.dy[i], l.dz[i]); }

void trace_lanes(void* ctx, gl_lanes* l, int coherent) {
    thread_ray_count() += C(ctx).accel.intersect_lanes(*l, coherent != 0);
}

void sampler_next_lanes(void* ctx, gl_sampler* s, const int32_t* active, uint32_t n, float* u1,
                        float* u2) {
    if (C(ctx).lanes.independent_sampler) {
        if (u2)
            independent_next_2d_lanes(s, active, n, u1, u2);
        else
            independent_next_1d_lanes(s, active, n, u1);
        return;
    }
    const Sampler& smp = C(ctx).sampler;
    for (uint32_t i = 0; i < n; ++i) {
        if (!active[i]) continue;
        if (u2)
            smp.next_2d(s[i], u1[i], u2[i]);
        else
            u1[i] = smp.next_1d(s[i]);
    }
}

void camera_lanes(void* ctx, gl_pixel_lanes* p, gl_sampler* s, gl_lanes* l) {
    const Camera& cam = C(ctx).scene.camera;
    if (C(ctx).lanes.independent_sampler && cam.kind == Camera::Kind::Perspective) {
        pinhole_camera_lanes(cam, C(ctx).sampler.seed(), *p, s, *l);
        return;
    }
    const gl_host_api& h = C(ctx).api; // the per-path queries, lane by lane
    for (uint32_t i = 0; i < l->n; ++i) {
        h.sampler_start(ctx, &s[i], p->x[i], p->y[i], p->index[i]);
        float u1, u2, v1, v2;
        h.sampler_next_2d(ctx, &s[i], &u1, &u2);
        h.sampler_next_2d(ctx, &s[i], &v1, &v2);
        p->film_x[i] = float(p->x[i]) + u1, p->film_y[i] = float(p->y[i]) + u2;
        gl_ray r{};
        gl_color w{0.f, 0.f, 0.f};
        l->active[i] = h.camera_ray(ctx, p->film_x[i], p->film_y[i], v1, v2, &r, &w) ? 1 : 0;
        if (!l->active[i]) w = {0.f, 0.f, 0.f};
        l->ox[i] = r.org.x, l->oy[i] = r.org.y, l->oz[i] = r.org.z;
        l->dx[i] = r.dir.x, l->dy[i] = r.dir.y, l->dz[i] = r.dir.z;
        l->tmin[i] = r.tmin, l->tmax[i] = r.tmax;
        p->wr[i] = w.r, p->wg[i] = w.g, p->wb[i] = w.b;
    }
}

void film_add_lanes(void* ctx, const gl_tile* tile, const gl_pixel_lanes* px, const float* r,
                    const float* g, const float* b, uint32_t n) {
    Film& film = C(ctx).film;
    auto& block = *static_cast<Film::Block*>(tile->block);
    for (uint32_t i = 0; i < n; ++i)
        film.add(block, px->film_x[i], px->film_y[i], Color(r[i], g[i], b[i]));
}

void emitter_sample_lanes(void* ctx, const gl_lanes* at, const float* u_pick, const float* u1,
                          const float* u2, gl_light_lanes* out) {
    const Scene& sc = C(ctx).scene;
    int32_t other[GL_LANES];
    const int32_t* per_hit = at->active; // the lanes the per-hit code answers
    if (C(ctx).lanes.light.usable) {
        mesh_light_lanes(C(ctx).lanes, *at, u_pick, u1, u2, *out, other);
        per_hit = other;
    }
    for (uint32_t i = 0; i < at->n; ++i) {
        if (!per_hit[i]) continue;
        out->ok[i] = 0;
        gl_emitter_sample s;
        if (!emitter_sample_direct(sc, lane_point(*at, i), u_pick[i], {u1[i], u2[i]}, s) ||
            !(s.pdf > 0.f))
            continue;
        out->ok[i] = 1;
        out->wix[i] = s.wi.x, out->wiy[i] = s.wi.y, out->wiz[i] = s.wi.z;
        out->dist[i] = s.dist, out->pdf[i] = s.pdf;
        out->wr[i] = s.weight.r, out->wg[i] = s.weight.g, out->wb[i] = s.weight.b;
        out->flags[i] = s.flags;
        out->px[i] = s.at.p.x, out->py[i] = s.at.p.y, out->pz[i] = s.at.p.z;
        out->nx[i] = s.at.n.x, out->ny[i] = s.at.n.y, out->nz[i] = s.at.n.z;
        out->ex[i] = s.at.p_error.x, out->ey[i] = s.at.p_error.y, out->ez[i] = s.at.p_error.z;
    }
}

void emitter_hit_lanes(void* ctx, const gl_lanes* at, const float* prev_x, const float* prev_y,
                       const float* prev_z, float* le, float* pdf) {
    if (C(ctx).lanes.light.usable) { // every emitter hit is on that light
        mesh_light_hit_lanes(C(ctx).lanes, *at, prev_x, prev_y, prev_z, le, pdf);
        return;
    }
    const Scene& sc = C(ctx).scene;
    for (uint32_t i = 0; i < at->n; ++i) {
        if (!at->active[i] || at->emitter[i] < 0) continue;
        gl_hit h = lane_hit(*at, i);
        Color c = emitter_eval(sc, h.emitter, h, wo_of(*at, i));
        le[3 * i] = c.x, le[3 * i + 1] = c.y, le[3 * i + 2] = c.z;
        gl_point prev{{prev_x[i], prev_y[i], prev_z[i]}, {0, 0, 0}, {0, 0, 0}};
        pdf[i] = emitter_pdf_direct(sc, h.emitter, prev, point_of(h));
    }
}

void bsdf_eval_pdf_lanes(void* ctx, const gl_lanes* at, const float* wix, const float* wiy,
                         const float* wiz, int mode, float* f, float* pdf) {
    const Scene& sc = C(ctx).scene;
    int32_t other[GL_LANES];
    const int32_t* per_hit = at->active; // the lanes the per-hit code answers
    if (mode == GL_MODE_RADIANCE) {
        lambert_eval_pdf_lanes(C(ctx).lanes, *at, wix, wiy, wiz, f, pdf, other);
        per_hit = other;
    }
    for (uint32_t i = 0; i < at->n; ++i) {
        if (!per_hit[i]) continue;
        float p = 0.f;
        Color c = bsdf_eval_pdf(sc, lane_hit(*at, i), wo_of(*at, i), Vec3(wix[i], wiy[i], wiz[i]),
                                mode, p, nullptr);
        f[3 * i] = c.x, f[3 * i + 1] = c.y, f[3 * i + 2] = c.z;
        pdf[i] = p;
    }
}

void bsdf_sample_lanes(void* ctx, const gl_lanes* at, const float* u_lobe, const float* u1,
                       const float* u2, int mode, gl_bsdf_lanes* out) {
    const Scene& sc = C(ctx).scene;
    int32_t other[GL_LANES];
    const int32_t* per_hit = at->active; // the lanes the per-hit code answers
    if (mode == GL_MODE_RADIANCE) {
        lambert_sample_lanes(C(ctx).lanes, *at, u1, u2, *out, other);
        per_hit = other;
    }
    for (uint32_t i = 0; i < at->n; ++i) {
        if (!per_hit[i]) continue;
        out->ok[i] = 0;
        gl_bsdf_sample s;
        if (!bsdf_sample(sc, lane_hit(*at, i), wo_of(*at, i), u_lobe[i], {u1[i], u2[i]}, mode, s))
            continue;
        out->ok[i] = 1;
        out->wix[i] = s.wi.x, out->wiy[i] = s.wi.y, out->wiz[i] = s.wi.z;
        out->pdf[i] = s.pdf;
        out->wr[i] = s.weight.r, out->wg[i] = s.weight.g, out->wb[i] = s.weight.b;
        out->flags[i] = s.flags;
    }
}

void occluded_lanes(void* ctx, const gl_lanes* from, const gl_light_lanes* to, int32_t* occ) {
    SegmentLanes seg;
    shadow_segment_lanes(*from, *to, seg);
    thread_ray_count() += C(ctx).accel.occluded_lanes(seg, from->active, from->n, occ);
}

} // namespace

LaneTables make_lane_tables(const Scene& sc, bool independent_sampler) {
    LaneTables t;
    t.independent_sampler = independent_sampler;
    auto row = [&](const BsdfNode* b) {
        const Texture* r = b ? b->lambert : nullptr;
        Color c = r && r->is_constant() ? r->value : Color(-1.f);
        t.lambert_r.push_back(c.x), t.lambert_g.push_back(c.y), t.lambert_b.push_back(c.z);
    };
    t.lambert_r.push_back(0.5f), t.lambert_g.push_back(0.5f), t.lambert_b.push_back(0.5f);
    for (const auto& b : sc.bsdfs)
        row(b.get());
    if (sc.emitters.size() != 1) return t;
    const Emitter& e = sc.emitters[0];
    if (e.kind != Emitter::Kind::Area || e.radiance_texture || e.shape < 0) return t;
    const Shape& s = sc.shapes[size_t(e.shape)];
    if (s.kind != Shape::Kind::Triangles || s.emitter_triangles.empty() ||
        s.emitter_triangles.size() > size_t(LaneTables::kLightTriangles))
        return t;
    LaneTables::Light& L = t.light;
    for (const TriangleRecord& r : s.emitter_triangles) {
        L.p0x.push_back(r.p0.x), L.p0y.push_back(r.p0.y), L.p0z.push_back(r.p0.z);
        L.e1x.push_back(r.e1.x), L.e1y.push_back(r.e1.y), L.e1z.push_back(r.e1.z);
        L.e2x.push_back(r.e2.x), L.e2y.push_back(r.e2.y), L.e2z.push_back(r.e2.z);
        L.nx.push_back(r.ng.x), L.ny.push_back(r.ng.y), L.nz.push_back(r.ng.z);
        L.err.push_back(r.err);
    }
    for (size_t j = 1; j < s.emitter_triangles.size(); ++j)
        L.cdf[j] = s.triangle_area.cdf[j];
    L.area = s.area_f;
    L.radiance = e.radiance;
    L.usable = true;
    return t;
}

void install_lanes_queries(gl_host_api& h) {
    h.trace_lanes = trace_lanes;
    h.sampler_next_lanes = sampler_next_lanes;
    h.emitter_sample_lanes = emitter_sample_lanes;
    h.emitter_hit_lanes = emitter_hit_lanes;
    h.bsdf_eval_pdf_lanes = bsdf_eval_pdf_lanes;
    h.bsdf_sample_lanes = bsdf_sample_lanes;
    h.occluded_lanes = occluded_lanes;
    h.camera_lanes = camera_lanes;
    h.film_add_lanes = film_add_lanes;
}

} // namespace gilab
