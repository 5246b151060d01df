// OBJ and PLY reading, shapes' geometry, and corrupt mesh files.
#include "load/mesh_io.hpp"
#include "scene_helpers.hpp"

#include <cstring>

using namespace gilab;
using namespace gilab::test;

namespace {
std::string binary_ply(bool truncate, uint32_t bad_index = 0) {
    std::string h = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float "
                    "x\nproperty float y\n"
                    "property float z\nproperty float u\nproperty float v\nelement face 1\n"
                    "property list uchar int vertex_indices\nend_header\n";
    float v[15] = {0, 0, 0, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
    std::string body(reinterpret_cast<const char*>(v), sizeof v);
    unsigned char n = 3;
    int idx[3] = {0, 1, int(bad_index ? bad_index : 2)};
    body += std::string(reinterpret_cast<const char*>(&n), 1);
    body += std::string(reinterpret_cast<const char*>(idx), sizeof idx);
    if (truncate) body.resize(body.size() - 6);
    return h + body;
}
SourceLoc here{"test.xml", 1, 1};
} // namespace

TEST(MeshIo, AsciiPlyWithNormalsAndQuads) {
    std::string p = write_temp(
        "quad.ply", "ply\nformat ascii 1.0\ncomment made by hand\nelement vertex 4\n"
                    "property float x\nproperty float y\nproperty float z\n"
                    "property float nx\nproperty float ny\nproperty float nz\n"
                    "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                    "0 0 0 0 0 1\n1 0 0 0 0 1\n1 1 0 0 0 1\n0 1 0 0 0 1\n4 0 1 2 3\n");
    Mesh m = load_ply(p, here);
    EXPECT_EQ(m.p.size(), 4u);
    EXPECT_EQ(m.n.size(), 4u);
    ASSERT_EQ(m.tris.size(), 2u); // the quad is fanned into two triangles
    EXPECT_EQ(m.tris[1], glm::uvec3(0, 2, 3));
}

TEST(MeshIo, BinaryPlyWithUv) {
    Mesh m = load_ply(write_temp("tri.ply", binary_ply(false)), here);
    ASSERT_EQ(m.p.size(), 3u);
    ASSERT_EQ(m.uv.size(), 3u);
    EXPECT_EQ(m.p[1], Vec3(1, 0, 0));
    EXPECT_EQ(m.uv[2], Vec2(0, 1));
    EXPECT_EQ(m.tris.size(), 1u);
}

TEST(MeshIo, BigEndianPly) {
    std::string h =
        "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty double x\nproperty double "
        "y\n"
        "property double z\nelement face 1\nproperty list uchar uint vertex_indices\nend_header\n";
    std::string body;
    auto be = [&](const void* p, size_t n) {
        std::string s(static_cast<const char*>(p), n);
        std::reverse(s.begin(), s.end());
        body += s;
    };
    double v[9] = {0, 0, 0, 2, 0, 0, 0, 3, 0};
    for (double d : v)
        be(&d, 8);
    body += char(3);
    for (uint32_t i : {0u, 1u, 2u})
        be(&i, 4);
    Mesh m = load_ply(write_temp("be.ply", h + body), here);
    EXPECT_EQ(m.p[1], Vec3(2, 0, 0));
    EXPECT_EQ(m.p[2], Vec3(0, 3, 0));
}

TEST(MeshIo, CorruptPlyFilesAreRefused) {
    auto fails = [](const std::string& name, const std::string& text, const std::string& what) {
        try {
            load_ply(write_temp(name, text), here);
            ADD_FAILURE() << name << " accepted";
        } catch (const SceneError& e) {
            EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
        }
    };
    fails("trunc.ply", binary_ply(true), "truncated");
    fails("badidx.ply", binary_ply(false, 7), "out of range");
    fails("huge.ply",
          "ply\nformat binary_little_endian 1.0\nelement vertex 1099511627776\nproperty float x\n"
          "property float y\nproperty float z\nend_header\n",
          "too short");
    fails("noply.ply", "solid ascii stl\n", "not a PLY file");
    fails("empty.ply", "", "not a PLY file");
    fails("noend.ply", "ply\nformat ascii 1.0\n", "end_header");
}

TEST(MeshIo, ObjWithNormalsAndUv) {
    std::string p = write_temp(
        "t.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
                 "f 1/1/1 2/2/1 3/3/1 4/4/1\n");
    Mesh m = load_obj(p, here);
    EXPECT_EQ(m.tris.size(), 2u);
    EXPECT_EQ(m.p.size(), 4u);
    EXPECT_EQ(m.n.size(), 4u);
    EXPECT_EQ(m.uv.size(), 4u);
}

TEST(MeshIo, CorruptObjFilesAreRefused) {
    EXPECT_THROW(load_obj(write_temp("oob.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 9\n"), here),
                 SceneError);
    EXPECT_THROW(load_obj(write_temp("neg.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 -7\n"), here),
                 SceneError);
    EXPECT_THROW(load_obj(write_temp("none.obj", "# nothing\n"), here), SceneError);
    EXPECT_THROW(load_obj(::testing::TempDir(), here), SceneError); // a directory
}

TEST(Shapes, BuiltInShapesHaveMitsubaGeometry) {
    Scene s = load_str(scene3(R"(
        <shape type="rectangle"><transform name="to_world"><scale x="2" y="3"/></transform></shape>
        <shape type="cube"/>
        <shape type="sphere"><point name="center" value="1,2,3"/><float name="radius" value="0.5"/></shape>
        <shape type="disk"><boolean name="flip_normals" value="true"/></shape>
        <shape type="ply"><string name="filename" value=")" +
                              write_temp("s.ply", binary_ply(false)) + R"("/>
          <boolean name="face_normals" value="true"/></shape>)"));
    ASSERT_EQ(s.shapes.size(), 5u);
    EXPECT_NEAR(s.shapes[0].area, 4 * 2 * 3, 1e-4);
    EXPECT_NEAR(s.shapes[1].area, 24, 1e-4);
    EXPECT_NEAR(s.shapes[2].area, kPi, 1e-4);
    EXPECT_EQ(s.shapes[2].center, Vec3(1, 2, 3));
    EXPECT_TRUE(s.shapes[3].flip_normals);
    EXPECT_TRUE(s.shapes[4].mesh.n.empty());
    // Cube faces wind counter-clockwise seen from outside: normals point away from the center.
    const Mesh& c = s.shapes[1].mesh;
    for (const glm::uvec3& t : c.tris) {
        Vec3 n = glm::cross(c.p[t.y] - c.p[t.x], c.p[t.z] - c.p[t.x]);
        EXPECT_GT(glm::dot(n, (c.p[t.x] + c.p[t.y] + c.p[t.z]) / 3.f), 0.f);
    }
    // The rectangle faces +z.
    const Mesh& r = s.shapes[0].mesh;
    EXPECT_GT(glm::cross(r.p[1] - r.p[0], r.p[2] - r.p[0]).z, 0.f);
}

TEST(Shapes, SphereTransformsAsMitsubasDo) {
    // radius from the image of the x axis; a mirroring map turns the sphere inside out
    Scene s = load_str(scene3(R"(
        <shape type="sphere"><float name="radius" value="2"/>
          <transform name="to_world"><scale x="-1.5" y="1.5" z="1.5"/><translate x="3"/></transform></shape>
        <shape type="sphere"><boolean name="flip_normals" value="true"/>
          <transform name="to_world"><scale x="1" y="1" z="-1"/></transform></shape>
        <shape type="sphere"><transform name="to_world"><scale value="0.5"/></transform></shape>)"));
    ASSERT_EQ(s.shapes.size(), 3u);
    EXPECT_NEAR(s.shapes[0].radius, 3.f, 1e-6f);
    EXPECT_NEAR(s.shapes[0].center.x, 3.f, 1e-6f);
    EXPECT_TRUE(s.shapes[0].flip_normals);
    EXPECT_FALSE(s.shapes[1].flip_normals); // flipped twice
    EXPECT_FALSE(s.shapes[2].flip_normals);
}
