#include "sweep.hpp"

#include "util/error.hpp"

#include <cmath>
#include <sstream>

namespace gilab {

namespace {

std::vector<std::string> split(const std::string& s, char sep) {
    std::vector<std::string> out;
    std::string item;
    std::istringstream in(s);
    while (std::getline(in, item, sep))
        out.push_back(item);
    if (!s.empty() && s.back() == sep) out.emplace_back();
    return out;
}

} // namespace

std::vector<SweepConfig> expand_sweep(const std::string& spec) {
    auto bad = [&](const std::string& why) {
        return Error("integrator sweep '" + spec + "': " + why +
                     " (expected TYPE[:name=v1,v2,...,name2=w1,...])");
    };
    size_t colon = spec.find(':');
    std::string type = spec.substr(0, colon);
    if (type.empty()) throw bad("no integrator type");
    std::vector<std::pair<std::string, std::vector<std::string>>> axes;
    if (colon != std::string::npos) {
        for (const std::string& tok : split(spec.substr(colon + 1), ',')) {
            if (tok.empty()) throw bad("an empty value");
            size_t eq = tok.find('=');
            if (eq == std::string::npos) {
                if (axes.empty()) throw bad("'" + tok + "' has no name=");
                axes.back().second.push_back(tok);
            } else {
                std::string name = tok.substr(0, eq), value = tok.substr(eq + 1);
                if (name.empty() || value.empty()) throw bad("'" + tok + "' needs name=value");
                for (const auto& a : axes)
                    if (a.first == name) throw bad("'" + name + "' is given twice");
                axes.push_back({name, {value}});
            }
        }
        if (axes.empty()) throw bad("nothing after ':'");
    }
    std::vector<SweepConfig> out;
    std::vector<size_t> index(axes.size(), 0);
    while (true) {
        SweepConfig c{type, type, type};
        for (size_t a = 0; a < axes.size(); ++a) {
            const std::string& v = axes[a].second[index[a]];
            c.spec += (a == 0 ? ":" : ",") + axes[a].first + "=" + v;
            c.label += " " + axes[a].first + "=" + v;
        }
        out.push_back(c);
        // odometer, last axis fastest
        size_t a = axes.size();
        while (a > 0 && ++index[a - 1] == axes[a - 1].second.size())
            index[--a] = 0;
        if (a == 0) break;
    }
    return out;
}

std::vector<double> parse_positive_list(const std::string& list, const std::string& what) {
    std::vector<double> out;
    if (list.empty()) throw Error(what + " is empty");
    for (const std::string& tok : split(list, ',')) {
        size_t used = 0;
        double v = 0;
        try {
            v = std::stod(tok, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used != tok.size() || tok.empty() || !std::isfinite(v) || v <= 0)
            throw Error(what + " '" + list + "': '" + tok + "' is not a positive number");
        out.push_back(v);
    }
    return out;
}

} // namespace gilab
