#pragma once
// Where log lines go besides stderr, and the verbosity that writes none: what the runner's
// --logfile and Falcor's verbosity 0 need, kept apart from Log.h, which every file includes.
#include "Core/Log.h"
#include <string>

namespace viscache {

/// The verbosity below every level: nothing is logged (Falcor's verbosity 0). The runner's
/// final error line is printed apart from the log, with logAlways().
constexpr LogLevel kLogNothing = static_cast<LogLevel>(-1);

/// Writes every later message (at or below the verbosity) to `path` as well, emptied first as
/// Falcor does (the runner's --logfile); throws naming the path if it cannot be opened. An
/// empty path closes the file.
void setLogFile(const std::string& path);
/// Writes `line` to stderr and to the log file whatever the verbosity: the runner's final error
/// line, which a log file read after a failed run must show.
void logAlways(const std::string& line);

} // namespace viscache
