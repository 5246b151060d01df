// Instant radiosity (Keller 1997) and its clamped form: `ir`, `clamped_ir`, and `vpl`, which
// takes Mitsuba 0.6's vpl parameters. At the first camera hit: emission, direct light from the
// real emitters (next-event estimation), and the sum over VPLs of their light, with visibility
// by batched shadow rays or by per-VPL shadow maps. clamped_ir bounds each VPL's geometry term
// (eq. 12) and can recover the clamped energy (Kollig & Keller 2004) without bias.
#include "../vpl/camera_path.hpp"
#include "../vpl/gather.hpp"
#include "../vpl/lightcut.hpp"
#include "../vpl/shadow_gather.hpp"
#include "../vpl/shadow_map.hpp"
#include "../vpl/vpl.hpp"

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>

namespace gilab::vpl {
namespace {

// visibility=ism: the point set and each VPL's map (Ritschel et al. 2008).
#define GILAB_ISM_PARAMS                                                                           \
    {"ism_points", GL_PARAM_INT, "100000",                                                         \
     16,           1e8,          "visibility=ism: area-uniform points on the scene's surfaces."},  \
        {"ism_points_per_vpl",                                                                     \
         GL_PARAM_INT,                                                                             \
         "4096",                                                                                   \
         1,                                                                                        \
         1e8,                                                                                      \
         "visibility=ism: points splatted into each VPL's map (a random subset)."},                \
        {"ism_resolution",                                                                         \
         GL_PARAM_INT,                                                                             \
         "32",                                                                                     \
         2,                                                                                        \
         1024,                                                                                     \
         "visibility=ism: texels per side of each VPL's map; a power of two (pull-push)."},        \
    {                                                                                              \
        "ism_bias", GL_PARAM_FLOAT, "0.02", 0, 10,                                                 \
            "visibility=ism: depth bias relative to the distance (a slope-scaled term is added)."  \
    }

#define GILAB_VPL_COMMON_PARAMS                                                                    \
    {"vpl_count",                                                                                  \
     GL_PARAM_INT,                                                                                 \
     "1024",                                                                                       \
     0,                                                                                            \
     1e8,                                                                                          \
     "Light paths traced from the emitters; each leaves a VPL at every hit with a smooth lobe."},  \
        {"seed", GL_PARAM_INT, "0",                                                                \
         0,      1e9,          "Seed of the light paths (with the scene's sampler seed)."},        \
        {"quasi_random",                                                                           \
         GL_PARAM_BOOL,                                                                            \
         "false",                                                                                  \
         0,                                                                                        \
         1,                                                                                        \
         "Halton light paths (as Keller used) instead of independent ones."},                      \
        {"visibility",                                                                             \
         GL_PARAM_STRING,                                                                          \
         "ray",                                                                                    \
         0,                                                                                        \
         0,                                                                                        \
         "VPL visibility: ray (exact shadow rays), shadowmap (per-VPL paraboloid depth maps) "     \
         "or ism (imperfect shadow maps: splatted surface points, holes filled by pull-push)."},   \
        {"gather",                                                                                 \
         GL_PARAM_STRING,                                                                          \
         "all",                                                                                    \
         0,                                                                                        \
         0,                                                                                        \
         "How a point sums the VPLs: all (every VPL) or lightcuts (a cut through a light tree, "   \
         "Walter et al. 2005; visibility=ray)."},                                                  \
        {"error",                                                                                  \
         GL_PARAM_FLOAT,                                                                           \
         "0.02",                                                                                   \
         0,                                                                                        \
         1,                                                                                        \
         "gather=lightcuts: a cut node's error bound, relative to the point's total, at most."},   \
        {"max_cut", GL_PARAM_INT, "1000", 1, 1e8, "gather=lightcuts: most nodes in one cut."},     \
        GILAB_ISM_PARAMS, GILAB_SHADOW_MAP_PARAMS, {                                               \
        "hide_emitters", GL_PARAM_BOOL, "false", 0, 1,                                             \
            "Hide emitters that the camera sees directly."                                         \
    }

const gl_param_def kIrParams[] = {
    {"max_depth", GL_PARAM_INT, "5", -1, 1e9,
     "Longest path, in segments (2: direct light only); -1 = unbounded."},
    GILAB_VPL_COMMON_PARAMS,
};

const gl_param_def kClampedParams[] = {
    {"max_depth", GL_PARAM_INT, "5", -1, 1e9,
     "Longest path, in segments (2: direct light only); -1 = unbounded."},
    GILAB_VPL_COMMON_PARAMS,
    {"clamp", GL_PARAM_FLOAT, "0", 0, 1e30,
     "Absolute bound c on G(y,x) fr(x) per VPL (eq. 12); 0: use clamping."},
    {"clamping", GL_PARAM_FLOAT, "0.1", 0, 1,
     "Relative clamping as Mitsuba 0.6: distances below clamping x the scene's bounding radius "
     "count as that distance."},
    {"bias_compensation", GL_PARAM_BOOL, "false", 0, 1,
     "Recover the clamped energy by BSDF sampling (Kollig & Keller 2004): unbiased again."},
    {"compensation_depth", GL_PARAM_INT, "8", 1, 64, "Recursion limit of the bias compensation."},
};

// Mitsuba 0.6's `vpl`: its sample count is the number of VPL light paths, each pixel is gathered
// once.
const gl_param_def kMitsubaParams[] = {
    {"max_depth", GL_PARAM_INT, "5", -1, 1e9,
     "Longest path, in segments, as Mitsuba 0.6's maxDepth."},
    {"shadow_map_resolution", GL_PARAM_INT, "512", 4, 4096,
     "Mitsuba 0.6's shadowMapResolution (with visibility=shadowmap)."},
    {"clamping", GL_PARAM_FLOAT, "0.1", 0, 1, "Mitsuba 0.6's relative clamping."},
    {"vpl_count", GL_PARAM_INT, "0", 0, 1e8,
     "Light paths; 0: the scene's sample count, as Mitsuba 0.6 does."},
    {"visibility", GL_PARAM_STRING, "ray", 0, 0, "ray, shadowmap or ism."},
    GILAB_ISM_PARAMS,
    {"shadow_bias", GL_PARAM_FLOAT, "0.01", 0, 1,
     "Shadow-map depth bias, relative to the distance."},
};

enum class Flavor { Ir, Clamped, Mitsuba };

class InstantRadiosity final : public Integrator {
  public:
    InstantRadiosity(Host host, Params p, Flavor flavor) : host_(host), flavor_(flavor) {
        max_depth_ = int(p.get_int("max_depth"));
        trace_.max_depth = max_depth_;
        std::string vis = p.get_string("visibility");
        if (vis != "ray" && vis != "shadowmap" && vis != "ism")
            throw std::runtime_error("visibility must be ray, shadowmap or ism, got '" + vis + "'");
        shadow_maps_ = vis != "ray";
        ism_ = vis == "ism";
        ism_res_ = int(p.get_int("ism_resolution"));
        if (ism_ && (ism_res_ & (ism_res_ - 1)) != 0)
            throw std::runtime_error("ism_resolution must be a power of two, got " +
                                     std::to_string(ism_res_));
        ism_settings_.points = uint32_t(p.get_int("ism_points"));
        ism_settings_.per_vpl = uint32_t(p.get_int("ism_points_per_vpl"));
        ism_bias_ = float(p.get_float("ism_bias"));
        sm_res_ = int(p.get_int("shadow_map_resolution"));
        sm_bias_ = float(p.get_float("shadow_bias"));
        if (flavor == Flavor::Mitsuba) {
            int64_t n = p.get_int("vpl_count");
            trace_.paths = uint32_t(n > 0 ? n : host_.spp());
            clamping_ = float(p.get_float("clamping"));
            gather_once_ = true;
        } else {
            trace_.paths = uint32_t(p.get_int("vpl_count"));
            trace_.halton = p.get_bool("quasi_random");
            seed_ = uint32_t(p.get_int("seed"));
            hide_emitters_ = p.get_bool("hide_emitters");
            std::string gather = p.get_string("gather");
            if (gather != "all" && gather != "lightcuts")
                throw std::runtime_error("gather must be all or lightcuts, got '" + gather + "'");
            lightcuts_ = gather == "lightcuts";
            if (lightcuts_ && vis != "ray")
                throw std::runtime_error("gather=lightcuts needs visibility=ray, got '" + vis +
                                         "'");
            cut_error_ = float(p.get_float("error"));
            max_cut_ = uint32_t(p.get_int("max_cut"));
        }
        if (flavor == Flavor::Clamped) {
            clamp_ = float(p.get_float("clamp"));
            clamping_ = clamp_ > 0.f ? 0.f : float(p.get_float("clamping"));
            compensate_ = p.get_bool("bias_compensation");
            compensation_depth_ = int(p.get_int("compensation_depth"));
        }
    }

