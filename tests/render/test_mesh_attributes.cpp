// Mitsuba's mesh_attribute texture over PLY colours: reading (integer channels are sRGB-encoded,
// floats linear), rendering (a plane under a uniform sky shows its albedo, here the colours),
// and the scenes that cannot have them.
#include "analytic.hpp"
#include "load/mesh_io.hpp"
#include "unit/scene_helpers.hpp"

using namespace gilab;
using namespace gilab::test;

namespace {

// A unit quad in z = 0 (two triangles along its diagonal) with vertex and face colours.
std::string quad_ply(bool uchar_vertices) {
    std::string vtype = uchar_vertices ? "uchar" : "float";
    std::string s = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float "
                    "y\nproperty float z\nproperty " +
                    vtype + " red\nproperty " + vtype + " green\nproperty " + vtype +
                    " blue\nelement face 2\nproperty list uchar "
                    "int vertex_indices\nproperty float r\nproperty float g\nproperty float "
                    "b\nend_header\n";
    // colours linear in (x, y): c = (0.2 + 0.6 x, 0.1 + 0.5 y, 0.7 - 0.4 x)
    const float xy[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    for (const auto& v : xy) {
        float x = 0.5f * (v[0] + 1.f), y = 0.5f * (v[1] + 1.f);
        float c[3] = {0.2f + 0.6f * x, 0.1f + 0.5f * y, 0.7f - 0.4f * x};
        s += std::to_string(v[0]) + " " + std::to_string(v[1]) + " 0";
        for (float ch : c)
            s += " " +
                 (uchar_vertices ? std::to_string(int(ch * 255.f + 0.5f)) : std::to_string(ch));
        s += "\n";
    }
    s += "3 0 1 2 0.9 0.1 0.1\n3 0 2 3 0.1 0.2 0.8\n";
    return s;
}

std::string scene(const std::string& ply, const std::string& attribute) {
    return R"(<scene version="3.0.0"><integrator type="path"><integer name="max_depth" value="3"/>
      </integrator><sensor type="orthographic"><transform name="to_world">
        <lookat origin="0, 0, 3" target="0, 0, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="16"/></sampler>
        <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="16"/>
          <rfilter type="box"/></film></sensor>
      <emitter type="constant"><rgb name="radiance" value="1"/></emitter>
      <shape type="ply"><string name="filename" value=")" +
           ply + R"("/><bsdf type="diffuse"><texture type="mesh_attribute" name="reflectance">
          <string name="name" value=")" +
           attribute + R"("/></texture></bsdf></shape></scene>)";
}

// Pixel (i, j)'s centre on the quad: the orthographic film spans [-1, 1]^2 (raster x along +x).
Vec2 pixel_xy(int i, int j) { return {-1.f + (i + 0.5f) / 8.f, 1.f - (j + 0.5f) / 8.f}; }

} // namespace

TEST(MeshAttributes, PlyColoursAreReadAsMitsubaReadsThem) {
    const SourceLoc here{"test.xml", 1, 1};
    Mesh m = load_ply(write_temp("c8.ply", quad_ply(true)), here);
    ASSERT_EQ(m.vertex_color.size(), 4u);
    ASSERT_EQ(m.face_color.size(), 2u);
    // vertex 1: (0.8, 0.1, 0.3) stored as bytes, decoded from sRGB
    auto srgb = [](float value) {
        double v = int(value * 255.f + 0.5f) / 255.0; // the byte the file holds
        return float(v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4));
    };
    EXPECT_NEAR(m.vertex_color[1].x, srgb(0.2f + 0.6f), 1e-6f);
    EXPECT_NEAR(m.vertex_color[1].y, srgb(0.1f), 1e-6f);
    EXPECT_NEAR(m.vertex_color[1].z, srgb(0.7f - 0.4f), 1e-6f);
    EXPECT_LT(m.vertex_color[1].z, 0.08f);       // far below the byte's 0.3: it was decoded
    EXPECT_NEAR(m.face_color[1].z, 0.8f, 1e-6f); // floats as they stand
    Mesh f = load_ply(write_temp("cf_load.ply", quad_ply(false)), here);
    EXPECT_NEAR(f.vertex_color[1].x, 0.8f, 1e-6f);
}

// A plane under a uniform sky of radiance 1 sends its albedo: every pixel shows the colour
// attribute at its centre (vertex colours linear over the quad) or its triangle's colour.
TEST(MeshAttributes, VertexAndFaceColoursRenderAsTheAlbedo) {
    std::string ply = write_temp("cf_render.ply", quad_ply(false));
    RenderResult v = render_xml(scene(ply, "vertex_color"));
    RenderResult f = render_xml(scene(ply, "face_color"));
    for (int c = 0; c < 3; ++c) {
        std::vector<float> expected, exact;
        std::vector<float> img = channel(v.image, c), var = channel(v.variance, c);
        for (int j = 0; j < 16; ++j)
            for (int i = 0; i < 16; ++i) {
                Vec2 p = pixel_xy(i, j);
                float x = 0.5f * (p.x + 1.f), y = 0.5f * (p.y + 1.f);
                float col[3] = {0.2f + 0.6f * x, 0.1f + 0.5f * y, 0.7f - 0.4f * x};
                expected.push_back(col[c]);
            }
        exact.assign(expected.size(), 0.f);
        ZTestResult z = z_test(img, var, expected, exact);
        EXPECT_LT(std::abs(z.aggregate_z), 3.5) << "vertex_color " << c << ": " << z.summary();
        EXPECT_GE(z.pass_fraction(), 0.99) << "vertex_color " << c << ": " << z.summary();
    }
    // face colours: pixels clear of the diagonal y = x
    const float face[2][3] = {{0.9f, 0.1f, 0.1f}, {0.1f, 0.2f, 0.8f}};
    int checked = 0;
    for (int j = 0; j < 16; ++j)
        for (int i = 0; i < 16; ++i) {
            Vec2 p = pixel_xy(i, j);
            if (std::abs(p.x - p.y) < 0.2f) continue;
            const float* col = face[p.y > p.x ? 1 : 0]; // triangle 0 lies below the diagonal
            size_t k = size_t(j * 16 + i) * 3;
            for (int c = 0; c < 3; ++c) {
                float sd = std::sqrt(f.variance.data[k + size_t(c)]);
                EXPECT_NEAR(f.image.data[k + size_t(c)], col[c], 5.f * sd + 1e-5f) << i << "," << j;
            }
            ++checked;
        }
    EXPECT_GT(checked, 150);
}

