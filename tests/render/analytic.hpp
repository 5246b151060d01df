// Scenes with closed-form answers, parameterized by integrator: every integrator that claims
// to solve the rendering equation is checked against them with one line per case.
#pragma once

#include "render_util.hpp"
#include "stats.hpp"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

namespace gilab::test {

inline std::vector<float> channel(const Image& img, int c) {
    std::vector<float> v(size_t(img.width) * img.height);
    for (size_t i = 0; i < v.size(); ++i)
        v[i] = img.data[i * 3 + c];
    return v;
}

// Inside a closed sphere of albedo rho emitting Le everywhere, radiance is Le / (1 - rho);
// with max_depth k, the finite series Le (1 - rho^k) / (1 - rho).
inline void check_furnace(const std::string& integrator, float rho, float le, int max_depth,
                          int spp = 512, int res = 24) {
    std::string xml =
        R"(<scene version="3.0.0">
      <integrator type=")" +
        integrator + R"("><integer name="max_depth" value=")" + std::to_string(max_depth) + R"("/>
        <integer name="rr_depth" value="3"/></integrator>
      <sensor type="perspective"><float name="fov" value="90"/>
        <sampler type="independent"><integer name="sample_count" value=")" +
        std::to_string(spp) + R"("/></sampler>
        <film type="hdrfilm"><integer name="width" value=")" +
        std::to_string(res) + R"("/><integer name="height" value=")" + std::to_string(res) + R"("/>
          <rfilter type="box"/></film></sensor>
      <shape type="sphere"><float name="radius" value="2"/><boolean name="flip_normals" value="true"/>
        <bsdf type="diffuse"><rgb name="reflectance" value=")" +
        std::to_string(rho) + R"("/></bsdf>
        <emitter type="area"><rgb name="radiance" value=")" +
        std::to_string(le) + R"("/></emitter>
      </shape></scene>)";
    RenderResult r = render_xml(xml);
    double expected =
        max_depth < 0 ? le / (1.0 - rho) : le * (1 - std::pow(rho, max_depth)) / (1 - rho);
    for (int c = 0; c < 3; ++c) {
        std::vector<float> mean = channel(r.image, c), var = channel(r.variance, c);
        std::vector<float> ref(mean.size(), float(expected)), zero(mean.size(), 0.f);
        ZTestResult z = z_test(mean, var, ref, zero);
        EXPECT_LT(std::abs(z.aggregate_z), 3.0)
            << integrator << " expected " << expected << ": " << z.summary();
        EXPECT_GE(z.pass_fraction(), 0.9975) << integrator << ": " << z.summary();
    }
    EXPECT_EQ(r.nonfinite, 0u);
}

// A diffuse plane under a point light: L = rho/pi * I cos(theta) / r^2, averaged over each
// pixel's footprint (box filter) by quadrature with rays computed here from the lookat frame.
inline void check_point_lit_plane(const std::string& integrator, int spp = 64) {
    const float rho = 0.8f, intensity = 5.f, h = 1.5f;
    const int res = 16;
    const Vec3 eye(0.f, -2.f, 3.f), target(0.f, 0.f, 0.f), light(0.3f, 0.2f, h);
    std::string xml = R"(<scene version="3.0.0">
      <integrator type=")" +
                      integrator + R"("><integer name="max_depth" value="2"/></integrator>
      <sensor type="perspective"><float name="fov" value="50"/>
        <transform name="to_world"><lookat origin="0, -2, 3" target="0, 0, 0" up="0, 0, 1"/></transform>
        <sampler type="independent"><integer name="sample_count" value=")" +
                      std::to_string(spp) + R"("/></sampler>
        <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="16"/>
          <rfilter type="box"/></film></sensor>
      <shape type="rectangle"><transform name="to_world"><scale value="20"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.8"/></bsdf></shape>
      <emitter type="point"><point name="position" value="0.3, 0.2, 1.5"/>
        <rgb name="intensity" value="5"/></emitter></scene>)";
    RenderResult r = render_xml(xml);

    Vec3 fwd = glm::normalize(target - eye);
    Vec3 left = glm::normalize(glm::cross(Vec3(0, 0, 1), fwd));
    Vec3 up = glm::cross(fwd, left);
    float t = std::tan(glm::radians(25.f));
    std::vector<float> mean(res * res), var(res * res), ref(res * res), zero(res * res, 0.f);
    const int q = 16;
    for (int py = 0; py < res; ++py)
        for (int px = 0; px < res; ++px) {
            double sum = 0;
            for (int j = 0; j < q; ++j)
                for (int i = 0; i < q; ++i) {
                    float fx = px + (i + 0.5f) / q, fy = py + (j + 0.5f) / q;
                    Vec3 d = glm::normalize(left * ((1 - 2 * fx / res) * t) +
                                            up * ((1 - 2 * fy / res) * t) + fwd);
                    if (d.z >= 0) continue;
                    Vec3 p = eye + d * (-eye.z / d.z);
                    Vec3 l = light - p;
                    float r2 = glm::dot(l, l);
                    sum += rho / kPi * intensity * (l.z / std::sqrt(r2)) / r2;
                }
            size_t k = size_t(py) * res + px;
            ref[k] = float(sum / (q * q));
            mean[k] = r.image.data[k * 3];
            var[k] = r.variance.data[k * 3];
        }
    ZTestResult z = z_test(mean, var, ref, zero);
    EXPECT_GE(z.pass_fraction(), 0.9975) << integrator << ": " << z.summary();
    EXPECT_LT(std::abs(z.aggregate_z), 3.0) << integrator << ": " << z.summary();
    EXPECT_GT(z.mean_b, 0.0);
}

} // namespace gilab::test