    void preprocess() override {
        trace_.seed = seed_;
        vpls_ = trace_vpls(host_, trace_);
        gl_vec3 lo, hi;
        host_.api()->scene_bounds(host_.api()->ctx, &lo, &hi);
        float radius = 0.5f * glm::length(to_vec(hi) - to_vec(lo));
        dmin2_ = clamping_ * radius * clamping_ * radius;
        if (ism_) {
            ism_settings_.seed = seed_;
            std::vector<Vec3> points = surface_points(host_, ism_settings_.points, seed_);
            maps_ = std::make_unique<ShadowMaps>(host_, vpls_, ism_res_, ism_bias_, points,
                                                 ism_settings_);
            host_.report_stat("ism_points", double(points.size()));
            host_.report_stat("ism_maps_without_points", double(maps_->undefined_maps()));
            build_light_cubes();
        } else if (shadow_maps_) {
            maps_ = std::make_unique<ShadowMaps>(host_, vpls_, sm_res_, sm_bias_);
            build_light_cubes();
        }
        if (lightcuts_) {
            tree_ = LightTree(host_, vpls_, 2.f * radius, seed_);
            host_.report_stat("lightcuts_tree_nodes", double(tree_.size()));
            host_.report_stat("lightcuts_tree_bytes", double(tree_.bytes()));
            host_.report_stat("lightcuts_vpls_beside_tree", double(tree_.singles().size()));
        }
        host_.report_stat("vpl_count", double(vpls_.size()));
        host_.log(GL_LOG_INFO, std::to_string(vpls_.size()) + " VPLs from " +
                                   std::to_string(trace_.paths) + " light paths");
    }

