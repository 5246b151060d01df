// gl_host_api entries: thin adapters from the C ABI to the host's scene, film and sampler.
// Nothing here may throw across the boundary.
#include "model/shading.hpp"
#include "render/context.hpp"
#include "render/lanes_api.hpp"

#include "util/log.hpp"

#include "util/parallel.hpp"

#include <cmath>
#include <cstdio>

#include <xmmintrin.h>

namespace gilab {

uint64_t& thread_ray_count() {
    static thread_local uint64_t count = 0;
    return count;
}

namespace {

RenderContext& C(void* ctx) { return *static_cast<RenderContext*>(ctx); }

int intersect(void* ctx, const gl_ray* ray, gl_hit* hit) {
    ++thread_ray_count();
    return C(ctx).accel.intersect(*ray, *hit);
}

int occluded(void* ctx, const gl_point* a, const gl_point* b) {
    ++thread_ray_count();
    gl_ray r = shadow_segment(*a, *b);
    return C(ctx).accel.occluded(to_vec(r.org), to_vec(r.dir), r.tmax);
}

void intersect_n(void* ctx, const gl_ray* rays, gl_hit* hits, int32_t* did_hit, uint32_t n) {
    thread_ray_count() += n;
    C(ctx).accel.intersect_n(rays, hits, did_hit, n);
}

void intersect_coherent_n(void* ctx, const gl_ray* rays, gl_hit* hits, int32_t* did_hit,
                          uint32_t n) {
    thread_ray_count() += n;
    C(ctx).accel.intersect_n(rays, hits, did_hit, n, true);
}

// Straight to the lanes' trace, the segments made in a vectorized loop: no gl_ray and no
// RTCRayHit built in between (bdpt 1-2 % faster).
void occluded_n(void* ctx, const gl_point* a, const gl_point* b, int32_t* occ, uint32_t n) {
    thread_ray_count() += n;
    static const std::vector<int32_t> all(GL_LANES, 1);
    SegmentLanes s;
    for (uint32_t base = 0; base < n; base += GL_LANES) {
        uint32_t m = std::min<uint32_t>(GL_LANES, n - base);
        shadow_segment_points(a + base, b + base, m, s);
        C(ctx).accel.occluded_lanes(s, all.data(), m, occ + base);
    }
}

void scene_bounds(void* ctx, gl_vec3* lo, gl_vec3* hi) {
    *lo = to_gl(C(ctx).scene.bounds_lo);
    *hi = to_gl(C(ctx).scene.bounds_hi);
}

int sample_direct(void* ctx, const gl_point* ref, float u_pick, float u1, float u2,
                  gl_emitter_sample* out) {
    return emitter_sample_direct(C(ctx).scene, *ref, u_pick, {u1, u2}, *out);
}
float pdf_direct(void* ctx, int32_t e, const gl_point* ref, const gl_point* at) {
    return emitter_pdf_direct(C(ctx).scene, e, *ref, *at);
}
gl_color eval_emitter(void* ctx, int32_t e, const gl_hit* at, gl_vec3 w) {
    return to_gl_color(emitter_eval(C(ctx).scene, e, *at, to_vec(w)));
}
gl_color eval_env(void* ctx, gl_vec3 dir, int32_t* e) {
    return to_gl_color(environment_eval(C(ctx).scene, to_vec(dir), e));
}
int sample_ray(void* ctx, float up, float u1, float u2, float u3, float u4, gl_emitter_ray* out) {
    return emitter_sample_ray(C(ctx).scene, up, {u1, u2}, {u3, u4}, *out);
}
void pdf_ray(void* ctx, int32_t e, const gl_point* at, gl_vec3 dir, float* pp, float* pd) {
    emitter_pdf_ray(C(ctx).scene, e, *at, to_vec(dir), *pp, *pd);
}
float pmf(void* ctx, int32_t e) {
    const Scene& s = C(ctx).scene;
    return e >= 0 && size_t(e) < s.emitters.size() ? s.emitter_pick.pmf(size_t(e)) : 0.f;
}
uint32_t flags(void* ctx, int32_t e) {
    const Scene& s = C(ctx).scene;
    return e >= 0 && size_t(e) < s.emitters.size() ? emitter_flags(s.emitters[e]) : 0u;
}

gl_color eval_bsdf(void* ctx, const gl_hit* h, gl_vec3 wo, gl_vec3 wi, int mode) {
    return to_gl_color(bsdf_eval(C(ctx).scene, *h, to_vec(wo), to_vec(wi), mode));
}
int sample_bsdf(void* ctx, const gl_hit* h, gl_vec3 wo, float u_lobe, float u1, float u2, int mode,
                gl_bsdf_sample* out) {
    return bsdf_sample(C(ctx).scene, *h, to_vec(wo), u_lobe, {u1, u2}, mode, *out);
}
float pdf_bsdf(void* ctx, const gl_hit* h, gl_vec3 wo, gl_vec3 wi) {
    return bsdf_pdf(C(ctx).scene, *h, to_vec(wo), to_vec(wi));
}
gl_color eval_pdf_bsdf(void* ctx, const gl_hit* h, gl_vec3 wo, gl_vec3 wi, int mode, float* pdf,
                       float* pdf_rev) {
    return to_gl_color(
        bsdf_eval_pdf(C(ctx).scene, *h, to_vec(wo), to_vec(wi), mode, *pdf, pdf_rev));
}
gl_color albedo(void* ctx, const gl_hit* h) { return to_gl_color(bsdf_albedo(C(ctx).scene, *h)); }
int is_diffuse(void* ctx, int32_t b) { return bsdf_is_diffuse(C(ctx).scene, b); }
uint32_t flags_bsdf(void* ctx, const gl_hit* h) { return bsdf_flags(C(ctx).scene, *h); }
float eta_bsdf(void* ctx, const gl_hit* h, gl_vec3 wo, gl_vec3 wi) {
    return bsdf_eta(C(ctx).scene, *h, to_vec(wo), to_vec(wi));
}
float bound_bsdf(void* ctx, const gl_hit* h, gl_vec3 wo, gl_vec3 axis, float cos_half) {
    return bsdf_bound(C(ctx).scene, *h, to_vec(wo), to_vec(axis), cos_half);
}

int camera_ray(void* ctx, float fx, float fy, float u1, float u2, gl_ray* ray, gl_color* weight) {
    Vec3 org, dir;
    float t0, t1;
    C(ctx).scene.camera.ray(fx, fy, {u1, u2}, org, dir, t0, t1);
    *ray = {to_gl(org), to_gl(dir), t0, t1};
    *weight = {1.f, 1.f, 1.f};
    return 1;
}

int sensor_direct(void* ctx, const gl_point* ref, float u1, float u2, gl_sensor_sample* out) {
    SensorSample s;
    if (!C(ctx).scene.camera.sample_toward(to_vec(ref->p), {u1, u2}, s)) return 0;
    out->at = {to_gl(s.at), {0, 0, 0}, {0, 0, 0}};
    out->wi = to_gl(s.wi);
    out->dist = s.dist;
    out->film_x = s.fx;
    out->film_y = s.fy;
    out->pdf = s.pdf;
    out->weight = {s.weight, s.weight, s.weight};
    return 1;
}

void sensor_pdf(void* ctx, gl_vec3 dir, float* pdf_pos, float* pdf_dir) {
    const Camera& cam = C(ctx).scene.camera;
    cam.pdf(cam.origin, to_vec(dir), *pdf_pos, *pdf_dir);
}
void sensor_pdf_at(void* ctx, const gl_point* origin, gl_vec3 dir, float* pdf_pos, float* pdf_dir) {
    C(ctx).scene.camera.pdf(to_vec(origin->p), to_vec(dir), *pdf_pos, *pdf_dir);
}
uint32_t sensor_flags(void* ctx) { return C(ctx).scene.camera.flags(); }

gl_point sensor_position(void* ctx) {
    const Camera& cam = C(ctx).scene.camera;
    return {to_gl(cam.origin), {0, 0, 0}, {0, 0, 0}};
}

void film_add(void* ctx, const gl_tile* tile, float fx, float fy, gl_color v) {
    C(ctx).film.add(*static_cast<Film::Block*>(tile->block), fx, fy, to_color(v));
}
void film_splat(void* ctx, float fx, float fy, gl_color v) {
    C(ctx).film.splat(fx, fy, to_color(v));
}

void sampler_start(void* ctx, gl_sampler* s, uint32_t px, uint32_t py, uint32_t i) {
    C(ctx).sampler.start(*s, px, py, i);
}
float next_1d(void* ctx, gl_sampler* s) { return C(ctx).sampler.next_1d(*s); }
void next_2d(void* ctx, gl_sampler* s, float* u1, float* u2) {
    C(ctx).sampler.next_2d(*s, *u1, *u2);
}

void parallel_for(void* ctx, uint64_t count, gl_range_fn fn, void* user) {
    RenderContext& c = C(ctx);
    parallel_for_chunks(size_t(count), c.max_threads, [&](size_t begin, size_t end) {
        _mm_setcsr(_mm_getcsr() | 0x8040); // flush denormals to zero on every worker
        uint64_t before = thread_ray_count();
        fn(user, begin, end);
        c.rays += thread_ray_count() - before;
    });
}

int cancelled(void* ctx) {
    const RenderContext& c = C(ctx);
    return (c.cancel_flag && c.cancel_flag->load()) || c.failed.load();
}

void log(void*, int level, const char* msg) {
    LogLevel l = level >= GL_LOG_ERROR  ? LogLevel::Error
                 : level == GL_LOG_WARN ? LogLevel::Warn
                 : level == GL_LOG_INFO ? LogLevel::Info
                                        : LogLevel::Debug;
    log_message(l, msg ? msg : "");
}

void report_stat(void* ctx, const char* name, double value) {
    RenderContext& c = C(ctx);
    std::lock_guard<std::mutex> lock(c.stats_mutex);
    c.stats[name ? name : "?"] = value;
}

void report_nonfinite(void* ctx, float fx, float fy, int32_t depth, const char* term, gl_color v) {
    RenderContext& c = C(ctx);
    std::lock_guard<std::mutex> lock(c.nonfinite_mutex);
    if (c.nonfinite_reports++ >= RenderContext::kNonfiniteKept) return;
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "non-finite sample at pixel (%d, %d): integrator '%s', path depth %d, term "
                  "'%s', value (%g, %g, %g)",
                  int(std::floor(fx)), int(std::floor(fy)), c.integrator.c_str(), int(depth),
                  term ? term : "?", double(v.r), double(v.g), double(v.b));
    c.nonfinite_samples.push_back(buf);
}

int surface_sample(void* ctx, float u_pick, float u1, float u2, gl_point* out, double* total_area) {
    const Scene& sc = C(ctx).scene;
    if (sc.shapes.empty() || !(sc.shape_area.total > 0)) return 0;
    float pmf, u_rest;
    size_t i = sc.shape_area.sample(u_pick, &pmf, &u_rest);
    const Shape& s = sc.shapes[i];
    *out = s.kind == Shape::Kind::Instance ? sample_instance_point(sc, s, Vec2(u1, u2), u_rest)
                                           : sample_shape_point(s, Vec2(u1, u2), u_rest, nullptr);
    if (total_area) *total_area = sc.shape_area.total;
    return 1;
}

int32_t aux_image(void* ctx, const char* name) {
    return C(ctx).film.aux_image(name ? name : "aux");
}
void aux_splat(void* ctx, int32_t image, float fx, float fy, gl_color v) {
    C(ctx).film.aux_splat(image, fx, fy, to_color(v));
}

} // namespace

