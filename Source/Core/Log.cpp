#include "Core/Log.h"
#include <atomic>
#include <cstdio>
#include <mutex>

namespace viscache {
namespace {
std::atomic<int> gVerbosity{static_cast<int>(LogLevel::Warning)};
std::mutex gWriteMutex;
const char* prefix(LogLevel level) {
    switch (level) {
    case LogLevel::Error: return "error: ";
    case LogLevel::Warning: return "warning: ";
    case LogLevel::Info: return "";
    case LogLevel::Debug: return "debug: ";
    }
    return "";
}
} // namespace

void setLogVerbosity(LogLevel level) { gVerbosity = static_cast<int>(level); }
LogLevel getLogVerbosity() { return static_cast<LogLevel>(gVerbosity.load()); }

void logMessage(LogLevel level, const std::string& message) {
    if (static_cast<int>(level) > gVerbosity.load()) return;
    std::lock_guard<std::mutex> lock(gWriteMutex);
    std::fprintf(stderr, "%s%s\n", prefix(level), message.c_str());
    std::fflush(stderr);
}

} // namespace viscache
