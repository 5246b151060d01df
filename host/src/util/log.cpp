#include "log.hpp"

#include <cstdio>
#include <mutex>

namespace gilab {
namespace {
std::mutex g_mutex;
LogLevel g_min = LogLevel::Info;
LogSink g_sink = [](LogLevel level, const std::string& msg) {
    const char* tag = level == LogLevel::Warn    ? "warning: "
                      : level == LogLevel::Error ? "error: "
                                                 : "";
    std::fprintf(stderr, "%s%s\n", tag, msg.c_str());
};
} // namespace

void log_message(LogLevel level, const std::string& msg) {
    std::lock_guard<std::mutex> lock(g_mutex);
    if (level < g_min) return;
    g_sink(level, msg);
}

LogSink set_log_sink(LogSink sink) {
    std::lock_guard<std::mutex> lock(g_mutex);
    LogSink old = std::move(g_sink);
    g_sink = std::move(sink);
    return old;
}

void set_log_verbosity(LogLevel min_level) {
    std::lock_guard<std::mutex> lock(g_mutex);
    g_min = min_level;
}

} // namespace gilab