    void render_tile(const gl_tile& tile, uint32_t first, uint32_t count) override {
        Energy energy;
        if (shadow_maps_) {
            render_tile_vpl_major(tile, first, count, energy);
            record(energy);
            return;
        }
        for (uint32_t y = tile.y0; y < tile.y1; ++y)
            for (uint32_t x = tile.x0; x < tile.x1; ++x)
                for (uint32_t s = first; s < first + count; ++s) {
                    if (gather_once_ && s > 0) continue;
                    gl_sampler smp;
                    host_.sampler_start(smp, x, y, s);
                    Vec2 film =
                        Vec2(float(x), float(y)) + (gather_once_ ? Vec2(0.5f) : host_.next_2d(smp));
                    Ray ray;
                    Color w;
                    Color value(0.f);
                    if (host_.camera_ray(film, host_.next_2d(smp), ray, w))
                        value = w * radiance(ray, smp, film, energy, nullptr);
                    host_.film_add(tile, film, value);
                }
        record(energy);
    }

  private:
    struct Energy {
        double total = 0,
               removed = 0; // luminance of the VPL terms before clamping, and clamped away
        uint64_t cuts = 0, cut_nodes = 0, capped = 0, full = 0; // gather=lightcuts
    };

    // Receivers whose VPL sums the tile-wide shadow-map gather adds later, with the path
    // throughput that reached them and the pixel they belong to.
    struct Deferred {
        std::vector<Receiver> receivers;
        std::vector<Color> throughput;
        std::vector<size_t> pixel;
        size_t current = 0;
        void push(const Receiver& r, Color w) {
            receivers.push_back(r);
            throughput.push_back(w);
            pixel.push_back(current);
        }
    };

    // Bias compensation estimates, for a receiver x, the part of the light leaving y toward x
    // that clamping removed: each light arriving at y (from direction wl) is weighted by the
    // residual of the clamp for x, y and wl (toward x along wx, at distance^2 d2, where x's
    // BSDF toward y is fx = max(f cos_x)).
    struct Toward {
        Vec3 wx{0.f};
        float d2 = 0.f, fx = 0.f;
        Vpl sender; // y as a VPL lighting x: what clamping measures of it
    };

    using Path = CameraPath<std::function<Color(const gl_hit&, Vec3, int, Color, gl_sampler&)>>;

