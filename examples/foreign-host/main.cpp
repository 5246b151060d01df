// SPDX-License-Identifier: Apache-2.0
// gilab_foreign_host: a minimal renderer that implements gl_host_api on its own (brute-force
// ray-triangle tests over a hard-coded copy of scenes/cornell-box.xml), loads an integrator
// plugin binary and writes the mean and per-pixel variance of its image.
//   gilab_foreign_host PLUGIN.so INTEGRATOR OUT.bin RES SPP MAX_DEPTH
// OUT.bin: "GLFH" uint32 width, uint32 height, then width*height*(3 means, 3 variances) floats.
#include <gilab/gilab_api.h>
#include <gilab/math.hpp>
#include <gilab/sampling.hpp>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat4x4.hpp>

#include <dlfcn.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

using namespace gilab;

namespace {

struct Tri {
    Vec3 p0, p1, p2, n;
    int bsdf;
    int emitter;
};

struct World {
    std::vector<Tri> tris;
    std::vector<Color> albedo;
    Color light_radiance{17.f, 12.f, 4.f};
    std::vector<int> light_tris;
    float light_area = 0.f;
    // camera
    Vec3 origin{0.f, 1.f, 3.8f}, left, up, forward;
    float tan_y = std::tan(glm::radians(20.f)), tan_x = tan_y;
    int res = 32;
    uint32_t spp = 64;
    // film: per pixel sum rgb, sum of squares rgb, count
    std::vector<double> film;
};

World g;

void add_quad(const glm::mat4& m, Vec3 a, Vec3 b, Vec3 c, Vec3 d, int bsdf, int emitter) {
    auto tf = [&](Vec3 p) { return Vec3(m * glm::vec4(p, 1.f)); };
    Vec3 q[4] = {tf(a), tf(b), tf(c), tf(d)};
    for (int k = 0; k < 2; ++k) {
        Tri t{q[0], q[1 + k], q[2 + k], {}, bsdf, emitter};
        t.n = glm::normalize(glm::cross(t.p1 - t.p0, t.p2 - t.p0));
        if (emitter >= 0) {
            g.light_tris.push_back(int(g.tris.size()));
            g.light_area += 0.5f * glm::length(glm::cross(t.p1 - t.p0, t.p2 - t.p0));
        }
        g.tris.push_back(t);
    }
}

void rectangle(const glm::mat4& m, int bsdf, int emitter = -1) {
    add_quad(m, {-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}, bsdf, emitter);
}

void cube(const glm::mat4& m, int bsdf) {
    for (int axis = 0; axis < 3; ++axis)
        for (int side = -1; side <= 1; side += 2) {
            Vec3 n(0.f), a(0.f), b(0.f);
            n[axis] = float(side);
            a[(axis + 1) % 3] = 1.f;
            b[(axis + 2) % 3] = 1.f;
            if (side < 0) std::swap(a, b);
            add_quad(m, n - a - b, n + a - b, n + a + b, n - a + b, bsdf, -1);
        }
}

glm::mat4 T(Vec3 t) { return glm::translate(glm::mat4(1.f), t); }
glm::mat4 R(Vec3 axis, float deg) { return glm::rotate(glm::mat4(1.f), glm::radians(deg), axis); }
glm::mat4 S(Vec3 s) { return glm::scale(glm::mat4(1.f), s); }

void build_scene() {
    g.albedo = {
        {0.725f, 0.71f, 0.68f}, {0.63f, 0.065f, 0.05f}, {0.14f, 0.45f, 0.091f}, {0.f, 0.f, 0.f}};
    Vec3 X(1, 0, 0), Y(0, 1, 0);
    rectangle(R(X, -90), 0);
    rectangle(T({0, 2, 0}) * R(X, 90), 0);
    rectangle(T({0, 1, -1}), 0);
    rectangle(T({-1, 1, 0}) * R(Y, 90), 1);
    rectangle(T({1, 1, 0}) * R(Y, -90), 2);
    cube(T({-0.35f, 0.6f, -0.3f}) * R(Y, 20) * S({0.3f, 0.6f, 0.3f}), 0);
    cube(T({0.35f, 0.3f, 0.3f}) * R(Y, -17) * S(Vec3(0.3f)), 0);
    rectangle(T({0, 1.98f, 0}) * R(X, 90) * S(Vec3(0.25f)), 3, 0);
    g.forward = glm::normalize(Vec3(0, 1, 0) - g.origin);
    g.left = glm::normalize(glm::cross(Vec3(0, 1, 0), g.forward));
    g.up = glm::cross(g.forward, g.left);
}

// ---- scene queries: brute force ----
bool hit_tri(const Tri& t, Vec3 o, Vec3 d, float tmin, float tmax, float& tt, float& b1,
             float& b2) {
    Vec3 e1 = t.p1 - t.p0, e2 = t.p2 - t.p0, pv = glm::cross(d, e2);
    float det = glm::dot(e1, pv);
    if (std::abs(det) < 1e-12f) return false;
    float inv = 1.f / det;
    Vec3 tv = o - t.p0;
    b1 = glm::dot(tv, pv) * inv;
    if (b1 < 0.f || b1 > 1.f) return false;
    Vec3 qv = glm::cross(tv, e1);
    b2 = glm::dot(d, qv) * inv;
    if (b2 < 0.f || b1 + b2 > 1.f) return false;
    tt = glm::dot(e2, qv) * inv;
    return tt > tmin && tt < tmax;
}

void fill(const Tri& t, float b1, float b2, float tt, gl_hit* h, uint32_t prim) {
    Vec3 p = (1.f - b1 - b2) * t.p0 + b1 * t.p1 + b2 * t.p2;
    float m = std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z), 1.f});
    h->p = to_gl(p);
    h->p_error = to_gl(Vec3(m * 2e-6f));
    h->ng = h->ns = to_gl(t.n);
    h->u = b1;
    h->v = b2;
    h->t = tt;
    h->bsdf = t.bsdf;
    h->emitter = t.emitter;
    h->shape = 0;
    h->prim = prim;
}

