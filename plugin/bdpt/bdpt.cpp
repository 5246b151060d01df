// `bdpt`: bidirectional path tracing (Veach 1997). Every strategy (s, t) with t >= 1 is used:
// s = 0 (the camera path hits an emitter), s = 1 (a fresh emitter sample: next-event
// estimation), t = 1 (a light vertex connected to the camera and splatted: light tracing) and
// all interior connections, weighted by the power heuristic (mis_weight.hpp).
// In participating media (as Mitsuba 0.6's bdpt) both walks scatter in media by the host's
// delta tracking, making medium vertices that every strategy connects to like surface ones,
// with the phase function for the BSDF; walks pass null boundaries without a vertex, and each
// connection carries the transmittance of its segment through media and null boundaries.
// There, too, an area emitter the camera sees is also lit by (1, 1) (lens_to_light), and the
// weights count the distances tracking drew in grey homogeneous media (host_model.hpp).
#include "host_model.hpp"
#include "mis_weight.hpp"

#include <gilab/lanes.hpp>
#include <gilab/media.hpp>
#include <gilab/plugin.hpp>
#include <gilab/scratch.hpp>

#include <cstdio>
#include <string>
#include <vector>

namespace gilab::bdpt {
namespace {

const gl_param_def kParams[] = {
    {"max_depth", GL_PARAM_INT, "-1", -1, 1e9,
     "Longest path, in segments (1: visible emitters only, 2: direct light); -1 = unbounded "
     "(Russian roulette ends paths; subpaths stop at 1024 vertices)."},
    {"rr_depth", GL_PARAM_INT, "5", 1, 1e9,
     "Subpath depth at which Russian roulette starts to terminate subpaths."},
    {"hide_emitters", GL_PARAM_BOOL, "false", 0, 1,
     "Hide emitters that the camera sees directly (their light still reaches the scene)."},
    {"strategy_images", GL_PARAM_BOOL, "false", 0, 1,
     "Also write one image per strategy (s, t), weighted and unweighted, as "
     "<output>.s<S>_t<T>_weighted.exr and ..._unweighted.exr, for path lengths up to 6."},
};

constexpr int kMaxVertices = 1024;
constexpr int kInitialVertices = 16;
constexpr int kMaxNullCrossings = 256; // per walk: a stack of index-matched sheets ends it
constexpr int kStrategyImageDepth = 6;

class Bdpt final : public Integrator {
  public:
    Bdpt(Host host, Params p)
        : host_(host), model_(host_), max_depth_(int(p.get_int("max_depth"))),
          rr_depth_(int(p.get_int("rr_depth"))), hide_emitters_(p.get_bool("hide_emitters")),
          media_(host_.has_media()) {
        media_lanes_ = media_ && host_.has_medium_lanes();
        for (uint32_t m = 0; media_lanes_ && m < host_.api()->medium_count; ++m)
            media_lanes_ = (host_.medium_flags(int32_t(m)) & GL_MEDIUM_HOMOGENEOUS) != 0;
        if (p.get_bool("strategy_images")) {
            int depth =
                max_depth_ < 0 ? kStrategyImageDepth : std::min(max_depth_, kStrategyImageDepth);
            for (int len = 1; len <= depth; ++len)
                for (int s = 0; s <= len + 1; ++s) {
                    int t = len + 1 - s;
                    if (t < 1 || (s == 1 && t == 1 && !media_)) continue;
                    std::string n = "s" + std::to_string(s) + "_t" + std::to_string(t);
                    images_.push_back({s, t, host_.aux_image((n + "_weighted").c_str()),
                                       host_.aux_image((n + "_unweighted").c_str())});
                }
        }
    }

