/* SPDX-License-Identifier: Apache-2.0 */
/* gilab host interface: the C ABI between the gilab host and integrator plugins.
 *
 * Only C types cross this boundary. A plugin library exports two functions:
 *   uint32_t gilab_plugin_api_version(void);           -- the GILAB_API_VERSION it was built with
 *   int      gilab_plugin_register(gl_registry* reg);  -- registers its integrators
 * The host calls the first, refuses the library when it was built for a newer interface than
 * the host's own (or for none), and only then calls the second. No exception may leave a
 * plugin function: errors are returned as status codes with a message written through
 * gl_host_api::set_error.
 *
 * Conventions
 *   - Colors are linear Rec.709 RGB. Directions are unit vectors in world space.
 *   - "wo" points away from a surface toward where light goes (the viewer for radiance
 *     transport); "wi" points away from the surface toward where light comes from.
 *   - bsdf_eval returns f(wo, wi) * |cos(wi, shading normal)|; with GL_MODE_IMPORTANCE it
 *     includes the adjoint shading-normal correction, so bidirectional methods stay consistent.
 *   - Film coordinates are continuous raster positions: (0,0) is the top-left corner of the
 *     image, (width, height) the bottom-right one.
 *   - Index handles: -1 means "none".
 *
 * Interface version history
 *   1  first version: scene queries (single and batched), emitters, BSDFs, sensor, film,
 *      sampler, tile scheduling, logging.
 *   2  auxiliary images (aux_image, aux_splat), e.g. bdpt's per-strategy images.
 *   3  report_nonfinite: where a non-finite contribution arose (pixel, path depth, term),
 *      for `gilab render --debug-nan`; surface_sample: area-uniform points on the scene
 *      (imperfect shadow maps); gl_integrator_desc.scene_changed, for animations.
 *   4  intersect_coherent_n: batched closest hits for rays known to be coherent (traced as
 *      packets), e.g. a shadow map's texels.
 *   5  bsdf_eval_pdf: bsdf_eval and the densities of both directions in one query, for
 *      integrators that weight by MIS (path's next-event estimation, bdpt's connections).
 *   6  bsdf_flags: the lobes a hit's BSDF has (diffuse, glossy, delta), so that an integrator
 *      knows whether a vertex can be connected to (any non-delta lobe) before it samples.
 *      BSDFs are no longer all diffuse: conductors, dielectrics, plastics, masks... whose
 *      delta lobes bsdf_sample reports in gl_bsdf_sample.flags (pdf: the lobe's probability).
 *   7  GL_BSDF_TRANSMISSION in bsdf_flags: a non-delta lobe transmits (bsdf_eval can be
 *      non-zero with wo and wi on opposite sides), so that a VPL on a rough glass knows it
 *      lights both sides. Hosts before 7 do not set it: Host::bsdf_flags then assumes it for
 *      every BSDF that is not diffuse only.
 *   8  thin-lens and orthographic sensors: sensor_flags (GL_SENSOR_DELTA_POSITION for a pinhole,
 *      GL_SENSOR_DELTA_DIRECTION for an orthographic view, which no scene point can be
 *      connected to: sensor_sample_direct then returns 0), and sensor_pdf_at, the densities of
 *      a camera ray from a given origin on the lens or film plane (sensor_pdf answers for rays
 *      from the lens centre). camera_ray reads the lens sample. Hosts refuse plugins built
 *      before 8 on a scene whose sensor is not a pinhole.
 *   9  bsdf_bound: an upper bound on f |cos| over a cone of directions, for the light tree of
 *      lightcuts at glossy receivers (diffuse, rough conductors and plastics; blends, masks
 *      and twosided of them). Hosts before 9 offer none: Host::bsdf_bound returns -1.
 *  10  lanes: the queries of a path vertex over structure-of-arrays batches (gl_lanes), so that
 *      an integrator can run up to GL_LANES paths in lockstep and the host answer each query
 *      with code vectorized over them: trace_lanes, sampler_next_lanes, emitter_sample_lanes,
 *      emitter_hit_lanes, bsdf_eval_pdf_lanes, bsdf_sample_lanes, occluded_lanes. Each answers
 *      lane i as the per-path query would; NULL when the host does not offer them.
 *  11  camera_lanes: the first vertex of up to GL_LANES samples (gl_pixel_lanes), as the
 *      per-path sampler_start, sampler_next_2d and camera_ray make it; film_add_lanes, their
 *      values into the film in lane order. NULL when not offered.
 *  12  participating media: medium_count, the media of the sensor, of emitters and on either
 *      side of a surface (medium_after), distance sampling (medium_sample, delta tracking),
 *      transmittance along a segment inside one medium and between two points through any
 *      number of index-matched boundaries (transmittance), phase functions (phase_sample,
 *      phase_eval), and GL_BSDF_NULL: a delta lobe that leaves the direction unchanged (null,
 *      a thin dielectric's transmission, a mask's transparency), which shadow rays in media
 *      cross weighted by bsdf_null_transmission. Media are handles 0..medium_count-1; -1 is
 *      vacuum. Hosts refuse a scene with media for plugins built before 12.
 *  13  media over lanes: medium_sample_lanes, phase_sample_lanes, phase_eval_lanes and
 *      transmittance_lanes answer lane i as medium_sample, phase_sample, phase_eval and
 *      transmittance answer one path (gl_medium_lanes), so that volumetric paths step in
 *      lockstep as surface paths do. NULL when not offered.
 *  14  bsdf_eta: the relative index of refraction a pair of directions crosses (Mitsuba's
 *      BSDFSample::eta), which Russian roulette multiplies out of the throughput (squared)
 *      as Mitsuba does, so that a path inside glass is not ended for the radiance's 1/eta^2.
 * The table only grows at its end, so a host runs plugins built for any version from 1 to its
 * own; a plugin built for a newer host is refused.
 */