int intersect(void*, const gl_ray* r, gl_hit* h) {
    float best = r->tmax, b1b = 0, b2b = 0;
    int idx = -1;
    for (size_t i = 0; i < g.tris.size(); ++i) {
        float t, b1, b2;
        if (hit_tri(g.tris[i], to_vec(r->org), to_vec(r->dir), r->tmin, best, t, b1, b2)) {
            best = t;
            idx = int(i);
            b1b = b1;
            b2b = b2;
        }
    }
    if (idx < 0) return 0;
    fill(g.tris[idx], b1b, b2b, best, h, uint32_t(idx));
    return 1;
}

Vec3 offset(const gl_point& a, Vec3 toward) {
    Vec3 n = to_vec(a.n);
    if (glm::dot(n, n) == 0.f) return to_vec(a.p);
    return offset_ray_origin(to_vec(a.p), to_vec(a.p_error), n, toward - to_vec(a.p));
}

int occluded(void*, const gl_point* a, const gl_point* b) {
    Vec3 oa = offset(*a, to_vec(b->p)), ob = offset(*b, oa);
    Vec3 d = ob - oa;
    for (const Tri& t : g.tris) {
        float tt, b1, b2;
        if (hit_tri(t, oa, d, 0.f, 1.f - 1e-4f, tt, b1, b2)) return 1;
    }
    return 0;
}

void intersect_n(void* c, const gl_ray* r, gl_hit* h, int32_t* hit, uint32_t n) {
    for (uint32_t i = 0; i < n; ++i)
        hit[i] = intersect(c, &r[i], &h[i]);
}
void occluded_n(void* c, const gl_point* a, const gl_point* b, int32_t* o, uint32_t n) {
    for (uint32_t i = 0; i < n; ++i)
        o[i] = occluded(c, &a[i], &b[i]);
}
// Interface 12's media: this world is vacuum, so every ray keeps its (absent) medium, nothing
// scatters on the way, and transmittance is visibility.
int32_t no_medium(void*) { return -1; }
int32_t emitter_medium(void*, int32_t) { return -1; }
int32_t medium_after(void*, const gl_hit*, gl_vec3, int32_t current) { return current; }
uint32_t medium_flags(void*, int32_t) { return 0u; }
int medium_sample(void*, int32_t, const gl_ray* ray, gl_sampler*, gl_medium_sample* out) {
    *out = {};
    out->t = ray->tmax;
    out->weight = {1.f, 1.f, 1.f};
    return 0;
}
gl_color medium_transmittance(void*, int32_t, const gl_ray*, gl_sampler*) { return {1, 1, 1}; }
gl_color transmittance(void* c, const gl_point* a, const gl_point* b, int32_t, gl_sampler*) {
    float v = occluded(c, a, b) ? 0.f : 1.f;
    return {v, v, v};
}
gl_color null_transmission(void*, const gl_hit*, gl_vec3) { return {0, 0, 0}; } // all diffuse
int phase_sample(void*, int32_t, gl_vec3, float, float, float, gl_vec3*, float*) { return 0; }
float phase_eval(void*, int32_t, gl_vec3, gl_vec3) { return 0.f; }

