// Shared by the libFuzzer targets: an input either loads or is refused with gilab's own error
// types. Anything else (a crash, a sanitizer report, another exception) is a finding.
#pragma once

#include "util/error.hpp"
#include "util/log.hpp"

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

namespace gilab::fuzz {

template <class F> void expect_clean(F&& load) {
    try {
        load();
    } catch (const SceneError&) {
    } catch (const Error&) {
    }
}

// The mesh readers take a path: the input goes to a file of this process's own.
inline std::string write_input(const uint8_t* data, size_t size, const char* ext) {
    std::string path = "/tmp/gilab-fuzz-" + std::to_string(getpid()) + ext;
    std::ofstream(path, std::ios::binary)
        .write(reinterpret_cast<const char*>(data), std::streamsize(size));
    return path;
}

inline void quiet() { set_log_verbosity(LogLevel::Error); }

} // namespace gilab::fuzz