#ifndef GILAB_API_H
#define GILAB_API_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define GILAB_API_VERSION 14u

typedef struct gl_vec3 {
    float x, y, z;
} gl_vec3;

typedef struct gl_color {
    float r, g, b;
} gl_color;

typedef struct gl_ray {
    gl_vec3 org;
    gl_vec3 dir; /* need not be unit length for batched occlusion; unit for intersect */
    float tmin, tmax;
} gl_ray;

/* A point a ray can be spawned from or aimed at, with its floating-point error bound.
 * n is the geometric normal (zero for points that are not on a surface: point lights, pinhole). */
typedef struct gl_point {
    gl_vec3 p;
    gl_vec3 n;
    gl_vec3 p_error;
} gl_point;

typedef struct gl_hit {
    gl_vec3 p;       /* position, computed from barycentrics */
    gl_vec3 p_error; /* conservative absolute error bound of p, per component */
    gl_vec3 ng;      /* unit geometric normal (after flip_normals) */
    gl_vec3 ns;      /* unit shading normal */
    float u, v;      /* texture coordinates */
    float t;         /* ray parameter of the hit */
    int32_t bsdf;    /* BSDF handle or -1 */
    int32_t emitter; /* area emitter handle or -1 */
    uint32_t shape, prim;
} gl_hit;

enum gl_emitter_flags {
    GL_EMITTER_DELTA_POSITION = 1u,  /* point, spot */
    GL_EMITTER_DELTA_DIRECTION = 2u, /* directional */
    GL_EMITTER_INFINITE = 4u,        /* constant environment, directional */
    GL_EMITTER_SURFACE = 8u          /* area emitter on a shape */
};

/* Direct (next-event) sample of an emitter seen from a reference point. */
typedef struct gl_emitter_sample {
    gl_point at;       /* point on the emitter (p at distance `dist` for infinite emitters) */
    gl_vec3 wi;        /* unit direction from the reference point toward the emitter */
    float dist;        /* distance to `at`; large finite value for infinite emitters */
    gl_color radiance; /* radiance (or intensity / r^2 for delta emitters) arriving along -wi */
    gl_color weight;   /* radiance / pdf: the estimator's factor, pmf included */
    float pdf;         /* solid-angle pdf including the emitter pick pmf; pmf alone for deltas */
    int32_t emitter;
    uint32_t flags;
} gl_emitter_sample;

/* A ray leaving an emitter, for light paths. */
typedef struct gl_emitter_ray {
    gl_point origin;
    gl_vec3 dir;
    gl_color weight; /* Le * |cos| / (pmf * pdf_pos * pdf_dir): flux carried by the sample */
    gl_color le;     /* emitted radiance (intensity for delta-position emitters) */
    float pdf_pos;   /* area density of the origin (delta emitters: 1) */
    float pdf_dir;   /* solid-angle density of dir (delta-direction emitters: 1) */
    float pmf;       /* probability of picking this emitter */
    int32_t emitter;
    uint32_t flags;
} gl_emitter_ray;

