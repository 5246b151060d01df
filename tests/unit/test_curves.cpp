// Mitsuba 3's curves: the curve file's format and its errors, hits on linear and B-spline
// tubes against closed forms (position, normal, Mitsuba's uv and tangents), Embree's culling of
// hits from inside, the joints and caps of linear curves, and points on curves in proportion
// to area.
#include "load/mesh_io.hpp"
#include "model/geometry.hpp"
#include "model/shading.hpp"
#include "render/accel.hpp"
#include "scene_helpers.hpp"
#include "stats.hpp"

#include <random>

using namespace gilab;
using namespace gilab::test;

namespace {

// A scene of one curve shape from the given control points (one curve per block).
Scene curve_scene(const std::string& type, const std::string& points,
                  const std::string& extra = "") {
    std::string file = write_temp(test_unique("curve_" + type + ".txt"), points);
    return load_str(scene3("<shape type=\"" + type + "\"><string name=\"filename\" value=\"" +
                           file + "\"/>" + extra + "</shape>"));
}

bool trace(const Accel& a, Vec3 o, Vec3 d, gl_hit& h) {
    gl_ray r{to_gl(o), to_gl(glm::normalize(d)), 0.f, kInfinity};
    return a.intersect(r, h);
}

void expect_vec(Vec3 got, Vec3 want, float tol, const std::string& what) {
    EXPECT_NEAR(got.x, want.x, tol) << what;
    EXPECT_NEAR(got.y, want.y, tol) << what;
    EXPECT_NEAR(got.z, want.z, tol) << what;
}

} // namespace

// The nearest t > 0 of ray o + t d (d unit) on a sphere, or -1.
double sphere_t(Vec3 o, Vec3 d, Vec3 c, double r) {
    glm::dvec3 oc = glm::dvec3(o - c), dd(d);
    double b = glm::dot(oc, dd), disc = b * b - (glm::dot(oc, oc) - r * r);
    if (disc < 0) return -1;
    double t = -b - std::sqrt(disc);
    return t > 0 ? t : -b + std::sqrt(disc);
}

// A straight linear curve of constant radius along x is a cylinder with round caps.
TEST(Curves, LinearTubeHitsAsACylinderWithSphericalCaps) {
    Scene sc = curve_scene("linearcurve", "0 0 0 0.5\n2 0 0 0.5\n");
    Accel a(sc);
    gl_hit h;
    // from above, at a quarter of the way: the top of the tube
    ASSERT_TRUE(trace(a, {0.5f, 0.f, 5.f}, {0, 0, -1}, h));
    EXPECT_NEAR(h.t, 4.5f, 1e-4f);
    expect_vec(to_vec(h.ng), {0, 0, 1}, 1e-4f, "top normal");
    expect_vec(to_vec(h.ns), {0, 0, 1}, 1e-4f, "top shading normal");
    // Mitsuba's uv: u around from the frame's radial axis (here +y, +z a quarter turn on),
    // v along the segments; gilab's hit v counts from the other end
    EXPECT_NEAR(h.u, 0.25f, 1e-4f);
    EXPECT_NEAR(1.f - h.v, 0.25f, 1e-4f);
    // off-centre: the normal of a cylinder
    ASSERT_TRUE(trace(a, {1.f, 0.3f, 5.f}, {0, 0, -1}, h));
    expect_vec(to_vec(h.p), {1.f, 0.3f, 0.4f}, 1e-4f, "cylinder point");
    expect_vec(to_vec(h.ng), {0, 0.6f, 0.8f}, 1e-4f, "cylinder normal");
    // both ends are capped by half spheres (rays exactly along the axis miss them: Embree's
    // round linear test does not handle them, a set of no measure)
    for (float side : {1.f, -1.f}) {
        Vec3 o(1.f + 4.f * side, 0.1f, 0.2f), d = glm::normalize(Vec3(-side, 0.01f, -0.02f));
        Vec3 centre = side > 0 ? Vec3(2, 0, 0) : Vec3(0, 0, 0);
        double t = sphere_t(o, d, centre, 0.5);
        ASSERT_TRUE(trace(a, o, d, h)) << side;
        EXPECT_NEAR(h.t, t, 1e-4) << side;
        expect_vec(to_vec(h.ng), glm::normalize(o + float(t) * d - centre), 1e-4f, "cap normal");
    }
    // past the caps' reach, nothing
    EXPECT_FALSE(trace(a, {2.6f, 0.f, 5.f}, {0, 0, -1}, h));
    // a ray from inside the tube sees no wall, and nothing blocks it
    EXPECT_FALSE(trace(a, {1.f, 0.f, 0.f}, {0, 0.3f, 1}, h));
    EXPECT_FALSE(a.occluded({1.f, 0.f, 0.f}, {0, 0, 5}, 1.f));
    EXPECT_TRUE(a.occluded({1.f, 0.f, 5.f}, {0, 0, -10}, 1.f));
}

