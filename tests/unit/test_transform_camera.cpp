// Transforms and the camera against values computed by hand.
#include "scene_helpers.hpp"

#include "load/properties.hpp"

using namespace gilab;
using namespace gilab::test;

namespace {
glm::mat4 parse(const std::string& inner) {
    XmlScene x = load_xml_scene_string(scene3("<transform name=\"t\">" + inner + "</transform>"),
                                       virtual_path(), {});
    return parse_transform(x.root.children.at(0));
}
Vec3 apply(const glm::mat4& m, Vec3 p) { return Vec3(m * glm::vec4(p, 1.f)); }
void expect_vec(Vec3 a, Vec3 b, float eps = 1e-5f) {
    EXPECT_NEAR(a.x, b.x, eps);
    EXPECT_NEAR(a.y, b.y, eps);
    EXPECT_NEAR(a.z, b.z, eps);
}
} // namespace

TEST(Transform, TranslateScaleRotate) {
    expect_vec(apply(parse(R"(<translate x="1" y="2" z="3"/>)"), {1, 1, 1}), {2, 3, 4});
    expect_vec(apply(parse(R"(<translate value="1 2 3"/>)"), {0, 0, 0}), {1, 2, 3});
    expect_vec(apply(parse(R"(<scale value="2"/>)"), {1, 2, 3}), {2, 4, 6});
    expect_vec(apply(parse(R"(<scale x="2" y="3"/>)"), {1, 1, 1}), {2, 3, 1});
    // 90 degrees about +z takes +x to +y (right-handed).
    expect_vec(apply(parse(R"(<rotate z="1" angle="90"/>)"), {1, 0, 0}), {0, 1, 0});
    expect_vec(apply(parse(R"(<rotate value="1, 0, 0" angle="-90"/>)"), {0, 0, 1}), {0, 1, 0});
}

TEST(Transform, StepsAreLeftMultipliedInOrder) {
    // scale, then rotate, then translate: p' = T R S p
    glm::mat4 m = parse(R"(<scale value="2"/><rotate z="1" angle="90"/><translate x="10"/>)");
    expect_vec(apply(m, {1, 0, 0}), {10, 2, 0});
    glm::mat4 n = parse(R"(<translate x="10"/><rotate z="1" angle="90"/>)");
    expect_vec(apply(n, {1, 0, 0}), {0, 11, 0});
}

TEST(Transform, MatrixIsRowMajor) {
    glm::mat4 m = parse(R"(<matrix value="1 0 0 5  0 1 0 6  0 0 1 7  0 0 0 1"/>)");
    expect_vec(apply(m, {0, 0, 0}), {5, 6, 7});
    glm::mat4 r = parse(R"(<matrix value="0 -1 0 0, 1 0 0 0, 0 0 1 0, 0 0 0 1"/>)");
    expect_vec(apply(r, {1, 0, 0}), {0, 1, 0});
}

TEST(Transform, LookatBuildsLeftUpForward) {
    glm::mat4 m = parse(R"(<lookat origin="1, 2, 3" target="1, 2, 4" up="0, 1, 0"/>)");
    expect_vec(Vec3(m[3]), {1, 2, 3});
    expect_vec(Vec3(m[2]), {0, 0, 1});
    expect_vec(Vec3(m[0]), {1, 0, 0}); // left = up x dir
    expect_vec(Vec3(m[1]), {0, 1, 0});
}

TEST(Transform, BadTransformsAreErrors) {
    expect_scene_error(
        scene3(
            R"(<shape type="sphere"><transform name="to_world"><scale value="0"/></transform></shape>)"),
        "singular", 2);
    expect_scene_error(
        scene3(
            R"(<shape type="sphere"><transform name="to_world"><matrix value="1 2 3"/></transform></shape>)"),
        "16 (or 9) numbers", 2);
    expect_scene_error(
        scene3(
            R"(<shape type="sphere"><transform name="to_world"><lookat origin="0,0,0" target="0,0,0"/></transform></shape>)"),
        "coincide", 2);
    expect_scene_error(
        scene3(
            R"(<shape type="sphere"><transform name="to_world"><rotate angle="3"/></transform></shape>)"),
        "nonzero axis", 2);
    expect_scene_error(
        scene3(R"(<shape type="sphere"><transform name="to_world"><shear/></transform></shape>)"),
        "unknown transform step <shear>", 2);
}

TEST(Camera, RaysThroughCornersAndCenter) {
    Camera c;
    // Looking down -z from (0,0,5): left = up x dir = (0,1,0) x (0,0,-1) = (-1,0,0).
    glm::mat4 m = parse(R"(<lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/>)");
    c.setup(m, 90.f, "x", 200, 100);
    expect_vec(c.direction(100, 50), {0, 0, -1});
    // Raster x = 0 is the image's left edge: direction toward the camera's left, tan = 1.
    expect_vec(c.direction(0, 50), glm::normalize(Vec3(-1, 0, -1)));
    // fov along x = 90 degrees, aspect 2: the top edge is at tan = 0.5.
    expect_vec(c.direction(100, 0), glm::normalize(Vec3(0, 0.5f, -1)));
    float fx, fy;
    ASSERT_TRUE(c.project(glm::normalize(Vec3(-1, 0.5f, -1)), fx, fy));
    EXPECT_NEAR(fx, 0.f, 1e-3f);
    EXPECT_NEAR(fy, 0.f, 1e-3f);
    EXPECT_FALSE(c.project(Vec3(0, 0, 1), fx, fy));
}

TEST(Camera, FovAxes) {
    Camera c;
    float t = std::tan(glm::radians(20.f));
    c.setup(glm::mat4(1.f), 40.f, "y", 300, 100);
    EXPECT_NEAR(c.tan_half_y, t, 1e-6f);
    EXPECT_NEAR(c.tan_half_x, 3 * t, 1e-5f);
    c.setup(glm::mat4(1.f), 40.f, "smaller", 300, 100); // smaller side is y
    EXPECT_NEAR(c.tan_half_y, t, 1e-6f);
    c.setup(glm::mat4(1.f), 40.f, "larger", 300, 100);
    EXPECT_NEAR(c.tan_half_x, t, 1e-6f);
    c.setup(glm::mat4(1.f), 40.f, "diagonal", 300, 400);
    EXPECT_NEAR(std::hypot(c.tan_half_x, c.tan_half_y), t, 1e-6f);
    EXPECT_THROW(c.setup(glm::mat4(1.f), 40.f, "z", 3, 4), Error);
}

TEST(Camera, ImportanceIntegratesToOneOverTheImage) {
    // With the cosine at the sensor, We = 1 / (A cos^4) integrates to 1 over the image's solid
    // angle.
    Camera c;
    c.setup(glm::mat4(1.f), 60.f, "x", 64, 48);
    double sum = 0;
    const int n = 400;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            // integrate over the image plane at z = 1: d omega = cos^3 dA
            float x = (-1 + 2 * (i + 0.5f) / n) * c.tan_half_x,
                  y = (-1 + 2 * (j + 0.5f) / n) * c.tan_half_y;
            Vec3 d = glm::normalize(Vec3(x, y, 1));
            double cos4 = std::pow(d.z, 4.0); // cos at the sensor times d omega = cos^3 dA
            sum += c.importance(d) * cos4 * (4.0 * c.tan_half_x * c.tan_half_y) / (double(n) * n);
        }
    EXPECT_NEAR(sum, 1.0, 1e-3);
}
