// Mitsuba's .serialized meshes (written here, in versions 3 and 4, single and double precision,
// several meshes per file) against their OBJ twins; damaged files; and the cylinder shape.
#include "load/mesh_io.hpp"
#include "render/accel.hpp"
#include "render_util.hpp"
#include "scene_helpers.hpp"
#include "serialized_writer.hpp"

#include <zlib.h>

#include <cstring>
#include <random>

using namespace gilab;
using namespace gilab::test;

namespace {

const SourceLoc here{"test.xml", 1, 1};

std::string obj_text(const TestMesh& m) {
    std::string s;
    char buf[160];
    for (size_t i = 0; i < m.p.size(); ++i) {
        std::snprintf(buf, sizeof buf, "v %.9g %.9g %.9g\nvn %.9g %.9g %.9g\nvt %.9g %.9g\n",
                      m.p[i].x, m.p[i].y, m.p[i].z, m.n[i].x, m.n[i].y, m.n[i].z, m.uv[i].x,
                      m.uv[i].y);
        s += buf;
    }
    for (const glm::uvec3& t : m.tris) {
        std::snprintf(buf, sizeof buf, "f %u/%u/%u %u/%u/%u %u/%u/%u\n", t.x + 1, t.x + 1, t.x + 1,
                      t.y + 1, t.y + 1, t.y + 1, t.z + 1, t.z + 1, t.z + 1);
        s += buf;
    }
    return s;
}

// The triangles of a loaded shape as corner positions, normals and uv, in order.
void expect_same_triangles(const Shape& a, const Shape& b) {
    ASSERT_EQ(a.mesh.tris.size(), b.mesh.tris.size());
    ASSERT_FALSE(a.mesh.n.empty());
    ASSERT_FALSE(b.mesh.n.empty());
    for (size_t t = 0; t < a.mesh.tris.size(); ++t)
        for (int k = 0; k < 3; ++k) {
            uint32_t i = a.mesh.tris[t][k], j = b.mesh.tris[t][k];
            EXPECT_LT(glm::length(a.mesh.p[i] - b.mesh.p[j]), 1e-6f) << t;
            EXPECT_LT(glm::length(a.mesh.n[i] - b.mesh.n[j]), 1e-6f) << t;
            EXPECT_LT(glm::length(a.mesh.uv[i] - b.mesh.uv[j]), 1e-6f) << t;
        }
}

} // namespace

// The twin's uv as written: Mitsuba takes a serialized mesh's uv as stored and flips an OBJ's v
// unless flip_tex_coords is false.
TEST(Serialized, LoadsTheSameTrianglesAsItsObjTwin) {
    std::vector<TestMesh> meshes = {strip(0.3f), strip(-0.7f), strip(1.1f)};
    const std::string tf = R"(<transform name="to_world"><scale x="2" y="1" z="0.5"/>
        <rotate x="1" angle="20"/><translate z="3"/></transform>)";
    for (int version : {3, 4})
        for (bool dbl : {false, true}) {
            std::string file =
                write_temp("m" + std::to_string(version) + (dbl ? "d" : "f") + ".serialized",
                           serialized_file(meshes, version, dbl));
            for (int index : {0, 2}) {
                std::string obj = write_temp("twin" + std::to_string(index) + ".obj",
                                             obj_text(meshes[size_t(index)]));
                Scene s = load_str(scene3(
                    R"(<shape type="serialized"><string name="filename" value=")" + file +
                    R"("/><integer name="shape_index" value=")" + std::to_string(index) + R"("/>)" +
                    tf + R"(</shape><shape type="obj"><string name="filename" value=")" + obj +
                    R"("/><boolean name="flip_tex_coords" value="false"/>)" + tf + "</shape>"));
                SCOPED_TRACE("version " + std::to_string(version) + (dbl ? " double" : " float") +
                             " mesh " + std::to_string(index));
                expect_same_triangles(s.shapes[0], s.shapes[1]);
                EXPECT_NEAR(s.shapes[0].area, s.shapes[1].area, 1e-6 * s.shapes[1].area);
            }
        }
}

TEST(Serialized, FaceNormalsFromTheFileOrTheSceneAndVertexColoursSkipped) {
    std::string flat = serialized_mesh(strip(0.5f), 4, false, 0x0010 | 0x0008);
    bool face_normals = false;
    Mesh m = load_serialized(write_temp("flat.serialized", flat), 0, here, &face_normals);
    EXPECT_TRUE(face_normals);
    EXPECT_EQ(m.tris.size(), 12u);
    std::string smooth = write_temp("smooth.serialized", serialized_mesh(strip(0.5f), 4, false));
    Scene s =
        load_str(scene3(R"(<shape type="serialized"><string name="filename" value=")" + smooth +
                        R"("/><boolean name="face_normals" value="true"/></shape>)"));
    EXPECT_TRUE(s.shapes[0].mesh.n.empty());
}

