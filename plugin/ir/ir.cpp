// Instant radiosity (Keller 1997) and its clamped form: `ir`, `clamped_ir`, and `vpl`, Mitsuba
// 0.6's vpl with its parameters and their meaning. At every camera hit with a smooth lobe:
// emission, direct light from the real emitters (one emitter sample, or with direct=vpl VPLs on
// the area emitters), and the sum over VPLs of their light, every VPL or a lightcut, with
// visibility by batched shadow rays or by per-VPL shadow maps. clamped_ir bounds each VPL's
// geometry term (eq. 12) and can recover the clamped energy (Kollig & Keller 2004) without bias.
// In participating media VPLs sit on medium points too, camera paths gather at them, every
// connection carries its transmittance, and clamping bounds G fr with the phase functions in
// place of the cosine-weighted BSDFs (gather.hpp); visibility by shadow maps and lightcuts do
// not model transmittance and are refused there.
#include "../vpl/camera_path.hpp"
#include "../vpl/clamp_distance.hpp"
#include "../vpl/gather.hpp"
#include "../vpl/lightcut.hpp"
#include "../vpl/shadow_gather.hpp"
#include "../vpl/shadow_map.hpp"
#include "../vpl/vpl.hpp"
#include "params.hpp"

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <numeric>

namespace gilab::vpl {
namespace {

enum class Flavor { Ir, Clamped, Mitsuba };

class InstantRadiosity final : public Integrator {
  private:
    // Luminance of VPL terms before clamping, and what the clamp took away.
    struct Energy {
        double total = 0, removed = 0;
    };
    // What one tile's samples count, and which VPLs the current camera sample gathers.
    struct Tally {
        Energy energy;
        uint64_t cuts = 0, cut_nodes = 0, capped = 0, full = 0; // gather=lightcuts
        // vpl's pixel_samples: this camera sample gathers the VPLs k with k % subsets == subset,
        // each weighted by `subsets`
        uint32_t subset = 0, subsets = 1;
        CutScratch cut; // gather=lightcuts' working memory
    };

  public:
    InstantRadiosity(Host host, Params p, Flavor flavor)
        : host_(host), flavor_(flavor), media_(host_.has_media()) {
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
        std::string direct = p.get_string("direct");
        if (direct != "sample" && direct != "vpl")
            throw std::runtime_error("direct must be sample or vpl, got '" + direct + "'");
        direct_vpl_ = trace_.emitter_vpls = direct == "vpl";
        if (flavor == Flavor::Mitsuba) {
            int64_t n = p.get_int("vpl_count");
            trace_.min_vpls = uint32_t(n > 0 ? n : host_.spp());
            trace_.prune = p.get_bool("prune");
            trace_.roulette_first = true;
            trace_.halton = p.get_bool("quasi_random");
            clamping_ = float(p.get_float("clamping"));
            per_vpl_clamp_ = true;
            gather_once_ = true;
            pixel_samples_ = uint32_t(p.get_int("pixel_samples"));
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
        if (media_ && shadow_maps_)
            throw std::runtime_error("visibility=" + vis +
                                     " does not carry the transmittance of "
                                     "participating media, and this scene has a <medium>: use "
                                     "visibility=ray");
        if (media_ && lightcuts_)
            throw std::runtime_error("gather=lightcuts does not carry the transmittance of "
                                     "participating media, and this scene has a <medium>: use "
                                     "gather=all");
        if (flavor == Flavor::Clamped) {
            clamp_ = float(p.get_float("clamp"));
            clamping_ = clamp_ > 0.f ? 0.f : float(p.get_float("clamping"));
            compensate_ = p.get_bool("bias_compensation");
            compensation_depth_ = int(p.get_int("compensation_depth"));
        }
    }

    void preprocess() override {
        trace_.seed = seed_;
        uint32_t paths = 0;
        vpls_ = trace_vpls(host_, trace_, &paths);
        gl_vec3 lo, hi;
        host_.api()->scene_bounds(host_.api()->ctx, &lo, &hi);
        float radius = 0.5f * glm::length(to_vec(hi) - to_vec(lo));
        if (per_vpl_clamp_)
            set_clamp_distances(host_, vpls_, clamping_, to_vec(lo), to_vec(hi));
        else
            dmin2_ = clamping_ * radius * clamping_ * radius;
        if (direct_vpl_) find_unrepresented_emitters();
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
            tree_ = LightTree(host_, vpls_, 2.f * radius, seed_, find_tree_lights());
            host_.report_stat("lightcuts_lights_in_tree", double(tree_lights_.size()));
            // their light is the cut's now, not direct_rest's
            if (!tree_lights_.empty()) point_emitters_.clear();
            host_.report_stat("lightcuts_tree_nodes", double(tree_.size()));
            host_.report_stat("lightcuts_tree_bytes", double(tree_.bytes()));
            host_.report_stat("lightcuts_tree_depth", double(tree_.depth()));
            host_.report_stat("lightcuts_vpls_beside_tree", double(tree_.singles().size()));
        }
        host_.report_stat("vpl_count", double(vpls_.size()));
        host_.report_stat("light_paths", double(paths));
        host_.log(GL_LOG_INFO, std::to_string(vpls_.size()) + " VPLs from " +
                                   std::to_string(paths) + " light paths");
    }

