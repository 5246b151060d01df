// Virtual point lights (Keller 1997), shared by the VPL integrators: particles traced from
// the emitters leave a VPL at every hit whose BSDF has a smooth (non-delta) lobe; through a
// delta lobe (mirror, glass) the particle only goes on. A VPL at y with arriving flux Phi sends
// toward x the intensity Phi f(y; wl -> x) |cos_y| (wl: toward where the light came from). On a
// Lambertian surface that is Phi rho / pi cos_y, so `intensity` stores Phi rho / pi and the
// contribution at x is intensity * cos_y * f(x) cos_x / d^2, with no BSDF query; on any other
// surface the VPL keeps the hit and wl, `intensity` stores Phi, and the host evaluates its BSDF
// in importance mode (gather.hpp). In participating media the particles scatter by the host's
// delta tracking too, and every scattering point in a medium leaves a VPL that sends Phi
// p(wl -> x) by the medium's phase function; they pass null boundaries without a VPL.
#pragma once

#include <gilab/low_discrepancy.hpp>
#include <gilab/media.hpp>
#include <gilab/plugin.hpp>

#include <memory>
#include <optional>
#include <vector>

namespace gilab::vpl {

// What a VPL that is not on a Lambertian surface needs to send by its BSDF: the hit, the
// direction its light came from, and max(rho) / pi, which clamping measures the lobe against
// (gather.hpp, sender_factor). Held apart so that the VPLs the gather loops stream through stay
// small.
struct SenderBsdf {
    gl_hit hit{};
    Vec3 wl{0.f};
    float lobe_norm = kInvPi; // a medium VPL's: the isotropic phase function's 1 / (4 pi)
};

struct Vpl {
    Vec3 p{0.f}, n{0.f}; // position and geometric normal (facing the side it lights)
    Vec3 p_error{0.f};
    Color intensity{0.f}; // Lambertian: Phi * rho / pi; otherwise Phi
    Color albedo{0.f};
    int bounce = 1;          // scattering events from the light: its paths have bounce + 2 segments
    float clamp_dist2 = 0.f; // vpl (Mitsuba 0.6): its own clamping distance, squared
    std::shared_ptr<SenderBsdf> bsdf; // null: Lambertian
    int32_t medium = -1;              // >= 0: a point in this medium, sending by its phase function
    bool lambert() const { return !bsdf; }
    bool in_medium() const { return medium >= 0; }
    gl_point point() const { return {to_gl(p), to_gl(n), to_gl(p_error)}; }
};

inline void set_flux(Vpl& v, Color flux) {
    v.intensity = v.lambert() ? flux * v.albedo * kInvPi : flux;
}

// A VPL at the point `at` of `medium`, lit from direction wl (its flux not yet set): it has no
// normal, and no albedo but the medium's (what it sends is the flux the walk gave it).
inline Vpl medium_vpl_at(Vec3 at, int32_t medium, Vec3 wl, int bounce) {
    Vpl v;
    v.p = at;
    v.medium = medium;
    v.bounce = bounce;
    v.albedo = Color(1.f);
    v.bsdf = std::make_shared<SenderBsdf>(SenderBsdf{{}, wl, kInvFourPi});
    return v;
}

// A VPL at hit lit from direction wl (its flux not yet set).
inline Vpl vpl_at(const Host& host, const gl_hit& hit, Vec3 wl, int bounce) {
    Vpl v;
    v.p = to_vec(hit.p);
    v.n = to_vec(hit.ng);
    if (glm::dot(v.n, wl) < 0.f) v.n = -v.n;
    v.p_error = to_vec(hit.p_error);
    v.albedo = host.bsdf_albedo(hit);
    v.bounce = bounce;
    if (!host.bsdf_is_diffuse(hit.bsdf)) {
        float m = max_component(v.albedo);
        v.bsdf = std::make_shared<SenderBsdf>(SenderBsdf{hit, wl, m > 0.f ? m * kInvPi : kInvPi});
    }
    return v;
}

// The VPLs that flux `flux` arriving at `hit` from direction wl leaves: none without a smooth
// lobe; one lighting the side wl is on; and, for a BSDF that transmits, one more for the other
// side (each side has its own shadow map).
inline void add_vpls(const Host& host, const gl_hit& hit, Vec3 wl, Color flux, int bounce,
                     std::vector<Vpl>& out) {
    uint32_t flags = host.bsdf_flags(hit);
    if (!(flags & GL_BSDF_SMOOTH) || is_black(flux)) return;
    Vpl v = vpl_at(host, hit, wl, bounce);
    set_flux(v, flux);
    if (is_black(v.intensity)) return;
    out.push_back(v);
    if (!v.lambert() && (flags & GL_BSDF_TRANSMISSION)) {
        v.n = -v.n;
        out.push_back(v);
    }
}

// Dimension d of light path i: independent (host sampler), or scrambled Halton for the first
// kHaltonDimensions dimensions (its key from the seeds, so a seed is one point set) and
// independent after them.
class PathSampler {
  public:
    // halton: null for independent paths
    PathSampler(const Host& host, uint32_t path, uint32_t seed, const ScrambledHalton* halton)
        : host_(host), path_(path), halton_(halton) {
        host_.sampler_start(smp_, path, 0xffffffffu - seed, 0); // a row no pixel uses
    }
    float next() {
        if (!halton_ || dim_ >= kHaltonDimensions) return host_.next_1d(smp_);
        return (*halton_)(dim_++, path_);
    }
    Vec2 next_2d() {
        float a = next();
        return {a, next()};
    }
    // The independent stream, for the host's queries that draw their own numbers (media).
    gl_sampler& stream() { return smp_; }

