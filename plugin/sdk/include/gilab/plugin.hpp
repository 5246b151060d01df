// SPDX-License-Identifier: Apache-2.0
// Thin C++ layer over the C ABI for plugin authors: a Host wrapper with GLM types, typed
// parameter access, an Integrator base class and the macro that exports a plugin library.
// Exceptions thrown by an integrator are caught here, at the boundary, and become status codes.
#pragma once

#include "gilab_api.h"
#include "math.hpp"

#include <cstring>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace gilab {

struct Ray {
    Vec3 org, dir;
    float tmin = 0.f, tmax = kInfinity;
};

inline gl_point point_of(const gl_hit& h) { return {h.p, h.ng, h.p_error}; }

// Every call is a single indirect call into the host.
class Host {
  public:
    explicit Host(const gl_host_api* api) : api_(api), ctx_(api->ctx) {}
    const gl_host_api* api() const { return api_; }

    bool intersect(const Ray& r, gl_hit& hit) const {
        gl_ray ray{to_gl(r.org), to_gl(r.dir), r.tmin, r.tmax};
        return api_->intersect(ctx_, &ray, &hit) != 0;
    }
    bool occluded(const gl_point& a, const gl_point& b) const {
        return api_->occluded(ctx_, &a, &b) != 0;
    }
    // Batched forms: one host call, and Embree traces the rays as a stream.
    void intersect_n(const gl_ray* rays, gl_hit* hits, int32_t* did_hit, uint32_t n) const {
        api_->intersect_n(ctx_, rays, hits, did_hit, n);
    }
    // For coherent rays (a shadow map's row of texels): packets where the host offers them.
    void intersect_coherent_n(const gl_ray* rays, gl_hit* hits, int32_t* did_hit,
                              uint32_t n) const {
        auto fn = api_->version >= 4 && api_->intersect_coherent_n ? api_->intersect_coherent_n
                                                                   : api_->intersect_n;
        fn(ctx_, rays, hits, did_hit, n);
    }
    void occluded_n(const gl_point* a, const gl_point* b, int32_t* occluded, uint32_t n) const {
        api_->occluded_n(ctx_, a, b, occluded, n);
    }
    // Ray leaving a hit in direction w, its origin offset past the hit's error bound.
    Ray spawn(const gl_hit& h, Vec3 w) const {
        return {offset_ray_origin(to_vec(h.p), to_vec(h.p_error), to_vec(h.ng), w), w, 0.f,
                kInfinity};
    }

    uint32_t emitter_count() const { return api_->emitter_count; }
    bool sample_emitter(const gl_point& ref, float u_pick, Vec2 u, gl_emitter_sample& s) const {
        return api_->emitter_sample_direct(ctx_, &ref, u_pick, u.x, u.y, &s) != 0;
    }
    float emitter_pdf(int32_t emitter, const gl_point& ref, const gl_point& at) const {
        return api_->emitter_pdf_direct(ctx_, emitter, &ref, &at);
    }
    Color emitter_eval(const gl_hit& at, Vec3 w) const {
        return to_color(api_->emitter_eval(ctx_, at.emitter, &at, to_gl(w)));
    }
    Color environment(Vec3 dir, int32_t* emitter) const {
        return to_color(api_->environment_eval(ctx_, to_gl(dir), emitter));
    }
    bool sample_emitter_ray(float u_pick, Vec2 u_pos, Vec2 u_dir, gl_emitter_ray& r) const {
        return api_->emitter_sample_ray(ctx_, u_pick, u_pos.x, u_pos.y, u_dir.x, u_dir.y, &r) != 0;
    }
    float emitter_pmf(int32_t emitter) const { return api_->emitter_pmf(ctx_, emitter); }
    uint32_t emitter_flags(int32_t emitter) const { return api_->emitter_flags(ctx_, emitter); }

