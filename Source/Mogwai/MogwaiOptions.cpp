#include "Mogwai/MogwaiOptions.h"
#include "Core/Error.h"
#include "Core/LogOutput.h"
#include <filesystem>
#include <fstream>

namespace viscache {

const char* const kMogwaiUsage =
    "usage: mogwai [options]\n"
    "  --headless           accepted for Falcor compatibility (there is never a window)\n"
    "  -s, --script FILE    Python render-graph script, run with `m` (the runner) predefined\n"
    "  -S, --scene FILE     glTF scene loaded before the script runs\n"
    "  --width N            frame width in pixels (default 256)\n"
    "  --height N           frame height in pixels (default 256)\n"
    "  --frames N           total frames to render, counting those the script rendered\n"
    "                       (default: up to the last scheduled capture, at least 1)\n"
    "  --output-dir DIR     capture directory; the marked outputs of the last frame are written there\n"
    "  -v, --verbosity N    Falcor's levels: 0 none, 1 fatal, 2 error, 3 warning (default), 4 info, 5 debug\n"
    "  -l, --logfile FILE   also write every log line to FILE (emptied first)\n"
    "  --validation, --enable-debug-layer\n"
    "                       enable the Vulkan validation layer (also VISCACHE_VALIDATION=1)\n"
    "  --allow-outside-files  let a scene's buffer and image URIs name files outside its folder\n"
    "                       (refused by default: an absolute path or a '..' that leaves it)\n"
    "  -d, --device-type vulkan|d3d12  accepted; every run uses the Vulkan device\n"
    "  --list-gpus          print the device and exit\n"
    "  --gpu 0              accepted; there is one device\n"
    "  --silent, --deferred, --precise, --fullscreen, -c/--use-cache, --rebuild-cache,\n"
    "  --debug-shaders, --enable-raytracing-validation, --shadercache DIR, -a/--attributes FILE\n"
    "                       Falcor's options that change nothing here: accepted with a warning\n"
    "  -h, --help           this text\n";

namespace {

/// Plain decimal digits only: strtoull alone would also take a sign ("+64", "-1" wraps), leading
/// white space and, with base 0, hex or octal.
uint64_t parseNumber(const std::string& flag, const std::string& text, uint64_t min, uint64_t max) {
    size_t used = 0;
    unsigned long long value = 0;
    const bool digitsOnly = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
    try {
        if (digitsOnly) value = std::stoull(text, &used, 10);
    } catch (const std::exception&) {
        used = 0;
    }
    if (!digitsOnly || used != text.size() || value < min || value > max)
        throw UsageError{concat(flag, ": expected an integer in ", min, "..", max,
                                digitsOnly ? "" : " in plain decimal digits (no sign, space or prefix)", ", got '", text, "'")};
    return value;
}

/// Falcor's options that mean nothing for a headless Vulkan renderer, with what a user should
/// know instead. Accepted so Falcor's command lines (its image-test harness passes --precise)
/// run unchanged; each one leaves a warning so nobody believes it did something.
struct IneffectiveFlag {
    const char* shortName; ///< "" when there is none
    const char* longName;
    bool takesValue;
    const char* why;
};
const IneffectiveFlag kIneffectiveFlags[] = {
    {"", "--silent", false, "there is never a window (Falcor's deprecated --headless)"},
    {"", "--deferred", false, "the script always runs once the device exists"},
    {"", "--precise", false, "the GLSL shaders have no relaxed-precision mode to turn off"},
    {"", "--fullscreen", false, "there is never a window"},
    {"-c", "--use-cache", false, "there is no scene cache; every scene is imported from its file"},
    {"", "--rebuild-cache", false, "there is no scene cache"},
    {"", "--debug-shaders", false, "shaders are compiled from the source tree at run time, without debug info"},
    {"", "--enable-raytracing-validation", false, "there is no ray-tracing validation layer on lavapipe"},
    {"", "--shadercache", true, "shaders are compiled at run time; there is no shader cache"},
    {"-a", "--attributes", true, "there are no Falcor settings attributes to filter"},
};

/// The command line as a cursor: the current flag, its "--flag=value" part, and the next word.
class Arguments {
public:
    Arguments(int argc, const char* const* argv) : mArgc(argc), mArgv(argv) {}
    bool next() {
        if (++mIndex >= mArgc) return false;
        mFlag = mArgv[mIndex];
        mHasInline = mFlag.rfind("--", 0) == 0 && mFlag.find('=') != std::string::npos;
        if (mHasInline) {
            mInline = mFlag.substr(mFlag.find('=') + 1);
            mFlag = mFlag.substr(0, mFlag.find('='));
        }
        return true;
    }
    const std::string& flag() const { return mFlag; }
    bool is(const char* shortName, const char* longName) const {
        return mFlag == longName || (shortName[0] != '\0' && mFlag == shortName);
    }
    std::string value() {
        if (mHasInline) return mInline;
        if (mIndex + 1 >= mArgc) throw UsageError{concat(mFlag, ": missing value")};
        return mArgv[++mIndex];
    }
    void noValue() const {
        if (mHasInline) throw UsageError{concat(mFlag, ": takes no value")};
    }

private:
    int mArgc;
    const char* const* mArgv;
    int mIndex = 0;
    std::string mFlag;
    std::string mInline;
    bool mHasInline = false;
};

bool parseIneffective(Arguments& args, MogwaiOptions& options) {
    for (const IneffectiveFlag& flag : kIneffectiveFlags) {
        if (!args.is(flag.shortName, flag.longName)) continue;
        if (flag.takesValue) args.value();
        else args.noValue();
        options.notes.push_back(concat(args.flag(), ": accepted without effect: ", flag.why));
        return true;
    }
    return false;
}

/// Falcor's device choices: its image tests name the device type of each run, D3D12 when a
/// test does not say; both run here on the one Vulkan device.
bool parseDeviceChoice(Arguments& args, MogwaiOptions& options) {
    if (args.is("-d", "--device-type")) {
        const std::string type = args.value();
        if (type != "vulkan" && type != "d3d12")
            throw UsageError{concat(args.flag(), ": expected 'vulkan' or 'd3d12' (Falcor's device types), got '", type, "'")};
        if (type == "d3d12")
            options.notes.push_back(concat(args.flag(), " d3d12: there is no D3D12 device here; the run uses Vulkan"));
        return true;
    }
    if (args.is("", "--gpu")) {
        parseNumber(args.flag(), args.value(), 0, 0);
        options.notes.push_back(concat(args.flag(), ": accepted; there is one device, GPU 0"));
        return true;
    }
    if (args.is("", "--list-gpus")) {
        args.noValue();
        options.listGpus = true;
        return true;
    }
    if (args.is("", "--validation") || args.is("", "--enable-debug-layer")) {
        args.noValue();
        options.validation = true;
        return true;
    }
    return false;
}

/// The options that change what the run does.
bool parseEffective(Arguments& args, MogwaiOptions& options) {
    if (args.is("", "--headless")) args.noValue();
    else if (args.is("", "--allow-outside-files")) { args.noValue(); options.allowOutsideFiles = true; }
    else if (args.is("-s", "--script")) options.script = args.value();
    else if (args.is("-S", "--scene")) options.scene = args.value();
    else if (args.is("", "--width")) options.width = uint32_t(parseNumber(args.flag(), args.value(), 1, 16384));
    else if (args.is("", "--height")) options.height = uint32_t(parseNumber(args.flag(), args.value(), 1, 16384));
    else if (args.is("", "--frames")) options.frames = parseNumber(args.flag(), args.value(), 0, 1u << 30);
    else if (args.is("-v", "--verbosity")) options.verbosity = int(parseNumber(args.flag(), args.value(), 0, 5));
    else if (args.is("", "--output-dir")) {
        options.outputDir = args.value();
        if (options.outputDir.empty()) throw UsageError{"--output-dir: empty directory name"};
    } else if (args.is("-l", "--logfile")) {
        options.logFile = args.value();
        if (options.logFile.empty()) throw UsageError{concat(args.flag(), ": empty file name")};
    } else return false;
    return true;
}

} // namespace

LogLevel logLevelOfVerbosity(int verbosity) {
    // Falcor tells fatal errors (1) from errors (2); here every error is fatal to the run.
    switch (verbosity) {
    case 0: return kLogNothing;
    case 1:
    case 2: return LogLevel::Error;
    case 3: return LogLevel::Warning;
    case 4: return LogLevel::Info;
    default: return LogLevel::Debug;
    }
}

bool parseMogwaiArguments(int argc, const char* const* argv, MogwaiOptions& options) {
    Arguments args(argc, argv);
    while (args.next()) {
        if (args.is("-h", "--help")) return false;
        if (!parseEffective(args, options) && !parseDeviceChoice(args, options) && !parseIneffective(args, options))
            throw UsageError{concat("unknown argument '", args.flag(), "'")};
    }
    return true;
}

void checkScriptFile(const std::string& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        throwError("script '", path, "': is a directory; expected a Python file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throwError("script '", path, "': cannot open the file");
    // Python source is text without NUL bytes: python3 3.12 refuses such a file, 3.11 stops
    // reading at the NUL (a syntax error, or silently dropping the rest of the script).
    size_t line = 1, column = 1;
    for (char c; in.get(c);) {
        if (c == '\0')
            throwError("script '", path, "': line ", line, ", column ", column,
                       ": a NUL byte; expected Python source text, which cannot contain NUL bytes");
        if (c == '\n') ++line, column = 1;
        else ++column;
    }
}

} // namespace viscache
