// gl_host_api's participating-media entries (interface 12): the media of the sensor, emitters
// and surfaces, delta tracking, transmittance and phase functions, over the scene's media; and
// the same over lanes (interface 13), each lane answered as the per-path entry answers it.
#include "model/shading.hpp"
#include "render/accel.hpp"
#include "render/context.hpp"
#include "render/lanes_api.hpp"

#include <gilab/lanes.hpp>

#include <limits>

namespace gilab {

namespace {

RenderContext& C(void* ctx) { return *static_cast<RenderContext*>(ctx); }

const Medium* medium_of(void* ctx, int32_t m) {
    const Scene& sc = C(ctx).scene;
    return m >= 0 && size_t(m) < sc.media.size() ? sc.media[size_t(m)].get() : nullptr;
}

// The tracking loops' uniform numbers: one dimension of the path's sampler keys a stream, so
// that a ray with many tentative collisions draws each number in a few instructions rather
// than by the sampler's own call (the path's later dimensions do not move with the collision
// count either).
MediumRng tracking_rng(gl_sampler* s) { return {draw_hash(*s, s->words[2]++)}; }

int32_t sensor_medium(void* ctx) { return C(ctx).scene.sensor_medium; }

int32_t emitter_medium(void* ctx, int32_t e) {
    const Scene& sc = C(ctx).scene;
    return e >= 0 && size_t(e) < sc.emitters.size() ? sc.emitters[size_t(e)].medium : -1;
}

int32_t after(const Scene& sc, const gl_hit& h, Vec3 dir, int32_t current) {
    if (h.shape >= sc.shapes.size()) return current;
    const Shape& s = sc.shapes[h.shape];
    if (!s.medium_boundary()) return current;
    return glm::dot(dir, to_vec(h.ng)) > 0.f ? s.exterior : s.interior;
}

int32_t medium_after(void* ctx, const gl_hit* h, gl_vec3 dir, int32_t current) {
    return after(C(ctx).scene, *h, to_vec(dir), current);
}

uint32_t medium_flags(void* ctx, int32_t m) {
    const Medium* md = medium_of(ctx, m);
    if (!md) return 0u;
    return (md->homogeneous() ? uint32_t(GL_MEDIUM_HOMOGENEOUS) : 0u) |
           (md->spectral() ? uint32_t(GL_MEDIUM_SPECTRAL) : 0u) |
           (md->sample_emitters ? uint32_t(GL_MEDIUM_SAMPLE_EMITTERS) : 0u);
}

int medium_sample(void* ctx, int32_t m, const gl_ray* ray, gl_sampler* s, gl_medium_sample* out) {
    const Medium* md = medium_of(ctx, m);
    *out = {};
    out->t = ray->tmax;
    out->weight = {1.f, 1.f, 1.f};
    if (!md) return 0;
    MediumRng rng = tracking_rng(s);
    Vec3 o = to_vec(ray->org), d = to_vec(ray->dir);
    MediumEvent ev = md->sample(o, d, ray->tmin, ray->tmax, rng);
    out->t = ev.t;
    out->p = to_gl(o + ev.t * d);
    out->weight = to_gl_color(ev.weight);
    out->pdf = ev.pdf;
    out->scattered = ev.scattered ? 1 : 0;
    return out->scattered;
}

gl_color medium_transmittance(void* ctx, int32_t m, const gl_ray* ray, gl_sampler* s) {
    const Medium* md = medium_of(ctx, m);
    if (!md) return {1.f, 1.f, 1.f};
    MediumRng rng = tracking_rng(s);
    return to_gl_color(
        md->transmittance(to_vec(ray->org), to_vec(ray->dir), ray->tmin, ray->tmax, rng));
}

gl_color null_transmission(void* ctx, const gl_hit* h, gl_vec3 wo) {
    return to_gl_color(bsdf_null_transmission(C(ctx).scene, *h, to_vec(wo)));
}

// From a to b, crossing boundaries with a null lobe; the medium changes where they say.
gl_color transmittance(void* ctx, const gl_point* a, const gl_point* b, int32_t medium,
                       gl_sampler* s) {
    RenderContext& c = C(ctx);
    gl_ray seg = shadow_segment(*a, *b);
    Vec3 org = to_vec(seg.org), end = org + to_vec(seg.dir);
    float len = glm::length(end - org);
    if (!(len > 0.f)) return {1.f, 1.f, 1.f};
    Vec3 d = (end - org) / len;
    float remaining = len * kSegmentEnd;
    MediumRng rng = tracking_rng(s);
    Color tr(1.f);
    for (int crossings = 0; crossings < 1024; ++crossings) {
        gl_ray ray{to_gl(org), to_gl(d), 0.f, remaining};
        gl_hit hit;
        ++thread_ray_count();
        bool found = c.accel.intersect(ray, hit);
        float t = found ? hit.t : remaining;
        if (const Medium* md = medium_of(ctx, medium)) tr *= md->transmittance(org, d, 0.f, t, rng);
        if (!found) return to_gl_color(tr);
        tr *= bsdf_null_transmission(c.scene, hit, -d);
        if (is_black(tr)) return {0.f, 0.f, 0.f};
        medium = after(c.scene, hit, d, medium);
        org = offset_ray_origin(to_vec(hit.p), to_vec(hit.p_error), to_vec(hit.ng), d);
        remaining = glm::dot(end - org, d) * kSegmentEnd;
        if (!(remaining > 0.f)) return to_gl_color(tr);
    }
    return {0.f, 0.f, 0.f}; // a pathological stack of sheets: taken as opaque
}

// transmittance for scenes without a null lobe anywhere: any surface between a and b blocks
// the light, so one occlusion query and the medium's own transmittance give what the general
// loop gives (the same numbers, drawn from the same stream), without its closest hits.
gl_color transmittance_opaque_surfaces(void* ctx, const gl_point* a, const gl_point* b,
                                       int32_t medium, gl_sampler* s) {
    RenderContext& c = C(ctx);
    gl_ray seg = shadow_segment(*a, *b);
    Vec3 org = to_vec(seg.org), d = to_vec(seg.dir);
    float len = glm::length(d);
    if (!(len > 0.f)) return {1.f, 1.f, 1.f};
    MediumRng rng = tracking_rng(s); // keyed where the general loop keys it
    ++thread_ray_count();
    if (c.accel.occluded(org, d, kSegmentEnd)) return {0.f, 0.f, 0.f};
    const Medium* md = medium_of(ctx, medium);
    if (!md) return {1.f, 1.f, 1.f};
    return to_gl_color(md->transmittance(org, d / len, 0.f, len * kSegmentEnd, rng));
}

int phase_sample(void* ctx, int32_t m, gl_vec3 wo, float u_lobe, float u1, float u2, gl_vec3* wi,
                 float* pdf) {
    const Medium* md = medium_of(ctx, m);
    Vec3 w;
    if (!md || !md->phase->sample(to_vec(wo), u_lobe, {u1, u2}, w, *pdf)) return 0;
    *wi = to_gl(w);
    return 1;
}

float phase_eval(void* ctx, int32_t m, gl_vec3 wo, gl_vec3 wi) {
    const Medium* md = medium_of(ctx, m);
    return md ? md->phase->eval(to_vec(wo), to_vec(wi)) : 0.f;
}

// ---- interface 13: the same queries over lanes ----

Vec3 lane_dir(const gl_lanes& l, uint32_t i) { return Vec3(l.dx[i], l.dy[i], l.dz[i]); }

void medium_sample_lanes(void* ctx, const gl_lanes* l, gl_sampler* s, gl_medium_lanes* m) {
    for (uint32_t i = 0; i < l->n; ++i) {
        if (!l->active[i]) continue;
        m->scattered[i] = 0;
        m->wr[i] = m->wg[i] = m->wb[i] = 1.f;
        m->pdf[i] = 0.f;
        float tmax = l->found[i] ? l->t[i] : kInfinity;
        m->t[i] = tmax;
        const Medium* md = medium_of(ctx, m->medium[i]);
        if (!md) continue;
        MediumRng rng = tracking_rng(&s[i]);
        Vec3 o(l->ox[i], l->oy[i], l->oz[i]), d = lane_dir(*l, i);
        MediumEvent ev = md->sample(o, d, l->tmin[i], tmax, rng);
        Vec3 p = o + ev.t * d;
        m->scattered[i] = ev.scattered ? 1 : 0;
        m->t[i] = ev.t;
        m->px[i] = p.x, m->py[i] = p.y, m->pz[i] = p.z;
        m->wr[i] = ev.weight.x, m->wg[i] = ev.weight.y, m->wb[i] = ev.weight.z;
        m->pdf[i] = ev.pdf;
    }
}

// The Henyey-Greenstein parameter where every active lane is in one medium whose phase function
// is Henyey-Greenstein or isotropic (the kernels' case), else NaN.
float one_hg(void* ctx, const gl_lanes& l, const gl_medium_lanes& m) {
    const float none = std::numeric_limits<float>::quiet_NaN();
    int32_t first = -1;
    for (uint32_t i = 0; i < l.n; ++i) {
        if (!l.active[i]) continue;
        if (first < 0) first = m.medium[i];
        if (m.medium[i] != first) return none;
    }
    const Medium* md = medium_of(ctx, first);
    if (!md) return none;
    const PhaseFunction& ph = *md->phase;
    if (ph.kind == PhaseFunction::Kind::Isotropic) return 0.f;
    return ph.kind == PhaseFunction::Kind::HenyeyGreenstein ? ph.g : none;
}

void phase_sample_lanes(void* ctx, const gl_lanes* at, const gl_medium_lanes* m,
                        const float* u_lobe, const float* u1, const float* u2, gl_bsdf_lanes* out) {
    float g = one_hg(ctx, *at, *m);
    if (g == g) {
        hg_phase_sample_lanes(g, *at, u1, u2, *out);
        return;
    }
    for (uint32_t i = 0; i < at->n; ++i) {
        if (!at->active[i]) continue;
        out->ok[i] = 0;
        const Medium* md = medium_of(ctx, m->medium[i]);
        Vec3 w;
        float pdf = 0.f;
        if (!md || !md->phase->sample(-lane_dir(*at, i), u_lobe[i], {u1[i], u2[i]}, w, pdf))
            continue;
        out->ok[i] = 1;
        out->wix[i] = w.x, out->wiy[i] = w.y, out->wiz[i] = w.z;
        out->pdf[i] = pdf;
        out->wr[i] = out->wg[i] = out->wb[i] = 1.f;
        out->flags[i] = 0u;
    }
}

void phase_eval_lanes(void* ctx, const gl_lanes* at, const gl_medium_lanes* m, const float* wix,
                      const float* wiy, const float* wiz, float* value) {
    float g = one_hg(ctx, *at, *m);
    if (g == g) {
        hg_phase_eval_lanes(g, *at, wix, wiy, wiz, value);
        return;
    }
    for (uint32_t i = 0; i < at->n; ++i) {
        if (!at->active[i]) continue;
        const Medium* md = medium_of(ctx, m->medium[i]);
        value[i] = md ? md->phase->eval(-lane_dir(*at, i), Vec3(wix[i], wiy[i], wiz[i])) : 0.f;
    }
}

gl_point light_point(const gl_light_lanes& l, uint32_t i) {
    return {{l.px[i], l.py[i], l.pz[i]}, {l.nx[i], l.ny[i], l.nz[i]}, {l.ex[i], l.ey[i], l.ez[i]}};
}
void put_color(float* rgb, uint32_t i, Color c) {
    rgb[3 * i] = c.x, rgb[3 * i + 1] = c.y, rgb[3 * i + 2] = c.z;
}

// Scenes with a null lobe somewhere: the general loop, lane by lane.
void transmittance_lanes(void* ctx, const gl_lanes* from, const gl_light_lanes* to,
                         const int32_t* medium, gl_sampler* s, float* tr) {
    for (uint32_t i = 0; i < from->n; ++i) {
        if (!from->active[i]) continue;
        gl_point a = lane_point(*from, i), b = light_point(*to, i);
        gl_color c = transmittance(ctx, &a, &b, medium[i], &s[i]);
        put_color(tr, i, {c.r, c.g, c.b});
    }
}

// Scenes without one: transmittance_opaque_surfaces over the lanes, its occlusion queries
// streamed as occluded_lanes streams them (the same segments, the same numbers).
void transmittance_opaque_surfaces_lanes(void* ctx, const gl_lanes* from, const gl_light_lanes* to,
                                         const int32_t* medium, gl_sampler* s, float* tr) {
    RenderContext& c = C(ctx);
    const uint32_t n = from->n;
    SegmentLanes seg;
    shadow_segment_lanes(*from, *to, seg);
    MediumRng rng[GL_LANES];
    float len[GL_LANES];
    int32_t on[GL_LANES]; // the lanes with a segment: a zero-length one passes untraced
    for (uint32_t i = 0; i < n; ++i) {
        len[i] = glm::length(Vec3(seg.dx[i], seg.dy[i], seg.dz[i]));
        on[i] = from->active[i] && len[i] > 0.f;
        if (on[i]) rng[i] = tracking_rng(&s[i]); // keyed where the per-path query keys it
    }
    int32_t occ[GL_LANES];
    thread_ray_count() += c.accel.occluded_lanes(seg, on, n, occ);
    for (uint32_t i = 0; i < n; ++i) {
        if (!from->active[i]) continue;
        Color t(on[i] && occ[i] ? 0.f : 1.f);
        const Medium* md = medium_of(ctx, medium[i]);
        if (on[i] && !occ[i] && md) {
            Vec3 org(seg.ox[i], seg.oy[i], seg.oz[i]), d(seg.dx[i], seg.dy[i], seg.dz[i]);
            t = md->transmittance(org, d / len[i], 0.f, len[i] * kSegmentEnd, rng[i]);
        }
        put_color(tr, i, t);
    }
}

} // namespace

void install_medium_queries(gl_host_api& h, const Scene& scene) {
    h.medium_count = uint32_t(scene.media.size());
    h.sensor_medium = sensor_medium;
    h.emitter_medium = emitter_medium;
    h.medium_after = medium_after;
    h.medium_flags = medium_flags;
    h.medium_sample = medium_sample;
    h.medium_transmittance = medium_transmittance;
    bool null_lobes = false;
    for (const std::unique_ptr<BsdfNode>& b : scene.bsdfs)
        null_lobes = null_lobes || (b->flags() & GL_BSDF_NULL);
    h.transmittance = null_lobes ? transmittance : transmittance_opaque_surfaces;
    h.medium_sample_lanes = medium_sample_lanes;
    h.phase_sample_lanes = phase_sample_lanes;
    h.phase_eval_lanes = phase_eval_lanes;
    h.transmittance_lanes = null_lobes ? transmittance_lanes : transmittance_opaque_surfaces_lanes;
    h.bsdf_null_transmission = null_transmission;
    h.phase_sample = phase_sample;
    h.phase_eval = phase_eval;
}

} // namespace gilab
