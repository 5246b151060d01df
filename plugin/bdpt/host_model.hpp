// The densities bdpt's MIS weights need beyond the BSDFs': endpoints (emission, camera), the
// conversion of solid-angle densities to area measure, and in grey homogeneous media the
// densities of the distances that delta tracking draws.
//
// Distances. A walk that crosses a segment of length d inside a grey homogeneous medium of
// extinction sigma reaches a medium vertex at its end with density sigma exp(-sigma d) and a
// surface with probability exp(-sigma d); a connection crosses its segment without drawing
// it. Leaving these out makes every strategy look as likely to cross a thick stretch of fog as
// to connect over it, and the weights then favour the sampled crossings that fog makes noisy.
// The factor is a function of the segment alone, the same from both ends and for every
// strategy that makes the path, so the weights still sum to 1: a segment whose two ends see one
// grey homogeneous medium gets it, any other (heterogeneous or chromatic media, a medium
// boundary crossed on the way, an endpoint at infinity) gets 1, as before. A light's own medium
// is the one its segment's other end sees, which is how both walks and both kinds of
// connection agree on it whether the light is a walk's start, a surface it hits, or a sample.
#pragma once

#include "vertex.hpp"

#include <gilab/plugin.hpp>

#include <cmath>
#include <vector>

namespace gilab::bdpt {

class HostModel {
  public:
    explicit HostModel(const Host& host) : host_(host), media_(host.has_media()) {
        for (uint32_t i = 0; i < host.emitter_count(); ++i) {
            uint32_t f = host.emitter_flags(int32_t(i));
            if ((f & GL_EMITTER_INFINITE) && !(f & GL_EMITTER_DELTA_DIRECTION))
                environment_.push_back(int32_t(i));
        }
        if (media_)
            for (uint32_t m = 0; m < host.api()->medium_count; ++m) {
                sigma_t_.push_back(grey_extinction(int32_t(m)));
                grey_media_ = grey_media_ || sigma_t_.back() > 0.f;
            }
    }

    // The factors that turn solid-angle densities at one end of the segment a-b into area
    // densities at the other: |cos| at the far end over the squared distance (1 toward an
    // infinite light, whose densities stay in solid angle), times the distance density of the
    // segment where it has one. Both share one square root.
    struct Geometry {
        Vec3 w{0.f}; // unit direction from a to b
        float to_b = 0.f, to_a = 0.f;
        Geometry reversed() const { return {-w, to_a, to_b}; } // of b-a
    };
    Geometry geometry(const Vertex& a, const Vertex& b) const {
        Geometry g;
        float inv_d2;
        if (!direction(a, b, g.w, inv_d2)) return g;
        auto at = [&](const Vertex& v) {
            if (v.is_infinite_light()) return 1.f;
            return v.on_surface() ? std::abs(glm::dot(v.ng, g.w)) * inv_d2 : inv_d2;
        };
        g.to_b = at(b);
        g.to_a = at(a);
        if (grey_media_) distance_densities(a, b, inv_d2, g);
        return g;
    }

    // Density that the camera at `cam` sends a ray toward `next`, in area measure at `next`
    // (g: geometry(cam, next)).
    float pdf_camera(const Vertex& cam, const Geometry& g) const {
        if (g.to_b == 0.f) return 0.f;
        float pp, pdf_sa;
        host_.sensor_pdf(cam.point(), g.w, pp, pdf_sa);
        return pdf_sa * g.to_b;
    }

