// Points on shapes with floating-point error bounds, for robust ray spawning: hit records,
// emitter and surface samples all build their points here.
#pragma once

#include "model/scene.hpp"

#include <gilab/gilab_api.h>

namespace gilab {

TriangleRecord triangle_record(const Shape& s, uint32_t prim);
// Position, geometric normal and error bound at barycentrics (b1, b2).
inline gl_point triangle_point(const TriangleRecord& r, float b1, float b2) {
    Vec3 p = r.p0 + b1 * r.e1 + b2 * r.e2;
    return {to_gl(p), to_gl(r.ng), to_gl(Vec3(r.err))};
}
// Point on a shape's surface: position, geometric normal and error bound.
gl_point shape_point(const Shape& s, uint32_t prim, float b1, float b2);
gl_point sphere_point(const Shape& s, Vec3 dir_from_center);
// A sphere's parametrization at the point in direction d (any length) from its centre, as
// Mitsuba's: in the sphere's own frame, u = phi / 2 pi with phi in [0, 2 pi) about its z axis,
// and v = theta / pi from its +z pole. The uv is in the hit records' convention, v up as mesh
// files store it (1 - theta / pi); the tangents are dp/du and dp/dv for Mitsuba's v (theta /
// pi), as triangle_tangents gives them.
inline Vec3 sphere_local(const Shape& s, Vec3 d) { // rotation^T d: its columns are the axes
    const glm::mat3& r = s.rotation;
    return {glm::dot(r[0], d), glm::dot(r[1], d), glm::dot(r[2], d)};
}
inline Vec2 sphere_uv(const Shape& s, Vec3 d) {
    Vec3 l = sphere_local(s, d);
    float phi = std::atan2(l.y, l.x);
    if (phi < 0.f) phi += 2.f * kPi;
    float theta = std::acos(std::clamp(l.z / glm::length(l), -1.f, 1.f));
    return {phi * (0.5f * kInvPi), 1.f - theta * kInvPi};
}
void sphere_tangents(const Shape& s, Vec3 d, Vec3& dpdu, Vec3& dpdv);

// Instances. A point of the prototype (group space) in the world: position, unit normal and an
// error bound that also covers the transform's rounding and the ray's trip back into the
// group's space inside Embree.
gl_point instance_point(const Shape& inst, const gl_point& local);
Vec3 instance_vector(const Shape& inst, Vec3 v); // a tangent vector
Vec3 instance_normal(const Shape& inst, Vec3 n); // unit
// Bounds and area of an instance of `proto`, exact for any invertible affine map.
void instance_bounds(const Shape& inst, const Shape& proto, Vec3& lo, Vec3& hi);
double instance_area(const Shape& inst, const Shape& proto);
// True when a linear map is a similarity (rotation, mirror and uniform scale): it scales every
// area by one factor, `area_scale`.
bool is_similarity(const glm::mat3& m, float* area_scale);
// The rotation in a linear map, as Mitsuba 3 takes a sphere's frame from its to_world: the
// orthogonal factor of the polar decomposition, negated where it mirrors (a mirroring map turns
// the sphere inside out instead). The identity for a singular map.
glm::mat3 rotation_of(const glm::mat3& m);
inline bool instance_is_similarity(const Shape& inst, float* area_scale) {
    return is_similarity(glm::mat3(inst.to_world), area_scale);
}

} // namespace gilab