void bounds(void*, gl_vec3* lo, gl_vec3* hi) {
    *lo = {-1, 0, -1};
    *hi = {1, 2, 1};
}

// ---- the one area light, sampled uniformly by area ----
gl_point light_point(float u_tri, Vec2 u) {
    const Tri& t = g.tris[g.light_tris[u_tri < 0.5f ? 0 : 1]];
    Vec2 b = square_to_uniform_triangle(u);
    Vec3 p = (1.f - b.x - b.y) * t.p0 + b.x * t.p1 + b.y * t.p2;
    return {to_gl(p), to_gl(t.n), to_gl(Vec3(4e-6f))};
}

int sample_direct(void*, const gl_point* ref, float u_pick, float u1, float u2,
                  gl_emitter_sample* s) {
    gl_point at = light_point(u_pick, {u1, u2});
    Vec3 d = to_vec(at.p) - to_vec(ref->p);
    float dist = glm::length(d);
    Vec3 wi = d / dist;
    float c = -glm::dot(to_vec(at.n), wi);
    if (c <= 0.f) return 0;
    s->at = at;
    s->wi = to_gl(wi);
    s->dist = dist;
    s->pdf = dist * dist / (g.light_area * c);
    s->radiance = to_gl_color(g.light_radiance);
    s->weight = to_gl_color(g.light_radiance / s->pdf);
    s->emitter = 0;
    s->flags = GL_EMITTER_SURFACE;
    return 1;
}
float pdf_direct(void*, int32_t e, const gl_point* ref, const gl_point* at) {
    if (e != 0) return 0.f;
    Vec3 d = to_vec(at->p) - to_vec(ref->p);
    float dist = glm::length(d);
    float c = -glm::dot(to_vec(at->n), d / dist);
    return c > 0.f ? dist * dist / (g.light_area * c) : 0.f;
}
gl_color emitter_eval(void*, int32_t e, const gl_hit* h, gl_vec3 w) {
    if (e != 0 || glm::dot(to_vec(h->ng), to_vec(w)) <= 0.f) return {0, 0, 0};
    return to_gl_color(g.light_radiance);
}
gl_color env(void*, gl_vec3, int32_t* e) {
    *e = -1;
    return {0, 0, 0};
}
int sample_ray(void*, float up, float u1, float u2, float u3, float u4, gl_emitter_ray* r) {
    r->origin = light_point(up, {u1, u2});
    Vec3 local = square_to_cosine_hemisphere({u3, u4});
    r->dir = to_gl(Frame(to_vec(r->origin.n)).to_world(local));
    r->pdf_pos = 1.f / g.light_area;
    r->pdf_dir = local.z * kInvPi;
    r->pmf = 1.f;
    r->le = to_gl_color(g.light_radiance);
    r->weight = to_gl_color(g.light_radiance * kPi * g.light_area);
    r->emitter = 0;
    r->flags = GL_EMITTER_SURFACE;
    return local.z > 0.f;
}
void pdf_ray(void*, int32_t, const gl_point* at, gl_vec3 dir, float* pp, float* pd) {
    *pp = 1.f / g.light_area;
    *pd = std::max(0.f, glm::dot(to_vec(at->n), to_vec(dir))) * kInvPi;
}
float pmf(void*, int32_t e) { return e == 0 ? 1.f : 0.f; }
uint32_t eflags(void*, int32_t e) { return e == 0 ? uint32_t(GL_EMITTER_SURFACE) : 0u; }

