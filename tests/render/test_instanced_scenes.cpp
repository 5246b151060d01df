// Instanced geometry rendered: an analytic convex instance under uniform light, and a glossy,
// textured, anisotropic scene whose instances must render as the same shapes placed directly.
#include "analytic.hpp"

using namespace gilab;
using namespace gilab::test;

namespace {

std::string sensor(const std::string& origin, float fov, int res, int spp) {
    return R"(<sensor type="perspective"><float name="fov" value=")" + std::to_string(fov) +
           R"("/><transform name="to_world"><lookat origin=")" + origin +
           R"(" target="0, 0, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value=")" +
           std::to_string(spp) + R"("/></sampler>
        <film type="hdrfilm"><integer name="width" value=")" +
           std::to_string(res) + R"("/><integer name="height" value=")" + std::to_string(res) +
           R"("/><rfilter type="box"/></film></sensor>)";
}

} // namespace

// A convex surface of albedo rho under a uniform sky of radiance 1 sends rho everywhere: no
// light is hidden from it and none of it comes back. The sphere is stretched, turned and moved
// by its instance, the camera sees only it: a wrong normal, area or self-intersection darkens
// pixels.
TEST(InstancedScenes, StretchedSphereUnderUniformSkyReflectsItsAlbedo) {
    for (const char* integrator : {"path", "bdpt"}) {
        std::string xml = std::string(R"(<scene version="3.0.0"><integrator type=")") + integrator +
                          R"("><integer name="max_depth" value="4"/></integrator>)" +
                          sensor("3, 2, 20", 10.f, 16, 256) + R"(
          <emitter type="constant"><rgb name="radiance" value="1"/></emitter>
          <shape type="shapegroup" id="g"><shape type="sphere">
            <bsdf type="diffuse"><rgb name="reflectance" value="0.5"/></bsdf></shape></shape>
          <shape type="instance"><ref id="g"/><transform name="to_world">
            <scale x="4" y="2.5" z="6"/><rotate x="1" y="2" z="0.5" angle="30"/>
            <translate x="0.3" y="-0.2" z="0.1"/></transform></shape></scene>)";
        RenderResult r = render_xml(xml);
        for (int c = 0; c < 3; ++c) {
            std::vector<float> mean = channel(r.image, c), var = channel(r.variance, c);
            std::vector<float> ref(mean.size(), 0.5f), zero(mean.size(), 0.f);
            ZTestResult z = z_test(mean, var, ref, zero);
            EXPECT_LT(std::abs(z.aggregate_z), 3.0) << integrator << ": " << z.summary();
            EXPECT_GE(z.pass_fraction(), 0.99) << integrator << ": " << z.summary();
        }
        EXPECT_EQ(r.nonfinite, 0u);
    }
}

// Anisotropic glossy boxes with a texture, placed by instances of one group under non-uniform
// scales and rotations, against the same boxes given those transforms directly: independent
// renders agree pixel by pixel (z-test on both variances).
TEST(InstancedScenes, GlossyTexturedInstancesRenderAsTheirDirectTwins) {
    const std::string box_bsdf = R"(<bsdf type="roughconductor"><string name="material" value="Au"/>
        <float name="alpha_u" value="0.02"/><float name="alpha_v" value="0.5"/></bsdf>)";
    const std::string floor_bsdf = R"(<bsdf type="diffuse"><texture type="checkerboard"
        name="reflectance"><transform name="to_uv"><scale value="4"/></transform></texture></bsdf>)";
    const std::string tf[2] = {R"(<scale x="0.6" y="1.2" z="0.4"/><rotate x="0.3" y="1" angle="35"/>
                                  <translate x="-0.9" y="0.2"/>)",
                               R"(<scale x="0.5" y="0.3" z="0.9"/><rotate x="1" z="1" angle="50"/>
                                  <translate x="0.8" y="-0.1" z="0.3"/>)"};
    const std::string common = sensor("0, 1.5, 5", 36.f, 32, 256) + R"(
        <emitter type="point"><point name="position" value="1, 4, 3"/>
          <rgb name="intensity" value="30"/></emitter>
        <emitter type="constant"><rgb name="radiance" value="0.2"/></emitter>)";
    auto scene = [&](bool instanced) {
        std::string body = common;
        if (instanced) {
            body += "<shape type=\"shapegroup\" id=\"boxes\"><shape type=\"cube\">" + box_bsdf +
                    "</shape><shape type=\"rectangle\"><transform name=\"to_world\"><rotate "
                    "x=\"1\" angle=\"-90\"/><translate y=\"-1\"/><scale value=\"3\"/></transform>" +
                    floor_bsdf + "</shape></shape>";
            for (const std::string& t : tf)
                body += "<shape type=\"instance\"><ref id=\"boxes\"/><transform "
                        "name=\"to_world\">" +
                        t + "</transform></shape>";
        } else {
            for (const std::string& t : tf)
                body += "<shape type=\"cube\">" + box_bsdf + "<transform name=\"to_world\">" + t +
                        "</transform></shape><shape type=\"rectangle\"><transform "
                        "name=\"to_world\"><rotate x=\"1\" angle=\"-90\"/><translate "
                        "y=\"-1\"/><scale value=\"3\"/>" +
                        t + "</transform>" + floor_bsdf + "</shape>";
        }
        return "<scene version=\"3.0.0\"><integrator type=\"path\"><integer name=\"max_depth\" "
               "value=\"4\"/></integrator>" +
               body + "</scene>";
    };
    LoadOptions other_seed;
    other_seed.seed = 7;
    RenderResult a = render_xml(scene(true)), b = render_xml(scene(false), other_seed);
    for (int c = 0; c < 3; ++c) {
        ZTestResult z = z_test(channel(a.image, c), channel(a.variance, c), channel(b.image, c),
                               channel(b.variance, c));
        EXPECT_LT(std::abs(z.aggregate_z), 3.5) << z.summary();
        EXPECT_GE(z.pass_fraction(), 0.99) << z.summary();
    }
}