    void render_tile(const gl_tile& tile, uint32_t first, uint32_t count) override {
        Tally tally;
        if (shadow_maps_) {
            render_tile_vpl_major(tile, first, count, tally);
            record(tally);
            return;
        }
        for (uint32_t y = tile.y0; y < tile.y1; ++y)
            for (uint32_t x = tile.x0; x < tile.x1; ++x)
                for (uint32_t s = first; s < first + count; ++s)
                    for (uint32_t k = 0; k < camera_samples(s); ++k) {
                        gl_sampler smp;
                        Vec2 film = start_sample(smp, x, y, s, k, tally);
                        Ray ray;
                        Color w;
                        Color value(0.f);
                        if (host_.camera_ray(film, host_.next_2d(smp), ray, w))
                            value = w * radiance(ray, smp, film, tally, nullptr);
                        host_.film_add(tile, film, value);
                    }
        record(tally);
    }

  private:
    // Camera samples that pass s takes in each pixel: vpl gathers once, in pass 0, over
    // pixel_samples camera samples that divide the VPLs between them.
    uint32_t camera_samples(uint32_t s) const {
        if (!gather_once_) return 1;
        return s == 0 ? pixel_samples_ : 0;
    }

    // Starts camera sample k of pass s at pixel (x, y); its film position.
    Vec2 start_sample(gl_sampler& smp, uint32_t x, uint32_t y, uint32_t s, uint32_t k,
                      Tally& tally) const {
        Vec2 px{float(x), float(y)};
        if (!gather_once_) {
            host_.sampler_start(smp, x, y, s);
            return px + host_.next_2d(smp);
        }
        tally.subset = k;
        tally.subsets = pixel_samples_;
        if (pixel_samples_ == 1) {
            host_.sampler_start(smp, x, y, k);
            return px + Vec2(0.5f);
        }
        // the pixel's samples stratified, as a scrambled (0,2)-sequence whose keys come from
        // the host's sampler: edges see an even spread of sub-pixel positions, not clumps
        host_.sampler_start(smp, x, y, pixel_samples_);
        Vec2 a = host_.next_2d(smp), b = host_.next_2d(smp);
        uint32_t key_x = scramble_key(a.x, a.y), key_y = scramble_key(b.x, b.y);
        host_.sampler_start(smp, x, y, k);
        return px + scrambled_sobol_2d(k, key_x, key_y);
    }