    Color bsdf_eval(const gl_hit& h, Vec3 wo, Vec3 wi, int mode = GL_MODE_RADIANCE) const {
        return to_color(api_->bsdf_eval(ctx_, &h, to_gl(wo), to_gl(wi), mode));
    }
    bool bsdf_sample(const gl_hit& h, Vec3 wo, float u_lobe, Vec2 u, gl_bsdf_sample& s,
                     int mode = GL_MODE_RADIANCE) const {
        return api_->bsdf_sample(ctx_, &h, to_gl(wo), u_lobe, u.x, u.y, mode, &s) != 0;
    }
    float bsdf_pdf(const gl_hit& h, Vec3 wo, Vec3 wi) const {
        return api_->bsdf_pdf(ctx_, &h, to_gl(wo), to_gl(wi));
    }
    // bsdf_eval with the density of sampling wi from wo (pdf) and, when pdf_rev is given, of
    // sampling wo from wi: one host query instead of three.
    Color bsdf_eval_pdf(const gl_hit& h, Vec3 wo, Vec3 wi, int mode, float& pdf,
                        float* pdf_rev = nullptr) const {
        if (api_->version >= 5 && api_->bsdf_eval_pdf)
            return to_color(
                api_->bsdf_eval_pdf(ctx_, &h, to_gl(wo), to_gl(wi), mode, &pdf, pdf_rev));
        pdf = bsdf_pdf(h, wo, wi);
        if (pdf_rev) *pdf_rev = bsdf_pdf(h, wi, wo);
        return bsdf_eval(h, wo, wi, mode);
    }
    Color bsdf_albedo(const gl_hit& h) const { return to_color(api_->bsdf_albedo(ctx_, &h)); }
    bool bsdf_is_diffuse(int32_t bsdf) const { return api_->bsdf_is_diffuse(ctx_, bsdf) != 0; }
    // The lobes of the hit's BSDF (gl_bsdf_flags); hosts before v6 model diffuse BSDFs only,
    // and hosts before v7 do not say which transmit (any BSDF but a diffuse one may).
    uint32_t bsdf_flags(const gl_hit& h) const {
        if (api_->version < 6 || !api_->bsdf_flags) return GL_BSDF_DIFFUSE;
        uint32_t f = api_->bsdf_flags(ctx_, &h);
        if (api_->version < 7 && (f & GL_BSDF_SMOOTH) && (f & GL_BSDF_SMOOTH) != GL_BSDF_DIFFUSE)
            f |= GL_BSDF_TRANSMISSION;
        return f;
    }

    // An upper bound on max_component(bsdf_eval(h, wo, wi)) over wi within acos(cos_half) of
    // axis; negative when the host or the BSDF has none.
    float bsdf_bound(const gl_hit& h, Vec3 wo, Vec3 axis, float cos_half) const {
        if (api_->version < 9 || !api_->bsdf_bound) return -1.f;
        return api_->bsdf_bound(ctx_, &h, to_gl(wo), to_gl(axis), cos_half);
    }

    // v12: participating media; hosts before 12 have none (every query answers for vacuum).
    bool has_media() const { return api_->version >= 12 && api_->medium_count > 0; }
    int32_t sensor_medium() const { return has_media() ? api_->sensor_medium(ctx_) : -1; }
    int32_t emitter_medium(int32_t emitter) const {
        return has_media() ? api_->emitter_medium(ctx_, emitter) : -1;
    }
    // The medium a ray leaving hit h in direction dir travels in.
    int32_t medium_after(const gl_hit& h, Vec3 dir, int32_t current) const {
        return has_media() ? api_->medium_after(ctx_, &h, to_gl(dir), current) : current;
    }
    uint32_t medium_flags(int32_t medium) const {
        return has_media() && medium >= 0 ? api_->medium_flags(ctx_, medium) : 0u;
    }
    bool medium_sample(int32_t medium, const Ray& r, gl_sampler& s, gl_medium_sample& out) const {
        if (!has_media()) return false;
        gl_ray ray{to_gl(r.org), to_gl(r.dir), r.tmin, r.tmax};
        return api_->medium_sample(ctx_, medium, &ray, &s, &out) != 0;
    }
    // Transmittance along ray r's [tmin, tmax] inside `medium` alone (no surfaces looked at).
    Color medium_transmittance(int32_t medium, const Ray& r, gl_sampler& s) const {
        if (!has_media() || medium < 0) return Color(1.f);
        gl_ray ray{to_gl(r.org), to_gl(r.dir), r.tmin, r.tmax};
        return to_color(api_->medium_transmittance(ctx_, medium, &ray, &s));
    }
    // Transmittance from a, in `medium`, to b: 0 or 1 (occlusion) without media.
    Color transmittance(const gl_point& a, const gl_point& b, int32_t medium, gl_sampler& s) const {
        if (!has_media()) return Color(occluded(a, b) ? 0.f : 1.f);
        return to_color(api_->transmittance(ctx_, &a, &b, medium, &s));
    }
    // The relative IOR the pair (wo, wi) crosses (1 before interface 14: no refraction known).
    float bsdf_eta(const gl_hit& h, Vec3 wo, Vec3 wi) const {
        if (api_->version < 14 || !api_->bsdf_eta) return 1.f;
        return api_->bsdf_eta(ctx_, &h, to_gl(wo), to_gl(wi));
    }
    Color bsdf_null_transmission(const gl_hit& h, Vec3 wo) const {
        if (api_->version < 12) return Color(0.f);
        return to_color(api_->bsdf_null_transmission(ctx_, &h, to_gl(wo)));
    }
    bool phase_sample(int32_t medium, Vec3 wo, float u_lobe, Vec2 u, Vec3& wi, float& pdf) const {
        if (!has_media()) return false;
        gl_vec3 w;
        if (!api_->phase_sample(ctx_, medium, to_gl(wo), u_lobe, u.x, u.y, &w, &pdf)) return false;
        wi = to_vec(w);
        return true;
    }
    float phase_eval(int32_t medium, Vec3 wo, Vec3 wi) const {
        if (!has_media()) return 0.f;
        return api_->phase_eval(ctx_, medium, to_gl(wo), to_gl(wi));
    }

