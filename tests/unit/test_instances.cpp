// <shapegroup> and <instance>: what the loader builds and refuses, an instance's area, points,
// error bounds and hits against the same geometry placed without instancing, and what 1,000
// instances of a 100k-triangle group cost in memory.
#include "model/geometry.hpp"
#include "model/shading.hpp"
#include "render/accel.hpp"
#include "scene_helpers.hpp"
#include "stats.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <cstdio>
#include <random>

using namespace gilab;
using namespace gilab::test;

namespace {

const char* kGroup = R"(
  <shape type="shapegroup" id="grp">
    <shape type="cube"><bsdf type="diffuse"/></shape>
    <shape type="sphere"><point name="center" x="0" y="3" z="0"/>
      <bsdf type="roughconductor"/></shape>
  </shape>)";

std::string instance(const std::string& transform) {
    return "<shape type=\"instance\"><ref id=\"grp\"/><transform name=\"to_world\">" + transform +
           "</transform></shape>";
}

// A cube (Mitsuba's, side 2) placed by `m`, as a group of one member with one instance.
Scene cube_instance(const glm::mat4& m) {
    Scene s = load_str(scene3(R"(<shape type="shapegroup" id="grp"><shape type="cube"/></shape>
                                 <shape type="instance"><ref id="grp"/></shape>)"));
    s.shapes[0].to_world = m;
    s.shapes[0].from_world = glm::inverse(m);
    s.finalize();
    return s;
}

glm::mat4 stretch_and_turn() {
    glm::mat4 m = glm::translate(glm::mat4(1.f), Vec3(0.5f, -2.f, 1.f));
    m = glm::rotate(m, 0.7f, glm::normalize(Vec3(1.f, 2.f, 0.5f)));
    return glm::scale(m, Vec3(1.f, 2.f, 3.f));
}

} // namespace

TEST(Instances, MembersAreSharedPrototypesAndInstancesCarryOnlyTransforms) {
    Scene s = load_str(scene3(std::string(kGroup) + instance("<translate x=\"5\"/>") +
                              instance("<scale value=\"2\"/>") +
                              instance("<rotate y=\"1\" angle=\"90\"/>")));
    ASSERT_EQ(s.prototypes.size(), 2u);
    ASSERT_EQ(s.groups.size(), 1u);
    ASSERT_EQ(s.shapes.size(), 6u); // 3 instances x 2 members
    for (const Shape& sh : s.shapes) {
        EXPECT_EQ(sh.kind, Shape::Kind::Instance);
        EXPECT_TRUE(sh.mesh.p.empty() && sh.mesh.tris.empty());
        EXPECT_EQ(sh.bsdf, s.prototypes[size_t(sh.prototype)].bsdf);
    }
    // areas: the cube's 24 and the unit sphere's 4 pi, times 1, 4 and 1
    EXPECT_NEAR(s.shapes[0].area, 24.0, 1e-4);
    EXPECT_NEAR(s.shapes[2].area, 96.0, 1e-3);
    EXPECT_NEAR(s.shapes[3].area, 16.0 * kPi, 1e-3);
    EXPECT_NEAR(s.shapes[5].area, 4.0 * kPi, 1e-4);
    // The bounds include the moved and scaled copies: x from -2 (scaled cube) to 6.
    EXPECT_NEAR(s.bounds_lo.x, -2.f, 1e-5f);
    EXPECT_NEAR(s.bounds_hi.x, 6.f, 1e-5f);
}

TEST(Instances, WhatMitsubaRefusesIsRefusedWithItsLocation) {
    expect_scene_error(scene3(R"(<shape type="shapegroup" id="g">
  <shape type="rectangle"><emitter type="area"/></shape></shape>)"),
                       "cannot emit", 3);
    expect_scene_error(scene3(R"(<shape type="shapegroup" id="g"><shape type="cube"/></shape>
<shape type="shapegroup" id="h">
  <shape type="instance"><ref id="g"/></shape></shape>)"),
                       "cannot contain a shape of type \"instance\"", 4);
    expect_scene_error(scene3(R"(<shape type="instance">
  <bsdf type="diffuse"/></shape>)"),
                       "exactly one <shapegroup>", 2);
    expect_scene_error(scene3(R"(<shape type="shapegroup" id="g"><shape type="cube"/></shape>
<shape type="instance"><ref id="g"/><bsdf type="diffuse"/></shape>)"),
                       "takes no <bsdf>", 3);
    expect_scene_error(scene3(R"(<shape type="shapegroup" id="g"><shape type="cube"/></shape>
<shape type="instance"><ref id="g"/>
  <transform name="to_world"><scale x="1" y="0" z="1"/></transform></shape>)"),
                       "singular", 4);
    expect_scene_error(scene3(R"(<shape type="shapegroup" id="g"/>)"), "at least one <shape>", 2);
}