TEST(Serialized, DamagedFilesAreRefusedWithTheFileNamed) {
    std::string good = serialized_file({strip(0.2f)}, 4, false);
    auto fails = [](const std::string& name, const std::string& bytes, const std::string& what,
                    int index = 0) {
        std::string path = write_temp(name, bytes);
        try {
            load_serialized(path, index, here, nullptr);
            ADD_FAILURE() << name << ": expected an error containing '" << what << "'";
        } catch (const SceneError& e) {
            EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
        }
    };
    fails("empty.serialized", "", "not a Mitsuba .serialized file");
    fails("magic.serialized", "PLY\n" + good.substr(4), "not a Mitsuba .serialized file");
    std::string v9 = good;
    v9[2] = 9;
    fails("v9.serialized", v9, "version 9");
    std::string v5 = good;
    v5[2] = 5;
    fails("v5.serialized", v5, "version 5");
    fails("truncated.serialized", good.substr(0, good.size() / 2), "damaged compressed stream");
    fails("index.serialized", good, "shape_index 3 is out of range", 3);
    // counts that promise more than the stream holds
    TestMesh liar = strip(0.2f);
    liar.tris.push_back({0, 1, 99});
    fails("oob.serialized", serialized_mesh(liar, 4, false), "refers to vertex 99");
}

TEST(Cylinder, OpenTubeFromP0ToP1) {
    Scene s = load_str(scene3(R"(<shape type="cylinder"><point name="p0" value="1, 2, 3"/>
        <point name="p1" value="1, 2, 7"/><float name="radius" value="0.5"/></shape>
        <shape type="cylinder"><transform name="to_world"><scale value="2"/>
          <rotate x="1" angle="90"/></transform></shape>)"));
    ASSERT_EQ(s.shapes.size(), 2u);
    // 2 pi r h, open at both ends
    EXPECT_NEAR(s.shapes[0].area, 2.0 * kPi * 0.5 * 4.0, 3e-5 * 4.0 * kPi);
    EXPECT_NEAR(s.shapes[1].area, 2.0 * kPi * 2.0 * 2.0, 3e-5 * 8.0 * kPi);
    // every vertex at the radius from the axis, normals radial and outward
    const Mesh& m = s.shapes[0].mesh;
    for (size_t i = 0; i < m.p.size(); ++i) {
        Vec3 radial = m.p[i] - Vec3(1.f, 2.f, m.p[i].z);
        EXPECT_NEAR(glm::length(radial), 0.5f, 1e-5f);
        EXPECT_GT(glm::dot(m.n[i], radial), 0.499f);
        EXPECT_TRUE(m.p[i].z == 3.f || m.p[i].z == 7.f) << m.p[i].z;
    }
    // geometric normals agree with the vertex normals: the winding faces outward
    for (const glm::uvec3& t : m.tris) {
        Vec3 ng = glm::cross(m.p[t.y] - m.p[t.x], m.p[t.z] - m.p[t.x]);
        EXPECT_GT(glm::dot(ng, m.n[t.x]), 0.f);
    }
    // a ray along the axis of the open tube goes through; one across hits at the radius
    Accel accel(s);
    gl_hit h;
    gl_ray along{to_gl(Vec3(1.f, 2.f, 0.f)), to_gl(Vec3(0.f, 0.f, 1.f)), 0.f, kInfinity};
    // (the second cylinder lies along -y through the origin, clear of this ray)
    EXPECT_FALSE(accel.intersect(along, h));
    gl_ray across{to_gl(Vec3(-5.f, 2.f, 5.f)), to_gl(Vec3(1.f, 0.f, 0.f)), 0.f, kInfinity};
    ASSERT_TRUE(accel.intersect(across, h));
    EXPECT_NEAR(h.t, 5.5f, 2e-5f);
    EXPECT_NEAR(h.v, 0.5f, 1e-5f); // halfway up: Mitsuba's v = z = 0.5
    expect_scene_error(
        scene3(R"(<shape type="cylinder"><point name="p1" value="0, 0, 0"/></shape>)"),
        "p0 and p1 must differ", 2);
}

// An emitting tube seen from inside: with flip_normals its one-sided emission faces the axis
// and fills every pixel but the far opening's; without, the camera sees its back: black.
TEST(Cylinder, FlippedEmittingTubeSeenFromInside) {
    for (bool flip : {true, false}) {
        std::string xml = R"(<scene version="3.0.0"><integrator type="path">
            <integer name="max_depth" value="1"/></integrator>
          <sensor type="perspective"><float name="fov" value="60"/><transform name="to_world">
            <lookat origin="0, 0, 0" target="0, 0, 1" up="0, 1, 0"/></transform>
            <sampler type="independent"><integer name="sample_count" value="4"/></sampler>
            <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="16"/>
            <rfilter type="box"/></film></sensor>
          <shape type="cylinder"><point name="p0" value="0, 0, -50"/><point name="p1" value="0, 0, 50"/>
            <transform name="to_world"><rotate z="1" angle="30"/></transform>
            <boolean name="flip_normals" value=")" +
                          std::string(flip ? "true" : "false") + R"("/>
            <emitter type="area"><rgb name="radiance" value="2"/></emitter></shape></scene>)";
        RenderResult r = render_xml(xml);
        for (int j = 0; j < 16; ++j)
            for (int i = 0; i < 16; ++i) {
                if (i >= 7 && i <= 8 && j >= 7 && j <= 8) continue; // the far opening
                float v = r.image.data[size_t(j * 16 + i) * 3];
                ASSERT_NEAR(v, flip ? 2.f : 0.f, 1e-5f) << i << "," << j;
            }
    }
}

