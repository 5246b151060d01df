// libFuzzer target: the PLY reader (ASCII and both binary byte orders).
#include "fuzz_target.hpp"
#include "load/mesh_io.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    gilab::fuzz::quiet();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::string path = gilab::fuzz::write_input(data, size, ".ply");
    gilab::fuzz::expect_clean([&] { gilab::load_ply(path, {"fuzz.xml", 1, 1}); });
    return 0;
}