TEST(Instances, AreaOfAStretchedCubeAndOfAnEllipsoid) {
    // side 2 scaled by (1, 2, 3): faces of 2x4, 2x6 and 4x6, twice each
    EXPECT_NEAR(cube_instance(stretch_and_turn()).shapes[0].area, 2.0 * (8 + 12 + 24), 1e-3);
    // a prolate spheroid, semi-axes (1, 1, 2): 2 pi a^2 (1 + c / (a e) asin e), e^2 = 1 - a^2/c^2
    Scene s = load_str(scene3(R"(<shape type="shapegroup" id="g"><shape type="sphere"/></shape>
        <shape type="instance"><ref id="g"/><transform name="to_world">
          <scale x="1" y="1" z="2"/><rotate x="1" angle="35"/></transform></shape>)"));
    double e = std::sqrt(1.0 - 1.0 / 4.0);
    double exact = 2.0 * kPi * (1.0 + 2.0 / e * std::asin(e));
    EXPECT_NEAR(s.shapes[0].area, exact, 1e-5 * exact);
}

TEST(Instances, PointsOnAStretchedInstanceAreUniformInWorldArea) {
    // Chi-square over the six faces: their shares of the world area are 8, 12, 24 out of 88
    // (twice each), where the group's own area would give each face 1/6.
    Scene s = cube_instance(stretch_and_turn());
    const Shape& inst = s.shapes[0];
    glm::mat3 m(inst.to_world);
    std::vector<double> count(6, 0.0), expected(6, 0.0);
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(0.f, 1.f);
    const int n = 200000;
    for (int i = 0; i < n; ++i) {
        gl_point p = sample_instance_point(s, inst, Vec2(u(rng), u(rng)), u(rng));
        // the face: the group-space axis whose image the world normal follows
        Vec3 local = glm::transpose(m) * to_vec(p.n);
        int axis = std::abs(local.x) > std::abs(local.y)
                       ? (std::abs(local.x) > std::abs(local.z) ? 0 : 2)
                       : (std::abs(local.y) > std::abs(local.z) ? 1 : 2);
        count[size_t(2 * axis + (local[axis] > 0.f))] += 1;
    }
    const double face[3] = {24, 12, 8}; // normal along x: 4x6; y: 2x6; z: 2x4
    for (int f = 0; f < 6; ++f)
        expected[size_t(f)] = n * face[f / 2] / 88.0;
    Chi2Result r = chi2_test(count, expected);
    EXPECT_GT(r.p_value, 1e-3) << r.summary();
}

TEST(Instances, ErrorBoundCoversTheExactPointFarFromTheOrigin) {
    glm::mat4 m = glm::translate(glm::mat4(1.f), Vec3(1234.5f, -800.25f, 77.f));
    m = glm::rotate(m, 1.1f, glm::normalize(Vec3(0.3f, 1.f, -0.4f)));
    m = glm::scale(m, Vec3(3.f, 0.5f, 7.f));
    Scene s = cube_instance(m);
    const Shape& inst = s.shapes[0];
    const Shape& proto = s.prototypes[0];
    glm::dmat4 md(inst.to_world); // as finalize() left it: the scene is recentred
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(0.f, 1.f);
    for (uint32_t tri = 0; tri < proto.mesh.tris.size(); ++tri)
        for (int i = 0; i < 2000; ++i) {
            float b1 = u(rng), b2 = u(rng);
            if (b1 + b2 > 1.f) b1 = 1.f - b1, b2 = 1.f - b2;
            gl_point w = instance_point(inst, shape_point(proto, tri, b1, b2));
            const glm::uvec3& t = proto.mesh.tris[tri];
            double b0 = 1.0 - double(b1) - double(b2);
            glm::dvec3 local = b0 * glm::dvec3(proto.mesh.p[t.x]) +
                               double(b1) * glm::dvec3(proto.mesh.p[t.y]) +
                               double(b2) * glm::dvec3(proto.mesh.p[t.z]);
            glm::dvec3 exact(md * glm::dvec4(local, 1.0));
            ASSERT_LE(std::abs(w.p.x - exact.x), w.p_error.x) << tri;
            ASSERT_LE(std::abs(w.p.y - exact.y), w.p_error.y) << tri;
            ASSERT_LE(std::abs(w.p.z - exact.z), w.p_error.z) << tri;
        }
}

TEST(Instances, HitsAgreeWithTheSameMeshPlacedDirectly) {
    // The group's cube under one transform, and the same cube with that to_world: every ray
    // hits both at the same distance, normal, texture coordinates and BSDF.
    const std::string tf = "<scale x=\"1\" y=\"2\" z=\"0.5\"/><rotate x=\"1\" y=\"1\" "
                           "angle=\"40\"/><translate x=\"0.2\" y=\"-0.1\" z=\"0.3\"/>";
    Scene direct = load_str(scene3("<shape type=\"cube\"><bsdf type=\"diffuse\"/>"
                                   "<transform name=\"to_world\">" +
                                   tf + "</transform></shape>"));
    Scene inst = load_str(scene3("<shape type=\"shapegroup\" id=\"grp\"><shape type=\"cube\">"
                                 "<bsdf type=\"diffuse\"/></shape></shape>" +
                                 instance(tf)));
    Accel a(direct), b(inst);
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(-1.f, 1.f);
    int hits = 0;
    for (int i = 0; i < 5000; ++i) {
        Vec3 org = 5.f * glm::normalize(Vec3(u(rng), u(rng), u(rng)));
        Vec3 dir = glm::normalize(0.5f * Vec3(u(rng), u(rng), u(rng)) - org);
        gl_ray ray{to_gl(org), to_gl(dir), 0.f, kInfinity};
        gl_hit ha, hb;
        bool hit_a = a.intersect(ray, ha), hit_b = b.intersect(ray, hb);
        ASSERT_EQ(hit_a, hit_b) << i;
        if (!hit_a) continue;
        ++hits;
        EXPECT_NEAR(ha.t, hb.t, 1e-4f * ha.t) << i;
        EXPECT_EQ(ha.prim, hb.prim) << i;
        EXPECT_GT(glm::dot(to_vec(ha.ng), to_vec(hb.ng)), 1.f - 1e-5f) << i;
        EXPECT_NEAR(ha.u, hb.u, 1e-4f) << i;
        EXPECT_NEAR(ha.v, hb.v, 1e-4f) << i;
        EXPECT_EQ(ha.bsdf, hb.bsdf);
        EXPECT_EQ(hb.shape, 0u);
        EXPECT_LE(glm::length(to_vec(ha.p) - to_vec(hb.p)), 4.f * glm::length(to_vec(hb.p_error)));
    }
    EXPECT_GT(hits, 1000);
}

TEST(Instances, AThousandInstancesCostOneGroupPlusTheirTransforms) {
    // A grid of 100,352 triangles in one group, instanced once and 1,000 times.
    Shape grid;
    const int n = 224;
    for (int y = 0; y <= n; ++y)
        for (int x = 0; x <= n; ++x)
            grid.mesh.p.push_back(Vec3(float(x) / n, float(y) / n, 0.02f * std::sin(0.3f * x)));
    for (uint32_t y = 0; y < uint32_t(n); ++y)
        for (uint32_t x = 0; x < uint32_t(n); ++x) {
            uint32_t v = y * (n + 1) + x;
            grid.mesh.tris.push_back({v, v + 1, v + n + 2});
            grid.mesh.tris.push_back({v, v + n + 2, v + n + 1});
        }
    grid.mesh.p.reserve(grid.mesh.p.size() + 1);
    std::vector<double> areas(grid.mesh.tris.size(), 1.0);
    grid.triangle_area.build(areas);
    grid.area = 1.0;
    auto scene_with = [&](int count) {
        Scene s;
        s.prototypes.push_back(grid);
        s.prototypes[0].mesh.p.reserve(grid.mesh.p.size() + 1); // a copy loses the padding
        s.groups.push_back({0});
        for (int i = 0; i < count; ++i) {
            Shape inst;
            inst.kind = Shape::Kind::Instance;
            inst.prototype = 0;
            inst.group = 0;
            inst.member = 0;
            inst.to_world = glm::translate(glm::mat4(1.f), Vec3(float(i % 40), float(i / 40), 0.f));
            inst.from_world = glm::inverse(inst.to_world);
            s.shapes.push_back(inst);
        }
        s.finalize();
        return s;
    };
    Scene one = scene_with(1), many = scene_with(1000);
    Accel a1(one), a1000(many);
    double b1 = double(a1.memory_bytes()), b1000 = double(a1000.memory_bytes());
    double per_instance = (b1000 - b1) / 999.0 + double(sizeof(Shape));
    std::printf("[ memory   ] one instance %.1f MiB, 1000 instances %.1f MiB: %.0f bytes per "
                "further instance (%zu of them its Shape entry)\n",
                b1 / 1048576.0, b1000 / 1048576.0, per_instance, sizeof(Shape));
    EXPECT_GT(b1, 100352.0 * 64.0);  // the group itself: at least its triangle records
    EXPECT_LT(per_instance, 2048.0); // a transform and a top-level BVH entry, not a copy
    // and a ray finds the last instance
    gl_ray ray{to_gl(Vec3(39.5f, 24.5f, 1.f)), to_gl(Vec3(0.f, 0.f, -1.f)), 0.f, kInfinity};
    gl_hit h;
    ASSERT_TRUE(a1000.intersect(ray, h));
    EXPECT_EQ(h.shape, 999u);
}