  private:
    const Host& host_;
    gl_sampler smp_;
    uint32_t path_;
    const ScrambledHalton* halton_;
    int dim_ = 0;
};

struct TraceParams {
    uint32_t paths = 1024;
    int max_depth = 5; // full path segments (Mitsuba's meaning); VPLs at bounces <= max_depth - 2
    bool halton = false;
    uint32_t seed = 0;
    // A VPL where each light path leaves an area emitter (bounce 0): the emitters' direct
    // light as VPLs, as Keller and Mitsuba 0.6's vpl do.
    bool emitter_vpls = false;
    // > 0: `paths` is ignored; as many light paths as it takes to leave this many VPLs (the
    // whole of the last one), Mitsuba 0.6's meaning of its sample count.
    uint32_t min_vpls = 0;
    // Mitsuba 0.6's pruning: a VPL is kept with probability (k + 1) / 51, k of 50 random camera
    // points seeing it, and its intensity divided by that probability.
    bool prune = false;
    // Mitsuba 0.6's order: Russian roulette (survival max(weight), at most 0.95) before the VPL
    // at a hit, which only a survivor leaves, with its flux divided by the survival probability:
    // fewer VPLs a path, so a VPL budget buys more paths.
    bool roulette_first = false;
};

// The VPLs of light path i, their flux that of one path (the caller divides by the count).
// halton: the scrambled Halton point set (null: independent paths).
inline void trace_path(const Host& host, const TraceParams& tp, const ScrambledHalton* halton,
                       uint32_t i, std::vector<Vpl>& out) {
    PathSampler ps(host, i, tp.seed, halton);
    gl_emitter_ray er;
    float u_pick = ps.next();
    Vec2 u_pos = ps.next_2d(), u_dir = ps.next_2d();
    if (!host.sample_emitter_ray(u_pick, u_pos, u_dir, er)) return;
    // pruning draws from a stream of its own (as Mitsuba's does), so the path's dimensions stay
    // those of its (quasi-random) sequence
    PathSampler pr(host, i, tp.seed + 0x9e3779b9u, nullptr);
    auto keep = [&](size_t first) { // pruning, for the VPLs from `first` on
        if (!tp.prune) return;
        size_t kept = first;
        for (size_t k = first; k < out.size(); ++k) {
            int seen = 0;
            for (int j = 0; j < 50; ++j) {
                Vec2 film = pr.next_2d() * Vec2(float(host.width()), float(host.height()));
                Ray ray;
                Color w;
                gl_hit hit;
                if (!host.camera_ray(film, Vec2(0.5f), ray, w) || !host.intersect(ray, hit)) {
                    ++seen; // as Mitsuba: a camera ray into the void counts as seeing it
                    continue;
                }
                const Vpl& v = out[k];
                seen += !host.occluded(point_of(hit), {to_gl(v.p), to_gl(v.n), to_gl(v.p_error)});
            }
            float accept = float(seen + 1) / 51.f;
            if (!(pr.next() < accept)) continue;
            out[kept] = out[k];
            out[kept].intensity /= accept;
            ++kept;
        }
        out.resize(kept);
    };
    Vec3 n0 = to_vec(er.origin.n);
    if (tp.emitter_vpls && (er.flags & GL_EMITTER_SURFACE) && er.pmf > 0.f && er.pdf_pos > 0.f) {
        // one-sided and cosine-weighted: a Lambertian VPL of intensity Le / (pmf pdf_pos)
        Vpl v;
        v.p = to_vec(er.origin.p);
        v.n = glm::dot(n0, to_vec(er.dir)) < 0.f ? -n0 : n0;
        v.p_error = to_vec(er.origin.p_error);
        v.intensity = to_color(er.le) / (er.pmf * er.pdf_pos);
        v.albedo = Color(1.f);
        v.bounce = 0;
        if (!is_black(v.intensity) && is_finite(v.intensity)) {
            size_t first = out.size();
            out.push_back(v);
            keep(first);
        }
    }
    int mb = tp.max_depth < 0 ? 1 << 20 : tp.max_depth - 2;
    Color flux = to_color(er.weight);
    Ray ray{to_vec(er.origin.p), to_vec(er.dir), 0.f, kInfinity};
    if ((er.flags & GL_EMITTER_SURFACE) && glm::dot(n0, n0) > 0.f)
        ray.org = offset_ray_origin(ray.org, to_vec(er.origin.p_error), n0, ray.dir);
    const bool media = host.has_media();
    LightStart start;
    if (media) start = light_start_medium(host, er.emitter, ray);
    int32_t medium = start.medium;
    const gl_hit* known = start.known(); // the first segment's hit, where it was traced
    for (int bounce = 1, nulls = 0; bounce <= mb && !is_black(flux);) {
        Color before = flux;
        Segment seg = trace_segment(host, ray, medium, ps.stream(), flux, known, start.found);
        known = nullptr;
        Vec3 wo = -ray.dir;
        size_t first = out.size();
        if (seg.scattered) { // a medium VPL; the scattering weight (albedo) is in flux already
            Vpl v = medium_vpl_at(to_vec(seg.at.p), medium, wo, bounce);
            float u_rr = ps.next();
            float u_lobe = ps.next();
            Vec2 u = ps.next_2d();
            float q = std::min(max_component(flux) / std::max(max_component(before), 1e-30f),
                               tp.roulette_first ? 0.95f : 1.f);
            if (tp.roulette_first) { // as at surfaces: only a survivor leaves its VPL
                if (!(u_rr < q)) break;
                flux /= q;
            }
            v.intensity = flux;
            if (!is_black(flux) && is_finite(flux)) {
                out.push_back(v);
                keep(first);
            }
            Vec3 wi;
            float pdf;
            if (!host.phase_sample(medium, wo, u_lobe, u, wi, pdf)) break;
            if (!tp.roulette_first) { // survival by the albedo, as a surface's
                if (!(u_rr < q)) break;
                flux /= q;
            }
            ray = {v.p, wi, 0.f, kInfinity};
            ++bounce;
            continue;
        }
        if (!seg.found) break;
        const gl_hit& hit = seg.hit;
        if (!tp.roulette_first) {
            add_vpls(host, hit, wo, flux, bounce, out);
            keep(first);
        }
        // Russian roulette on the scattering weight (a Lambertian surface's albedo):
        // survivors keep their flux; a null or glass surface passes every particle on
        float u_rr = ps.next();
        float u_lobe = ps.next();
        Vec2 u = ps.next_2d();
        gl_bsdf_sample bs;
        if (!host.bsdf_sample(hit, wo, u_lobe, u, bs, GL_MODE_IMPORTANCE)) break;
        Color w = to_color(bs.weight);
        float q = std::min(max_component(w), tp.roulette_first ? 0.95f : 1.f);
        if (!(u_rr < q)) break;
        if (tp.roulette_first) { // the VPL only where the particle survives, its flux / q
            flux /= q;
            add_vpls(host, hit, wo, flux, bounce, out);
            keep(first);
            flux *= w;
        } else {
            flux *= w / q;
        }
        ray = host.spawn(hit, to_vec(bs.wi));
        medium = host.medium_after(hit, to_vec(bs.wi), medium);
        // a null boundary in a medium scene is no bounce: the segment goes on through it
        if (media && (bs.flags & GL_BSDF_NULL)) {
            if (++nulls > 256) break;
            continue;
        }
        ++bounce;
    }
}

// Traces the light paths; deterministic for the host's seed, whatever the thread count. Runs
// in parallel. `paths_used` receives the number of light paths the VPLs stand for.
inline std::vector<Vpl> trace_vpls(const Host& host, const TraceParams& tp,
                                   uint32_t* paths_used = nullptr) {
    if (paths_used) *paths_used = 0;
    if (host.emitter_count() == 0) return {};
    if (tp.max_depth >= 0 && tp.max_depth < (tp.emitter_vpls ? 2 : 3))
        return {}; // no VPL is needed: direct light only, or not even that
    if (tp.min_vpls == 0 && tp.paths == 0) return {};
    std::optional<ScrambledHalton> halton;
    if (tp.halton) { // one point set per seed pair: a key from the host's sampler
        gl_sampler s;
        host.sampler_start(s, 0xfffffffeu, 0xffffffffu - tp.seed, 0);
        float a = host.next_1d(s), b = host.next_1d(s);
        halton.emplace(scramble_key(a, b));
    }
    std::vector<std::vector<Vpl>> per_path;
    uint32_t paths = 0;
    size_t count = 0;
    for (;;) { // batches of paths until there are enough VPLs
        uint32_t begin = uint32_t(per_path.size());
        uint32_t n = tp.min_vpls == 0 ? tp.paths : std::clamp<uint32_t>(tp.min_vpls, 256, 1u << 20);
        per_path.resize(size_t(begin) + n);
        host.parallel_for(n, [&](uint64_t b, uint64_t e) {
            for (uint64_t i = b; i < e; ++i)
                trace_path(host, tp, halton ? &*halton : nullptr, uint32_t(begin + i),
                           per_path[begin + i]);
        });
        if (tp.min_vpls == 0) {
            paths = n;
            break;
        }
        for (paths = begin; paths < per_path.size() && count < tp.min_vpls; ++paths)
            count += per_path[paths].size();
        // enough; or no VPL from 10,000 paths (Mitsuba gives up there too); or a scene that
        // leaves almost none, where 1024 paths per VPL asked for is where this stops looking
        size_t cap = std::min(std::max<size_t>(10000, size_t(tp.min_vpls) * 1024), size_t(1) << 31);
        if (count >= tp.min_vpls || (count == 0 && per_path.size() >= 10000) ||
            per_path.size() >= cap)
            break;
    }
    if (tp.min_vpls > 0 && count < tp.min_vpls)
        host.log(GL_LOG_WARN, "only " + std::to_string(count) + " VPLs from " +
                                  std::to_string(paths) + " light paths, of " +
                                  std::to_string(tp.min_vpls) + " asked for");
    std::vector<Vpl> all;
    for (uint32_t i = 0; i < paths; ++i)
        for (Vpl& v : per_path[i]) {
            v.intensity /= float(paths);
            all.push_back(v);
        }
    if (paths_used) *paths_used = paths;
    return all;
}

} // namespace gilab::vpl