    uint32_t width() const { return api_->film_width; }
    uint32_t height() const { return api_->film_height; }
    uint32_t spp() const { return api_->samples_per_pixel; }
    bool camera_ray(Vec2 film, Vec2 lens, Ray& r, Color& weight) const {
        gl_ray ray;
        gl_color w;
        if (!api_->camera_ray(ctx_, film.x, film.y, lens.x, lens.y, &ray, &w)) return false;
        r = {to_vec(ray.org), to_vec(ray.dir), ray.tmin, ray.tmax};
        weight = to_color(w);
        return true;
    }
    bool sample_sensor(const gl_point& ref, Vec2 u, gl_sensor_sample& s) const {
        return api_->sensor_sample_direct(ctx_, &ref, u.x, u.y, &s) != 0;
    }
    // gl_sensor_flags; hosts before v8 have pinholes only.
    uint32_t sensor_flags() const {
        return api_->version < 8 ? uint32_t(GL_SENSOR_DELTA_POSITION) : api_->sensor_flags(ctx_);
    }
    // Densities of the camera ray from `origin` in `dir` (area, solid angle).
    void sensor_pdf(const gl_point& origin, Vec3 dir, float& pdf_pos, float& pdf_dir) const {
        if (api_->version < 8)
            api_->sensor_pdf(ctx_, to_gl(dir), &pdf_pos, &pdf_dir);
        else
            api_->sensor_pdf_at(ctx_, &origin, to_gl(dir), &pdf_pos, &pdf_dir);
    }

    void film_add(const gl_tile& tile, Vec2 film, Color value) const {
        api_->film_add(ctx_, &tile, film.x, film.y, to_gl_color(value));
    }
    void film_splat(Vec2 film, Color value) const {
        api_->film_splat(ctx_, film.x, film.y, to_gl_color(value));
    }

    void sampler_start(gl_sampler& s, uint32_t px, uint32_t py, uint32_t index) const {
        api_->sampler_start(ctx_, &s, px, py, index);
    }
    float next_1d(gl_sampler& s) const { return api_->sampler_next_1d(ctx_, &s); }
    Vec2 next_2d(gl_sampler& s) const {
        Vec2 u;
        api_->sampler_next_2d(ctx_, &s, &u.x, &u.y);
        return u;
    }

    int32_t aux_image(const char* name) const { return api_->aux_image(ctx_, name); }
    void aux_splat(int32_t image, Vec2 film, Color v) const {
        api_->aux_splat(ctx_, image, film.x, film.y, to_gl_color(v));
    }

    // body(begin, end) over chunks of [0, count) on the host's threads. The body is called
    // through the C boundary: it must not throw.
    template <class F> void parallel_for(uint64_t count, F&& body) const {
        using Body = std::remove_reference_t<F>;
        api_->parallel_for(
            ctx_, count,
            [](void* user, uint64_t begin, uint64_t end) {
                (*static_cast<Body*>(user))(begin, end);
            },
            &body);
    }

