// Mitsuba 3's built-in meshes as Mitsuba builds them: the disk's polar uv, the cube's face uv,
// and a mirroring to_world that turns a mesh's winding over so that its geometric normal stays
// with its vertex normals. (Mitsuba 3's various_shapes reference passed at 97.7 % of pixels
// without these; at 100 % with them.)
#include "render/accel.hpp"
#include "scene_helpers.hpp"

#include <cmath>

using namespace gilab;
using namespace gilab::test;

namespace {
gl_hit hit_from_above(const Scene& sc, Vec3 at) {
    Accel a(sc);
    gl_hit h{};
    EXPECT_TRUE(a.intersect({to_gl(at + Vec3(0, 0, 5)), {0, 0, -1}, 0.f, kInfinity}, h));
    return h;
}
} // namespace

TEST(BuiltinShapes, DiskHasMitsubasPolarUv) {
    Scene sc = load_str(scene3(R"(<shape type="disk"/>)"));
    for (float r : {0.1f, 0.5f, 0.9f})
        for (float phi : {0.3f, 2.f, 4.5f, 6.1f}) {
            gl_hit h = hit_from_above(sc, {r * std::cos(phi), r * std::sin(phi), 0.f});
            EXPECT_NEAR(h.u, r, 2e-3f) << r << " " << phi;
            // gilab's hit v runs bottom-up: Mitsuba's v is 1 - v
            EXPECT_NEAR(1.f - h.v, phi / (2.f * kPi), 2e-3f) << r << " " << phi;
        }
}

// Mitsuba's cube: the +z face (its fourth) has corners 5, 7, 6, 4 with uv (0, 1), (1, 1),
// (1, 0), (0, 0) in Mitsuba's convention.
TEST(BuiltinShapes, CubeFacesHaveMitsubasUv) {
    Scene sc = load_str(scene3(R"(<shape type="cube"/>)"));
    // corner 5 = (1, -1, 1) has Mitsuba uv (0, 1), corner 6 = (-1, 1, 1) has (1, 0)
    gl_hit h = hit_from_above(sc, {0.9f, -0.9f, 1.f});
    EXPECT_NEAR(h.u, 0.05f, 1e-3f);
    EXPECT_NEAR(1.f - h.v, 0.95f, 1e-3f);
    h = hit_from_above(sc, {-0.9f, 0.9f, 1.f});
    EXPECT_NEAR(h.u, 0.95f, 1e-3f);
    EXPECT_NEAR(1.f - h.v, 0.05f, 1e-3f);
    EXPECT_NEAR(h.ng.z, 1.f, 1e-6f);
}

TEST(BuiltinShapes, MirroringToWorldKeepsTheGeometricNormalWithTheVertexNormals) {
    // a rectangle facing +z, mirrored through the origin: it faces -z, normals and winding
    std::string obj =
        write_temp(test_unique("quad.obj"), "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\n"
                                            "vn 0 0 1\nf 1//1 2//1 3//1\nf 1//1 3//1 4//1\n");
    Scene sc = load_str(scene3("<shape type=\"obj\"><string name=\"filename\" value=\"" + obj +
                               "\"/><transform name=\"to_world\"><scale value=\"-0.5\"/>"
                               "</transform></shape>"));
    Accel a(sc);
    gl_hit h;
    ASSERT_TRUE(a.intersect({{0.1f, 0.1f, -5.f}, {0, 0, 1}, 0.f, kInfinity}, h));
    EXPECT_NEAR(h.ns.z, -1.f, 1e-5f);
    EXPECT_NEAR(h.ng.z, -1.f, 1e-5f);
}

// Mitsuba 3's shapes all take silhouette_sampling_weight (for differentiable rendering, which
// gilab does not do: it changes no image).
TEST(BuiltinShapes, EveryShapeTakesASilhouetteSamplingWeight) {
    for (const char* type : {"sphere", "rectangle", "cube", "disk", "cylinder"})
        EXPECT_NO_THROW(load_str(scene3(std::string("<shape type=\"") + type +
                                        "\"><float name=\"silhouette_sampling_weight\" "
                                        "value=\"2\"/></shape>")))
            << type;
}