// Cones between points of different radii, joined by spheres: each hit's normal passes through
// the centre of the sphere that touches the surface there.
TEST(Curves, LinearJointsAndTaperedConesHaveTheTouchingSpheresNormals) {
    Scene sc = curve_scene("linearcurve", "0 0 0 0.2\n1 0.5 0 0.4\n2 0 0.3 0.1\n");
    Accel a(sc);
    const Curves& cv = *sc.shapes[0].curves;
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<float> ux(-0.5f, 2.5f), uy(-0.5f, 1.f);
    int hits = 0;
    for (int i = 0; i < 4000; ++i) {
        Vec3 o(ux(rng), uy(rng), 5.f), d = glm::normalize(Vec3(0.05f, -0.02f, -1.f));
        gl_hit h;
        if (!trace(a, o, d, h)) continue;
        ++hits;
        Vec3 p = to_vec(h.p), n = to_vec(h.ng);
        // the touching sphere: centre c(v), radius r(v) for the segment's v along the line
        float v = std::clamp((1.f - h.v) * 2.f - float(h.prim), 0.f, 1.f);
        CurveFrame f = curve_at(cv, h.prim, v);
        EXPECT_NEAR(glm::length(p - f.c), f.r, 2e-4f) << i;
        EXPECT_GT(glm::dot(n, glm::normalize(p - f.c)), 0.99999f) << i;
        EXPECT_LT(glm::dot(n, d), 0.f) << i; // never the inside
    }
    EXPECT_GT(hits, 500);
}

// Four collinear, evenly spaced control points make a B-spline segment from the second to the
// third; a tube of constant radius has the normals, uv and tangents of a cylinder.
TEST(Curves, StraightBSplineIsAnOpenCylinder) {
    Scene sc = curve_scene("bsplinecurve", "0 0 0 0.5\n1 0 0 0.5\n2 0 0 0.5\n3 0 0 0.5\n");
    Accel a(sc);
    gl_hit h;
    ASSERT_TRUE(trace(a, {1.5f, 0.3f, 5.f}, {0, 0, -1}, h));
    expect_vec(to_vec(h.p), {1.5f, 0.3f, 0.4f}, 1e-4f, "point");
    expect_vec(to_vec(h.ng), {0, 0.6f, 0.8f}, 1e-4f, "geometric normal");
    expect_vec(to_vec(h.ns), {0, 0.6f, 0.8f}, 1e-4f, "Mitsuba's normal");
    EXPECT_NEAR(h.u, std::atan2(0.8f, 0.6f) / (2.f * kPi), 1e-4f);
    EXPECT_NEAR(1.f - h.v, 0.5f, 1e-4f);
    CurveSurface cs = curve_surface(*sc.shapes[0].curves, 0, 0.5f, to_vec(h.p));
    expect_vec(cs.dpdu, kPi * Vec3(0, -0.8f, 0.6f), 1e-4f, "dp/du"); // 2 pi r around
    expect_vec(cs.dpdv, {1, 0, 0}, 1e-4f, "dp/dv");                  // one segment
    // open-ended: along the axis through the tube, nothing; beyond the segment's ends, nothing
    EXPECT_FALSE(trace(a, {-3.f, 0.f, 0.01f}, {1, 0, 0.001f}, h));
    EXPECT_FALSE(trace(a, {0.9f, 0.f, 5.f}, {0, 0, -1}, h));
    EXPECT_FALSE(trace(a, {2.1f, 0.f, 5.f}, {0, 0, -1}, h));
}

// A bent B-spline of constant radius: Mitsuba's shading normal is the surface's (within the
// accuracy of Embree's parameter), and its frame carries the tangent along the fibre.
TEST(Curves, BentBSplineShadesWithItsSurfaceNormalAndFibreTangent) {
    Scene sc = curve_scene("bsplinecurve", "-1 0 0 0.2\n0 1 0 0.2\n1 0 0.5 0.2\n2 1 0 0.2\n"
                                           "3 0 0 0.2\n");
    Accel a(sc);
    const Curves& cv = *sc.shapes[0].curves;
    std::mt19937_64 rng(9);
    std::uniform_real_distribution<float> ux(-0.5f, 2.5f), uy(-0.2f, 1.2f);
    int hits = 0;
    for (int i = 0; i < 4000; ++i) {
        Vec3 o(ux(rng), uy(rng), 5.f), d(0, 0, -1);
        gl_hit h;
        if (!trace(a, o, d, h)) continue;
        ++hits;
        Vec3 ns = to_vec(h.ns), ng = to_vec(h.ng);
        EXPECT_GT(glm::dot(ns, ng), 0.999f) << i;
        float v = std::clamp((1.f - h.v) * 2.f - float(h.prim), 0.f, 1.f);
        CurveSurface cs = curve_surface(cv, h.prim, v, to_vec(h.p));
        Vec3 t = glm::normalize(curve_at(cv, h.prim, v).dc);
        EXPECT_NEAR(glm::dot(cs.dpdu, t), 0.f, 1e-3f * glm::length(cs.dpdu)) << i;
        EXPECT_NEAR(glm::length(cs.dpdu), 2.f * kPi * 0.2f, 1e-3f) << i;
    }
    EXPECT_GT(hits, 300);
}

