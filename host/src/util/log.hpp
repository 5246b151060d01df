// Logging for the host: warnings go to stderr once per distinct message; tests can capture them.
#pragma once

#include <functional>
#include <string>

namespace gilab {

enum class LogLevel { Debug, Info, Warn, Error };

void log_message(LogLevel level, const std::string& msg);
inline void warn(const std::string& msg) { log_message(LogLevel::Warn, msg); }
inline void info(const std::string& msg) { log_message(LogLevel::Info, msg); }

// Replaces the sink (tests capture warnings); returns the previous one.
using LogSink = std::function<void(LogLevel, const std::string&)>;
LogSink set_log_sink(LogSink sink);
void set_log_verbosity(LogLevel min_level);

} // namespace gilab
