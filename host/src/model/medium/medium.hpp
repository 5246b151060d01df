// Participating media: Mitsuba's homogeneous and heterogeneous media, with sigma_t (times
// `scale`) and albedo as volumes and a phase function. Distances are drawn by delta tracking
// against a majorant (null collisions where the medium is thinner than it, or where sigma_t
// differs between colour channels); transmittance is exact in homogeneous media and estimated
// by ratio tracking in heterogeneous ones. A heterogeneous medium keeps a coarse grid of
// majorants, so that sparse smoke is tracked at its own density, not its densest voxel's.
#pragma once

#include "model/medium/phase.hpp"
#include "model/medium/volume.hpp"

#include <gilab/hash.hpp>

#include <string>

namespace gilab {

// The uniform numbers delta and ratio tracking draw, as many as they need: a splitmix64
// stream from a key (the renderer's: one dimension of the path's sampler), inline, since a
// ray with many tentative collisions draws numbers by the dozen.
struct MediumRng {
    uint64_t state = 0;
    float operator()() {
        state += 0x9e3779b97f4a7c15ull;
        return float(uint32_t(mix64(state) >> 40)) * 0x1p-24f; // 24 bits: [0, 1)
    }
};

// What delta tracking found along a ray: a scattering at t, or none before tmax.
struct MediumEvent {
    bool scattered = false;
    float t = 0.f;
    Color weight{1.f}; // the path throughput's factor: albedo and null-collision weights
    // Its density where closed-form (homogeneous media: per unit length for a scattering, a
    // probability for passing, averaged over the channels as drawn), else 0.
    float pdf = 0.f;
};

class Medium {
  public:
    enum class Kind { Homogeneous, Heterogeneous };
    Kind kind = Kind::Homogeneous;
    Volume sigma_t, albedo; // sigma_t before `scale`
    float scale = 1.f;
    std::shared_ptr<const PhaseFunction> phase;
    bool sample_emitters = true; // Mitsuba 3's: next-event estimation at medium vertices
    std::string name;            // id or type, for messages

    // After the fields are set: whether it is chromatic, and the majorants.
    void prepare();
    bool homogeneous() const { return kind == Kind::Homogeneous; }
    // Extinction differs between colour channels somewhere.
    bool spectral() const { return spectral_; }

    // The first real scattering on the ray o + t d (d unit) with t in (tmin, tmax).
    MediumEvent sample(Vec3 o, Vec3 d, float tmin, float tmax, MediumRng& rng) const;
    // The transmittance of that segment (an unbiased estimate in heterogeneous media).
    Color transmittance(Vec3 o, Vec3 d, float tmin, float tmax, MediumRng& rng) const;

    Color sigma_t_at(Vec3 p) const { return scale * sigma_t.eval(p); }

  private:
    // A ray in the unit cube of sigma_t's region (the same parameter t as in the world).
    struct LocalRay {
        Vec3 o, d;
    };
    LocalRay local(Vec3 o, Vec3 d) const {
        return {transformed(sigma_t.to_local, o, 1.f), transformed(sigma_t.to_local, d, 0.f)};
    }

    // sigma_t at unit-cube point u of its region: the tracking loops' lookup, with no transform.
    Color sigma_t_local(Vec3 u) const {
        return scale * (sigma_t.grid ? sigma_t.grid->lookup(u) : sigma_t.constant);
    }
    // Heterogeneous media: calls visit(t0, t1, majorant) for the pieces of (tmin, tmax) inside
    // the medium's region, cell by cell of the majorant grid, while it returns true.
    template <class F> void march(const LocalRay& r, float tmin, float tmax, F&& visit) const;
    // sigma_t where it is grey (grey_): one value, one grid channel
    float sigma_grey(Vec3 u) const {
        return scale * (sigma_t.grid ? sigma_t.grid->lookup_grey(u) : sigma_t.constant.x);
    }
    // Heterogeneous media's tracking, with sigma_t as S: Color, or float where grey_.
    template <class S, class Sigma>
    MediumEvent delta_track(Vec3 o, Vec3 d, float tmin, float tmax, MediumRng& rng,
                            Sigma&& sigma) const;
    template <class S, class Sigma>
    S ratio_track(Vec3 o, Vec3 d, float tmin, float tmax, MediumRng& rng, Sigma&& sigma) const;

    bool spectral_ = false;
    bool grey_ = false;             // heterogeneous, and sigma_t one channel everywhere
    glm::ivec3 cells_{1};           // heterogeneous: the majorant grid over sigma_t's region
    std::vector<float> cell_major_; // ((z * ny + y) * nx + x)
};

} // namespace gilab