    // The two densities of the light vertex `cur` emitting toward `next`, from one host query
    // where the light has a position: `origin`, of `cur` as the start of a light path (area
    // measure; for infinite lights the solid-angle density of the direction, all environments
    // summed), and `toward`, of the emitted ray reaching `next` (area measure at `next`).
    struct Emission {
        float origin = 0.f, toward = 0.f;
    };
    Emission emission(const Vertex& cur, const Vertex& next) const {
        return emission(cur, next, geometry(cur, next));
    }
    Emission emission(const Vertex& cur, const Vertex& next, const Geometry& g) const {
        Emission e;
        if (glm::dot(g.w, g.w) == 0.f) return e; // the two coincide
        gl_point at = cur.point();
        float pp, pd;
        host_.api()->emitter_pdf_ray(host_.api()->ctx, cur.emitter, &at, to_gl(g.w), &pp, &pd);
        if (cur.is_infinite_light()) {
            // g.w is the direction light travels in, away from the environment; rays from
            // infinity start on a disk: its area density, turned to `next` by the cosine alone
            e.toward = pp * (next.on_surface() ? std::abs(glm::dot(next.ng, g.w)) : 1.f);
            for (int32_t env : environment_) {
                host_.api()->emitter_pdf_ray(host_.api()->ctx, env, &at, to_gl(g.w), &pp, &pd);
                e.origin += host_.emitter_pmf(env) * pd;
            }
        } else {
            e.origin = host_.emitter_pmf(cur.emitter) * pp;
            e.toward = pd * g.to_b;
        }
        return e;
    }

    // The medium a segment from v toward `to` starts in: a surface may be a medium boundary.
    int32_t medium_toward(const Vertex& v, const Vertex& to) const {
        if (!media_ || v.type != VertexType::Surface) return v.medium;
        return glm::dot(to.p - v.p, v.ng) > 0.f ? v.front : v.back;
    }
    // Gives the surface vertex v its front and back media (two medium_after queries, made once).
    void set_sides(Vertex& v) const {
        if (!media_) return;
        v.front = host_.medium_after(v.hit, v.ng, v.medium);
        v.back = host_.medium_after(v.hit, -v.ng, v.medium);
    }

  private:
    // Unit direction from a to b and their inverse squared distance, from one division;
    // false where the two coincide.
    static bool direction(const Vertex& a, const Vertex& b, Vec3& w, float& inv_d2) {
        w = b.p - a.p;
        float d2 = glm::dot(w, w);
        if (!(d2 > 0.f)) return false;
        float inv_len = 1.f / std::sqrt(d2);
        w *= inv_len;
        inv_d2 = inv_len * inv_len;
        return true;
    }

    // The extinction of a grey homogeneous medium, read off its transmittance over a length
    // short enough not to underflow; -1 for any other medium. Any fixed number would keep the
    // weights unbiased; the medium's own makes them the densities the tracking draws with.
    float grey_extinction(int32_t m) const {
        uint32_t f = host_.medium_flags(m);
        if (!(f & GL_MEDIUM_HOMOGENEOUS) || (f & GL_MEDIUM_SPECTRAL)) return -1.f;
        gl_sampler smp{}; // a homogeneous medium's transmittance draws nothing
        for (float len = 1.f; len > 1e-12f; len *= 1e-3f) {
            float tr =
                host_.medium_transmittance(m, Ray{Vec3(0.f), Vec3(0.f, 0.f, 1.f), 0.f, len}, smp).x;
            if (tr > 1e-20f) return tr < 1.f ? -std::log(tr) / len : 0.f;
        }
        return -1.f;
    }

    // The medium the segment's end v sees toward `other`; a light's is the other end's.
    int32_t segment_medium(const Vertex& v, const Vertex& other) const {
        if (v.is_light()) return other.is_light() ? -1 : medium_toward(other, v);
        return medium_toward(v, other);
    }

    // Multiplies the distance densities of the segment a-b into g (the header says which).
    [[gnu::noinline]] void distance_densities(const Vertex& a, const Vertex& b, float inv_d2,
                                              Geometry& g) const {
        if (a.is_infinite_light() || b.is_infinite_light()) return;
        int32_t m = segment_medium(a, b);
        if (m < 0 || m != segment_medium(b, a)) return;
        float sigma = sigma_t_[size_t(m)];
        if (!(sigma > 0.f)) return;
        float tr = std::exp(-sigma / std::sqrt(inv_d2));
        g.to_b *= b.type == VertexType::Medium ? sigma * tr : tr;
        g.to_a *= a.type == VertexType::Medium ? sigma * tr : tr;
    }

    const Host& host_;
    bool media_;
    bool grey_media_ = false; // some medium is grey and homogeneous: distances have densities
    std::vector<int32_t> environment_;
    std::vector<float> sigma_t_; // per medium: grey_extinction
};

} // namespace gilab::bdpt