    bool cancelled() const { return api_->cancelled(ctx_) != 0; }
    void log(int level, const std::string& msg) const { api_->log(ctx_, level, msg.c_str()); }
    void report_stat(const char* name, double value) const { api_->report_stat(ctx_, name, value); }
    // An area-uniform point on the scene's surfaces; false when there are none (or the host
    // does not offer it).
    bool surface_sample(float u_pick, Vec2 u, gl_point& out, double* total_area = nullptr) const {
        return api_->surface_sample &&
               api_->surface_sample(ctx_, u_pick, u.x, u.y, &out, total_area) != 0;
    }
    // v10 and v11: the lanes queries (gl_host_api documents them; gilab/lanes.hpp wraps
    // them). True when the host offers all of them, the camera and film ones of 11 included.
    bool has_lanes() const {
        return api_->version >= 11 && api_->trace_lanes && api_->camera_lanes &&
               api_->film_add_lanes;
    }
    // v13: the media queries over lanes, with those of 10 and 11.
    bool has_medium_lanes() const {
        return has_lanes() && api_->version >= 13 && api_->medium_sample_lanes &&
               api_->phase_sample_lanes && api_->phase_eval_lanes && api_->transmittance_lanes;
    }
    void* ctx() const { return ctx_; }

    // A contribution on its way to the film: reported with its depth and term when it is not
    // finite (for --debug-nan), and returned as it is.
    Color checked(Color c, Vec2 film, int depth, const char* term) const {
        if (!(std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z)))
            api_->report_nonfinite(ctx_, film.x, film.y, depth, term, to_gl_color(c));
        return c;
    }

  private:
    const gl_host_api* api_;
    void* ctx_;
};

// For an integrator that does not render participating media: a scene with any is refused,
// not rendered as if it were vacuum.
inline void refuse_media(const Host& host, const char* integrator) {
    if (host.has_media())
        throw std::runtime_error(std::string("integrator \"") + integrator +
                                 "\" does not render participating media, and this scene has "
                                 "a <medium>: render it with volpath");
}

// Typed view of the parameter set the host validated against the schema.
class Params {
  public:
    explicit Params(const gl_param_set* set) : set_(set) {}
    int64_t get_int(const char* name) const { return find(name, GL_PARAM_INT).i; }
    bool get_bool(const char* name) const { return find(name, GL_PARAM_BOOL).i != 0; }
    double get_float(const char* name) const { return find(name, GL_PARAM_FLOAT).f; }
    std::string get_string(const char* name) const { return find(name, GL_PARAM_STRING).s; }

  private:
    const gl_param_value& find(const char* name, int type) const {
        for (uint32_t i = 0; i < set_->count; ++i)
            if (std::strcmp(set_->values[i].name, name) == 0) {
                if (set_->values[i].type != type)
                    throw std::runtime_error(std::string("parameter '") + name +
                                             "' read with the wrong type");
                return set_->values[i];
            }
        throw std::runtime_error(std::string("parameter '") + name + "' is not in the schema");
    }
    const gl_param_set* set_;
};

class Integrator {
  public:
    virtual ~Integrator() = default;
    virtual void preprocess() {}
    virtual void render_tile(const gl_tile& tile, uint32_t first_sample, uint32_t count) = 0;
};

// Every sample of every pixel of a tile: starts the sampler, draws the film position and the
// lens sample, and adds weight * radiance(ray, sampler, film) to the film (0 where there is no
// ray); `film` is for Host::checked. Then, ray or not, also(sampler): a light tracer's light
// path, one per sample.
template <class F, class G>
void render_pixels(const Host& host, const gl_tile& tile, uint32_t first, uint32_t count,
                   F&& radiance, G&& also) {
    for (uint32_t y = tile.y0; y < tile.y1; ++y)
        for (uint32_t x = tile.x0; x < tile.x1; ++x)
            for (uint32_t s = first; s < first + count; ++s) {
                gl_sampler smp;
                host.sampler_start(smp, x, y, s);
                Vec2 film = Vec2(float(x), float(y)) + host.next_2d(smp);
                Vec2 lens = host.next_2d(smp);
                Ray ray;
                Color weight;
                Color value(0.f);
                if (host.camera_ray(film, lens, ray, weight))
                    value = weight * radiance(ray, smp, film);
                host.film_add(tile, film, value);
                also(smp);
            }
}

template <class F>
void render_pixels(const Host& host, const gl_tile& tile, uint32_t first, uint32_t count,
                   F&& radiance) {
    render_pixels(host, tile, first, count, radiance, [](gl_sampler&) {});
}