    Color radiance(const Ray& ray, gl_sampler& smp, Vec2 film, Energy& energy,
                   Deferred* deferred) const {
        const Path* self = nullptr;
        std::function<Color(const gl_hit&, Vec3, int, Color, gl_sampler&)> smooth =
            [&](const gl_hit& hit, Vec3 wo, int segments, Color w, gl_sampler& s) {
                return reflected(*self, hit, wo, s, energy, segments, nullptr, w, deferred);
            };
        Path path(host_, max_depth_, hide_emitters_, smooth);
        self = &path;
        return host_.checked(path.incident(ray, 1, Color(1.f), smp), film, -1, "camera path");
    }

    // Light leaving `hit` toward wo through its smooth lobes: direct light, VPLs and bias
    // compensation; `segments` counts the path from the camera to hit. toward: weighted for a
    // compensation (above). deferred: the VPL sum is left to the tile-wide gather.
    Color reflected(const Path& path, const gl_hit& hit, Vec3 wo, gl_sampler& smp, Energy& energy,
                    int segments, const Toward* toward, Color throughput,
                    Deferred* deferred) const {
        Color L(0.f);
        if (max_depth_ >= 0 && segments + 1 > max_depth_) return L;
        Vec3 wl;
        Color d = direct_light(host_, hit, wo, smp, shadow_maps_ ? &cubes_ : nullptr, &wl);
        if (!is_black(d)) L += d * weight(toward, wl);
        if (deferred && !toward) {
            Receiver r = receiver(hit, wo, segments);
            if (r.reflects) deferred->push(r, throughput);
        } else {
            L += gather(hit, wo, segments, energy, toward, luminance(L));
        }
        if (compensate_ && segments < compensation_depth_) {
            Vec3 wc;
            Color c = compensation(path, hit, wo, smp, energy, segments, throughput, wc);
            if (!is_black(c)) L += c * weight(toward, wc);
        }
        return L;
    }

    // The residual weight of light arriving from wl at a compensation's y (1 outside one).
    float weight(const Toward* t, Vec3 wl) const {
        if (!t) return 1.f;
        float s = sender_factor(host_, t->sender, wl, t->wx);
        return residual(t->fx * s / t->d2, t->d2);
    }

    // Residual weight of the clamp for a light point at distance^2 d2 seen under q = G fr.
    float residual(float q, float d2) const {
        if (clamp_ > 0.f) return q > clamp_ ? 1.f - clamp_ / q : 0.f;
        if (dmin2_ > 0.f) return d2 < dmin2_ ? 1.f - d2 / dmin2_ : 0.f;
        return 0.f;
    }

    Receiver receiver(const gl_hit& hit, Vec3 wo, int segments) const {
        // VPL at bounce b: light -> y (b segments) -> x -> camera (segments)
        return make_receiver(host_, hit, wo, max_depth_ < 0 ? 1 << 30 : max_depth_ - segments - 1);
    }

    // VPL k's light at r, clamped, before visibility; false when it sends none.
    bool term(size_t k, const Receiver& r, Energy& energy, Color& t, Vec3& wi, float& dist) const {
        VplTerm vt;
        if (!vpl_term(host_, vpls_[k], r, vt)) return false;
        t = vt.t;
        wi = vt.wi;
        dist = vt.dist;
        if (flavor_ != Flavor::Ir) {
            float lum = luminance(t);
            energy.total += lum;
            float kept = 1.f - residual(vt.g_fr, vt.d2);
            if (kept < 1.f) {
                energy.removed += lum * (1.f - kept);
                t *= kept;
            }
        }
        return is_finite(t); // a VPL on top of x: never a NaN into the image
    }

