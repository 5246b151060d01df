// Phase functions of participating media: isotropic, Henyey-Greenstein, Rayleigh and a blend of
// two. Directions follow gilab's convention: wo toward where light goes, wi toward where it
// comes from, both away from the scattering point; light turns by the angle between -wi and wo.
// Every phase function here is its own sampling density (value == pdf), as in Mitsuba.
#pragma once

#include <gilab/math.hpp>

#include <algorithm>
#include <cmath>
#include <memory>

namespace gilab {

struct PhaseFunction {
    enum class Kind { Isotropic, HenyeyGreenstein, Rayleigh, Blend };
    Kind kind = Kind::Isotropic;
    float g = 0.f;      // Henyey-Greenstein: mean cosine of the turn, in (-1, 1)
    float weight = 0.f; // blend: the probability of `second`
    std::shared_ptr<const PhaseFunction> first, second;

    // The density (per steradian) of light arriving along -wi leaving along wo.
    float eval(Vec3 wo, Vec3 wi) const;
    // Draws wi for a given wo; returns false when nothing is drawn. The weight is 1.
    bool sample(Vec3 wo, float u_lobe, Vec2 u, Vec3& wi, float& pdf) const;
};

// The density of a turn whose cosine (between the propagation directions) is mu (inline: the
// lanes' kernels vectorize it).
inline float henyey_greenstein(float g, float mu) {
    float d = 1.f + g * g - 2.f * g * mu;
    return (1.f - g * g) / (4.f * kPi * d * std::sqrt(std::max(d, 1e-12f)));
}
// The cosine of a Henyey-Greenstein turn for uniform u, by inversion of its distribution.
inline float sample_hg_cosine(float g, float u) {
    if (std::abs(g) < 1e-3f) return 1.f - 2.f * u;
    float s = (1.f - g * g) / (1.f + g - 2.f * g * u);
    return std::clamp((1.f + g * g - s * s) / (2.f * g), -1.f, 1.f);
}
float rayleigh(float mu);

} // namespace gilab