    void render_tile(const gl_tile& tile, uint32_t first, uint32_t count) override {
        // Room for short paths; the walks grow these as far as max_depth lets them. (Sized for
        // 1024 vertices up front, every tile would map and fault in fresh pages.)
        int cap = max_depth_ < 0 ? kInitialVertices : std::min(max_depth_ + 1, kInitialVertices);
        Scratch scratch{{}, {}, {}, {}, {}, {}, lane_scratch_.take()};
        scratch.cam.resize(size_t(cap) + 1);
        scratch.light.resize(size_t(cap) + 1);
        render_pixels_from_hits(host_, tile, first, count,
                                [&](const Ray& ray, Color weight, const gl_hit& hit, bool found,
                                    gl_sampler& smp, Vec2 film) {
                                    CameraRay cr{ray, weight, hit, found};
                                    return sample(film, smp, cr, scratch);
                                });
    }

  private:
    struct StrategyImage {
        int s, t;
        int32_t weighted, unweighted;
    };

    // One strategy's connection, evaluated but for the visibility of its segment.
    struct Connection {
        int s = 0, t = 0;
        Color L{0.f}; // the unweighted contribution, if the segment is unoccluded
        Vec2 raster{0.f};
        ConnectionPdfs pdfs;
        bool has_sampled = false; // s = 1 and t = 1 sample a vertex of their own
        bool test = false;        // the segment from -> to must be unoccluded
        gl_point from{}, to{};
        int32_t medium = -1;   // the medium the segment leaves `from` in
        HostModel::Geometry g; // of the segment, from its light-side end to its camera-side one
        Vertex sampled;
    };
    // Strategies are connected in batches whose shadow rays go to the host in one query.
    static constexpr int kBatch = 32;
    // A batch's segments as lanes, for the host's transmittance over lanes (media_lanes_).
    struct SegmentLanes {
        gl_lanes from;
        gl_light_lanes to;
        int32_t medium[kBatch];
        gl_sampler smp[kBatch];
        float tr[3 * kBatch];
    };
    struct Scratch {
        std::vector<Vertex> cam, light;
        Connection batch[kBatch];
        gl_point from[kBatch], to[kBatch];
        int32_t occluded[kBatch];
        ScratchPool<SegmentLanes>::Lease lanes;
    };

    // A camera ray with its closest hit, traced with its neighbours (render_pixels_from_hits).
    struct CameraRay {
        const Ray& ray;
        Color weight;
        const gl_hit& hit;
        bool found;
    };

    // Returns the contribution of the camera-side strategies; light tracing splats its own.
    Color sample(Vec2 film, gl_sampler& smp, const CameraRay& cr, Scratch& sc) const {
        int max_cam = max_depth_ < 0 ? kMaxVertices : max_depth_ + 1; // vertices incl. the camera
        int max_light = max_depth_ < 0 ? kMaxVertices : max_depth_;
        int n_cam = camera_subpath(cr, smp, sc.cam, max_cam);
        int n_light = light_subpath(smp, sc.light, max_light);
        accumulate_mis_sums(sc.cam.data(), n_cam, false);
        accumulate_mis_sums(sc.light.data(), n_light, true);
        const Vertex *cam = sc.cam.data(), *light = sc.light.data();
        Color sum(0.f);
        int pending = 0;
        for (int t = 1; t <= n_cam; ++t)
            for (int s = 0; s <= n_light; ++s) {
                int depth = s + t - 1; // segments
                if ((s == 1 && t == 1 && !lens_to_light(light[0])) || (t == 1 && s == 0) ||
                    (max_depth_ >= 0 && depth > max_depth_))
                    continue;
                if (hide_emitters_ && s + t == 2) continue; // (0, 2) and (1, 1) see emitters
                if (!prepare(light, cam, s, t, film, smp, sc.batch[pending])) continue;
                if (++pending == kBatch) {
                    finish(light, cam, sc, pending, smp, sum);
                    pending = 0;
                }
            }
        finish(light, cam, sc, pending, smp, sum);
        return sum;
    }

