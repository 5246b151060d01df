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

} // namespace gilab
