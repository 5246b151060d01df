// libFuzzer target: the whole scene loader (XML phases, includes, defaults, properties,
// transforms, objects) on arbitrary text. Relative files resolve in scenes/, so inputs can
// reach the bundled mesh.
#include "fuzz_target.hpp"
#include "load/loader.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    gilab::fuzz::quiet();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::string text(reinterpret_cast<const char*>(data), size);
    gilab::fuzz::expect_clean(
        [&] { gilab::load_scene_string(text, GILAB_SOURCE_DIR "/scenes/fuzz-input.xml", {}); });
    return 0;
}