    // Receivers whose VPL sums the tile-wide shadow-map gather adds later, with the path
    // throughput that reached them and the pixel they belong to.
    struct Deferred {
        std::vector<Receiver> receivers;
        std::vector<Color> throughput;
        std::vector<size_t> pixel;
        std::vector<uint32_t> subsets; // which VPLs each receiver gathers (Tally::subset)
        size_t current = 0;
        uint32_t subset = 0;
        void push(const Receiver& r, Color w) {
            receivers.push_back(r);
            throughput.push_back(w);
            pixel.push_back(current);
            subsets.push_back(subset);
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

    using Smooth = std::function<Color(const Site&, Vec3, int, Color, gl_sampler&)>;
    using Path = CameraPath<Smooth>;

    Color radiance(const Ray& ray, gl_sampler& smp, Vec2 film, Tally& tally,
                   Deferred* deferred) const {
        const Path* self = nullptr;
        Smooth smooth = [&](const Site& at, Vec3 wo, int segments, Color w, gl_sampler& s) {
            return reflected(*self, at, wo, s, tally, segments, nullptr, w, deferred);
        };
        Path path(host_, max_depth_, hide_emitters_, smooth);
        self = &path;
        return host_.checked(path.incident(ray, 1, Color(1.f), smp), film, -1, "camera path");
    }

    // Light leaving `at` toward wo through its smooth lobes: direct light, VPLs and bias
    // compensation; `segments` counts the path from the camera to `at`. toward: weighted for a
    // compensation (above). deferred: the VPL sum is left to the tile-wide gather.
    Color reflected(const Path& path, const Site& at, Vec3 wo, gl_sampler& smp, Tally& tally,
                    int segments, const Toward* toward, Color throughput,
                    Deferred* deferred) const {
        Color L(0.f);
        if (max_depth_ >= 0 && segments + 1 > max_depth_) return L;
        if (direct_vpl_) {
            L += direct_rest(at, wo, smp, toward);
        } else {
            Vec3 wl; // the point-like emitters in the light tree are gathered with the VPLs
            uint32_t skip = tree_lights_.empty() ? 0u : uint32_t(GL_EMITTER_DELTA_POSITION);
            Color d =
                direct_light(host_, at, wo, smp, shadow_maps_ ? &cubes_ : nullptr, &wl, 0, skip);
            if (!is_black(d)) L += d * weight(toward, wl);
        }
        if (deferred && !toward) {
            Receiver r = receiver(at, wo, segments);
            if (r.reflects) deferred->push(r, throughput);
        } else {
            L += gather(at, wo, segments, tally, toward, luminance(L), smp);
        }
        if (compensate_ && segments < compensation_depth_) {
            Vec3 wc;
            Color c = compensation(path, at, wo, smp, tally, segments, throughput, wc);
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

    // Residual weight of the clamp for a light point at distance^2 d2 seen under q = G fr,
    // where distances below sqrt(dmin2) are clamped.
    float residual(float q, float d2, float dmin2) const {
        if (clamp_ > 0.f) return q > clamp_ ? 1.f - clamp_ / q : 0.f;
        if (dmin2 > 0.f) return d2 < dmin2 ? 1.f - d2 / dmin2 : 0.f;
        return 0.f;
    }
    float residual(float q, float d2) const { return residual(q, d2, dmin2_); }

    Receiver receiver(const Site& at, Vec3 wo, int segments) const {
        // VPL at bounce b: light -> y (b segments) -> x -> camera (segments)
        return make_receiver(host_, at, wo, max_depth_ < 0 ? 1 << 30 : max_depth_ - segments - 1);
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
            float kept =
                1.f - residual(vt.g_fr, vt.d2, per_vpl_clamp_ ? vpls_[k].clamp_dist2 : dmin2_);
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
    Color gather(const Site& at, Vec3 wo, int segments, Tally& tally, const Toward* toward,
                 float known, gl_sampler& smp) const {
        const gl_hit& hit = at.hit; // lightcuts, below, are vacuum's: a surface hit
        Receiver r = receiver(at, wo, segments);
        if (!r.reflects) return Color(0.f);
        if (tally.subsets > 1) // vpl's pixel_samples
            return gather_each(AllVpls{vpls_.size(), tally.subset, tally.subsets}, r, at.point(),
                               tally, toward, smp) *
                   float(tally.subsets);
        // the tree holds VPLs of every bounce: a point behind a specular chain, which takes only
        // the lower ones, gathers them all; so does one whose BSDF the host cannot bound
        bool bounded = r.lambert || (lightcuts_ && host_.bsdf_bound(hit, wo, r.ns, -1.f) >= 0.f);
        if (!lightcuts_ || tree_.empty() || !bounded || r.max_bounce < tree_.max_bounce()) {
            if (lightcuts_) ++tally.full;
            Color lights(0.f);
            for (const auto& light : tree_lights_) {
                CutTerm t;
                if (light_term(light, hit, wo, toward, t) && !host_.occluded(point_of(hit), t.to))
                    lights += t.t;
            }
            return lights + gather_each(all_vpls(), r, at.point(), tally, toward, smp);
        }
        Color L = gather_each(tree_.singles(), r, point_of(hit), tally, toward, smp);
        CutReceiver cr;
        cr.x = r.x;
        cr.frame = Frame(r.ns);
        if (!r.lambert) {
            cr.host = &host_;
            cr.glossy = &hit;
            cr.wo = wo;
        }
        cr.fr_max = max_component(r.fr);
        cr.clamp = flavor_ == Flavor::Ir ? 0.f : clamp_;
        cr.min_dist2 = flavor_ == Flavor::Ir || clamp_ > 0.f ? 0.f : dmin2_;
        auto cut_term = [&](uint32_t k, CutTerm& out) {
            if (k >= vpls_.size())
                return light_term(tree_lights_[k - vpls_.size()], hit, wo, toward, out);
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
                                 known + luminance(L), tally.cut, cut_term);
        tally.energy.total += cut.lum_all;
        tally.energy.removed += cut.lum_all - cut.lum_kept;
        ++tally.cuts;
        tally.cut_nodes += cut.size;
        tally.capped += cut.capped;
        return L + cut.L;
    }

    // The sum over the VPLs `which` (indices) at r: shadow rays in batches, or in media each
    // segment's transmittance.
    template <class Indices>
    Color gather_each(const Indices& which, const Receiver& r, gl_point here, Tally& tally,
                      const Toward* toward, gl_sampler& smp) const {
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
            if (!term(k, r, tally.energy, t, wi, dist)) continue;
            if (toward) {
                t *= weight(toward, wi);
                if (is_black(t)) continue;
            }
            if (shadow_maps_) {
                if (maps_->visible(k, -wi, dist, std::abs(glm::dot(r.ng, wi)))) L += t;
                continue;
            }
            const Vpl& v = vpls_[k];
            if (media_) {
                L += t * host_.transmittance(here, v.point(), r.medium_toward(host_, wi), smp);
                continue;
            }
            from[n] = here;
            to[n] = v.point();
            terms[n] = t;
            if (++n == kBatch) flush();
        }
        flush();
        return L;
    }

    // first, first + step, ... below n, without storing them.
    struct AllVpls {
        size_t n, first = 0, step = 1;
        struct It {
            size_t i, step;
            size_t operator*() const { return i; }
            It& operator++() {
                i += step;
                return *this;
            }
            bool operator!=(const It& o) const { return i < o.i; }
        };
        It begin() const { return {first, step}; }
        It end() const { return {n, step}; }
    };
    AllVpls all_vpls() const { return {vpls_.size()}; }

    // Shadow maps: VPL-major over the whole tile, so that each VPL's map is read from cache for
    // every receiver instead of from memory for every receiver-VPL pair. The camera paths run
    // first, deferring their VPL sums; Lambertian pairs at first hits go through the vectorized
    // kernel (unclamped ir), all others through the general term.
    void render_tile_vpl_major(const gl_tile& tile, uint32_t first, uint32_t count, Tally& tally) {
        struct Px {
            Vec2 film;
            Color w, L;
        };
        std::vector<Px> px;
        std::vector<Receiver> fast;
        std::vector<size_t> fast_owner, general, everyone;
        Receivers soa;
        Deferred deferred;
        for (uint32_t s = first; s < first + count; ++s) {
            if (camera_samples(s) == 0) continue;
            px.clear();
            deferred = Deferred{};
            for (uint32_t y = tile.y0; y < tile.y1; ++y)
                for (uint32_t x = tile.x0; x < tile.x1; ++x)
                    for (uint32_t k = 0; k < camera_samples(s); ++k) {
                        gl_sampler smp;
                        Px p;
                        p.film = start_sample(smp, x, y, s, k, tally);
                        p.L = Color(0.f);
                        Ray ray;
                        deferred.current = px.size();
                        deferred.subset = tally.subset;
                        if (host_.camera_ray(p.film, host_.next_2d(smp), ray, p.w))
                            p.L = radiance(ray, smp, p.film, tally, &deferred);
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
            everyone.resize(deferred.receivers.size());
            std::iota(everyone.begin(), everyone.end(), size_t(0));
            std::vector<Color> sums(deferred.receivers.size(), Color(0.f));
            for (size_t k = 0; k < vpls_.size(); ++k) {
                const Vpl& v = vpls_[k];
                bool by_kernel = v.lambert() && v.bounce <= first_hit_bounce && !fast.empty();
                if (by_kernel) gather_vpl(v, maps_->view(k), 0.f, soa);
                for (size_t i : by_kernel ? general : everyone) {
                    if (deferred.subsets[i] != k % pixel_samples_) continue;
                    Color t;
                    Vec3 wi;
                    float dist;
                    const Receiver& r = deferred.receivers[i];
                    if (term(k, r, tally.energy, t, wi, dist) &&
                        maps_->visible(k, -wi, dist, std::abs(glm::dot(r.ng, wi))))
                        sums[i] += t;
                }
            }
            for (size_t j = 0; j < fast.size(); ++j)
                sums[fast_owner[j]] += soa.sum(j);
            for (size_t i = 0; i < sums.size(); ++i) {
                Px& p = px[deferred.pixel[i]];
                p.L += host_.checked(deferred.throughput[i] * sums[i] *
                                         float(gather_once_ ? pixel_samples_ : 1),
                                     p.film, -1, "vpl gather");
            }
            for (Px& p : px)
                host_.film_add(tile, p.film, p.w * p.L);
        }
    }

    // Kollig & Keller: sample a direction wc at x; where the clamp removed part of the light
    // that point y sends to x, add that part, computing y's reflected light the same way, with
    // the light y gets through delta lobes further on. In media y is where the host's delta
    // tracking stops the ray: a medium point, or a surface.
    Color compensation(const Path& path, const Site& at, Vec3 wo, gl_sampler& smp, Tally& tally,
                       int segments, Color throughput, Vec3& wc) const {
        float u_lobe = host_.next_1d(smp);
        Vec2 u = host_.next_2d(smp);
        wc = Vec3(0.f);
        Vec3 wi;
        Color w;
        Ray ray;
        if (!at.sample_smooth(host_, wo, u_lobe, u, wi, w, ray)) return Color(0.f);
        int32_t medium = at.medium_toward(host_, wi);
        Segment seg = trace_segment(host_, ray, medium, smp, w);
        if (!seg.found && !seg.scattered) return Color(0.f);
        Site y =
            seg.scattered ? Site::medium_point(seg.at, medium) : Site::surface(seg.hit, medium);
        wc = wi; // what a compensation above this one weighs whatever is returned by
        Toward t;
        t.wx = -wi;
        Vec3 d = to_vec(y.hit.p) - to_vec(at.hit.p);
        t.d2 = glm::dot(d, d);
        if (clamp_ <= 0.f && !(t.d2 < dmin2_)) return Color(0.f); // distance clamping only
        t.fx = max_component(at.scatter(host_, wo, wi));
        const gl_hit& next = y.hit;
        // direct=vpl: the emitter VPLs' light was clamped too; its residual is y's emission
        Color emitted(0.f);
        if (direct_vpl_ && !y.in_medium && next.emitter >= 0) {
            Vec3 ng = to_vec(next.ng);
            float cos_y = std::abs(glm::dot(ng, t.wx));
            Color le = to_color(
                host_.api()->emitter_eval(host_.api()->ctx, next.emitter, &next, to_gl(t.wx)));
            emitted = w * le * residual(t.fx * cos_y / t.d2, t.d2);
        }
        if (!y.in_medium && !(host_.bsdf_flags(next) & GL_BSDF_SMOOTH)) return emitted;
        // y as a VPL lighting x
        t.sender = y.in_medium ? medium_vpl_at(to_vec(next.p), medium, t.wx, 1)
                               : vpl_at(host_, next, t.wx, 1);
        // a Lambertian y: the weight is one number, and often zero
        if (t.sender.lambert() && !(weight(&t, Vec3(0.f)) > 0.f)) return emitted;
        Color Lr = reflected(path, y, t.wx, smp, tally, segments + 1, &t, throughput * w, nullptr);
        Vec3 w_caustic;
        Color c = path.caustic(y, t.wx, segments + 1, throughput * w, smp, &w_caustic);
        if (!is_black(c)) Lr += c * weight(&t, w_caustic);
        return emitted + w * Lr;
    }

    // A point-like emitter's light at the hit, unclamped (exact: its sample is deterministic),
    // weighed for a compensation's receiver, for the light tree.
    bool light_term(const std::pair<int32_t, float>& light, const gl_hit& hit, Vec3 wo,
                    const Toward* toward, CutTerm& out) const {
        gl_emitter_sample ls;
        if (!host_.sample_emitter(point_of(hit), light.second, Vec2(0.5f), ls) ||
            ls.emitter != light.first || !(ls.pdf > 0.f))
            return false;
        Vec3 wl = to_vec(ls.wi);
        Color t = host_.bsdf_eval(hit, wo, wl) * to_color(ls.weight) * ls.pdf * weight(toward, wl);
        if (is_black(t) || !is_finite(t)) return false;
        out = {t, ls.at, 0.f, 0.f};
        return true;
    }

    // gather=lightcuts: the point-like emitters join the VPLs in the tree. The bound needs the
    // largest intensity: a point light's is its intensity; a spot's or a projector's, the
    // largest of 256 stratified directions (its peak, unless the profile is finer than that).
    std::vector<TreeLight> find_tree_lights() {
        std::vector<TreeLight> lights;
        std::vector<float> cdf = emitter_cdf();
        for (uint32_t i = 0; i < host_.emitter_count(); ++i) {
            if (!(host_.emitter_flags(int32_t(i)) & GL_EMITTER_DELTA_POSITION) ||
                !(cdf[i + 1] > cdf[i]))
                continue;
            float u_pick = 0.5f * (cdf[i] + cdf[i + 1]);
            TreeLight tl;
            bool found = false;
            for (int s = 0; s < 256; ++s) {
                gl_emitter_ray er;
                Vec2 u((s % 16 + 0.5f) / 16.f, (s / 16 + 0.5f) / 16.f);
                if (!host_.sample_emitter_ray(u_pick, Vec2(0.5f), u, er) ||
                    er.emitter != int32_t(i))
                    continue;
                found = true;
                tl.p = to_vec(er.origin.p);
                tl.lum = std::max(tl.lum, luminance(to_color(er.le)));
            }
            if (!found || !(tl.lum > 0.f)) continue;
            lights.push_back(tl);
            tree_lights_.push_back({int32_t(i), u_pick});
        }
        return lights;
    }

    // direct=vpl: the light of the emitters that the VPLs do not carry. A point-like emitter's
    // sample is deterministic, so each is taken exactly (picked at the middle of its interval of
    // the host's pick, its pmf taken out again); the infinite ones by one sample.
    Color direct_rest(const Site& at, Vec3 wo, gl_sampler& smp, const Toward* toward) const {
        Color L(0.f);
        gl_point here = at.point();
        for (const auto& [emitter, u_pick] : point_emitters_) {
            gl_emitter_sample ls;
            if (!host_.sample_emitter(here, u_pick, Vec2(0.5f), ls) || ls.emitter != emitter ||
                !(ls.pdf > 0.f))
                continue;
            Vec3 wl = to_vec(ls.wi);
            Color f = at.scatter(host_, wo, wl);
            if (is_black(f)) continue;
            const DepthCube* cube =
                shadow_maps_ && size_t(emitter) < cubes_.size() ? cubes_[emitter].get() : nullptr;
            Color seen = cube ? Color(cube->visible(to_vec(here.p)) ? 1.f : 0.f)
                              : host_.transmittance(here, ls.at, at.medium_toward(host_, wl), smp);
            L += f * seen * to_color(ls.weight) * ls.pdf * weight(toward, wl);
        }
        if (infinite_emitters_) {
            Vec3 wl;
            Color d = direct_light(host_, at, wo, smp, nullptr, &wl, GL_EMITTER_INFINITE);
            if (!is_black(d)) L += d * weight(toward, wl);
        }
        return L;
    }

    // The emitters' intervals in the host's pick (in index order, by their pmfs).
    std::vector<float> emitter_cdf() const {
        std::vector<float> cdf{0.f};
        for (uint32_t i = 0; i < host_.emitter_count(); ++i)
            cdf.push_back(cdf.back() + host_.emitter_pmf(int32_t(i)));
        return cdf;
    }

    void find_unrepresented_emitters() {
        std::vector<float> cdf = emitter_cdf();
        for (uint32_t i = 0; i < host_.emitter_count(); ++i) {
            uint32_t f = host_.emitter_flags(int32_t(i));
            if ((f & GL_EMITTER_DELTA_POSITION) && cdf[i + 1] > cdf[i])
                point_emitters_.push_back({int32_t(i), 0.5f * (cdf[i] + cdf[i + 1])});
            infinite_emitters_ |= (f & GL_EMITTER_INFINITE) != 0;
        }
    }

    // visibility=shadowmap: point-like real emitters (point, spot, projector) get depth cubes.
    void build_light_cubes() {
        std::vector<float> cdf = emitter_cdf();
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

    void record(const Tally& e) const {
        std::lock_guard<std::mutex> lock(energy_mutex_);
        Energy& en = sum_.energy;
        en.total += e.energy.total;
        en.removed += e.energy.removed;
        if (flavor_ != Flavor::Ir)
            host_.report_stat("clamped_energy_fraction",
                              en.total > 0 ? en.removed / en.total : 0.0);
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
    bool media_; // the scene has participating media
    TraceParams trace_;
    int max_depth_ = 5;
    uint32_t seed_ = 0;
    bool ism_ = false;
    int ism_res_ = 32;
    float ism_bias_ = 0.02f;
    IsmSettings ism_settings_;
    bool hide_emitters_ = false, shadow_maps_ = false, gather_once_ = false, compensate_ = false;
    int sm_res_ = 64, compensation_depth_ = 8;
    uint32_t pixel_samples_ = 1;
    float sm_bias_ = 0.01f, clamp_ = 0.f, clamping_ = 0.f, dmin2_ = 0.f;
    std::vector<Vpl> vpls_;
    std::unique_ptr<ShadowMaps> maps_;
    std::vector<std::unique_ptr<DepthCube>> cubes_;
    bool lightcuts_ = false, direct_vpl_ = false, per_vpl_clamp_ = false,
         infinite_emitters_ = false;
    std::vector<std::pair<int32_t, float>> point_emitters_; // direct=vpl: (emitter, its pick)
    std::vector<std::pair<int32_t, float>> tree_lights_;    // lightcuts: the same, in the tree
    float cut_error_ = 0.02f;
    uint32_t max_cut_ = 1000;
    LightTree tree_;
    mutable std::mutex energy_mutex_;
    mutable Tally sum_;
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
