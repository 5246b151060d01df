// Virtual point lights (Keller 1997), shared by the VPL integrators: particles traced from
// the emitters leave a VPL at every hit whose BSDF has a smooth (non-delta) lobe; through a
// delta lobe (mirror, glass) the particle only goes on. A VPL at y with arriving flux Phi sends
// toward x the intensity Phi f(y; wl -> x) |cos_y| (wl: toward where the light came from). On a
// Lambertian surface that is Phi rho / pi cos_y, so `intensity` stores Phi rho / pi and the
// contribution at x is intensity * cos_y * f(x) cos_x / d^2, with no BSDF query; on any other
// surface the VPL keeps the hit and wl, `intensity` stores Phi, and the host evaluates its BSDF
// in importance mode (gather.hpp).
#pragma once

#include <gilab/plugin.hpp>

#include <memory>
#include <vector>

namespace gilab::vpl {

// What a VPL that is not on a Lambertian surface needs to send by its BSDF: the hit, the
// direction its light came from, and max(rho) / pi, which clamping measures the lobe against
// (gather.hpp, sender_factor). Held apart so that the VPLs the gather loops stream through stay
// small.
struct SenderBsdf {
    gl_hit hit{};
    Vec3 wl{0.f};
    float lobe_norm = kInvPi;
};

struct Vpl {
    Vec3 p{0.f}, n{0.f}; // position and geometric normal (facing the side it lights)
    Vec3 p_error{0.f};
    Color intensity{0.f}; // Lambertian: Phi * rho / pi; otherwise Phi
    Color albedo{0.f};
    int bounce = 1; // surface hits from the light: the path through it has bounce + 2 segments
    std::shared_ptr<SenderBsdf> bsdf; // null: Lambertian
    bool lambert() const { return !bsdf; }
};

inline void set_flux(Vpl& v, Color flux) {
    v.intensity = v.lambert() ? flux * v.albedo * kInvPi : flux;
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

// Radical inverse in base b, for Halton light paths.
inline float radical_inverse(uint32_t base, uint64_t i) {
    double inv = 1.0 / base, f = inv, r = 0.0;
    while (i > 0) {
        r += f * double(i % base);
        i /= base;
        f *= inv;
    }
    return float(std::min(r, 0.99999994));
}

// Dimension d of light path i: independent (host sampler) or Halton with a per-dimension
// Cranley-Patterson rotation from the host sampler, so different seeds give different sets.
class PathSampler {
  public:
    PathSampler(const Host& host, uint32_t path, uint32_t seed, bool halton)
        : host_(host), path_(path), halton_(halton) {
        host_.sampler_start(smp_, path, 0xffffffffu - seed, 0); // a row no pixel uses
    }
    float next() {
        float r = host_.next_1d(smp_);
        if (!halton_ || dim_ >= kPrimes) return r;
        float h = radical_inverse(kPrime[dim_++], path_ + 1) + r;
        return h >= 1.f ? h - 1.f : h;
    }
    Vec2 next_2d() {
        float a = next();
        return {a, next()};
    }

  private:
    static constexpr int kPrimes = 16;
    static constexpr uint32_t kPrime[kPrimes] = {2,  3,  5,  7,  11, 13, 17, 19,
                                                 23, 29, 31, 37, 41, 43, 47, 53};
    const Host& host_;
    gl_sampler smp_;
    uint32_t path_;
    bool halton_;
    int dim_ = 0;
};

struct TraceParams {
    uint32_t paths = 1024;
    int max_depth = 5; // full path segments (Mitsuba's meaning); VPLs at bounces <= max_depth - 2
    bool halton = false;
    uint32_t seed = 0;
};

// Traces `paths` light paths; deterministic for the host's seed. Runs in parallel.
inline std::vector<Vpl> trace_vpls(const Host& host, const TraceParams& tp) {
    if (host.emitter_count() == 0 || tp.paths == 0) return {};
    if (tp.max_depth >= 0 && tp.max_depth < 3) return {}; // direct light only: no VPL is needed
    std::vector<std::vector<Vpl>> per_path(tp.paths);
    host.parallel_for(tp.paths, [&](uint64_t begin, uint64_t end) {
        int mb = tp.max_depth < 0 ? 1 << 20 : tp.max_depth - 2;
        for (uint64_t i = begin; i < end; ++i) {
            PathSampler ps(host, uint32_t(i), tp.seed, tp.halton);
            gl_emitter_ray er;
            float u_pick = ps.next();
            Vec2 u_pos = ps.next_2d(), u_dir = ps.next_2d();
            if (!host.sample_emitter_ray(u_pick, u_pos, u_dir, er)) continue;
            Color flux = to_color(er.weight) / float(tp.paths);
            Ray ray{to_vec(er.origin.p), to_vec(er.dir), 0.f, kInfinity};
            Vec3 n0 = to_vec(er.origin.n);
            if ((er.flags & GL_EMITTER_SURFACE) && glm::dot(n0, n0) > 0.f)
                ray.org = offset_ray_origin(ray.org, to_vec(er.origin.p_error), n0, ray.dir);
            for (int bounce = 1; bounce <= mb && !is_black(flux); ++bounce) {
                gl_hit hit;
                if (!host.intersect(ray, hit)) break;
                Vec3 wo = -ray.dir;
                add_vpls(host, hit, wo, flux, bounce, per_path[i]);
                // Russian roulette on the scattering weight (a Lambertian surface's albedo):
                // survivors keep their flux; a null or glass surface passes every particle on
                float u_rr = ps.next();
                float u_lobe = ps.next();
                Vec2 u = ps.next_2d();
                gl_bsdf_sample bs;
                if (!host.bsdf_sample(hit, wo, u_lobe, u, bs, GL_MODE_IMPORTANCE)) break;
                Color w = to_color(bs.weight);
                float q = std::min(max_component(w), 1.f);
                if (!(u_rr < q)) break;
                flux *= w / q;
                ray = host.spawn(hit, to_vec(bs.wi));
            }
        }
    });
    std::vector<Vpl> all;
    for (auto& v : per_path)
        all.insert(all.end(), v.begin(), v.end());
    return all;
}

} // namespace gilab::vpl