enum gl_transport_mode { GL_MODE_RADIANCE = 0, GL_MODE_IMPORTANCE = 1 };

enum gl_bsdf_flags {
    GL_BSDF_DIFFUSE = 1u,
    GL_BSDF_GLOSSY = 2u,
    GL_BSDF_DELTA = 4u,
    GL_BSDF_TRANSMISSION = 8u /* v7: a non-delta lobe transmits; not a lobe of its own */
};
#define GL_BSDF_SMOOTH (GL_BSDF_DIFFUSE | GL_BSDF_GLOSSY) /* lobes eval and pdf see */

/* v12: a delta lobe that leaves the direction unchanged (in gl_bsdf_sample.flags and
 * bsdf_flags, with GL_BSDF_DELTA): the surface is a boundary, not a scattering event. */
enum gl_bsdf_flags_v12 { GL_BSDF_NULL = 16u };

/* v12: what a medium is (medium_flags). */
enum gl_medium_flags {
    GL_MEDIUM_HOMOGENEOUS = 1u,    /* the same coefficients everywhere */
    GL_MEDIUM_SPECTRAL = 2u,       /* extinction differs between colour channels */
    GL_MEDIUM_SAMPLE_EMITTERS = 4u /* next-event estimation at its vertices is wanted */
};

/* v12: what medium_sample found along a ray. */
typedef struct gl_medium_sample {
    gl_vec3 p;         /* the scattering point (scattered) */
    float t;           /* its ray parameter; the ray's tmax when it passed */
    gl_color weight;   /* the throughput's factor: sigma_s Tr / pdf, or Tr / P(pass) */
    float pdf;         /* its density where closed-form (homogeneous media), else 0 */
    int32_t scattered; /* nonzero: a real scattering before tmax */
} gl_medium_sample;

/* v8: what the sensor's rays have in common (sensor_flags). */
enum gl_sensor_flags {
    GL_SENSOR_DELTA_POSITION = 1u, /* a pinhole: every ray leaves one point */
    GL_SENSOR_DELTA_DIRECTION = 2u /* orthographic: every ray has one direction */
};

typedef struct gl_bsdf_sample {
    gl_vec3 wi;
    gl_color weight; /* f * |cos| / pdf */
    float pdf;       /* solid-angle pdf of wi; for a delta lobe the probability of choosing it */
    uint32_t flags;  /* lobe that was sampled */
} gl_bsdf_sample;

/* Direct sample of the sensor seen from a scene point (light tracing, VPL splatting). */
typedef struct gl_sensor_sample {
    gl_point at; /* point on the sensor (the pinhole) */
    gl_vec3 wi;  /* unit direction from the scene point toward the sensor */
    float dist;
    float film_x, film_y; /* raster position the point projects to */
    gl_color weight;      /* We / pdf: importance over the solid-angle pdf */
    float pdf;            /* solid-angle pdf of wi seen from the scene point */
} gl_sensor_sample;

typedef struct gl_tile {
    uint32_t x0, y0, x1, y1; /* pixel rectangle [x0,x1) x [y0,y1) */
    uint32_t index;          /* tile number, stable for one film size */
    void* block;             /* host's film block for film_add; opaque */
} gl_tile;

/* Sampler state: the host owns its meaning. Plugins keep one per path on the stack. */
typedef struct gl_sampler {
    uint64_t words[4];
} gl_sampler;

enum gl_log_level { GL_LOG_DEBUG = 0, GL_LOG_INFO = 1, GL_LOG_WARN = 2, GL_LOG_ERROR = 3 };

typedef void (*gl_range_fn)(void* user, uint64_t begin, uint64_t end);

