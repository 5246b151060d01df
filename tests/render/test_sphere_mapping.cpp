// The analytic sphere's parametrization, as Mitsuba's (0.6's src/shapes/sphere.cpp and 3's):
// in the sphere's own frame (to_world's rotation), u = phi / 2 pi with phi in [0, 2 pi) about
// its z axis from its +x axis, v = theta / pi from its +z pole (the hit record keeps 1 - v, the
// mesh files' convention); dp/du and dp/dv the derivatives of that map. gilab once took u from
// -x and ignored the rotation: a textured sphere showed the far side of its texture, upside
// down, and did not turn with its to_world.
#include "model/geometry.hpp"
#include "render/accel.hpp"
#include "render_util.hpp"
#include "unit/scene_helpers.hpp"

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <cmath>

using namespace gilab;
using namespace gilab::test;

namespace {

// Radius 2 about (1, 2, 3), turned 37 degrees about (1, 0.3, 0): to_world = T S R.
const char* kSphere = R"(<shape type="sphere"><transform name="to_world">
    <rotate x="1" y="0.3" angle="37"/><scale value="2"/><translate x="1" y="2" z="3"/>
    </transform></shape>)";

glm::mat3 expected_rotation() {
    return glm::mat3(glm::rotate(glm::mat4(1.f), glm::radians(37.f), glm::vec3(1.f, 0.3f, 0.f)));
}

// The point of the sphere at (u, Mitsuba's v), by the definition.
Vec3 point_at(const glm::mat3& r, float u, float v) {
    float phi = 2.f * kPi * u, theta = kPi * v;
    return Vec3(1, 2, 3) + 2.f * (r * Vec3(std::sin(theta) * std::cos(phi),
                                           std::sin(theta) * std::sin(phi), std::cos(theta)));
}

} // namespace

TEST(SphereMapping, RotationOfAToWorldIsItsPolarFactorWithoutTheMirror) {
    glm::mat3 r = expected_rotation();
    glm::mat3 stretch(1.f);
    stretch[1][1] = 2.f, stretch[2][2] = 3.f;
    for (const glm::mat3& m : {2.f * r, -2.f * r, r * stretch}) {
        glm::mat3 q = rotation_of(m);
        for (int c = 0; c < 3; ++c)
            for (int k = 0; k < 3; ++k)
                EXPECT_NEAR(q[c][k], r[c][k], 1e-5f) << c << k;
    }
    glm::mat3 flat(1.f);
    flat[2][2] = 0.f;
    EXPECT_EQ(rotation_of(flat), glm::mat3(1.f)); // singular: refused elsewhere, finite here
}

TEST(SphereMapping, HitsHaveMitsubasUvInTheSpheresOwnFrame) {
    Scene s = load_str(scene3(kSphere));
    ASSERT_EQ(s.shapes.size(), 1u);
    Accel accel(s);
    glm::mat3 r = expected_rotation();
    // (u, Mitsuba's v) of points on the sphere, the quadrants and the poles' neighbourhoods
    const float uvs[][2] = {{0.f, 0.5f},   {0.25f, 0.5f}, {0.5f, 0.5f}, {0.75f, 0.5f},
                            {0.1f, 0.02f}, {0.6f, 0.97f}, {0.9f, 0.3f}, {0.37f, 0.81f}};
    for (const auto& uv : uvs) {
        Vec3 target = point_at(r, uv[0], uv[1]);
        Vec3 out = glm::normalize(target - Vec3(1, 2, 3));
        gl_ray ray{to_gl(target + 5.f * out), to_gl(-out), 0.f, kInfinity};
        gl_hit hit;
        ASSERT_TRUE(accel.intersect(ray, hit));
        float du = std::abs(hit.u - uv[0]);
        EXPECT_LT(std::min(du, 1.f - du), 1e-4f) << "u " << uv[0] << " v " << uv[1];
        EXPECT_NEAR(hit.v, 1.f - uv[1], 1e-4f) << "u " << uv[0] << " v " << uv[1];
    }
}

TEST(SphereMapping, TangentsAreTheMapsDerivatives) {
    Scene s = load_str(scene3(kSphere));
    const Shape& sphere = s.shapes[0];
    glm::mat3 r = expected_rotation();
    const float h = 1e-3f;
    for (const auto& uv : {Vec2(0.1f, 0.3f), Vec2(0.55f, 0.5f), Vec2(0.8f, 0.9f)}) {
        Vec3 dpdu, dpdv;
        sphere_tangents(sphere, point_at(r, uv.x, uv.y) - sphere.center, dpdu, dpdv);
        Vec3 fu = (point_at(r, uv.x + h, uv.y) - point_at(r, uv.x - h, uv.y)) / (2.f * h);
        Vec3 fv = (point_at(r, uv.x, uv.y + h) - point_at(r, uv.x, uv.y - h)) / (2.f * h);
        EXPECT_LT(glm::length(dpdu - fu), 2e-3f * glm::length(fu)) << uv.x << " " << uv.y;
        EXPECT_LT(glm::length(dpdv - fv), 2e-3f * glm::length(fv)) << uv.x << " " << uv.y;
    }
}

// Turning the sphere by R and the camera by R^-1 about the same axis is the same picture: the
// texture turns with the sphere. The sphere emits its texture and the camera sees only that
// (max_depth 1), so the two renders have the same samples and no noise of their own.
TEST(SphereMapping, ATurnedSphereCarriesItsTexture) {
    auto scene = [](const std::string& camera_origin, int angle) {
        return scene3(R"(<integrator type="path"><integer name="max_depth" value="1"/></integrator>
          <sensor type="perspective"><float name="fov" value="30"/><transform name="to_world">
            <lookat origin=")" +
                      camera_origin + R"(" target="0, 0, 0" up="0, 0, 1"/></transform>
            <sampler type="independent"><integer name="sample_count" value="16"/></sampler>
            <film type="hdrfilm"><integer name="width" value="24"/>
              <integer name="height" value="24"/><rfilter type="box"/></film></sensor>
          <shape type="sphere"><transform name="to_world"><rotate z="1" angle=")" +
                      std::to_string(angle) + R"("/></transform>
            <emitter type="area"><texture type="checkerboard" name="radiance">
              <rgb name="color0" value="0.8, 0.1, 0.1"/><rgb name="color1" value="0.1, 0.1, 0.8"/>
            </texture></emitter></shape>)");
    };
    Image turned = render_xml(scene("0, -6, 0", 90)).image;
    Image camera_turned = render_xml(scene("-6, 0, 0", 0)).image;
    Image unturned = render_xml(scene("0, -6, 0", 0)).image;
    auto mean_difference = [](const Image& a, const Image& b) {
        double d = 0, m = 0;
        for (size_t i = 0; i < a.data.size(); ++i)
            d += std::abs(a.data[i] - b.data[i]), m += a.data[i];
        return d / m;
    };
    // The same samples through rotated rays: float rounding, and a sample now and then on the
    // other side of a checker edge.
    EXPECT_LT(mean_difference(turned, camera_turned), 1e-3);
    // The texture does show the turn.
    EXPECT_GT(mean_difference(turned, unturned), 0.2);
}
