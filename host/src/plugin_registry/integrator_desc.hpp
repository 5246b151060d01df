// The integrator a scene (or --integrator) asks for: a registered plugin's name and the
// parameters given to it, in the form the registry checks against the plugin's schema. The
// loader fills it; ParamBlock turns it into the C form the plugin reads.
#pragma once

#include "util/error.hpp"

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace gilab {

struct ParamValue {
    // The plugin interface's four types; Other is any other kind a scene can write (rgb, point,
    // transform...), which no schema accepts.
    enum class Kind { Bool, Int, Float, String, Other };
    Kind kind = Kind::Float;
    bool b = false;
    int64_t i = 0;
    double f = 0;
    std::string s;
    std::string
        written_as; // the kind as the scene wrote it ("integer", "rgb/spectrum"), for errors
    SourceLoc loc;
};

struct IntegratorDesc {
    std::string type = "path";
    std::vector<std::pair<std::string, ParamValue>> params;
    SourceLoc loc;
};

} // namespace gilab