/* Everything an integrator can ask of the host. `ctx` is passed back to every function. */
/* v10: up to GL_LANES paths as structure of arrays: lane i of every array is one path. */
#define GL_LANES 256
typedef struct gl_lanes {
    uint32_t n;               /* lanes in use */
    int32_t active[GL_LANES]; /* in: nonzero where the lane is to be traced or queried */
    /* the ray: in for trace_lanes; the other queries take wo = -dir */
    float ox[GL_LANES], oy[GL_LANES], oz[GL_LANES], dx[GL_LANES], dy[GL_LANES], dz[GL_LANES];
    float tmin[GL_LANES], tmax[GL_LANES];
    /* the hit record (out of trace_lanes), as in gl_hit; found: nonzero where the ray hit */
    int32_t found[GL_LANES];
    float px[GL_LANES], py[GL_LANES], pz[GL_LANES], ex[GL_LANES], ey[GL_LANES], ez[GL_LANES];
    float ngx[GL_LANES], ngy[GL_LANES], ngz[GL_LANES], nsx[GL_LANES], nsy[GL_LANES], nsz[GL_LANES];
    float u[GL_LANES], v[GL_LANES], t[GL_LANES];
    int32_t bsdf[GL_LANES], emitter[GL_LANES];
    uint32_t shape[GL_LANES], prim[GL_LANES];
} gl_lanes;

/* v10: per lane, what gl_emitter_sample holds (ok: nonzero where the sample exists; the point
 * on the emitter as p, n, p_error) or gl_bsdf_sample (wi, weight, pdf, flags; ok). */
typedef struct gl_light_lanes {
    int32_t ok[GL_LANES];
    float wix[GL_LANES], wiy[GL_LANES], wiz[GL_LANES], dist[GL_LANES], pdf[GL_LANES];
    float wr[GL_LANES], wg[GL_LANES], wb[GL_LANES]; /* weight: radiance / pdf */
    uint32_t flags[GL_LANES];
    float px[GL_LANES], py[GL_LANES], pz[GL_LANES], nx[GL_LANES], ny[GL_LANES], nz[GL_LANES];
    float ex[GL_LANES], ey[GL_LANES], ez[GL_LANES];
} gl_light_lanes;
typedef struct gl_bsdf_lanes {
    int32_t ok[GL_LANES];
    float wix[GL_LANES], wiy[GL_LANES], wiz[GL_LANES], pdf[GL_LANES];
    float wr[GL_LANES], wg[GL_LANES], wb[GL_LANES];
    uint32_t flags[GL_LANES];
} gl_bsdf_lanes;

/* v11: the pixels and sample indices of up to GL_LANES samples, and what camera_lanes draws
 * for them: the film position (the pixel plus a next_2d) and camera_ray's weight. */
typedef struct gl_pixel_lanes {
    uint32_t x[GL_LANES], y[GL_LANES], index[GL_LANES]; /* in */
    float film_x[GL_LANES], film_y[GL_LANES];           /* out */
    float wr[GL_LANES], wg[GL_LANES], wb[GL_LANES];     /* out: 0 where no ray leaves */
} gl_pixel_lanes;

/* v13: per lane, the medium a lane's ray travels in (in) and what medium_sample_lanes found
 * along it (out), as gl_medium_sample holds it. */
typedef struct gl_medium_lanes {
    int32_t medium[GL_LANES]; /* in: the medium handle, -1 vacuum */
    int32_t scattered[GL_LANES];
    float t[GL_LANES], px[GL_LANES], py[GL_LANES], pz[GL_LANES];
    float wr[GL_LANES], wg[GL_LANES], wb[GL_LANES], pdf[GL_LANES];
} gl_medium_lanes;