    // Tests the visibility of a batch of connections in one query (in media, each segment's
    // transmittance), then weights them.
    void finish(const Vertex* light, const Vertex* cam, Scratch& sc, int n, gl_sampler& smp,
                Color& sum) const {
        uint32_t tests = 0;
        for (int i = 0; i < n; ++i)
            if (sc.batch[i].test) {
                sc.from[tests] = sc.batch[i].from;
                sc.to[tests++] = sc.batch[i].to;
            }
        if (tests > 0 && !media_) host_.occluded_n(sc.from, sc.to, sc.occluded, tests);
        if (tests > 0 && media_lanes_) transmittance_lanes(sc, n, smp);
        uint32_t k = 0;
        for (int i = 0; i < n; ++i) {
            Connection& c = sc.batch[i];
            if (c.test) {
                uint32_t j = k++;
                if (media_lanes_) {
                    const float* tr = &sc.lanes->tr[3 * j];
                    c.L *= Color(tr[0], tr[1], tr[2]);
                } else if (media_) {
                    c.L *= host_.transmittance(c.from, c.to, c.medium, smp);
                } else if (sc.occluded[j]) {
                    continue;
                }
                if (is_black(c.L)) continue;
            }
            Color unweighted = c.L;
            Color v = unweighted * weight(light, cam, c);
            int depth = c.s + c.t - 1;
            if (!is_finite(v)) {
                char term[48];
                std::snprintf(term, sizeof term, "strategy s=%d t=%d", c.s, c.t);
                host_.checked(v, c.raster, depth, term);
            }
            if (c.t == 1) {
                if (!is_black(v)) host_.film_splat(c.raster, v);
            } else {
                sum += v;
            }
            record(c.s, c.t, c.raster, v, unweighted);
        }
    }

    // The transmittance of the batch's tested segments, in order, into sc.lanes->tr: one query
    // over lanes, whose shadow rays the host streams. Only where every medium is homogeneous:
    // their transmittance draws no numbers, so each lane may take a copy of the path's sampler.
    void transmittance_lanes(Scratch& sc, int n, const gl_sampler& smp) const {
        SegmentLanes& b = *sc.lanes;
        uint32_t k = 0;
        for (int i = 0; i < n; ++i) {
            const Connection& c = sc.batch[i];
            if (!c.test) continue;
            const gl_point &a = c.from, &z = c.to;
            b.from.active[k] = 1;
            b.from.px[k] = a.p.x, b.from.py[k] = a.p.y, b.from.pz[k] = a.p.z;
            b.from.ngx[k] = a.n.x, b.from.ngy[k] = a.n.y, b.from.ngz[k] = a.n.z;
            b.from.ex[k] = a.p_error.x, b.from.ey[k] = a.p_error.y, b.from.ez[k] = a.p_error.z;
            b.to.px[k] = z.p.x, b.to.py[k] = z.p.y, b.to.pz[k] = z.p.z;
            b.to.nx[k] = z.n.x, b.to.ny[k] = z.n.y, b.to.nz[k] = z.n.z;
            b.to.ex[k] = z.p_error.x, b.to.ey[k] = z.p_error.y, b.to.ez[k] = z.p_error.z;
            b.medium[k] = c.medium;
            b.smp[k] = smp;
            ++k;
        }
        b.from.n = k;
        LaneQueries(host_).transmittance(b.from, b.to, b.medium, b.smp, b.tr);
    }

    void record(int s, int t, Vec2 raster, Color weighted, Color unweighted) const {
        for (const StrategyImage& im : images_)
            if (im.s == s && im.t == t) {
                if (!is_black(weighted)) host_.aux_splat(im.weighted, raster, weighted);
                if (!is_black(unweighted)) host_.aux_splat(im.unweighted, raster, unweighted);
            }
    }

    int camera_subpath(const CameraRay& cr, gl_sampler& smp, std::vector<Vertex>& path,
                       int max_vertices) const {
        if (max_vertices < 2) return 0;
        const Ray& ray = cr.ray;
        Color w = cr.weight;
        Vertex& c = path[0];
        reset(c);
        c.type = VertexType::Camera;
        c.p = ray.org; // the pinhole, or the ray's point on the lens or film plane
        // An orthographic view cannot be connected to: no light-tracing strategy competes.
        c.delta = (host_.sensor_flags() & GL_SENSOR_DELTA_DIRECTION) != 0;
        c.beta = w;
        c.medium = host_.sensor_medium();
        float pp, pdf_dir;
        host_.sensor_pdf(c.point(), ray.dir, pp, pdf_dir);
        return 1 + random_walk(ray, w, pdf_dir, smp, GL_MODE_RADIANCE, path, max_vertices - 1,
                               false, &cr.hit, cr.found);
    }

