// Sweeps of integrator parameters: "ir:vpl_count=64,256,clamping=0.1,0.2" is four
// configurations (the Cartesian product; a token without '=' is one more value of the key
// before it). Each configuration is an ordinary --integrator spec.
#pragma once

#include <string>
#include <vector>

namespace gilab {

struct SweepConfig {
    std::string family; // the integrator type: one curve per family in the trade plot
    std::string spec;   // TYPE[:k=v,...] as `gilab render --integrator` takes it
    std::string label;  // "ir vpl_count=64 clamping=0.1"
};

// Throws Error naming the spec when it is malformed.
std::vector<SweepConfig> expand_sweep(const std::string& spec);

// "1,2,4" -> {1, 2, 4}; every value finite and > 0.
std::vector<double> parse_positive_list(const std::string& list, const std::string& what);

} // namespace gilab