typedef struct gl_host_api {
    uint32_t version; /* GILAB_API_VERSION of the host */
    uint32_t struct_size;
    void* ctx;

    /* scene queries; each returns nonzero on hit / occlusion */
    int (*intersect)(void* ctx, const gl_ray* ray, gl_hit* hit);
    /* occlusion between two points, both ends offset robustly along their normals */
    int (*occluded)(void* ctx, const gl_point* a, const gl_point* b);
    void (*intersect_n)(void* ctx, const gl_ray* rays, gl_hit* hits, int32_t* did_hit, uint32_t n);
    void (*occluded_n)(void* ctx, const gl_point* a, const gl_point* b, int32_t* occluded,
                       uint32_t n);
    void (*scene_bounds)(void* ctx, gl_vec3* lo, gl_vec3* hi);

    /* emitters */
    uint32_t emitter_count;
    int (*emitter_sample_direct)(void* ctx, const gl_point* ref, float u_pick, float u1, float u2,
                                 gl_emitter_sample* out);
    /* solid-angle pdf (pmf included) that emitter_sample_direct picks point `at` on `emitter` */
    float (*emitter_pdf_direct)(void* ctx, int32_t emitter, const gl_point* ref,
                                const gl_point* at);
    /* radiance leaving an area emitter's point `at` toward direction w */
    gl_color (*emitter_eval)(void* ctx, int32_t emitter, const gl_hit* at, gl_vec3 w);
    /* radiance arriving along a ray that left the scene in direction dir (all infinite emitters);
     * `emitter` receives the handle of the environment emitter or -1 */
    gl_color (*environment_eval)(void* ctx, gl_vec3 dir, int32_t* emitter);
    int (*emitter_sample_ray)(void* ctx, float u_pick, float u1, float u2, float u3, float u4,
                              gl_emitter_ray* out);
    /* area/solid-angle densities for a ray leaving `emitter` at `at` in direction dir */
    void (*emitter_pdf_ray)(void* ctx, int32_t emitter, const gl_point* at, gl_vec3 dir,
                            float* pdf_pos, float* pdf_dir);
    float (*emitter_pmf)(void* ctx, int32_t emitter);
    uint32_t (*emitter_flags)(void* ctx, int32_t emitter);

    /* BSDFs, addressed through the hit that carries their handle */
    gl_color (*bsdf_eval)(void* ctx, const gl_hit* hit, gl_vec3 wo, gl_vec3 wi, int mode);
    int (*bsdf_sample)(void* ctx, const gl_hit* hit, gl_vec3 wo, float u1, float u2, float u3,
                       int mode, gl_bsdf_sample* out);
    float (*bsdf_pdf)(void* ctx, const gl_hit* hit, gl_vec3 wo, gl_vec3 wi);
    gl_color (*bsdf_albedo)(void* ctx, const gl_hit* hit);
    /* nonzero: Lambertian about the hit's shading normal, f = bsdf_albedo / pi, and nothing else
     * (no delta lobe, no normal or bump map); -1 (no BSDF) counts as diffuse */
    int (*bsdf_is_diffuse)(void* ctx, int32_t bsdf);

    /* sensor */
    uint32_t film_width, film_height;
    uint32_t samples_per_pixel;
    /* camera ray through raster position (x, y); returns 0 when there is none */
    int (*camera_ray)(void* ctx, float film_x, float film_y, float u_lens1, float u_lens2,
                      gl_ray* ray, gl_color* weight);
    int (*sensor_sample_direct)(void* ctx, const gl_point* ref, float u1, float u2,
                                gl_sensor_sample* out);
    /* densities of a camera ray leaving the sensor in direction dir (pdf_pos: area density of
     * the origin, 1 for a pinhole; pdf_dir: solid-angle density); 0 outside the view */
    void (*sensor_pdf)(void* ctx, gl_vec3 dir, float* pdf_pos, float* pdf_dir);
    gl_point (*sensor_position)(void* ctx);

    /* film: film_add inside render_tile only, with the tile it was given; film_splat anywhere,
     * thread-safe. Non-finite values are counted and dropped by the host. */
    void (*film_add)(void* ctx, const gl_tile* tile, float film_x, float film_y, gl_color value);
    void (*film_splat)(void* ctx, float film_x, float film_y, gl_color value);

    /* sampler: deterministic streams keyed by pixel and sample index, independent of threads */
    void (*sampler_start)(void* ctx, gl_sampler* s, uint32_t px, uint32_t py, uint32_t index);
    float (*sampler_next_1d)(void* ctx, gl_sampler* s);
    void (*sampler_next_2d)(void* ctx, gl_sampler* s, float* u1, float* u2);

    /* scheduling and reporting */
    void (*parallel_for)(void* ctx, uint64_t count, gl_range_fn fn, void* user);
    int (*cancelled)(void* ctx);
    void (*log)(void* ctx, int level, const char* message);
    /* for the output's metadata: a named statistic, e.g. "clamped_energy_fraction" */
    void (*report_stat)(void* ctx, const char* name, double value);

    /* auxiliary images, written beside the main output as <output>.<name>.exr: splats at raster
     * positions, divided by the samples per pixel like film_splat. aux_image returns a handle
     * (the same one for the same name); call it from create or preprocess. Thread-safe. */
    int32_t (*aux_image)(void* ctx, const char* name);
    void (*aux_splat)(void* ctx, int32_t image, float film_x, float film_y, gl_color value);

    /* v3: a contribution that is NaN or infinite, with where it arose: the film position it
     * goes to, the path depth (segments; -1 unknown) and the term ("nee", "emitter hit",
     * "s2_t3", ...). The value itself still goes to the film, which drops and counts it. */
    void (*report_nonfinite)(void* ctx, float film_x, float film_y, int32_t depth, const char* term,
                             gl_color value);
    /* v3: a point uniformly distributed over the area of all the scene's surfaces (density
     * 1 / total area; total_area receives it); 0 when the scene has no surface or the host
     * does not offer this. */
    int (*surface_sample)(void* ctx, float u_pick, float u1, float u2, gl_point* out,
                          double* total_area);
    /* v4: intersect_n for coherent rays (nearby origins, similar directions, consecutive in
     * the array): the same answers, traced as packets. Much slower than intersect_n for
     * incoherent rays. NULL when the host does not offer it. */
    void (*intersect_coherent_n)(void* ctx, const gl_ray* rays, gl_hit* hits, int32_t* did_hit,
                                 uint32_t n);
    /* v5: what bsdf_eval returns, with *pdf = bsdf_pdf(wo, wi) and, unless pdf_rev is NULL,
     * *pdf_rev = bsdf_pdf(wi, wo): one lookup of the BSDF where MIS needs all three. NULL when
     * the host does not offer it. */
    gl_color (*bsdf_eval_pdf)(void* ctx, const gl_hit* hit, gl_vec3 wo, gl_vec3 wi, int mode,
                              float* pdf, float* pdf_rev);
    /* v6: gl_bsdf_flags of every lobe of the hit's BSDF (GL_BSDF_DIFFUSE for a hit without
     * one), a function of hit->bsdf alone, which integrators may ask once per BSDF.
     * bsdf_eval and bsdf_pdf cover the non-delta lobes; a delta lobe is only sampled.
     * NULL when the host does not offer it (then every BSDF is diffuse). */
    uint32_t (*bsdf_flags)(void* ctx, const gl_hit* hit);
    /* v8: gl_sensor_flags of the scene's sensor (0: a lens, neither position nor direction is
     * a delta), and the densities of a camera ray leaving `origin` (a point sensor_sample_direct
     * or camera_ray gave) in direction dir: pdf_pos, area density of the origin (1 for a
     * pinhole), and pdf_dir, solid-angle density (1 for an orthographic view's one direction);
     * both 0 when that ray does not reach the film. */
    uint32_t (*sensor_flags)(void* ctx);
    void (*sensor_pdf_at)(void* ctx, const gl_point* origin, gl_vec3 dir, float* pdf_pos,
                          float* pdf_dir);
    /* v9: an upper bound on the largest channel of bsdf_eval(hit, wo, wi) (radiance mode) over
     * every wi within acos(cos_half) of the unit `axis`, e.g. the directions toward a cluster
     * of lights; negative when the hit's BSDF offers none (a normal map, a dielectric...). */
    float (*bsdf_bound)(void* ctx, const gl_hit* hit, gl_vec3 wo, gl_vec3 axis, float cos_half);
    /* v10: the lanes queries. Each answers the active lanes of its arguments; it may write
     * any lane below n, and only the active lanes' values mean anything.
     * trace_lanes: closest hits of the lanes' rays (coherent: camera rays and the like).
     * sampler_next_lanes: next_1d of samplers[i] into u1[i]; with u2, next_2d into both.
     * emitter_sample_lanes: sample_direct from the lanes' hit points (p, ng, p_error).
     * emitter_hit_lanes: for lanes whose hit is on an emitter, its radiance toward wo into
     *   le_rgb[3 * i] and emitter_pdf_direct from (prev_x, prev_y, prev_z) into pdf[i].
     * bsdf_eval_pdf_lanes: bsdf_eval_pdf(hit, wo, wi) into f_rgb[3 * i], pdf[i].
     * bsdf_sample_lanes: bsdf_sample(hit, wo, u_lobe, u1, u2).
     * occluded_lanes: occluded from the hit point to the emitter point of `to`, into occ[i]. */
    void (*trace_lanes)(void* ctx, gl_lanes* lanes, int coherent);
    void (*sampler_next_lanes)(void* ctx, gl_sampler* samplers, const int32_t* active, uint32_t n,
                               float* u1, float* u2);
    void (*emitter_sample_lanes)(void* ctx, const gl_lanes* at, const float* u_pick,
                                 const float* u1, const float* u2, gl_light_lanes* out);
    void (*emitter_hit_lanes)(void* ctx, const gl_lanes* at, const float* prev_x,
                              const float* prev_y, const float* prev_z, float* le_rgb, float* pdf);
    void (*bsdf_eval_pdf_lanes)(void* ctx, const gl_lanes* at, const float* wix, const float* wiy,
                                const float* wiz, int mode, float* f_rgb, float* pdf);
    void (*bsdf_sample_lanes)(void* ctx, const gl_lanes* at, const float* u_lobe, const float* u1,
                              const float* u2, int mode, gl_bsdf_lanes* out);
    void (*occluded_lanes)(void* ctx, const gl_lanes* from, const gl_light_lanes* to, int32_t* occ);

    /* v11: for lanes i < l->n: sampler_start(s[i], x[i], y[i], index[i]); the film position
     * (x[i], y[i]) + next_2d; a lens sample next_2d; camera_ray's ray through them into the
     * lanes' ray, whether it exists into active[i], its weight into wr, wg, wb. */
    void (*camera_lanes)(void* ctx, gl_pixel_lanes* px, gl_sampler* s, gl_lanes* l);
    /* v11: film_add of lanes i < n, in that order: (film_x[i], film_y[i]) of px, the value
     * (r[i], g[i], b[i]). */
    void (*film_add_lanes)(void* ctx, const gl_tile* tile, const gl_pixel_lanes* px, const float* r,
                           const float* g, const float* b, uint32_t n);

    /* v12: participating media (handles 0..medium_count-1, -1 vacuum). Queries that draw
     * random numbers take the path's sampler and draw from it as many as they need. */
    uint32_t medium_count;
    int32_t (*sensor_medium)(void* ctx);
    /* the medium light leaves `emitter` into (an area emitter: its shape's exterior) */
    int32_t (*emitter_medium)(void* ctx, int32_t emitter);
    /* the medium a ray leaving the hit in direction dir travels in: the shape's interior or
     * exterior where it is a medium boundary, else `current` */
    int32_t (*medium_after)(void* ctx, const gl_hit* hit, gl_vec3 dir, int32_t current);
    uint32_t (*medium_flags)(void* ctx, int32_t medium);
    /* delta tracking along ray (unit dir) from tmin to tmax inside `medium`: nonzero when it
     * scatters before tmax (out->p, t), with the throughput's factor either way */
    int (*medium_sample)(void* ctx, int32_t medium, const gl_ray* ray, gl_sampler* s,
                         gl_medium_sample* out);
    /* transmittance along ray from tmin to tmax inside `medium`, surfaces ignored */
    gl_color (*medium_transmittance)(void* ctx, int32_t medium, const gl_ray* ray, gl_sampler* s);
    /* transmittance from a (in `medium`) to b: through media and boundaries with a null lobe
     * (times bsdf_null_transmission), 0 where another surface is in between */
    gl_color (*transmittance)(void* ctx, const gl_point* a, const gl_point* b, int32_t medium,
                              gl_sampler* s);
    gl_color (*bsdf_null_transmission)(void* ctx, const gl_hit* hit, gl_vec3 wo);
    /* the phase function of `medium`: a direction wi for wo (value == pdf, weight 1) */
    int (*phase_sample)(void* ctx, int32_t medium, gl_vec3 wo, float u_lobe, float u1, float u2,
                        gl_vec3* wi, float* pdf);
    float (*phase_eval)(void* ctx, int32_t medium, gl_vec3 wo, gl_vec3 wi);

    /* v13: the media queries over lanes; each answers the active lanes of `l` or `at`, with
     * lane i's sampler s[i], as the per-path query answers it. The media are m->medium[i]
     * (medium_sample_lanes, phase_*_lanes) or medium[i] (transmittance_lanes).
     * medium_sample_lanes: delta tracking along lane i's ray from tmin to its hit t where
     *   found[i], else to infinity, into m; lanes in vacuum pass with weight 1.
     * phase_sample_lanes, phase_eval_lanes: the phase function at lane i for wo = -dir (into
     *   out's wi, pdf, ok, with weight 1; into value[i]).
     * transmittance_lanes: transmittance from lane i's point (px, py, pz with ng, p_error; a
     *   medium point has both zero) to the emitter point of `to`, into tr_rgb[3 * i]. */
    void (*medium_sample_lanes)(void* ctx, const gl_lanes* l, gl_sampler* s, gl_medium_lanes* m);
    void (*phase_sample_lanes)(void* ctx, const gl_lanes* at, const gl_medium_lanes* m,
                               const float* u_lobe, const float* u1, const float* u2,
                               gl_bsdf_lanes* out);
    void (*phase_eval_lanes)(void* ctx, const gl_lanes* at, const gl_medium_lanes* m,
                             const float* wix, const float* wiy, const float* wiz, float* value);
    void (*transmittance_lanes)(void* ctx, const gl_lanes* from, const gl_light_lanes* to,
                                const int32_t* medium, gl_sampler* s, float* tr_rgb);

    /* v14: the IOR on wi's side of the surface over the IOR on wo's side where wo and wi lie
     * on opposite sides and the BSDF refracts (a dielectric, a principled BSDF's
     * transmission); 1 for every other pair and BSDF (thin sheets, null lobes, masks). */
    float (*bsdf_eta)(void* ctx, const gl_hit* hit, gl_vec3 wo, gl_vec3 wi);
} gl_host_api;