RenderContext::RenderContext(const Scene& s, const Accel& a, Film& f, const Sampler& smp,
                             uint32_t spp, const std::atomic<bool>* cancel)
    : scene(s), accel(a), film(f), sampler(smp), cancel_flag(cancel),
      lanes(make_lane_tables(s, smp.independent())) {
    gl_host_api& h = api;
    h.version = GILAB_API_VERSION;
    h.struct_size = sizeof(gl_host_api);
    h.ctx = this;
    h.intersect = intersect;
    h.occluded = occluded;
    h.intersect_n = intersect_n;
    h.intersect_coherent_n = intersect_coherent_n;
    h.occluded_n = occluded_n;
    h.scene_bounds = scene_bounds;
    h.emitter_count = uint32_t(s.emitters.size());
    h.emitter_sample_direct = sample_direct;
    h.emitter_pdf_direct = pdf_direct;
    h.emitter_eval = eval_emitter;
    h.environment_eval = eval_env;
    h.emitter_sample_ray = sample_ray;
    h.emitter_pdf_ray = pdf_ray;
    h.emitter_pmf = pmf;
    h.emitter_flags = flags;
    h.bsdf_eval = eval_bsdf;
    h.bsdf_sample = sample_bsdf;
    h.bsdf_pdf = pdf_bsdf;
    h.bsdf_eval_pdf = eval_pdf_bsdf;
    h.bsdf_albedo = albedo;
    h.bsdf_is_diffuse = is_diffuse;
    h.bsdf_flags = flags_bsdf;
    h.bsdf_eta = eta_bsdf;
    h.film_width = uint32_t(f.width());
    h.film_height = uint32_t(f.height());
    h.samples_per_pixel = spp;
    h.camera_ray = camera_ray;
    h.sensor_sample_direct = sensor_direct;
    h.sensor_pdf = sensor_pdf;
    h.sensor_position = sensor_position;
    h.sensor_flags = sensor_flags;
    h.sensor_pdf_at = sensor_pdf_at;
    h.bsdf_bound = bound_bsdf;
    h.film_add = film_add;
    h.film_splat = film_splat;
    h.sampler_start = sampler_start;
    h.sampler_next_1d = next_1d;
    h.sampler_next_2d = next_2d;
    h.parallel_for = parallel_for;
    h.cancelled = cancelled;
    h.log = log;
    h.report_stat = report_stat;
    h.aux_image = aux_image;
    h.aux_splat = aux_splat;
    h.report_nonfinite = report_nonfinite;
    h.surface_sample = surface_sample;
    install_lanes_queries(h);
    install_medium_queries(h, s);
}

} // namespace gilab