// Each mesh format's texture coordinates as Mitsuba (0.6 and 3) reads them: a serialized
// mesh's and a PLY's v as stored, an OBJ's flipped unless flip_tex_coords is false, a PLY's
// flipped when it is true. gilab keeps v bottom-up, so Mitsuba's v is 1 - mesh.uv.y.
TEST(Serialized, TexCoordsAreMitsubasInEveryMeshFormat) {
    TestMesh t = strip(0.4f);
    for (Vec2& uv : t.uv)
        uv.y = 0.1f + 0.6f * uv.y; // no v is its own flip
    std::string ply = "ply\nformat ascii 1.0\nelement vertex " + std::to_string(t.p.size()) +
                      "\nproperty float x\nproperty float y\nproperty float z\nproperty float "
                      "u\nproperty float v\nelement face " +
                      std::to_string(t.tris.size()) +
                      "\nproperty list uchar int vertex_indices\nend_header\n";
    for (size_t i = 0; i < t.p.size(); ++i)
        ply += std::to_string(t.p[i].x) + " " + std::to_string(t.p[i].y) + " " +
               std::to_string(t.p[i].z) + " " + std::to_string(t.uv[i].x) + " " +
               std::to_string(t.uv[i].y) + "\n";
    for (const glm::uvec3& f : t.tris)
        ply += "3 " + std::to_string(f.x) + " " + std::to_string(f.y) + " " + std::to_string(f.z) +
               "\n";
    std::string files[] = {write_temp("uv.serialized", serialized_file({t}, 4, false)),
                           write_temp("uv.ply", ply), write_temp("uv.obj", obj_text(t))};
    auto mitsuba_v = [&](const std::string& type, const std::string& file,
                         const std::string& extra) {
        Scene s =
            load_str(scene3("<shape type=\"" + type + "\"><string name=\"filename\" value=\"" +
                            file + "\"/>" + extra + "</shape>"));
        std::vector<float> v;
        for (const glm::uvec3& f : s.shapes[0].mesh.tris)
            for (int k = 0; k < 3; ++k)
                v.push_back(1.f - s.shapes[0].mesh.uv[f[k]].y);
        return v;
    };
    std::vector<float> stored, flipped;
    for (const glm::uvec3& f : t.tris)
        for (int k = 0; k < 3; ++k) {
            stored.push_back(t.uv[f[k]].y);
            flipped.push_back(1.f - t.uv[f[k]].y);
        }
    auto expect_near = [](const std::vector<float>& a, const std::vector<float>& b,
                          const char* what) {
        ASSERT_EQ(a.size(), b.size()) << what;
        for (size_t i = 0; i < a.size(); ++i)
            EXPECT_NEAR(a[i], b[i], 1e-5f) << what << " corner " << i;
    };
    expect_near(mitsuba_v("serialized", files[0], ""), stored, "serialized");
    expect_near(mitsuba_v("ply", files[1], ""), stored, "ply");
    expect_near(mitsuba_v("ply", files[1], R"(<boolean name="flip_tex_coords" value="true"/>)"),
                flipped, "ply, flip_tex_coords");
    expect_near(mitsuba_v("obj", files[2], ""), flipped, "obj");
    expect_near(mitsuba_v("obj", files[2], R"(<boolean name="flip_tex_coords" value="false"/>)"),
                stored, "obj, no flip_tex_coords");
}