    int light_subpath(gl_sampler& smp, std::vector<Vertex>& path, int max_vertices) const {
        float u_pick = host_.next_1d(smp);
        Vec2 u_pos = host_.next_2d(smp), u_dir = host_.next_2d(smp);
        gl_emitter_ray er;
        if (max_vertices < 1 || host_.emitter_count() == 0 ||
            !host_.sample_emitter_ray(u_pick, u_pos, u_dir, er) || er.pdf_pos <= 0.f ||
            er.pdf_dir <= 0.f || er.pmf <= 0.f)
            return 0;
        Vertex& l = path[0];
        reset(l);
        l.type = VertexType::Light;
        l.p = to_vec(er.origin.p);
        l.light_flags = er.flags;
        l.emitter = er.emitter;
        l.hit.p_error = er.origin.p_error;
        bool infinite = er.flags & GL_EMITTER_INFINITE;
        if (er.flags & GL_EMITTER_SURFACE) l.ng = to_vec(er.origin.n);
        l.beta = to_color(er.le) / (er.pmf * er.pdf_pos);
        Vec3 dir = to_vec(er.dir);
        if (infinite) {
            Vertex probe = l; // direction density of every environment toward the scene
            probe.p = l.p + dir;
            l.pdf_fwd = model_.emission(l, probe).origin;
            if (er.flags & GL_EMITTER_DELTA_DIRECTION) l.pdf_fwd = er.pmf;
        } else {
            l.pdf_fwd = er.pmf * er.pdf_pos;
        }
        Ray ray{to_vec(er.origin.p), dir, 0.f, kInfinity};
        if (er.flags & GL_EMITTER_SURFACE)
            ray.org = offset_ray_origin(ray.org, to_vec(er.origin.p_error), l.ng, dir);
        LightStart start;
        if (media_) start = light_start_medium(host_, er.emitter, ray);
        l.medium = start.medium;
        float first_pdf = infinite ? er.pdf_pos : er.pdf_dir; // infinite: the disk's area density
        return 1 + random_walk(ray, to_color(er.weight), first_pdf, smp, GL_MODE_IMPORTANCE, path,
                               max_vertices - 1, infinite, start.known(), start.found);
    }

