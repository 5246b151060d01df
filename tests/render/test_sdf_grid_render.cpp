// SDF grids rendered: a sphere's distance on a grid in a white furnace.
#include "render_util.hpp"
#include "unit/scene_helpers.hpp"

#include <cmath>
#include <cstdint>
#include <vector>

using namespace gilab;
using namespace gilab::test;

// A white furnace for SDF grids: a sphere's distance on a grid, diffuse of albedo 0.5, in a
// constant environment of radiance 1 is 0.5 in every pixel that sees it, in path and bdpt, but
// for the dents of the trilinear surface (about h^2 / 8r deep for spacing h), which shade a
// little of the light that grazes it: measured 0.09 % at 8192 spp. A ray that met the surface
// it leaves (9,900 of 20,000 without the hit's offset) would darken it by far more.
TEST(SdfGridRender, ConvexGridInAFurnaceIsHalfTheEnvironment) {
    constexpr int n = 17;
    std::vector<float> v;
    for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x)
                v.push_back(glm::length(Vec3(x, y, z) / float(n - 1) - Vec3(0.5f)) - 0.4f);
    std::string bytes = "VOL";
    bytes.push_back(char(3));
    int32_t head[5] = {1, n, n, n, 1};
    float bounds[6] = {0, 0, 0, 1, 1, 1};
    bytes.append(reinterpret_cast<const char*>(head), sizeof head);
    bytes.append(reinterpret_cast<const char*>(bounds), sizeof bounds);
    bytes.append(reinterpret_cast<const char*>(v.data()), v.size() * 4);
    std::string file = write_temp("furnace_sdf.vol", bytes);
    for (const char* integrator : {"path", "bdpt"}) {
        RenderResult r = render_xml(scene3(std::string("<integrator type=\"") + integrator + R"("/>
          <sensor type="perspective"><float name="fov" value="20"/>
            <transform name="to_world"><lookat origin="0.5, 0.5, 4" target="0.5, 0.5, 0.5" up="0, 1, 0"/></transform>
            <sampler type="independent"><integer name="sample_count" value="2048"/></sampler>
            <film type="hdrfilm"><integer name="width" value="24"/><integer name="height" value="24"/>
              <rfilter type="box"/></film></sensor>
          <emitter type="constant"><rgb name="radiance" value="1"/></emitter>
          <shape type="sdfgrid"><string name="filename" value=")" +
                                           file + R"("/>
            <bsdf type="diffuse"><rgb name="reflectance" value="0.5"/></bsdf></shape>)"));
        ASSERT_EQ(r.nonfinite, 0u);
        // the pixels well inside the disc the sphere covers (radius 0.4 at distance 3.5)
        double sum = 0, var = 0;
        int count = 0;
        for (int y = 0; y < 24; ++y)
            for (int x = 0; x < 24; ++x) {
                float dx = (x + 0.5f) / 12.f - 1.f, dy = (y + 0.5f) / 12.f - 1.f;
                if (dx * dx + dy * dy > 0.5f * 0.5f) continue;
                sum += r.image.at(x, y)[1];
                var += r.variance.at(x, y)[1];
                ++count;
            }
        double mean = sum / count, se = std::sqrt(var) / count;
        EXPECT_GT(count, 100);
        EXPECT_LT(std::abs(mean - 0.5), 4.0 * se + 1e-3)
            << integrator << ": " << mean << " se " << se;
        std::printf("%s: mean %.6f (se %.2g) over %d pixels\n", integrator, mean, se, count);
    }
}
