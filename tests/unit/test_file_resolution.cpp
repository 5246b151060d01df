// Relative file names are found as Mitsuba finds them: the including file's folder, the main
// scene's, each <path> in order, then the -a folders; a missing file's error names them all.
#include "scene_helpers.hpp"

#include <filesystem>
#include <fstream>

using namespace gilab;
using namespace gilab::test;
namespace fs = std::filesystem;

namespace {

void write(const fs::path& p, const std::string& text) {
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
}

const char* kTriangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

// root/scene/main.xml includes parts/shapes.xml, whose meshes live in four other places.
fs::path make_tree(const std::string& name) {
    fs::path root = fs::path(::testing::TempDir()) / name;
    fs::remove_all(root);
    write(root / "scene" / "in_main_folder.obj", kTriangle);
    write(root / "meshes" / "in_path_folder.obj", kTriangle);
    write(root / "extra" / "in_extra_folder.obj", kTriangle);
    write(root / "scene" / "parts" / "beside_include.obj", kTriangle);
    auto shape = [](const std::string& file) {
        return "<shape type=\"obj\"><string name=\"filename\" value=\"" + file + "\"/></shape>\n";
    };
    write(root / "scene" / "parts" / "shapes.xml",
          scene3(shape("beside_include.obj") + shape("in_main_folder.obj") +
                 shape("in_path_folder.obj") + shape("in_extra_folder.obj")));
    write(root / "scene" / "main.xml",
          scene3("<path value=\"../meshes\"/>\n<include filename=\"parts/shapes.xml\"/>\n"));
    return root;
}

} // namespace

TEST(FileResolution, IncludingFolderMainFolderPathsThenSearchDirs) {
    fs::path root = make_tree("resolution_ok");
    LoadOptions lo;
    lo.search_dirs = {(root / "extra").string()};
    Scene s = load_scene((root / "scene" / "main.xml").string(), lo);
    EXPECT_EQ(s.shapes.size(), 4u);
    // every file the scene read is recorded (the compare cache keys on them)
    for (const char* f : {"beside_include.obj", "in_main_folder.obj", "in_path_folder.obj",
                          "in_extra_folder.obj"}) {
        bool found = false;
        for (const std::string& src : s.source_files)
            found |= fs::path(src).filename() == f && fs::exists(src);
        EXPECT_TRUE(found) << f;
    }
}

TEST(FileResolution, MissingFileNamesEveryFolderSearched) {
    fs::path root = make_tree("resolution_missing");
    try {
        load_scene((root / "scene" / "main.xml").string(), {}); // no -a: the last mesh is missing
        ADD_FAILURE() << "a mesh outside every searched folder was found";
    } catch (const SceneError& e) {
        std::string m = e.what();
        EXPECT_NE(m.find("in_extra_folder.obj"), std::string::npos) << m;
        EXPECT_NE(m.find("shapes.xml:5"), std::string::npos) << m; // where it is named
        for (const fs::path& d : {root / "scene" / "parts", root / "scene", root / "meshes"})
            EXPECT_NE(m.find("'" + d.lexically_normal().string() + "'"), std::string::npos)
                << d << " in " << m;
    }
}

// An include is looked up the same way: here in the main scene's folder, from a nested one.
TEST(FileResolution, IncludesSearchTheMainFolderToo) {
    fs::path root = fs::path(::testing::TempDir()) / "resolution_include";
    fs::remove_all(root);
    write(root / "common.xml", scene3("<default name=\"spp\" value=\"3\"/>"));
    write(root / "nested" / "part.xml", scene3("<include filename=\"common.xml\"/>"));
    write(root / "main.xml",
          scene3("<include filename=\"nested/part.xml\"/>\n"
                 "<sensor type=\"perspective\"><sampler type=\"independent\">"
                 "<integer name=\"sample_count\" value=\"$spp\"/></sampler></sensor>"));
    Scene s = load_scene((root / "main.xml").string(), {});
    EXPECT_EQ(s.sampler.sample_count, 3);
}