    // Extends path[0] by up to max_new vertices; returns how many were added.
    // The first ray's closest hit may be given (first_hit, first_found).
    int random_walk(Ray ray, Color beta, float pdf_fwd, gl_sampler& smp, int mode,
                    std::vector<Vertex>& path, int max_new, bool from_infinity,
                    const gl_hit* first_hit = nullptr, bool first_found = false) const {
        int n = 0, nulls = 0;
        int32_t medium = path[0].medium;
        // Camera subpaths: the relative IORs crossed, which the roulette multiplies out of
        // beta (squared) as Mitsuba 0.6's bdpt does; radiance alone is scaled by refraction.
        float eta = 1.f;
        while (n < max_new && !is_black(beta)) {
            if (path.size() < size_t(n) + 2) path.resize(2 * path.size());
            Vertex& prev = path[n];
            Vertex& v = path[n + 1];
            Segment seg = trace_segment(host_, ray, medium, smp, beta, first_hit, first_found);
            first_hit = nullptr;
            const gl_hit& hit = seg.hit;
            bool found = seg.found;
            if (seg.scattered) {
                reset(v);
                v.type = VertexType::Medium;
                v.p = to_vec(seg.at.p);
                v.wo = -ray.dir;
                v.medium = medium;
                v.beta = beta;
                if (!place(prev, v, pdf_fwd, from_infinity && n == 0, 1.f, n, max_new)) break;
                float u_lobe = host_.next_1d(smp);
                Vec2 u = host_.next_2d(smp);
                float u_rr = host_.next_1d(smp);
                Vec3 wi;
                if (!host_.phase_sample(medium, v.wo, u_lobe, u, wi, pdf_fwd) || !(pdf_fwd > 0.f))
                    break;
                prev.pdf_rev = pdf_fwd * v.to_prev; // phase functions are reciprocal
                ray = {v.p, wi, 0.f, kInfinity};
                if (!survives(beta, eta, n, u_rr)) break;
                continue;
            }
            if (is_black(beta)) break;
            if (!found) {
                if (mode == GL_MODE_RADIANCE) { // an escaped camera path ends on the environment
                    int32_t env = -1;
                    host_.environment(ray.dir, &env);
                    if (env >= 0) {
                        reset(v);
                        v.type = VertexType::Light;
                        v.light_flags = host_.emitter_flags(env);
                        v.emitter = env;
                        v.p = ray.org + ray.dir;
                        v.beta = beta;
                        v.pdf_fwd = pdf_fwd;
                        ++n;
                    }
                }
                break;
            }
            Vec3 wo = -ray.dir;
            gl_bsdf_sample bs;
            float u_rr = 0.f;
            bool sampled = false;
            auto sample_bsdf = [&] {
                float u_lobe = host_.next_1d(smp);
                Vec2 u = host_.next_2d(smp);
                u_rr = host_.next_1d(smp);
                sampled = host_.bsdf_sample(hit, wo, u_lobe, u, bs, mode) && bs.pdf > 0.f;
            };
            // In media the lobe is drawn first: a null one passes the boundary without a vertex.
            // (In vacuum a null lobe is a delta vertex, and a walk's last vertex draws none.)
            if (media_) sample_bsdf();
            if (media_ && sampled && (bs.flags & GL_BSDF_NULL)) {
                if (++nulls > kMaxNullCrossings) break;
                beta *= to_color(bs.weight);
                medium = host_.medium_after(hit, ray.dir, medium);
                ray = host_.spawn(hit, ray.dir);
                continue;
            }
            reset(v);
            v.type = VertexType::Surface;
            v.hit = hit;
            v.p = to_vec(hit.p);
            v.ng = to_vec(hit.ng);
            v.wo = wo;
            v.emitter = hit.emitter;
            v.medium = medium;
            v.beta = beta;
            v.smooth = (host_.bsdf_flags(hit) & GL_BSDF_SMOOTH) != 0;
            model_.set_sides(v);
            float cos_in = std::abs(glm::dot(v.ng, ray.dir));
            if (!place(prev, v, pdf_fwd, from_infinity && n == 0, cos_in, n, max_new)) break;
            if (!media_) sample_bsdf();
            if (!sampled) break;
            Vec3 wi = to_vec(bs.wi);
            pdf_fwd = bs.pdf;
            float pdf_rev = host_.bsdf_pdf(hit, wi, v.wo);
            if (bs.flags & GL_BSDF_DELTA) {
                v.delta = true;
                pdf_fwd = pdf_rev = 0.f;
            }
            beta *= to_color(bs.weight);
            if (mode == GL_MODE_RADIANCE && glm::dot(v.wo, v.ng) * glm::dot(wi, v.ng) < 0.f)
                eta *= host_.bsdf_eta(hit, v.wo, wi);
            prev.pdf_rev = pdf_rev * v.to_prev;
            if (media_) medium = glm::dot(wi, v.ng) > 0.f ? v.front : v.back;
            ray = host_.spawn(hit, wi);
            if (!survives(beta, eta, n, u_rr)) break;
        }
        return n;
    }

    // Gives the walk's new vertex v, reached from prev by a direction of solid-angle density
    // pdf_fwd, its densities, and counts it in n; false when the walk has no room for more.
    // The first vertex of a path from infinity has its ray's density on the disk, in area
    // measure already: only the cosine at v (1 in a medium) turns it to v's measure.
    bool place(Vertex& prev, Vertex& v, float pdf_fwd, bool first_from_infinity, float cos_at_v,
               int& n, int max_new) const {
        HostModel::Geometry g = model_.geometry(prev, v);
        if (first_from_infinity) g.to_b = cos_at_v;
        v.pdf_fwd = pdf_fwd * g.to_b;
        v.to_prev = g.to_a;
        return ++n < max_new;
    }

