/* SPDX-License-Identifier: Apache-2.0 */
/* `ao_c`: ambient occlusion in plain C11 against gilab_api.h alone: proof that the plugin
 * boundary is C. The same estimator as the C++ example: a camera ray's hit takes the fraction
 * of `samples` cosine-weighted directions around its shading normal that travel
 * `max_distance` (the scene's diameter by default) without hitting anything. */
#include <gilab/gilab_api.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define EXPORT __attribute__((visibility("default")))

typedef struct ao {
    const gl_host_api* host;
    int samples;
    float max_distance;
} ao;

static const gl_param_def params[] = {
    {"samples", GL_PARAM_INT, "1", 1, 1e6, "Occlusion rays per camera ray."},
    {"max_distance", GL_PARAM_FLOAT, "-1", -1, 1e30,
     "Occluders farther than this do not count; -1: the scene's diameter."},
};

static void* create(const gl_host_api* host, const gl_param_set* set, gl_error_sink* err) {
    ao* self = calloc(1, sizeof *self);
    if (!self) {
        err->set(err->ctx, "ao_c: out of memory");
        return NULL;
    }
    self->host = host;
    self->samples = 1;
    self->max_distance = -1.f;
    for (uint32_t i = 0; i < set->count; ++i) {
        const gl_param_value* v = &set->values[i];
        if (strcmp(v->name, "samples") == 0) self->samples = (int)v->i;
        if (strcmp(v->name, "max_distance") == 0) self->max_distance = (float)v->f;
    }
    if (self->max_distance <= 0.f) {
        gl_vec3 lo, hi;
        host->scene_bounds(host->ctx, &lo, &hi);
        float dx = hi.x - lo.x, dy = hi.y - lo.y, dz = hi.z - lo.z;
        self->max_distance = sqrtf(dx * dx + dy * dy + dz * dz);
    }
    return self;
}

/* Cosine-weighted direction around unit n (concentric disk, then an orthonormal basis). */
static gl_vec3 cosine_direction(gl_vec3 n, float u1, float u2) {
    const float pi = 3.14159265358979f;
    float x = 2.f * u1 - 1.f, y = 2.f * u2 - 1.f, r = 0.f, phi = 0.f;
    if (x != 0.f || y != 0.f) {
        if (fabsf(x) > fabsf(y)) {
            r = x;
            phi = (pi / 4.f) * (y / x);
        } else {
            r = y;
            phi = pi / 2.f - (pi / 4.f) * (x / y);
        }
    }
    float dx = r * cosf(phi), dy = r * sinf(phi);
    float dz = sqrtf(fmaxf(0.f, 1.f - dx * dx - dy * dy));
    float sign = copysignf(1.f, n.z), a = -1.f / (sign + n.z), b = n.x * n.y * a;
    gl_vec3 s = {1.f + sign * n.x * n.x * a, sign * b, -sign * n.x};
    gl_vec3 t = {b, sign + n.y * n.y * a, -n.y};
    gl_vec3 w = {s.x * dx + t.x * dy + n.x * dz, s.y * dx + t.y * dy + n.y * dz,
                 s.z * dx + t.z * dy + n.z * dz};
    return w;
}

static int render_tile(void* p, const gl_tile* tile, uint32_t first, uint32_t count,
                       gl_error_sink* err) {
    (void)err;
    const ao* self = p;
    const gl_host_api* h = self->host;
    for (uint32_t y = tile->y0; y < tile->y1; ++y)
        for (uint32_t x = tile->x0; x < tile->x1; ++x)
            for (uint32_t s = first; s < first + count; ++s) {
                if (h->cancelled(h->ctx)) return GL_CANCELLED;
                gl_sampler smp;
                float u1, u2, l1, l2;
                h->sampler_start(h->ctx, &smp, x, y, s);
                h->sampler_next_2d(h->ctx, &smp, &u1, &u2);
                h->sampler_next_2d(h->ctx, &smp, &l1, &l2);
                float fx = (float)x + u1, fy = (float)y + u2;
                gl_ray ray;
                gl_color weight, value = {0.f, 0.f, 0.f};
                gl_hit hit;
                if (h->camera_ray(h->ctx, fx, fy, l1, l2, &ray, &weight) &&
                    h->intersect(h->ctx, &ray, &hit)) {
                    gl_point from = {hit.p, hit.ng, hit.p_error};
                    int open = 0;
                    for (int i = 0; i < self->samples; ++i) {
                        h->sampler_next_2d(h->ctx, &smp, &u1, &u2);
                        gl_vec3 w = cosine_direction(hit.ns, u1, u2);
                        float d = self->max_distance;
                        gl_point to = {{hit.p.x + d * w.x, hit.p.y + d * w.y, hit.p.z + d * w.z},
                                       {0, 0, 0},
                                       {0, 0, 0}};
                        if (!h->occluded(h->ctx, &from, &to)) ++open;
                    }
                    float f = (float)open / (float)self->samples;
                    value.r = weight.r * f;
                    value.g = weight.g * f;
                    value.b = weight.b * f;
                }
                h->film_add(h->ctx, tile, fx, fy, value);
            }
    return GL_OK;
}

static void destroy(void* self) { free(self); }

static const gl_integrator_desc desc = {
    "ao_c",      "Ambient occlusion (the out-of-tree C example).",
    params,      sizeof params / sizeof params[0],
    create,      NULL,
    render_tile, destroy,
    NULL};

EXPORT uint32_t gilab_plugin_api_version(void) { return GILAB_API_VERSION; }

EXPORT int gilab_plugin_register(gl_registry* reg) {
    return reg->register_integrator(reg->ctx, &desc);
}
