// Mitsuba's binary grid files (.vol, version 3): the data of gridvolume and sdfgrid.
#pragma once

#include "util/error.hpp"

#include <glm/vec3.hpp>

#include <string>
#include <vector>

namespace gilab {

struct VolumeFile {
    glm::ivec3 res{0};
    int channels = 0;
    glm::vec3 bounds_lo{0.f}, bounds_hi{0.f}; // as the file states them
    std::vector<float> values;                // ((z * ny + y) * nx + x) * channels + c
};

// Errors are SceneErrors at `loc` (the element naming the file) that name the file and say
// what is wrong with it: magic, version, encoding, sizes, truncation, non-finite values.
VolumeFile load_volume(const std::string& path, const SourceLoc& loc);

} // namespace gilab
