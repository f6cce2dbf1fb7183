#include "Mogwai/MogwaiOptions.h"
#include "Core/Error.h"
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
    "  -v, --verbosity N    0 error, 1 warning (default), 2 info, 3 debug\n"
    "  --validation         enable the Vulkan validation layer (also VISCACHE_VALIDATION=1)\n"
    "  --allow-outside-files  let a scene's buffer and image URIs name files outside its folder\n"
    "                       (refused by default: an absolute path or a '..' that leaves it)\n"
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

} // namespace

bool parseMogwaiArguments(int argc, const char* const* argv, MogwaiOptions& options) {
    for (int i = 1; i < argc; ++i) {
        std::string arg = argv[i];
        // Accept both "--flag value" and "--flag=value".
        std::string inlineValue;
        bool hasInline = false;
        if (arg.rfind("--", 0) == 0 && arg.find('=') != std::string::npos) {
            inlineValue = arg.substr(arg.find('=') + 1);
            arg = arg.substr(0, arg.find('='));
            hasInline = true;
        }
        auto value = [&]() -> std::string {
            if (hasInline) return inlineValue;
            if (i + 1 >= argc) throw UsageError{concat(arg, ": missing value")};
            return argv[++i];
        };
        auto noValue = [&]() {
            if (hasInline) throw UsageError{concat(arg, ": takes no value")};
        };
        if (arg == "-h" || arg == "--help") return false;
        else if (arg == "--headless") noValue();
        else if (arg == "--validation") { noValue(); options.validation = true; }
        else if (arg == "--allow-outside-files") { noValue(); options.allowOutsideFiles = true; }
        else if (arg == "-s" || arg == "--script") options.script = value();
        else if (arg == "-S" || arg == "--scene") options.scene = value();
        else if (arg == "--width") options.width = uint32_t(parseNumber(arg, value(), 1, 16384));
        else if (arg == "--height") options.height = uint32_t(parseNumber(arg, value(), 1, 16384));
        else if (arg == "--frames") options.frames = parseNumber(arg, value(), 0, 1u << 30);
        else if (arg == "-v" || arg == "--verbosity") options.verbosity = int(parseNumber(arg, value(), 0, 3));
        else if (arg == "--output-dir") {
            options.outputDir = value();
            if (options.outputDir.empty()) throw UsageError{"--output-dir: empty directory name"};
        } else throw UsageError{concat("unknown argument '", arg, "'")};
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