// ---- one-sided diffuse ----
bool front(const gl_hit* h, Vec3 w) { return glm::dot(to_vec(h->ng), w) > 0.f; }
gl_color bsdf_eval(void*, const gl_hit* h, gl_vec3 wo, gl_vec3 wi, int) {
    if (!front(h, to_vec(wo)) || !front(h, to_vec(wi))) return {0, 0, 0};
    return to_gl_color(g.albedo[h->bsdf] * kInvPi * glm::dot(to_vec(wi), to_vec(h->ng)));
}
int bsdf_sample(void*, const gl_hit* h, gl_vec3 wo, float, float u1, float u2, int,
                gl_bsdf_sample* s) {
    if (!front(h, to_vec(wo))) return 0;
    Vec3 local = square_to_cosine_hemisphere({u1, u2});
    if (local.z <= 0.f) return 0;
    s->wi = to_gl(Frame(to_vec(h->ng)).to_world(local));
    s->pdf = local.z * kInvPi;
    s->weight = to_gl_color(g.albedo[h->bsdf]);
    s->flags = GL_BSDF_DIFFUSE;
    return 1;
}
float bsdf_pdf(void*, const gl_hit* h, gl_vec3 wo, gl_vec3 wi) {
    if (!front(h, to_vec(wo)) || !front(h, to_vec(wi))) return 0.f;
    return glm::dot(to_vec(wi), to_vec(h->ng)) * kInvPi;
}
gl_color albedo(void*, const gl_hit* h) { return to_gl_color(g.albedo[h->bsdf]); }
int is_diffuse(void*, int32_t) { return 1; }

// ---- pinhole camera ----
Vec3 cam_dir(float fx, float fy) {
    float x = (1.f - 2.f * fx / g.res) * g.tan_x, y = (1.f - 2.f * fy / g.res) * g.tan_y;
    return glm::normalize(g.left * x + g.up * y + g.forward);
}
int camera_ray(void*, float fx, float fy, float, float, gl_ray* r, gl_color* w) {
    *r = {to_gl(g.origin), to_gl(cam_dir(fx, fy)), 1e-2f, 1e4f};
    *w = {1, 1, 1};
    return 1;
}
bool project(Vec3 d, float& fx, float& fy) {
    float z = glm::dot(d, g.forward);
    if (z <= 0.f) return false;
    fx = (1.f - glm::dot(d, g.left) / z / g.tan_x) * 0.5f * g.res;
    fy = (1.f - glm::dot(d, g.up) / z / g.tan_y) * 0.5f * g.res;
    return fx >= 0 && fy >= 0 && fx < g.res && fy < g.res;
}
int sensor_direct(void*, const gl_point* ref, float, float, gl_sensor_sample* s) {
    Vec3 d = g.origin - to_vec(ref->p);
    float dist = glm::length(d);
    Vec3 wi = d / dist;
    if (!project(-wi, s->film_x, s->film_y)) return 0;
    float c = glm::dot(-wi, g.forward);
    float we = 1.f / (4.f * g.tan_x * g.tan_y * c * c * c * c);
    s->at = {to_gl(g.origin), {0, 0, 0}, {0, 0, 0}};
    s->wi = to_gl(wi);
    s->dist = dist;
    s->pdf = dist * dist / c;
    s->weight = to_gl_color(Color(we / s->pdf));
    return 1;
}
void sensor_pdf(void*, gl_vec3 dir, float* pp, float* pd) {
    float fx, fy;
    Vec3 d = to_vec(dir);
    float c = glm::dot(d, g.forward);
    *pp = 1.f;
    *pd = project(d, fx, fy) ? 1.f / (4.f * g.tan_x * g.tan_y * c * c * c) : 0.f;
}
gl_point sensor_position(void*) { return {to_gl(g.origin), {0, 0, 0}, {0, 0, 0}}; }
uint32_t sensor_flags(void*) { return GL_SENSOR_DELTA_POSITION; } // a pinhole
void sensor_pdf_at(void* ctx, const gl_point*, gl_vec3 dir, float* pp, float* pd) {
    sensor_pdf(ctx, dir, pp, pd); // every ray of a pinhole leaves its one point
}

