// Path vertices of the bidirectional path tracer. Densities are stored in area measure (solid
// angle for infinite lights, which have no position), forward along the subpath that created
// the vertex and reverse, as MIS needs both. In grey homogeneous media they include the
// density of the distance that put the vertex there (host_model.hpp).
#pragma once

#include <gilab/gilab_api.h>
#include <gilab/math.hpp>

#include <new>

namespace gilab::bdpt {

enum class VertexType : uint8_t { Camera, Light, Surface, Medium };

struct Vertex {
    VertexType type = VertexType::Surface;
    Vec3 p{0.f};
    Vec3 ng{0.f};         // geometric normal; zero off surfaces (pinhole, point light, infinity)
    Vec3 wo{0.f};         // toward the previous vertex of this subpath (surface and medium)
    Color beta{0.f};      // path throughput up to and including this vertex
    float pdf_fwd = 0.f;  // density of this vertex, sampled from its predecessor
    float pdf_rev = 0.f;  // density of this vertex, sampled from its successor
    float to_prev = 0.f;  // turns a solid-angle density here toward the predecessor into area
                          // measure there: |cos| there (1 off surfaces) over the squared
                          // distance, 1 for an infinite light (HostModel::geometry's to_a)
    bool delta = false;   // scattered by a delta lobe
    bool smooth = true;   // the BSDF has a non-delta lobe: connections can end here
    double mis_sum = 0.0; // ratio sum of this vertex and those before it (mis_weight.hpp)
    uint32_t light_flags = 0;      // gl_emitter_flags of a Light vertex
    int32_t emitter = -1;          // Light vertex: its emitter; Surface: the area emitter on it
    int32_t medium = -1;           // the medium the vertex was reached in (the camera's, a light's)
    int32_t front = -1, back = -1; // Surface vertices in media: the media on the side ng points
                                   // to and on the other (a boundary's exterior and interior)
    gl_hit hit{};                  // Surface vertices

    bool on_surface() const {
        return type == VertexType::Surface ||
               (type == VertexType::Light && (light_flags & GL_EMITTER_SURFACE));
    }
    bool is_light() const {
        return type == VertexType::Light || (type == VertexType::Surface && emitter >= 0);
    }
    bool is_delta_light() const {
        return type == VertexType::Light &&
               (light_flags & (GL_EMITTER_DELTA_POSITION | GL_EMITTER_DELTA_DIRECTION));
    }
    bool is_infinite_light() const {
        return type == VertexType::Light && (light_flags & GL_EMITTER_INFINITE);
    }
    bool connectible() const {
        if (type == VertexType::Light) return (light_flags & GL_EMITTER_DELTA_DIRECTION) == 0;
        return smooth; // whichever lobe the walk went on with: the strategy must not depend on it
    }
    gl_point point() const { return {to_gl(p), to_gl(ng), hit.p_error}; }
};

// Makes v a fresh Vertex in place. (`v = Vertex{}` builds the fresh one on the stack and copies
// it over: the copy's wide loads wait on the zeroing's narrow stores, a stall at every vertex.)
inline Vertex& reset(Vertex& v) { return *::new (&v) Vertex{}; }

} // namespace gilab::bdpt