    // Russian roulette once the walk has n vertices, on beta x eta^2; beta grows by the
    // survival odds.
    bool survives(Color& beta, float eta, int n, float u_rr) const {
        if (n < rr_depth_) return true;
        float q = std::min(max_component(beta) * eta * eta, 0.95f);
        if (!(u_rr < q)) return false;
        beta /= q;
        return true;
    }

    // f * |cos| at the surface vertex v toward `next` (the cosine included, as the host's
    // bsdf_eval returns it), with the two densities the connection gives MIS at v, both in
    // area measure: v scattering to `next`, and v scattering back to its predecessor on its
    // own subpath, as if the path had arrived from `next`. One host query for all three; the
    // walk that made v measured the segment to its predecessor (Vertex::to_prev).
    // At a medium vertex, the phase function stands for f |cos| and for both densities.
    // g is geometry(v, next).
    Color scatter(const Vertex& v, const HostModel::Geometry& g, int mode, float& to_next,
                  float& to_prev) const {
        if (v.type == VertexType::Medium) {
            float p = host_.phase_eval(v.medium, v.wo, g.w);
            to_next = p * g.to_b;
            to_prev = p * v.to_prev;
            return Color(p);
        }
        float pdf, pdf_rev;
        Color f = host_.bsdf_eval_pdf(v.hit, v.wo, g.w, mode, pdf, &pdf_rev);
        to_next = pdf * g.to_b;
        to_prev = pdf_rev * v.to_prev;
        return f;
    }

    // Whether the emitter at `v` (a light subpath's start, or the camera's hit on it) is seen by
    // two strategies: (0, 2), the camera's hit, and (1, 1), its point connected to the lens.
    // In vacuum (0, 2) is exact and alone. In media a camera ray reaches the emitter or not,
    // by the tracking's draw, and (1, 1) gives the transmittance in closed form from every
    // light path (Mitsuba 0.6's bdpt weighs both too): the emitters that fog hides are seen
    // without that draw's noise. Area emitters only: an environment has no point to connect.
    bool lens_to_light(const Vertex& v) const { return media_ && v.is_light() && v.on_surface(); }

    // Radiance the light vertex v emits toward `to`.
    Color le(const Vertex& v, const Vertex& to) const {
        if (v.is_infinite_light()) {
            int32_t env;
            return host_.environment(glm::normalize(v.p - to.p), &env);
        }
        return host_.emitter_eval(v.hit, glm::normalize(to.p - v.p));
    }