// Points for imperfect shadow maps: on the surface, in proportion to area (a tapered tube's
// area grows with its radius), and the shape's area is the frustum's.
TEST(Curves, SurfacePointsFollowTheArea) {
    Scene sc = curve_scene("linearcurve", "0 0 0 0.1\n2 0 0 0.5\n");
    const Shape& s = sc.shapes[0];
    double slant = std::sqrt(4.0 + 0.16);
    EXPECT_NEAR(s.area, kPi * 0.6 * slant, 1e-4);
    constexpr int kBins = Curves::kCells, kN = 200000;
    std::vector<double> obs(kBins, 0.0), expect(kBins, 0.0);
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<float> u01(0.f, 0x1.fffffep-1f);
    for (int i = 0; i < kN; ++i) {
        gl_point pt = sample_shape_point(s, {u01(rng), u01(rng)}, u01(rng), nullptr);
        Vec3 p = to_vec(pt.p);
        float r = 0.1f + 0.2f * p.x;
        ASSERT_NEAR(std::hypot(p.y, p.z), r, 1e-4f) << i;
        obs[size_t(std::clamp(int(p.x / 2.f * kBins), 0, kBins - 1))] += 1;
    }
    for (int b = 0; b < kBins; ++b) { // the area of each slice, in proportion to its mean radius
        double x0 = 2.0 * b / kBins, x1 = 2.0 * (b + 1) / kBins;
        expect[size_t(b)] = kN * (0.1 * (x1 - x0) + 0.1 * (x1 * x1 - x0 * x0)) / 0.6;
    }
    Chi2Result r = chi2_test(obs, expect);
    EXPECT_GT(r.p_value, 0.01) << r.summary();
}

// The curve file's errors name the file and the line; the scene's name the element.
TEST(Curves, BadCurveFilesAndUsesAreLocatedErrors) {
    auto expect_file_error = [](const std::string& type, const std::string& text,
                                const std::string& what, int line) {
        std::string file = write_temp("bad_curve.txt", text);
        try {
            load_str(scene3("<shape type=\"" + type + "\"><string name=\"filename\" value=\"" +
                            file + "\"/></shape>"));
            ADD_FAILURE() << "expected an error containing '" << what << "'";
        } catch (const SceneError& e) {
            EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
            EXPECT_EQ(e.loc().file, file) << e.what();
            EXPECT_EQ(e.loc().line, line) << e.what();
        }
    };
    expect_file_error("linearcurve", "0 0 0 1\n1 0 0 1\n\n2 0 0 1\n", "at least 2", 4);
    expect_file_error("bsplinecurve", "0 0 0 1\n1 0 0 1\n2 0 0 1\n", "at least 4", 1);
    expect_file_error("linearcurve", "0 0 0 1\n1 0 zero 1\n", "four numbers", 2);
    expect_file_error("linearcurve", "0 0 0 1\n1 0 0\n", "four numbers", 2);
    expect_file_error("linearcurve", "0 0 0 1\n1 0 0 -1\n", "radius", 2);
    expect_file_error("linearcurve", "0 0 0 1\n1 nan 0 1\n", "not finite", 2);
    // what follows the radius is ignored, as Mitsuba 3 ignores it
    std::string ok = write_temp("ok_curve.txt", "0 0 0 1\n+1 0 0 1e-1 7 eight\r\n");
    EXPECT_EQ(load_str(scene3("<shape type=\"linearcurve\"><string name=\"filename\" value=\"" +
                              ok + "\"/></shape>"))
                  .shapes[0]
                  .curves->segments.size(),
              1u);
    expect_scene_error(scene3("<shape type=\"linearcurve\">\n<string name=\"filename\" value=\"" +
                              ok + "\"/>\n<emitter type=\"area\"/></shape>"),
                       "cannot emit", 4);
    expect_scene_error(scene3("<shape type=\"linearcurve\">\n<string name=\"filename\" "
                              "value=\"missing.txt\"/></shape>"),
                       "missing.txt", 3);
}
