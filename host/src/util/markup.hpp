// Text for XML and HTML: the four characters that markup would read otherwise, escaped.
#pragma once

#include <string>

namespace gilab {

inline std::string markup_escaped(const std::string& s) {
    std::string out;
    for (char c : s) {
        switch (c) {
        case '&':
            out += "&amp;";
            break;
        case '<':
            out += "&lt;";
            break;
        case '>':
            out += "&gt;";
            break;
        case '"':
            out += "&quot;";
            break;
        default:
            out += c;
        }
    }
    return out;
}

} // namespace gilab
