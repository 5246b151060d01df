// Mitsuba's thinlens and orthographic sensors: analytic views, a lens focused on a plane against
// the pinhole, and the light-tracing integrators (which must reach the lens: its importance and
// density) against path through the same lens.
#include "analytic.hpp"
#include "unit/scene_helpers.hpp"

using namespace gilab;
using namespace gilab::test;

namespace {

std::string film(int res, int spp) {
    return R"(<sampler type="independent"><integer name="sample_count" value=")" +
           std::to_string(spp) +
           R"("/></sampler><film type="hdrfilm"><integer name="width" value=")" +
           std::to_string(res) + R"("/><integer name="height" value=")" + std::to_string(res) +
           R"("/><rfilter type="box"/></film>)";
}

std::string scene(const std::string& integrator, const std::string& sensor,
                  const std::string& body) {
    return R"(<scene version="3.0.0"><integrator type=")" + integrator +
           R"("><integer name="max_depth" value="4"/></integrator>)" + sensor + body + "</scene>";
}

// Per-pixel z-test of two independent renders, every channel.
void expect_same_image(const RenderResult& a, const RenderResult& b, const std::string& what) {
    for (int c = 0; c < 3; ++c) {
        ZTestResult z = z_test(channel(a.image, c), channel(a.variance, c), channel(b.image, c),
                               channel(b.variance, c));
        EXPECT_LT(std::abs(z.aggregate_z), 3.5) << what << ": " << z.summary();
        EXPECT_GE(z.pass_fraction(), 0.99) << what << ": " << z.summary();
    }
    EXPECT_EQ(a.nonfinite + b.nonfinite, 0u) << what;
}

RenderResult render_seeded(const std::string& xml, uint64_t seed) {
    LoadOptions lo;
    lo.seed = seed;
    return render_xml(xml, lo);
}

// A diffuse box (floor, back wall, two blocks) under a small area light and a dim sky.
const char* kBoxScene = R"(
  <emitter type="constant"><rgb name="radiance" value="0.1"/></emitter>
  <shape type="rectangle"><transform name="to_world"><scale value="0.5"/><rotate x="1" angle="90"/>
      <translate y="2.5"/></transform><emitter type="area"><rgb name="radiance" value="12"/></emitter></shape>
  <shape type="rectangle"><transform name="to_world"><scale value="3"/><rotate x="1" angle="-90"/></transform>
      <bsdf type="diffuse"><rgb name="reflectance" value="0.6, 0.5, 0.4"/></bsdf></shape>
  <shape type="rectangle"><transform name="to_world"><scale value="3"/><translate z="-2"/></transform>
      <bsdf type="diffuse"><rgb name="reflectance" value="0.3, 0.6, 0.3"/></bsdf></shape>
  <shape type="cube"><transform name="to_world"><scale value="0.4"/><rotate y="1" angle="30"/>
      <translate x="-0.6" y="0.4" z="0.5"/></transform>
      <bsdf type="diffuse"><rgb name="reflectance" value="0.7"/></bsdf></shape>
  <shape type="sphere"><point name="center" value="0.7, 0.5, -0.6"/><float name="radius" value="0.5"/>
      <bsdf type="diffuse"><rgb name="reflectance" value="0.5, 0.5, 0.8"/></bsdf></shape>)";

} // namespace