    // Strategy (s, t) but for the visibility of its segment; false when it contributes nothing.
    bool prepare(const Vertex* light, const Vertex* cam, int s, int t, Vec2 film, gl_sampler& smp,
                 Connection& c) const {
        c.s = s;
        c.t = t;
        c.L = Color(0.f);
        c.raster = film;
        c.pdfs = ConnectionPdfs{}; // filled where the BSDF queries give them
        c.has_sampled = c.test = false;
        Color& L = c.L;
        const Vertex& pt = cam[t - 1];
        if (t > 1 && s != 0 && pt.type == VertexType::Light) return false;
        if (s == 0) {
            if (pt.is_light()) L = pt.beta * le(pt, cam[t - 2]);
        } else if (t == 1) {
            const Vertex& qs = light[s - 1];
            gl_sensor_sample ss;
            Vec2 u = host_.next_2d(smp);
            if (qs.connectible() && host_.sample_sensor(qs.point(), u, ss) && ss.pdf > 0.f) {
                Vertex& v = c.sampled;
                reset(v);
                v.type = VertexType::Camera;
                v.p = to_vec(ss.at.p);
                v.medium = host_.sensor_medium();
                v.beta = to_color(ss.weight);
                c.has_sampled = true;
                c.g = model_.geometry(qs, v);
                if (s == 1) { // (1, 1): qs's emission (its radiance is in beta) toward the lens
                    float cos_l = glm::dot(qs.ng, c.g.w);
                    L = cos_l > 0.f ? qs.beta * cos_l * v.beta : Color(0.f);
                } else {
                    L = qs.beta * scatter(qs, c.g, GL_MODE_IMPORTANCE, c.pdfs.pt, c.pdfs.qs_minus) *
                        v.beta;
                }
                c.from = qs.point();
                c.to = ss.at;
                c.medium = model_.medium_toward(qs, v);
                c.raster = Vec2(ss.film_x, ss.film_y);
            }
        } else if (s == 1) {
            gl_emitter_sample es;
            float u_pick = host_.next_1d(smp);
            Vec2 u = host_.next_2d(smp);
            if (pt.connectible() && host_.sample_emitter(pt.point(), u_pick, u, es) &&
                es.pdf > 0.f) {
                Vertex& v = c.sampled;
                reset(v);
                v.type = VertexType::Light;
                v.p = to_vec(es.at.p);
                v.ng = (es.flags & GL_EMITTER_SURFACE) ? to_vec(es.at.n) : Vec3(0.f);
                v.hit.p_error = es.at.p_error;
                v.emitter = es.emitter;
                v.light_flags = es.flags;
                v.beta = to_color(es.weight);
                c.has_sampled = true;
                c.g = model_.geometry(v, pt);
                L = pt.beta *
                    scatter(pt, c.g.reversed(), GL_MODE_RADIANCE, c.pdfs.qs, c.pdfs.pt_minus) *
                    v.beta;
                c.from = pt.point();
                c.to = es.at;
                c.medium = model_.medium_toward(pt, v);
            }
        } else {
            const Vertex& qs = light[s - 1];
            if (qs.connectible() && pt.connectible()) {
                c.g = model_.geometry(qs, pt);
                L = qs.beta * scatter(qs, c.g, GL_MODE_IMPORTANCE, c.pdfs.pt, c.pdfs.qs_minus) *
                    scatter(pt, c.g.reversed(), GL_MODE_RADIANCE, c.pdfs.qs, c.pdfs.pt_minus) *
                    pt.beta;
                Vec3 d = qs.p - pt.p;
                if (!is_black(L)) L *= 1.f / glm::dot(d, d); // the cosines are inside f
                c.from = qs.point();
                c.to = pt.point();
                c.medium = model_.medium_toward(qs, pt);
            }
        }
        c.test = s > 0;
        return !is_black(L);
    }

    // The MIS weight of a connection whose segment is unoccluded.
    float weight(const Vertex* light, const Vertex* cam, Connection& c) const {
        int s = c.s, t = c.t;
        const Vertex& pt = cam[t - 1];
        // What the BSDF queries did not give: the endpoints' emission and sensor densities.
        if (s == 0) { // pt is on a light: its densities as the start of a light path
            HostModel::Emission e = model_.emission(pt, cam[t - 2]);
            c.pdfs.pt = e.origin;
            c.pdfs.pt_minus = e.toward;
        } else if (s == 1 && t > 1) {
            HostModel::Emission e = model_.emission(c.sampled, pt, c.g);
            c.sampled.pdf_fwd = e.origin;
            c.pdfs.pt = e.toward;
        } else if (t == 1) {
            c.pdfs.qs = model_.pdf_camera(c.sampled, c.g.reversed());
        }
        static const Vertex kNone{};
        bool direct_pair = s + t == 2 && lens_to_light(s == 0 ? pt : light[0]);
        return float(
            mis_weight(light, cam, c.has_sampled ? c.sampled : kNone, s, t, c.pdfs, direct_pair));
    }

    Host host_;
    HostModel model_;
    int max_depth_, rr_depth_;
    bool hide_emitters_;
    bool media_;               // the scene has participating media
    bool media_lanes_ = false; // ... all homogeneous, and the host has transmittance over lanes
    mutable ScratchPool<SegmentLanes> lane_scratch_;
    std::vector<StrategyImage> images_;
};

} // namespace
} // namespace gilab::bdpt

GILAB_PLUGIN(gilab::describe<gilab::bdpt::Bdpt>(
    "bdpt", "Bidirectional path tracer: every strategy (s, t), MIS by the power heuristic.",
    gilab::bdpt::kParams))
