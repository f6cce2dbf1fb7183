#pragma once
#include "Core/Error.h"
#include <string>

namespace viscache {

enum class LogLevel { Error = 0, Warning = 1, Info = 2, Debug = 3 };

/// Messages at or below the verbosity are written to stderr. The verbosity is process-wide
/// (set once by the runner's -v flag); it is the only knob of the logger.
void setLogVerbosity(LogLevel level);
LogLevel getLogVerbosity();
void logMessage(LogLevel level, const std::string& message);

template <typename... Args> void logError(const Args&... args) { logMessage(LogLevel::Error, concat(args...)); }
template <typename... Args> void logWarning(const Args&... args) { logMessage(LogLevel::Warning, concat(args...)); }
template <typename... Args> void logInfo(const Args&... args) { logMessage(LogLevel::Info, concat(args...)); }
template <typename... Args> void logDebug(const Args&... args) { logMessage(LogLevel::Debug, concat(args...)); }

} // namespace viscache