// ---- film, sampler, scheduling ----
void film_add(void*, const gl_tile*, float fx, float fy, gl_color v) {
    int x = std::min(int(fx), g.res - 1), y = std::min(int(fy), g.res - 1);
    double* p = &g.film[(size_t(y) * g.res + x) * 7];
    Color c = to_color(v);
    for (int k = 0; k < 3; ++k) {
        p[k] += c[k];
        p[3 + k] += double(c[k]) * c[k];
    }
    p[6] += 1;
}
std::vector<double> g_splat;
void film_splat(void*, float fx, float fy, gl_color v) {
    int x = int(fx), y = int(fy);
    if (x < 0 || y < 0 || x >= g.res || y >= g.res) return;
    g_splat[(size_t(y) * g.res + x) * 3 + 0] += v.r;
    g_splat[(size_t(y) * g.res + x) * 3 + 1] += v.g;
    g_splat[(size_t(y) * g.res + x) * 3 + 2] += v.b;
}

uint64_t hash64(uint64_t x) {
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
}
void sampler_start(void*, gl_sampler* s, uint32_t px, uint32_t py, uint32_t i) {
    s->words[0] = hash64((uint64_t(py) << 40) ^ (uint64_t(px) << 20) ^ i ^ 0x5eedull);
}
float next_1d(void*, gl_sampler* s) {
    s->words[0] = hash64(s->words[0]);
    return float(s->words[0] >> 40) * 0x1p-24f;
}
void next_2d(void* c, gl_sampler* s, float* a, float* b) {
    *a = next_1d(c, s);
    *b = next_1d(c, s);
}
void parallel_for(void*, uint64_t n, gl_range_fn fn, void* user) { fn(user, 0, n); }
int cancelled(void*) { return 0; }
void log(void*, int, const char* m) { std::fprintf(stderr, "%s\n", m); }
void report_stat(void*, const char*, double) {}
int32_t aux_image(void*, const char*) { return 0; }
void aux_splat(void*, int32_t, float, float, gl_color) {} // this host writes no auxiliary images
void report_nonfinite(void*, float, float, int32_t, const char*, gl_color) {}
int surface_sample(void*, float, float, float, gl_point*, double*) { return 0; } // not offered

} // namespace

