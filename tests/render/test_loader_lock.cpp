// `gilab render` loads its image module on a helper thread beside the render, and dlopen keeps
// the dynamic loader's lock while it relocates and initializes each of the module's 260
// libraries. A render thread that needs that lock (a plugin's first touch of a thread_local with
// a destructor registers it under the lock; dlsym and dlopen take it) waits: path lost up to the
// whole 0.25 s load in one render of three. Here another thread holds the lock, in a library's
// constructor, while every integrator renders.
#include "box_testing.hpp"
#include "render_util.hpp"
#include "util/parallel.hpp"

#include <gtest/gtest.h>

#include <dlfcn.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

using namespace gilab;
using namespace gilab::test;
namespace fs = std::filesystem;

TEST(LoaderLock, NoIntegratorWaitsForALibraryLoadingBesideIt) {
    const char* specs[] = {"path",
                           "path:lanes=false",
                           "bdpt",
                           "ptracer",
                           "ir:vpl_count=32",
                           "ir:vpl_count=32,visibility=ism",
                           "clamped_ir:vpl_count=32,gather=lightcuts",
                           "vpl:vpl_count=32",
                           "rsm",
                           "iir:vpl_count=32"};
    std::vector<Scene> scenes; // loaded first: the test is of the render
    for (const char* spec : specs) {
        LoadOptions lo;
        lo.defines = {{"res", "16"}, {"spp", "4"}};
        lo.integrator = spec;
        scenes.push_back(load_scene(scene_file("cornell-box.xml"), lo));
    }
    // What `gilab render` opens before it starts the image module's load.
    plugins();
    open_parallel_runtime();

    fs::path dir = fs::temp_directory_path() / ("gilab-loader-lock-" + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    setenv("GILAB_TEST_LOADER_LOCK_DIR", dir.c_str(), 1);
    std::thread loader([] { dlopen(GILAB_SLOW_CONSTRUCTOR, RTLD_NOW | RTLD_LOCAL); });
    // However the test ends: the constructor released, the loader joined, the folder removed.
    struct Release {
        fs::path dir;
        std::thread& loader;
        ~Release() {
            std::ofstream(dir / "release");
            loader.join();
            fs::remove_all(dir);
        }
    } release{dir, loader};
    for (int ms = 0; ms < 10000 && !fs::exists(dir / "started"); ++ms)
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    ASSERT_TRUE(fs::exists(dir / "started")) << "the library's constructor did not run";

    for (size_t i = 0; i < scenes.size(); ++i) {
        RenderResult r = render(scenes[i], plugins(), RenderOptions{});
        EXPECT_GT(mean(r.image), 0.0) << specs[i];
        // The constructor gives up after 10 s: an integrator that waited for the lock finished
        // only then.
        ASSERT_FALSE(fs::exists(dir / "timed_out")) << specs[i] << " waited for the loader's lock";
    }
}
