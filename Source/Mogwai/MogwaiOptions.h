#pragma once
// The runner's command line, apart from the runner so that it can be tested and fuzzed
// without a device or an interpreter (Tests/Fuzz/FuzzMogwaiCommandLine.cpp).
#include "Core/Log.h"
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace viscache {

struct MogwaiOptions {
    std::string script;
    std::string scene;
    uint32_t width = 256; // small default: every pixel costs real CPU time on lavapipe
    uint32_t height = 256;
    std::optional<uint64_t> frames;
    /// Falcor's scale: 0 nothing, 1 fatal errors, 2 errors, 3 warnings, 4 info, 5 debug. The
    /// default stays at warnings (Falcor's is 4): a headless run is quiet unless asked.
    int verbosity = 3;
    std::string outputDir;
    std::string logFile;        ///< -l, --logfile: every log line is also written there
    bool validation = false;
    bool allowOutsideFiles = false; ///< --allow-outside-files: a scene's files may lie outside its folder
    bool listGpus = false;      ///< --list-gpus: print the devices and exit, as Falcor does
    /// One line per Falcor option that was accepted but changes nothing here, saying why; the
    /// runner logs them as warnings once the log file is open.
    std::vector<std::string> notes;
};

/// The --help text.
extern const char* const kMogwaiUsage;

/// The log level a Falcor verbosity (0..5) stands for.
LogLevel logLevelOfVerbosity(int verbosity);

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
