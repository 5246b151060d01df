// libFuzzer target: the .serialized reader (its header, offset table and zlib stream), for the
// first and the second mesh of the file.
#include "fuzz_target.hpp"
#include "load/mesh_io.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    gilab::fuzz::quiet();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::string path = gilab::fuzz::write_input(data, size, ".serialized");
    for (int index : {0, 1})
        gilab::fuzz::expect_clean([&] {
            gilab::load_serialized(path, index, {"fuzz.xml", 1, 1}, nullptr);
        });
    return 0;
}
