// A library whose constructor keeps the dynamic loader's lock (dlopen runs constructors under
// it) until the test that opened it says so, as OIIO's constructors keep it while `gilab render`
// loads the image module beside the render. Told by files in GILAB_TEST_LOADER_LOCK_DIR: it
// writes `started`, waits for `release`, and writes `timed_out` if that has not come in 10 s.
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

namespace fs = std::filesystem;

namespace {

__attribute__((constructor)) void keep_the_loader_lock() {
    const char* dir = std::getenv("GILAB_TEST_LOADER_LOCK_DIR");
    if (!dir) return;
    std::ofstream(fs::path(dir) / "started");
    auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (!fs::exists(fs::path(dir) / "release")) {
        if (std::chrono::steady_clock::now() > give_up) {
            std::ofstream(fs::path(dir) / "timed_out");
            return;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
}

} // namespace