/* ---- what a plugin provides ---- */

enum gl_param_type { GL_PARAM_BOOL = 0, GL_PARAM_INT = 1, GL_PARAM_FLOAT = 2, GL_PARAM_STRING = 3 };

typedef struct gl_param_def {
    const char* name;
    int type;                  /* gl_param_type */
    const char* default_value; /* as it would be written in a scene file */
    double min, max;           /* inclusive range for INT and FLOAT */
    const char* doc;
} gl_param_def;

typedef struct gl_param_value {
    const char* name;
    int type;
    int64_t i; /* BOOL and INT */
    double f;  /* FLOAT */
    const char* s;
} gl_param_value;

typedef struct gl_param_set {
    const gl_param_value* values; /* every parameter of the schema, defaults filled in */
    uint32_t count;
} gl_param_set;

enum gl_status { GL_OK = 0, GL_ERROR = 1, GL_CANCELLED = 2 };

typedef struct gl_error_sink {
    void* ctx;
    void (*set)(void* ctx, const char* message);
} gl_error_sink;

/* Between the frames of an animation (gilab animate): what differs from the previous frame. */
typedef struct gl_scene_change {
    uint32_t frame;                /* the frame about to be rendered, 1 or more */
    uint32_t moved_emitter_count;  /* emitters whose position, direction or power changed */
    const int32_t* moved_emitters; /* their indices */
} gl_scene_change;

