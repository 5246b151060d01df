// libFuzzer target: the OBJ reader (tinyobjloader plus gilab's index and value checks).
#include "fuzz_target.hpp"
#include "load/mesh_io.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    gilab::fuzz::quiet();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::string path = gilab::fuzz::write_input(data, size, ".obj");
    gilab::fuzz::expect_clean([&] { gilab::load_obj(path, {"fuzz.xml", 1, 1}); });
    return 0;
}
