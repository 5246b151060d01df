// Phase functions of participating media: isotropic, Henyey-Greenstein, Rayleigh and a blend of
// two. Directions follow gilab's convention: wo toward where light goes, wi toward where it
// comes from, both away from the scattering point; light turns by the angle between -wi and wo.
// Every phase function here is its own sampling density (value == pdf), as in Mitsuba.
#pragma once

#include <gilab/math.hpp>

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

// The density of a turn whose cosine (between the propagation directions) is mu.
float henyey_greenstein(float g, float mu);
float rayleigh(float mu);

} // namespace gilab