typedef struct gl_integrator_desc {
    const char* name;
    const char* doc;
    const gl_param_def* params;
    uint32_t param_count;
    /* create an instance for one scene; NULL on error (message through err) */
    void* (*create)(const gl_host_api* host, const gl_param_set* params, gl_error_sink* err);
    /* once before rendering (e.g. trace VPLs); may use host->parallel_for */
    int (*preprocess)(void* self, gl_error_sink* err);
    /* render samples [first_sample, first_sample + count) of every pixel in the tile.
     * Called concurrently for different tiles. */
    int (*render_tile)(void* self, const gl_tile* tile, uint32_t first_sample, uint32_t count,
                       gl_error_sink* err);
    void (*destroy)(void* self);
    /* v3, optional (NULL): the next frame of an animation in which only emitters moved; the
     * host's queries already answer for the new frame. The instance updates what it keeps
     * (e.g. VPLs) instead of being created anew; without this entry point, or when more than
     * emitters changed, the host destroys it and creates a new one, which runs preprocess. */
    int (*scene_changed)(void* self, const gl_scene_change* change, gl_error_sink* err);
} gl_integrator_desc;

typedef struct gl_registry {
    void* ctx;
    /* copies nothing: desc and everything it points to must live as long as the library */
    int (*register_integrator)(void* ctx, const gl_integrator_desc* desc);
} gl_registry;

typedef uint32_t (*gl_plugin_api_version_fn)(void);
typedef int (*gl_plugin_register_fn)(gl_registry* registry);

#ifdef __cplusplus
}
#endif

#endif