// An emitter filling an orthographic view is its radiance in every pixel; one of known size
// inside the view covers its share of the film, which fixes the film's extent (to_world's scale).
TEST(Sensors, OrthographicViewOfAnEmitter) {
    const std::string ortho = R"(<sensor type="orthographic"><transform name="to_world">
        <scale x="2" y="2"/><lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/></transform>)" +
                              film(16, 16) + "</sensor>";
    for (const char* integrator : {"path", "bdpt", "ptracer"}) {
        // filling: a 10 x 10 rectangle facing the camera
        RenderResult r = render_xml(scene(integrator, ortho, R"(<shape type="rectangle">
            <transform name="to_world"><scale value="5"/></transform>
            <emitter type="area"><rgb name="radiance" value="3"/></emitter></shape>)"));
        for (float v : r.image.data)
            ASSERT_NEAR(v, 3.f, 1e-5f) << integrator;
        // inside: a 1.5 x 1 rectangle in the 4 x 4 film (half-extent 2 by the scale): 3/32
        RenderResult s = render_xml(scene(integrator, ortho, R"(<shape type="rectangle">
            <transform name="to_world"><scale x="0.75" y="0.5"/><translate x="0.3" y="-0.45"/></transform>
            <emitter type="area"><rgb name="radiance" value="4"/></emitter></shape>)"));
        std::vector<float> expected(s.image.data.size() / 3, float(4.0 * 1.5 * 1.0 / 16.0)),
            exact(expected.size(), 0.f);
        ZTestResult z = z_test(channel(s.image, 0), channel(s.variance, 0), expected, exact);
        EXPECT_LT(std::abs(z.aggregate_z), 4.0) << integrator << ": " << z.summary();
    }
}

// A lens focused on a textured plane facing it images the plane as a pinhole does: every point
// of the plane lands where the pinhole puts it, and a diffuse plane sends the same radiance
// toward every point of the lens.
TEST(Sensors, ThinLensFocusedOnAPlaneRendersItAsAPinhole) {
    auto sensor = [](const std::string& type, const std::string& extra) {
        return R"(<sensor type=")" + type + R"("><float name="fov" value="30"/>)" + extra +
               R"(<transform name="to_world"><lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/>
               </transform>)" +
               film(24, 64) + "</sensor>";
    };
    const std::string plane = R"(<emitter type="constant"><rgb name="radiance" value="1"/></emitter>
        <shape type="rectangle"><transform name="to_world"><scale value="3"/></transform>
          <bsdf type="diffuse"><texture type="checkerboard" name="reflectance">
            <rgb name="color0" value="0.1"/><rgb name="color1" value="0.9"/>
            <transform name="to_uv"><scale value="6"/></transform></texture></bsdf></shape>)";
    RenderResult lens = render_seeded(
        scene("path", sensor("thinlens", R"(<float name="aperture_radius" value="0.3"/>
                                    <float name="focus_distance" value="4"/>)"),
              plane),
        1);
    RenderResult pinhole = render_seeded(scene("path", sensor("perspective", ""), plane), 2);
    expect_same_image(lens, pinhole, "focused lens vs pinhole");
    // The VPL family traces its camera rays through the same lens (here all light is direct:
    // a plane alone under the sky holds no VPL light, so pixels are independent).
    for (const char* vpl : {"ir", "clamped_ir"}) {
        RenderResult v = render_seeded(
            scene(vpl, sensor("thinlens", R"(<float name="aperture_radius" value="0.3"/>
                                        <float name="focus_distance" value="4"/>)"),
                  plane),
            4);
        expect_same_image(v, pinhole, std::string(vpl) + " through the focused lens vs pinhole");
    }
    // and out of focus the checkerboard blurs: the same lens focused at 1.5 differs
    RenderResult blurred = render_seeded(
        scene("path", sensor("thinlens", R"(<float name="aperture_radius" value="0.3"/>
                                    <float name="focus_distance" value="1.5"/>)"),
              plane),
        3);
    ZTestResult z = z_test(channel(blurred.image, 1), channel(blurred.variance, 1),
                           channel(pinhole.image, 1), channel(pinhole.variance, 1));
    EXPECT_LT(z.pass_fraction(), 0.8) << z.summary();
}

// Light tracing through the lens: bdpt (all strategies, t = 1 included) and ptracer (t = 1
// only) agree with path on a defocused box; through an orthographic view, where no point can be
// connected to the sensor, bdpt agrees with path with its other strategies.
TEST(Sensors, LightTracingReachesTheLensAndSkipsTheOrthographicView) {
    const std::string lens = R"(<sensor type="thinlens"><float name="fov" value="45"/>
        <float name="aperture_radius" value="0.5"/><float name="focus_distance" value="2.5"/>
        <transform name="to_world"><lookat origin="0, 1.2, 5" target="0, 0.8, 0" up="0, 1, 0"/>
        </transform>)" + film(20, 256) +
                             "</sensor>";
    RenderResult path = render_seeded(scene("path", lens, kBoxScene), 1);
    expect_same_image(render_seeded(scene("bdpt", lens, kBoxScene), 2), path, "bdpt, thin lens");
    expect_same_image(render_seeded(scene("ptracer", lens, kBoxScene), 3), path,
                      "ptracer, thin lens");
    const std::string ortho = R"(<sensor type="orthographic"><transform name="to_world">
        <scale x="2.2" y="2.2"/><lookat origin="0.5, 2, 5" target="0, 0.6, 0" up="0, 1, 0"/>
        </transform>)" + film(20, 256) +
                              "</sensor>";
    expect_same_image(render_seeded(scene("bdpt", ortho, kBoxScene), 4),
                      render_seeded(scene("path", ortho, kBoxScene), 5), "bdpt, orthographic");
}

TEST(Sensors, ThinLensParametersAreCheckedWithTheirLocation) {
    expect_scene_error(scene3(R"(<sensor type="thinlens">
        <float name="fov" value="40"/></sensor>)"),
                       "needs aperture_radius", 2);
    expect_scene_error(scene3(R"(<sensor type="thinlens"><float name="aperture_radius" value="0"/>
        </sensor>)"),
                       "aperture_radius must be positive", 2);
    expect_scene_error(scene3(R"(<sensor type="thinlens"><float name="aperture_radius" value="0.1"/>
        <transform name="to_world"><scale value="2"/></transform></sensor>)"),
                       "must not scale", 3);
    expect_scene_error(scene3(R"(<sensor type="fisheye"/>)"), "sensor type \"fisheye\"", 2);
}
