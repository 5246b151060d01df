// Named IORs of dielectrics and complex IORs of conductors, as Mitsuba scenes name them.
#pragma once

#include <gilab/math.hpp>

#include <optional>
#include <string>

namespace gilab {

std::optional<float> named_ior(const std::string& name); // case-insensitive, e.g. "bk7"
std::string ior_names();                                 // for error messages

struct ConductorIor {
    Color eta, k;
};
std::optional<ConductorIor> conductor_preset(const std::string& name); // "Au", "a-C", "none"
std::string conductor_names();

} // namespace gilab