// render_pixels for integrators whose paths start at the camera ray's closest hit: the camera
// rays of up to 64 consecutive samples of a tile row are traced together as coherent rays
// (packets, where the host offers them), then sample(ray, weight, hit, did_hit, sampler, film)
// continues each path and returns what goes into the film (the camera weight applied). The
// order of the film additions is render_pixels', and so is the image on triangle meshes; on
// Embree's spheres a packet's hits may differ from single rays' in the last bits.
template <class F>
void render_pixels_from_hits(const Host& host, const gl_tile& tile, uint32_t first, uint32_t count,
                             F&& sample) {
    constexpr uint32_t kBatch = 64;
    struct Sample {
        gl_sampler smp;
        Vec2 film;
        Color weight;
        int32_t ray; // index into the batch's rays, -1 without a camera ray
    };
    Sample samples[kBatch];
    gl_ray rays[kBatch];
    gl_hit hits[kBatch];
    int32_t did_hit[kBatch];
    uint32_t n = 0, n_rays = 0;
    auto flush = [&] {
        host.intersect_coherent_n(rays, hits, did_hit, n_rays);
        for (uint32_t i = 0; i < n; ++i) {
            Sample& sm = samples[i];
            Color value(0.f);
            if (sm.ray >= 0) {
                const gl_ray& r = rays[sm.ray];
                Ray ray{to_vec(r.org), to_vec(r.dir), r.tmin, r.tmax};
                value = sample(ray, sm.weight, hits[sm.ray], did_hit[sm.ray] != 0, sm.smp, sm.film);
            }
            host.film_add(tile, sm.film, value);
        }
        n = n_rays = 0;
    };
    for (uint32_t y = tile.y0; y < tile.y1; ++y) {
        for (uint32_t x = tile.x0; x < tile.x1; ++x)
            for (uint32_t s = first; s < first + count; ++s) {
                Sample& sm = samples[n++];
                host.sampler_start(sm.smp, x, y, s);
                sm.film = Vec2(float(x), float(y)) + host.next_2d(sm.smp);
                Vec2 lens = host.next_2d(sm.smp);
                Ray ray;
                sm.ray = -1;
                if (host.camera_ray(sm.film, lens, ray, sm.weight)) {
                    sm.ray = int32_t(n_rays);
                    rays[n_rays++] = {to_gl(ray.org), to_gl(ray.dir), ray.tmin, ray.tmax};
                }
                if (n == kBatch) flush();
            }
        if (n > 0) flush(); // a batch stays within a row: its rays are coherent
    }
}

namespace detail {
inline int guarded(gl_error_sink* err, const auto& fn) {
    try {
        fn();
        return GL_OK;
    } catch (const std::exception& e) {
        if (err) err->set(err->ctx, e.what());
    } catch (...) {
        if (err) err->set(err->ctx, "unknown exception in plugin");
    }
    return GL_ERROR;
}
} // namespace detail

// Fills a descriptor whose entry points construct T(Host, Params) and forward to it.
template <class T, size_t N>
constexpr gl_integrator_desc describe(const char* name, const char* doc,
                                      const gl_param_def (&params)[N]) {
    gl_integrator_desc d{};
    d.name = name;
    d.doc = doc;
    d.params = params;
    d.param_count = uint32_t(N);
    d.create = [](const gl_host_api* host, const gl_param_set* p, gl_error_sink* err) -> void* {
        T* self = nullptr;
        detail::guarded(err, [&] { self = new T(Host(host), Params(p)); });
        return self;
    };
    d.preprocess = [](void* self, gl_error_sink* err) {
        return detail::guarded(err, [&] { static_cast<T*>(self)->preprocess(); });
    };
    d.render_tile = [](void* self, const gl_tile* tile, uint32_t first, uint32_t count,
                       gl_error_sink* err) {
        return detail::guarded(err,
                               [&] { static_cast<T*>(self)->render_tile(*tile, first, count); });
    };
    d.destroy = [](void* self) { delete static_cast<T*>(self); };
    // T::scene_changed(const gl_scene_change&), when T has one, updates it between frames
    if constexpr (requires(T & t, const gl_scene_change& c) { t.scene_changed(c); })
        d.scene_changed = [](void* self, const gl_scene_change* c, gl_error_sink* err) {
            return detail::guarded(err, [&] { static_cast<T*>(self)->scene_changed(*c); });
        };
    return d;
}

} // namespace gilab

// Exports the two entry points of a plugin library. Arguments: gl_integrator_desc objects.
#define GILAB_EXPORT extern "C" __attribute__((visibility("default")))
#define GILAB_PLUGIN(...)                                                                          \
    GILAB_EXPORT uint32_t gilab_plugin_api_version(void) { return GILAB_API_VERSION; }             \
    GILAB_EXPORT int gilab_plugin_register(gl_registry* registry) {                                \
        static const gl_integrator_desc descs[] = {__VA_ARGS__};                                   \
        for (const gl_integrator_desc& d : descs)                                                  \
            if (registry->register_integrator(registry->ctx, &d) != GL_OK) return GL_ERROR;        \
        return GL_OK;                                                                              \
    }
