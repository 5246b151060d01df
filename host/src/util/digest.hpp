// FNV-1a over byte strings and files' contents, written as 16 hex digits: the key of a cached
// reference (compare) and what MPI ranks compare to agree on their inputs (dist). It tells
// inputs apart; it is no defence against anyone crafting a collision.
#pragma once

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

namespace gilab {

class Digest {
  public:
    Digest& add(const std::string& bytes) {
        for (unsigned char c : bytes) {
            h_ ^= c;
            h_ *= 1099511628211ull;
        }
        return *this;
    }
    // The file's bytes (none when it cannot be read).
    Digest& add_file(const std::string& path) {
        std::ifstream in(path, std::ios::binary);
        std::ostringstream ss;
        ss << in.rdbuf();
        return add(ss.str());
    }
    std::string hex() const {
        char buf[17];
        std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h_));
        return buf;
    }

  private:
    uint64_t h_ = 14695981039346656037ull;
};

} // namespace gilab
