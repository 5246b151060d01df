#include "model/medium/phase.hpp"

namespace gilab {

float rayleigh(float mu) { return 3.f / (16.f * kPi) * (1.f + mu * mu); }

namespace {

// The cosine of a Rayleigh turn: the real root of mu^3 + 3 mu = 4 (2u - 1) (Cardano).
float sample_rayleigh_cosine(float u) {
    float z = 2.f * (2.f * u - 1.f), r = std::sqrt(z * z + 1.f);
    return std::clamp(std::cbrt(z + r) + std::cbrt(z - r), -1.f, 1.f);
}

// The direction at turn cosine mu from the propagation direction d, azimuth 2 pi u.
Vec3 turned(Vec3 d, float mu, float u) {
    float s = sin_of(mu), phi = 2.f * kPi * u;
    return glm::normalize(Frame(d).to_world(Vec3(s * std::cos(phi), s * std::sin(phi), mu)));
}

} // namespace

float PhaseFunction::eval(Vec3 wo, Vec3 wi) const {
    float mu = glm::dot(-wi, wo);
    switch (kind) {
    case Kind::Isotropic:
        return 1.f / (4.f * kPi);
    case Kind::HenyeyGreenstein:
        return henyey_greenstein(g, mu);
    case Kind::Rayleigh:
        return rayleigh(mu);
    case Kind::Blend:
        return (1.f - weight) * first->eval(wo, wi) + weight * second->eval(wo, wi);
    }
    return 0.f;
}

bool PhaseFunction::sample(Vec3 wo, float u_lobe, Vec2 u, Vec3& wi, float& pdf) const {
    // -wi, the direction light arrives in, is drawn at turn cosine mu from wo
    switch (kind) {
    case Kind::Isotropic:
        wi = -turned(wo, 1.f - 2.f * u.x, u.y);
        break;
    case Kind::HenyeyGreenstein:
        wi = -turned(wo, sample_hg_cosine(g, u.x), u.y);
        break;
    case Kind::Rayleigh:
        wi = -turned(wo, sample_rayleigh_cosine(u.x), u.y);
        break;
    case Kind::Blend: {
        bool two = u_lobe < weight;
        float p = two ? weight : 1.f - weight;
        if (!(p > 0.f)) return false;
        float u_nested =
            std::min(two ? u_lobe / weight : (u_lobe - weight) / (1.f - weight), 0x1.fffffep-1f);
        float nested_pdf;
        if (!(two ? second : first)->sample(wo, u_nested, u, wi, nested_pdf)) return false;
        break;
    }
    }
    pdf = eval(wo, wi);
    return pdf > 0.f;
}

} // namespace gilab
