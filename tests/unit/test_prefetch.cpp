// The loader's read-ahead (load/prefetch.hpp): a scene of many files loads exactly as it would
// without it, a file named twice reaches both shapes, and a bad file is reported by the loader,
// at the element that names it, as before.
#include "scene_helpers.hpp"

#include "io/image_io.hpp"
#include "load/mesh_io.hpp"
#include "load/prefetch.hpp"

#include <gtest/gtest.h>

using namespace gilab;
using namespace gilab::test;

namespace {

// A triangle fan of n triangles, shifted by dx: each file different.
std::string fan_obj(int n, float dx) {
    std::string s = "v " + std::to_string(dx) + " 0 0\n";
    for (int i = 0; i <= n; ++i)
        s += "v " + std::to_string(dx + std::cos(i * 0.3f)) + " " +
             std::to_string(std::sin(i * 0.3f)) + " 0\nvt " + std::to_string(i / float(n)) +
             " 0.5\n";
    for (int i = 0; i < n; ++i)
        s += "f 1/1 " + std::to_string(i + 2) + "/" + std::to_string(i + 1) + " " +
             std::to_string(i + 3) + "/" + std::to_string(i + 2) + "\n";
    return s;
}

std::string obj_shape(const std::string& file) {
    return "<shape type=\"obj\"><string name=\"filename\" value=\"" + file + "\"/></shape>\n";
}

bool same_mesh(const Mesh& a, const Mesh& b) {
    return a.p == b.p && a.tris == b.tris && a.uv == b.uv && a.n == b.n;
}

} // namespace

TEST(Prefetch, HandsOutWhatTheReadersWouldReadThemselves) {
    std::vector<std::string> files;
    std::string body;
    for (int i = 0; i < 6; ++i) {
        files.push_back(
            write_temp(test_unique("m" + std::to_string(i) + ".obj"), fan_obj(3 + i, float(i))));
        body += obj_shape(files.back());
    }
    body += obj_shape(files[2]); // named twice
    body += obj_shape(::testing::TempDir() + "/no-such-file.obj");
    XmlScene xml = load_xml_scene_string(scene3(body), virtual_path(), {});
    SourceLoc here{"test", 1, 0};
    FilePrefetch ahead(xml);
    for (int i = 0; i < 6; ++i) {
        std::optional<Mesh> m = ahead.mesh(FilePrefetch::Kind::Obj, files[i], 0, nullptr);
        ASSERT_TRUE(m) << files[i];
        EXPECT_TRUE(same_mesh(*m, load_obj(files[i], here))) << files[i];
    }
    // the second shape that names m2 gets it too; a third request is the caller's to read
    std::optional<Mesh> again = ahead.mesh(FilePrefetch::Kind::Obj, files[2], 0, nullptr);
    ASSERT_TRUE(again);
    EXPECT_TRUE(same_mesh(*again, load_obj(files[2], here)));
    EXPECT_FALSE(ahead.mesh(FilePrefetch::Kind::Obj, files[2], 0, nullptr));
    // a file the scene does not name, or names as another kind, was not read ahead
    EXPECT_FALSE(ahead.mesh(FilePrefetch::Kind::Ply, files[0], 0, nullptr));
    EXPECT_FALSE(ahead.pixels(files[0]));
}

TEST(Prefetch, SceneLoadsAsWithoutIt) {
    // Six meshes (one named twice, under another transform) and two textures.
    std::string png[2];
    for (int i = 0; i < 2; ++i) {
        Image img;
        img.width = 3 + i;
        img.height = 2;
        img.channels = 3;
        img.data.resize(size_t(img.width) * img.height * 3);
        for (size_t k = 0; k < img.data.size(); ++k)
            img.data[k] = float((k * 37 + i * 11) % 256) / 255.f;
        png[i] = ::testing::TempDir() + "/" + test_unique("t" + std::to_string(i) + ".png");
        write_display_referred(png[i], img);
    }
    std::string body, files[6];
    for (int i = 0; i < 6; ++i) {
        files[i] =
            write_temp(test_unique("m" + std::to_string(i) + ".obj"), fan_obj(4 + i, float(i)));
        body += "<shape type=\"obj\"><string name=\"filename\" value=\"" + files[i] +
                "\"/><bsdf type=\"diffuse\"><texture type=\"bitmap\" name=\"reflectance\">"
                "<string name=\"filename\" value=\"" +
                png[i % 2] + "\"/></texture></bsdf></shape>\n";
    }
    body += "<shape type=\"obj\"><string name=\"filename\" value=\"" + files[3] +
            "\"/><transform name=\"to_world\"><translate x=\"0\" y=\"0\" z=\"2\"/></transform>"
            "</shape>\n";
    Scene s = load_str(scene3(body));
    ASSERT_EQ(s.shapes.size(), 7u);
    SourceLoc here{"test", 1, 0};
    for (int i = 0; i < 6; ++i) {
        Mesh m = load_obj(files[i], here);
        EXPECT_EQ(s.shapes[i].mesh.p, m.p) << i;
        EXPECT_EQ(s.shapes[i].mesh.tris, m.tris) << i;
        const Texture* t = s.bsdfs[s.shapes[i].bsdf]->diffuse_reflectance();
        ASSERT_TRUE(t);
        DecodedTexture d = load_texture_image(png[i % 2], {}, here);
        EXPECT_EQ(t->width, d.width);
        EXPECT_EQ(t->pixels, d.pixels) << i;
    }
    Mesh m3 = load_obj(files[3], here);
    ASSERT_EQ(s.shapes[6].mesh.p.size(), m3.p.size());
    for (size_t k = 0; k < m3.p.size(); ++k)
        EXPECT_EQ(s.shapes[6].mesh.p[k], m3.p[k] + Vec3(0.f, 0.f, 2.f));
}

TEST(Prefetch, BadFileIsReportedAtTheShapeThatNamesIt) {
    std::string good = write_temp(test_unique("good.obj"), fan_obj(5, 0.f));
    std::string bad = write_temp(test_unique("bad.obj"), "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 9\n");
    std::string body = obj_shape(good) + obj_shape(good) + obj_shape(bad) + obj_shape(good);
    // the bad shape is on line 4 of the scene (line 1 is <scene>)
    expect_scene_error(scene3(body), "bad.obj", 4);
}
