#include "Core/Log.h"
#include "Core/LogOutput.h"
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <mutex>

namespace viscache {
namespace {
std::atomic<int> gVerbosity{static_cast<int>(LogLevel::Warning)};
std::mutex gWriteMutex;
std::FILE* gLogFile = nullptr; ///< guarded by gWriteMutex
const char* prefix(LogLevel level) {
    switch (level) {
    case LogLevel::Error: return "error: ";
    case LogLevel::Warning: return "warning: ";
    case LogLevel::Info: return "";
    case LogLevel::Debug: return "debug: ";
    }
    return "";
}

void writeLine(const char* prefixText, const std::string& message) {
    std::lock_guard<std::mutex> lock(gWriteMutex);
    std::fprintf(stderr, "%s%s\n", prefixText, message.c_str());
    std::fflush(stderr);
    if (gLogFile) {
        std::fprintf(gLogFile, "%s%s\n", prefixText, message.c_str());
        std::fflush(gLogFile); // a run that crashes later still leaves every line written so far
    }
}
} // namespace

void setLogVerbosity(LogLevel level) { gVerbosity = static_cast<int>(level); }
LogLevel getLogVerbosity() { return static_cast<LogLevel>(gVerbosity.load()); }

void logMessage(LogLevel level, const std::string& message) {
    if (static_cast<int>(level) > gVerbosity.load()) return;
    writeLine(prefix(level), message);
}

void logAlways(const std::string& line) { writeLine("", line); }

void setLogFile(const std::string& path) {
    std::FILE* file = path.empty() ? nullptr : std::fopen(path.c_str(), "w");
    if (!path.empty() && !file) throwError("log file '", path, "': cannot open it for writing: ", std::strerror(errno));
    std::lock_guard<std::mutex> lock(gWriteMutex);
    if (gLogFile) std::fclose(gLogFile);
    gLogFile = file;
}

} // namespace viscache