int main(int argc, char** argv) {
    if (argc != 7) {
        std::fprintf(stderr, "usage: %s PLUGIN.so INTEGRATOR OUT.bin RES SPP MAX_DEPTH\n", argv[0]);
        return 2;
    }
    g.res = std::atoi(argv[4]);
    g.spp = uint32_t(std::atoi(argv[5]));
    long max_depth = std::atol(argv[6]);
    build_scene();
    g.film.assign(size_t(g.res) * g.res * 7, 0.0);
    g_splat.assign(size_t(g.res) * g.res * 3, 0.0);

    void* lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        std::fprintf(stderr, "cannot load %s: %s\n", argv[1], dlerror());
        return 1;
    }
    auto version =
        reinterpret_cast<gl_plugin_api_version_fn>(dlsym(lib, "gilab_plugin_api_version"));
    auto reg_fn = reinterpret_cast<gl_plugin_register_fn>(dlsym(lib, "gilab_plugin_register"));
    // A plugin built for this interface version or an older one (it reads a prefix of the
    // table); one built for a newer version would read past its end.
    uint32_t v = version ? version() : 0;
    if (!reg_fn || v < 1 || v > GILAB_API_VERSION) {
        std::fprintf(stderr, "%s is not a gilab plugin of interface version 1 to %u\n", argv[1],
                     GILAB_API_VERSION);
        return 1;
    }
    struct Found {
        const char* want;
        const gl_integrator_desc* desc;
    } found{argv[2], nullptr};
    gl_registry reg{&found, [](void* c, const gl_integrator_desc* d) {
                        auto* f = static_cast<Found*>(c);
                        if (std::strcmp(d->name, f->want) == 0) f->desc = d;
                        return int(GL_OK);
                    }};
    if (reg_fn(&reg) != GL_OK || !found.desc) {
        std::fprintf(stderr, "%s does not provide integrator %s\n", argv[1], argv[2]);
        return 1;
    }
    const gl_integrator_desc& d = *found.desc;

    // Every schema parameter at its default, max_depth from the command line.
    std::vector<gl_param_value> values(d.param_count);
    for (uint32_t i = 0; i < d.param_count; ++i) {
        const gl_param_def& p = d.params[i];
        gl_param_value& v = values[i];
        v.name = p.name;
        v.type = p.type;
        v.s = p.default_value;
        v.i = p.type == GL_PARAM_BOOL ? std::strcmp(p.default_value, "true") == 0
                                      : std::atoll(p.default_value);
        v.f = std::atof(p.default_value);
        if (std::strcmp(p.name, "max_depth") == 0) v.i = max_depth;
    }
    gl_param_set params{values.data(), uint32_t(values.size())};

    gl_host_api h{};
    h.version = GILAB_API_VERSION;
    h.struct_size = sizeof h;
    h.intersect = intersect;
    h.occluded = occluded;
    h.intersect_n = intersect_n;
    h.occluded_n = occluded_n;
    h.scene_bounds = bounds;
    h.emitter_count = 1;
    h.emitter_sample_direct = sample_direct;
    h.emitter_pdf_direct = pdf_direct;
    h.emitter_eval = emitter_eval;
    h.environment_eval = env;
    h.emitter_sample_ray = sample_ray;
    h.emitter_pdf_ray = pdf_ray;
    h.emitter_pmf = pmf;
    h.emitter_flags = eflags;
    h.bsdf_eval = bsdf_eval;
    h.bsdf_sample = bsdf_sample;
    h.bsdf_pdf = bsdf_pdf;
    h.bsdf_albedo = albedo;
    h.bsdf_is_diffuse = is_diffuse;
    h.film_width = h.film_height = uint32_t(g.res);
    h.samples_per_pixel = g.spp;
    h.camera_ray = camera_ray;
    h.sensor_sample_direct = sensor_direct;
    h.sensor_pdf = sensor_pdf;
    h.sensor_position = sensor_position;
    h.sensor_flags = sensor_flags;
    h.sensor_pdf_at = sensor_pdf_at;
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
    h.medium_count = 0;
    h.sensor_medium = no_medium;
    h.emitter_medium = emitter_medium;
    h.medium_after = medium_after;
    h.medium_flags = medium_flags;
    h.medium_sample = medium_sample;
    h.medium_transmittance = medium_transmittance;
    h.transmittance = transmittance;
    h.bsdf_null_transmission = null_transmission;
    h.phase_sample = phase_sample;
    h.phase_eval = phase_eval;

    std::string err;
    gl_error_sink sink{&err, [](void* c, const char* m) { *static_cast<std::string*>(c) = m; }};
    void* self = d.create(&h, &params, &sink);
    if (!self || (d.preprocess && d.preprocess(self, &sink) != GL_OK)) {
        std::fprintf(stderr, "integrator failed: %s\n", err.c_str());
        return 1;
    }
    for (int y = 0; y < g.res; y += 16)
        for (int x = 0; x < g.res; x += 16) {
            gl_tile t{uint32_t(x),
                      uint32_t(y),
                      uint32_t(std::min(x + 16, g.res)),
                      uint32_t(std::min(y + 16, g.res)),
                      0,
                      nullptr};
            if (d.render_tile(self, &t, 0, g.spp, &sink) != GL_OK) {
                std::fprintf(stderr, "render failed: %s\n", err.c_str());
                return 1;
            }
        }
    d.destroy(self);

    FILE* f = std::fopen(argv[3], "wb");
    if (!f) return 1;
    uint32_t w = uint32_t(g.res);
    std::fwrite("GLFH", 1, 4, f);
    std::fwrite(&w, 4, 1, f);
    std::fwrite(&w, 4, 1, f);
    for (size_t i = 0; i < size_t(g.res) * g.res; ++i) {
        const double* p = &g.film[i * 7];
        float out[6];
        for (int k = 0; k < 3; ++k) {
            double n = std::max(p[6], 1.0), mean = p[k] / n;
            double var = std::max(0.0, p[3 + k] / n - mean * mean) * n / std::max(n - 1, 1.0);
            out[k] = float(mean + g_splat[i * 3 + k] / g.spp);
            out[3 + k] = float(var / n);
        }
        std::fwrite(out, sizeof(float), 6, f);
    }
    std::fclose(f);
    return 0;
}
