// Errors carry where they come from: file, line and column of the scene element at fault.
#pragma once

#include <stdexcept>
#include <string>

namespace gilab {

struct SourceLoc {
    std::string file;
    int line = 0, col = 0;
    std::string str() const {
        if (file.empty()) return "<command line>";
        std::string s = file;
        if (line > 0) s += ":" + std::to_string(line);
        if (line > 0 && col > 0) s += ":" + std::to_string(col);
        return s;
    }
};

// An error in the user's input, reported as "file:line:col: error: message".
class SceneError : public std::runtime_error {
  public:
    SceneError(const SourceLoc& loc, const std::string& msg)
        : std::runtime_error(loc.str() + ": error: " + msg), loc_(loc), msg_(msg) {}
    const SourceLoc& loc() const { return loc_; }
    const std::string& message() const { return msg_; }

  private:
    SourceLoc loc_;
    std::string msg_;
};

// Any other failure of the host (I/O, plugin, resources): plain message.
class Error : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

} // namespace gilab