    // Sum over VPLs at one point: every VPL, by shadow rays in batches or shadow-map lookups,
    // or a lightcut, whose error is relative to the point's whole light (`known`: what it
    // already has, its direct light); each term weighted for a compensation's receiver when
    // `toward` is given.
    Color gather(const gl_hit& hit, Vec3 wo, int segments, Energy& energy, const Toward* toward,
                 float known) const {
        Receiver r = receiver(hit, wo, segments);
        if (!r.reflects) return Color(0.f);
        // the tree holds VPLs of every bounce: a point behind a specular chain, which takes only
        // the lower ones, gathers them all
        if (!lightcuts_ || tree_.empty() || !r.lambert || r.max_bounce < tree_.max_bounce()) {
            if (lightcuts_) ++energy.full;
            return gather_each(all_vpls(), r, point_of(hit), energy, toward);
        }
        Color L = gather_each(tree_.singles(), r, point_of(hit), energy, toward);
        CutReceiver cr;
        cr.x = r.x;
        cr.ns = r.ns;
        cr.fr_max = max_component(r.fr);
        cr.clamp = flavor_ == Flavor::Ir ? 0.f : clamp_;
        cr.min_dist2 = flavor_ == Flavor::Ir || clamp_ > 0.f ? 0.f : dmin2_;
        auto cut_term = [&](uint32_t k, CutTerm& out) {
            Energy e;
            Color t;
            Vec3 wi;
            float dist;
            if (!term(k, r, e, t, wi, dist)) return false;
            if (toward) t *= weight(toward, wi);
            if (is_black(t)) return false;
            const Vpl& v = vpls_[k];
            out = {t,
                   {to_gl(v.p), to_gl(v.n), to_gl(v.p_error)},
                   float(e.total),
                   float(e.total - e.removed)};
            return true;
        };
        CutResult cut = lightcut(host_, tree_, cr, point_of(hit), cut_error_, max_cut_,
                                 known + luminance(L), cut_term);
        energy.total += cut.lum_all;
        energy.removed += cut.lum_all - cut.lum_kept;
        ++energy.cuts;
        energy.cut_nodes += cut.size;
        energy.capped += cut.capped;
        return L + cut.L;
    }

    // The sum over the VPLs `which` (indices) at r.
    template <class Indices>
    Color gather_each(const Indices& which, const Receiver& r, gl_point here, Energy& energy,
                      const Toward* toward) const {
        constexpr uint32_t kBatch = 128;
        gl_point from[kBatch], to[kBatch];
        Color terms[kBatch];
        int32_t occ[kBatch];
        uint32_t n = 0;
        Color L(0.f);
        auto flush = [&] {
            if (n == 0) return;
            host_.occluded_n(from, to, occ, n);
            for (uint32_t k = 0; k < n; ++k)
                if (!occ[k]) L += terms[k];
            n = 0;
        };
        for (size_t k : which) {
            Color t;
            Vec3 wi;
            float dist;
            if (!term(k, r, energy, t, wi, dist)) continue;
            if (toward) {
                t *= weight(toward, wi);
                if (is_black(t)) continue;
            }
            if (shadow_maps_) {
                if (maps_->visible(k, -wi, dist, std::abs(glm::dot(r.ng, wi)))) L += t;
                continue;
            }
            const Vpl& v = vpls_[k];
            from[n] = here;
            to[n] = {to_gl(v.p), to_gl(v.n), to_gl(v.p_error)};
            terms[n] = t;
            if (++n == kBatch) flush();
        }
        flush();
        return L;
    }

    // 0 .. vpls_.size() - 1, without storing them.
    struct AllVpls {
        size_t n;
        struct It {
            size_t i;
            size_t operator*() const { return i; }
            It& operator++() {
                ++i;
                return *this;
            }
            bool operator!=(const It& o) const { return i != o.i; }
        };
        It begin() const { return {0}; }
        It end() const { return {n}; }
    };
    AllVpls all_vpls() const { return {vpls_.size()}; }