TEST(MeshAttributes, ScenesThatCannotHaveThemAreRefused) {
    expect_scene_error(scene3(R"(<shape type="rectangle"><bsdf type="diffuse">
        <texture type="mesh_attribute" name="reflectance"><string name="name" value="vertex_color"/>
        </texture></bsdf></shape>)"),
                       "does not have", 2);
    expect_scene_error(scene3(R"(<shape type="rectangle"><emitter type="area">
        <texture type="mesh_attribute" name="radiance"><string name="name" value="face_color"/>
        </texture></emitter></shape>)"),
                       "cannot be an emitter's radiance", 3);
    expect_scene_error(scene3(R"(<shape type="rectangle"><bsdf type="diffuse">
        <texture type="mesh_attribute" name="reflectance"><string name="name" value="vertex_uv2"/>
        </texture></bsdf></shape>)"),
                       "\"vertex_uv2\", which shape 'rectangle' does not have", 2);
    expect_scene_error(scene3(R"(<shape type="rectangle"><bsdf type="diffuse">
        <texture type="mesh_attribute" name="reflectance"><string name="name" value="uv2"/>
        </texture></bsdf></shape>)"),
                       "names no mesh attribute; expected vertex_NAME or face_NAME", 3);
}

// Mitsuba 3's PLY property groups NAME_0.., NAME_x.., NAME_r..: one or three fields make the
// attribute vertex_NAME or face_NAME (NAME_color for r, g, b), a group named color is the colour;
// others are ignored with a warning. A quad face's values go to both its triangles.
TEST(MeshAttributes, PlyPropertyGroupsAreNamedAsMitsuba3NamesThem) {
    std::string ply =
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
        "property float z\nproperty float color_0\nproperty float color_1\nproperty float "
        "color_2\nproperty float dir_x\nproperty float dir_y\nproperty float dir_z\n"
        "property float pair_0\nproperty float pair_1\nproperty float tint_r\nproperty float "
        "tint_g\nproperty float tint_b\nproperty float lonely\nelement face 1\nproperty list "
        "uchar int vertex_indices\nproperty float weight_0\nend_header\n";
    for (int v = 0; v < 4; ++v) {
        float x = float(v == 1 || v == 2), y = float(v >= 2);
        ply += std::to_string(2 * x - 1) + " " + std::to_string(2 * y - 1) + " 0";
        for (float a : {0.1f * v, 0.2f, 0.3f, x, y, 0.5f, 1.f, 2.f, 0.4f, 0.5f, 0.6f, 9.f})
            ply += " " + std::to_string(a);
        ply += "\n";
    }
    ply += "4 0 1 2 3 0.25\n";
    std::string file = write_temp("groups.ply", ply);
    WarningCapture w;
    Mesh m = load_ply(file, {"test.xml", 1, 1});
    ASSERT_EQ(m.vertex_color.size(), 4u); // color_0..2
    EXPECT_FLOAT_EQ(m.vertex_color[3].x, 0.3f);
    EXPECT_FLOAT_EQ(m.vertex_color[3].z, 0.3f);
    ASSERT_EQ(m.vertex_attributes.size(), 2u);
    EXPECT_EQ(m.vertex_attributes[0].name, "vertex_dir");
    EXPECT_EQ(m.vertex_attributes[0].dim, 3);
    EXPECT_EQ(m.vertex_attributes[1].name, "vertex_tint_color");
    EXPECT_FLOAT_EQ(m.vertex_attributes[1].at(2).y, 0.5f);
    ASSERT_EQ(m.face_attributes.size(), 1u);
    EXPECT_EQ(m.face_attributes[0].name, "face_weight");
    ASSERT_EQ(m.face_attributes[0].values.size(), 2u); // the quad's two triangles
    EXPECT_FLOAT_EQ(m.face_attributes[0].values[1], 0.25f);
    EXPECT_EQ(w.count("'pair' with 2 fields"), 1u);
    EXPECT_EQ(w.count("'lonely'"), 1u);

    // rendered: a plane under a sky of radiance 1 shows vertex_dir = (x, y, 0.5) as its albedo
    RenderResult r = render_xml(scene(file, "vertex_dir"));
    std::vector<float> expected, exact;
    std::vector<float> img = channel(r.image, 0), var = channel(r.variance, 0);
    for (int j = 0; j < 16; ++j)
        for (int i = 0; i < 16; ++i)
            expected.push_back(0.5f * (pixel_xy(i, j).x + 1.f));
    exact.assign(expected.size(), 0.f);
    ZTestResult z = z_test(img, var, expected, exact);
    EXPECT_GE(z.pass_fraction(), 0.99) << z.summary();
    EXPECT_LT(std::abs(z.aggregate_z), 3.5) << z.summary();
    RenderResult f = render_xml(scene(file, "face_weight"));
    for (size_t k = 0; k < f.image.data.size(); ++k)
        EXPECT_NEAR(f.image.data[k], 0.25f, 5.f * std::sqrt(f.variance.data[k]) + 1e-4f) << k;
}
