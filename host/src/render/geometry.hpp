// Points on shapes with floating-point error bounds, for robust ray spawning: hit records,
// emitter and surface samples all build their points here.
#pragma once

#include "render/scene.hpp"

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
inline bool instance_is_similarity(const Shape& inst, float* area_scale) {
    return is_similarity(glm::mat3(inst.to_world), area_scale);
}

} // namespace gilab