    // Shadow maps: VPL-major over the whole tile, so that each VPL's map is read from cache for
    // every receiver instead of from memory for every receiver-VPL pair. The camera paths run
    // first, deferring their VPL sums; Lambertian pairs at first hits go through the vectorized
    // kernel (unclamped ir), all others through the general term.
    void render_tile_vpl_major(const gl_tile& tile, uint32_t first, uint32_t count,
                               Energy& energy) {
        struct Px {
            Vec2 film;
            Color w, L;
        };
        std::vector<Px> px;
        std::vector<Receiver> fast;
        std::vector<size_t> fast_owner, general;
        Receivers soa;
        Deferred deferred;
        for (uint32_t s = first; s < first + count; ++s) {
            if (gather_once_ && s > 0) continue;
            px.clear();
            deferred = Deferred{};
            for (uint32_t y = tile.y0; y < tile.y1; ++y)
                for (uint32_t x = tile.x0; x < tile.x1; ++x) {
                    gl_sampler smp;
                    host_.sampler_start(smp, x, y, s);
                    Px p;
                    p.film =
                        Vec2(float(x), float(y)) + (gather_once_ ? Vec2(0.5f) : host_.next_2d(smp));
                    p.L = Color(0.f);
                    Ray ray;
                    deferred.current = px.size();
                    if (host_.camera_ray(p.film, host_.next_2d(smp), ray, p.w))
                        p.L = radiance(ray, smp, p.film, energy, &deferred);
                    else
                        p.w = Color(0.f);
                    px.push_back(p);
                }
            fast.clear();
            fast_owner.clear();
            general.clear();
            const bool kernel = flavor_ == Flavor::Ir;
            const int first_hit_bounce = max_depth_ < 0 ? 1 << 30 : max_depth_ - 2;
            for (size_t i = 0; i < deferred.receivers.size(); ++i) {
                const Receiver& r = deferred.receivers[i];
                if (kernel && r.lambert && r.max_bounce == first_hit_bounce) {
                    fast.push_back(r);
                    fast_owner.push_back(i);
                } else {
                    general.push_back(i);
                }
            }
            soa.assign(fast);
            std::vector<Color> sums(deferred.receivers.size(), Color(0.f));
            for (size_t k = 0; k < vpls_.size(); ++k) {
                const Vpl& v = vpls_[k];
                bool by_kernel = v.lambert() && v.bounce <= first_hit_bounce && !fast.empty();
                if (by_kernel) gather_vpl(v, maps_->view(k), 0.f, soa);
                for (size_t i : by_kernel ? general : all(deferred.receivers.size())) {
                    Color t;
                    Vec3 wi;
                    float dist;
                    const Receiver& r = deferred.receivers[i];
                    if (term(k, r, energy, t, wi, dist) &&
                        maps_->visible(k, -wi, dist, std::abs(glm::dot(r.ng, wi))))
                        sums[i] += t;
                }
            }
            for (size_t j = 0; j < fast.size(); ++j)
                sums[fast_owner[j]] += soa.sum(j);
            for (size_t i = 0; i < sums.size(); ++i) {
                Px& p = px[deferred.pixel[i]];
                p.L += host_.checked(deferred.throughput[i] * sums[i], p.film, -1, "vpl gather");
            }
            for (Px& p : px)
                host_.film_add(tile, p.film, p.w * p.L);
        }
    }

    // 0 .. n-1, for the loop above when every receiver takes the general term.
    const std::vector<size_t>& all(size_t n) const {
        thread_local std::vector<size_t> v;
        if (v.size() != n) {
            v.resize(n);
            for (size_t i = 0; i < n; ++i)
                v[i] = i;
        }
        return v;
    }

    // Kollig & Keller: sample a direction wc at x; where the clamp removed part of the light
    // that point y sends to x, add that part, computing y's reflected light the same way, with
    // the light y gets through delta lobes further on.
    Color compensation(const Path& path, const gl_hit& hit, Vec3 wo, gl_sampler& smp,
                       Energy& energy, int segments, Color throughput, Vec3& wc) const {
        float u_lobe = host_.next_1d(smp);
        Vec2 u = host_.next_2d(smp);
        wc = Vec3(0.f);
        gl_bsdf_sample bs;
        if (!host_.bsdf_sample(hit, wo, u_lobe, u, bs) || (bs.flags & GL_BSDF_DELTA))
            return Color(0.f);
        Vec3 wi = to_vec(bs.wi);
        gl_hit next;
        if (!host_.intersect(host_.spawn(hit, wi), next) ||
            !(host_.bsdf_flags(next) & GL_BSDF_SMOOTH))
            return Color(0.f);
        Toward t;
        t.wx = -wi;
        Vec3 d = to_vec(next.p) - to_vec(hit.p);
        t.d2 = glm::dot(d, d);
        if (clamp_ <= 0.f && !(t.d2 < dmin2_)) return Color(0.f); // distance clamping only
        t.fx = max_component(host_.bsdf_eval(hit, wo, wi));
        t.sender = vpl_at(host_, next, t.wx, 1); // next as a VPL lighting x
        // a Lambertian y: the weight is one number, and often zero
        if (t.sender.lambert() && !(weight(&t, Vec3(0.f)) > 0.f)) return Color(0.f);
        wc = wi;
        Color w = to_color(bs.weight);
        Color Lr =
            reflected(path, next, t.wx, smp, energy, segments + 1, &t, throughput * w, nullptr);
        Vec3 w_caustic;
        Color c = path.caustic(next, t.wx, segments + 1, throughput * w, smp, &w_caustic);
        if (!is_black(c)) Lr += c * weight(&t, w_caustic);
        return w * Lr;
    }

