// Curves in every integrator, against a closed form: a straight white tube lit by a
// directional light along the view, seen from far away (a pinhole 1000 units off, so that light
// tracing reaches it, with the view of an orthographic camera to 1e-6), has radiance
// rho / pi * E * cos(theta) where the normal turns by theta from the view, and nothing else
// (a convex tube lights no part of itself). Each image row's mean is the integral of that
// over the row's strip of the tube, and every integrator (light tracing, VPLs, shadow maps and
// imperfect shadow maps among them) must agree with it within its own noise.
#include "render_util.hpp"
#include "unit/scene_helpers.hpp"

#include <cmath>

using namespace gilab;
using namespace gilab::test;

namespace {

constexpr int kSize = 32;       // pixels per side; the view spans [-1, 1]^2
constexpr float kRadius = 0.5f; // of the tube, along x through the origin
constexpr float kRho = 0.6f, kIrradiance = 2.f;

// The mean of sqrt(1 - (y / r)^2) over y in [y0, y1] (zero beyond the tube).
double mean_cosine(double y0, double y1) {
    auto F = [](double y) {
        double s = std::clamp(y / kRadius, -1.0, 1.0);
        return 0.5 * kRadius * (s * std::sqrt(1 - s * s) + std::asin(s));
    };
    return (F(y1) - F(y0)) / (y1 - y0);
}

std::string scene(const std::string& integrator, const std::string& shape, int spp) {
    return scene3(integrator + R"(
  <sensor type="perspective"><float name="fov" value="0.114591559"/>
    <transform name="to_world"><lookat origin="0, 0, 1000" target="0, 0, 0" up="0, 1, 0"/></transform>
    <sampler type="independent"><integer name="sample_count" value=")" +
                  std::to_string(spp) + R"("/></sampler>
    <film type="hdrfilm"><integer name="width" value=")" +
                  std::to_string(kSize) + R"("/><integer name="height" value=")" +
                  std::to_string(kSize) + R"("/>
      <rfilter type="box"/></film>
  </sensor>
  <emitter type="directional"><vector name="direction" value="0, 0, -1"/>
    <rgb name="irradiance" value=")" +
                  std::to_string(kIrradiance) + R"("/></emitter>
  )" + shape);
}

std::string curve(const std::string& type, const std::string& points) {
    std::string file = write_temp("tube_" + type + ".txt", points);
    return "<shape type=\"" + type + "\"><string name=\"filename\" value=\"" + file +
           "\"/><bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"" + std::to_string(kRho) +
           "\"/></bsdf></shape>";
}

// Every image row's mean against the closed form, within 4.5 standard errors; the worst |z|.
double check_tube(const RenderResult& r, const std::string& what) {
    EXPECT_EQ(r.nonfinite, 0u) << what;
    const double scale = kRho / kPi * kIrradiance;
    double worst = 0;
    int lit_rows = 0;
    for (int y = 0; y < kSize; ++y) {
        double y0 = 1.0 - 2.0 * (y + 1) / kSize, y1 = 1.0 - 2.0 * y / kSize;
        double expect = scale * mean_cosine(y0, y1);
        double sum = 0, var = 0;
        for (int x = 0; x < kSize; ++x) {
            sum += r.image.at(x, y)[1];
            var += r.variance.at(x, y)[1];
        }
        double mean = sum / kSize, se = std::sqrt(var) / kSize;
        double z = (mean - expect) / std::max(se, 1e-4 * scale);
        worst = std::max(worst, std::abs(z));
        lit_rows += expect > 0;
        EXPECT_LT(std::abs(z), 4.5) << what << " row " << y << ": " << mean << " against " << expect
                                    << " (se " << se << ")";
    }
    EXPECT_EQ(lit_rows, kSize / 2) << what;
    return worst;
}

} // namespace

TEST(CurvesRender, EveryIntegratorShadesATubeAsTheClosedFormSays) {
    const std::string linear = curve("linearcurve", "-3 0 0 0.5\n0 0 0 0.5\n3 0 0 0.5\n");
    const std::string bspline = curve("bsplinecurve", "-6 0 0 0.5\n-2 0 0 0.5\n2 0 0 0.5\n"
                                                      "6 0 0 0.5\n");
    struct Case {
        const char* integrator;
        int spp;
    };
    const Case cases[] = {
        {R"(<integrator type="path"/>)", 16},
        {R"(<integrator type="direct"/>)", 16},
        {R"(<integrator type="bdpt"/>)", 16},
        {R"(<integrator type="ptracer"/>)", 64},
        {R"(<integrator type="ir"/>)", 8},
        {R"(<integrator type="clamped_ir"><string name="visibility" value="shadowmap"/></integrator>)",
         8},
        {R"(<integrator type="clamped_ir"><string name="visibility" value="ism"/></integrator>)",
         8},
        {R"(<integrator type="vpl"/>)", 8},
    };
    for (const std::string* shape : {&linear, &bspline})
        for (const Case& c : cases) {
            RenderResult r = render_xml(scene(c.integrator, *shape, c.spp));
            double worst = check_tube(r, c.integrator);
            std::printf("%s on %s: worst row |z| %.2f\n", c.integrator,
                        shape == &linear ? "linearcurve" : "bsplinecurve", worst);
        }
}

// A shape group's curves, instanced: the tube along y in the group, turned onto x by the
// instance, shades as the closed form says (Mitsuba 3 instances curves as any shape).
TEST(CurvesRender, InstancedCurvesShadeAsTheClosedFormSays) {
    for (const char* type : {"linearcurve", "bsplinecurve"}) {
        std::string file = write_temp(std::string("instanced_") + type + ".txt",
                                      "0 -6 0 0.5\n0 -2 0 0.5\n0 2 0 0.5\n0 6 0 0.5\n");
        std::string group = R"(<shape type="shapegroup" id="tube"><shape type=")" +
                            std::string(type) + R"("><string name="filename" value=")" + file +
                            R"("/><bsdf type="diffuse"><rgb name="reflectance" value=")" +
                            std::to_string(kRho) + R"("/></bsdf></shape></shape>
            <shape type="instance"><ref id="tube"/>
              <transform name="to_world"><rotate z="1" angle="90"/></transform></shape>)";
        for (const char* integrator :
             {R"(<integrator type="path"/>)", R"(<integrator type="bdpt"/>)"}) {
            double worst = check_tube(render_xml(scene(integrator, group, 16)),
                                      std::string(type) + " " + integrator);
            std::printf("instanced %s, %s: worst row |z| %.2f\n", type, integrator, worst);
        }
    }
}
