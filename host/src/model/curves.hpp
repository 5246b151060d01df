// Mitsuba 3's curve shapes, linearcurve and bsplinecurve: round tubes about a centre line whose
// radius varies along it, traced by Embree's round curves. Control points are in world space
// (to_world moves them; as in Mitsuba it leaves the radii as written). A linear curve's
// segments are cones joined and ended by spheres; a B-spline's are uniform cubic segments,
// open-ended.
#pragma once

#include "model/distribution.hpp"

#include <gilab/gilab_api.h>
#include <gilab/math.hpp>
#include <glm/vec4.hpp>

#include <vector>

namespace gilab {

struct Curves {
    enum class Basis { Linear, BSpline };
    Basis basis = Basis::Linear;
    std::vector<glm::vec4> control; // world x, y, z and the radius, Embree's FLOAT4 layout
    std::vector<uint32_t> segments; // each segment's first control point, Embree's index buffer
    // The area of each segment's kCells slices along v, for points in proportion to area
    // (build_curve_area).
    static constexpr int kCells = 8;
    Distribution1D cells;

    int order() const { return basis == Basis::Linear ? 2 : 4; } // control points per segment
    size_t segment_count() const { return segments.size(); }
};

// The centre line of segment `seg` at its local parameter v in [0, 1]: the point, its first
// two derivatives in v, the radius and its derivative.
struct CurveFrame {
    Vec3 c, dc, ddc;
    float r, dr;
};
CurveFrame curve_at(const Curves& cv, uint32_t seg, float v);

// A point on the surface: Mitsuba's shading normal and texture coordinates (u around the
// tube, v along all the segments in order), and dp/du, dp/dv for those coordinates.
struct CurveSurface {
    Vec3 n;
    Vec2 uv;
    Vec3 dpdu, dpdv;
    Vec3 err; // bound on p's distance from the surface, per axis: Embree's curve tests iterate
};
// At point p found on segment `seg` at Embree's curve parameter v.
CurveSurface curve_surface(const Curves& cv, uint32_t seg, float v, Vec3 p);

// Builds `cells` and returns the total area: a cell's area is 2 pi r sqrt(|c'|^2 + r'^2) at its
// middle times its length in v (exact for a straight tube; the curvature term averages out
// around the tube), the spheres of a linear curve's joints and ends left out.
double build_curve_area(Curves& cv);
// A point picked in proportion to the cells' areas, uniform in v within its cell and around the
// tube: points on the surface for imperfect shadow maps, whose density follows the area to
// within the variation of the area element across one cell.
gl_point sample_curve_point(const Curves& cv, Vec2 u, float u_cell);

// Bounds of the control points grown by their radii (a B-spline segment stays inside its
// control points' hull).
void curve_bounds(const Curves& cv, Vec3& lo, Vec3& hi);

} // namespace gilab