    // visibility=shadowmap: point-like real emitters (point, spot, projector) get depth cubes.
    void build_light_cubes() {
        std::vector<float> cdf{0.f};
        for (uint32_t i = 0; i < host_.emitter_count(); ++i)
            cdf.push_back(cdf.back() + host_.emitter_pmf(int32_t(i)));
        cubes_.resize(host_.emitter_count());
        for (uint32_t i = 0; i < host_.emitter_count(); ++i) {
            if (!(host_.emitter_flags(int32_t(i)) & GL_EMITTER_DELTA_POSITION) ||
                !(cdf[i + 1] > cdf[i]))
                continue;
            gl_emitter_ray er; // selects emitter i: the middle of its interval in the host's pick
            if (!host_.sample_emitter_ray(0.5f * (cdf[i] + cdf[i + 1]), Vec2(0.5f), Vec2(0.5f),
                                          er) ||
                er.emitter != int32_t(i))
                continue;
            cubes_[i] = std::make_unique<DepthCube>(host_, to_vec(er.origin.p), sm_res_, sm_bias_);
        }
    }

    void record(const Energy& e) const {
        std::lock_guard<std::mutex> lock(energy_mutex_);
        sum_.total += e.total;
        sum_.removed += e.removed;
        if (flavor_ != Flavor::Ir)
            host_.report_stat("clamped_energy_fraction",
                              sum_.total > 0 ? sum_.removed / sum_.total : 0.0);
        if (!lightcuts_) return;
        sum_.cuts += e.cuts;
        sum_.cut_nodes += e.cut_nodes;
        sum_.capped += e.capped;
        sum_.full += e.full;
        double cuts = double(std::max<uint64_t>(sum_.cuts, 1));
        host_.report_stat("lightcuts_mean_cut_size", double(sum_.cut_nodes) / cuts);
        host_.report_stat("lightcuts_capped_fraction", double(sum_.capped) / cuts);
        host_.report_stat("lightcuts_full_gathers", double(sum_.full));
    }

    Host host_;
    Flavor flavor_;
    TraceParams trace_;
    int max_depth_ = 5;
    uint32_t seed_ = 0;
    bool ism_ = false;
    int ism_res_ = 32;
    float ism_bias_ = 0.02f;
    IsmSettings ism_settings_;
    bool hide_emitters_ = false, shadow_maps_ = false, gather_once_ = false, compensate_ = false;
    int sm_res_ = 64, compensation_depth_ = 8;
    float sm_bias_ = 0.01f, clamp_ = 0.f, clamping_ = 0.f, dmin2_ = 0.f;
    std::vector<Vpl> vpls_;
    std::unique_ptr<ShadowMaps> maps_;
    std::vector<std::unique_ptr<DepthCube>> cubes_;
    bool lightcuts_ = false;
    float cut_error_ = 0.02f;
    uint32_t max_cut_ = 1000;
    LightTree tree_;
    mutable std::mutex energy_mutex_;
    mutable Energy sum_;
};

// The three integrator names are one estimator with three schemas.
template <Flavor F> class Flavored final : public Integrator {
  public:
    Flavored(Host h, Params p) : impl_(h, p, F) {}
    void preprocess() override { impl_.preprocess(); }
    void render_tile(const gl_tile& t, uint32_t f, uint32_t c) override {
        impl_.render_tile(t, f, c);
    }

  private:
    InstantRadiosity impl_;
};
using Ir = Flavored<Flavor::Ir>;
using ClampedIr = Flavored<Flavor::Clamped>;
using MitsubaVpl = Flavored<Flavor::Mitsuba>;

} // namespace
} // namespace gilab::vpl

GILAB_PLUGIN(
    gilab::describe<gilab::vpl::Ir>(
        "ir", "Instant radiosity: direct light plus unclamped virtual point lights (eq. 11).",
        gilab::vpl::kIrParams),
    gilab::describe<gilab::vpl::ClampedIr>(
        "clamped_ir",
        "Instant radiosity with clamped VPL contributions (eq. 12), optionally bias-compensated.",
        gilab::vpl::kClampedParams),
    gilab::describe<gilab::vpl::MitsubaVpl>(
        "vpl", "Mitsuba 0.6's vpl: clamped instant radiosity taking its parameter names.",
        gilab::vpl::kMitsubaParams))
