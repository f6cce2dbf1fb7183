#pragma once
// The runner's command line, apart from the runner so that it can be tested and fuzzed
// without a device or an interpreter (Tests/Fuzz/FuzzMogwaiCommandLine.cpp).
#include "Core/Log.h"
#include <cstdint>
#include <optional>
#include <string>

namespace viscache {

struct MogwaiOptions {
    std::string script;
    std::string scene;
    uint32_t width = 256; // small default: every pixel costs real CPU time on lavapipe
    uint32_t height = 256;
    std::optional<uint64_t> frames;
    int verbosity = static_cast<int>(LogLevel::Warning);
    std::string outputDir;
    bool validation = false;
    bool allowOutsideFiles = false; ///< --allow-outside-files: a scene's files may lie outside its folder
};

/// The --help text.
extern const char* const kMogwaiUsage;

/// A bad command line: the runner prints the message and the usage, and exits with 2.
struct UsageError {
    std::string message;
};

/// Parses argv[1..argc) into `options`; returns false if --help was given. Throws UsageError
/// naming the flag and what it expected.
bool parseMogwaiArguments(int argc, const char* const* argv, MogwaiOptions& options);

/// Throws viscache::Exception unless `path` names a regular file that can be opened for reading.
/// Checked before the device exists so a mistyped path fails in milliseconds, and because the
/// interpreter would run a directory as an empty script.
void checkScriptFile(const std::string& path);

} // namespace viscache
