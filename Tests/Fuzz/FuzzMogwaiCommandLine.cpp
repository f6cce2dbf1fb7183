// libFuzzer target for the runner's command line and its script-file check: the input is the
// argument list, NUL-separated (the one byte an argument cannot contain), after "mogwai". It
// must either parse or be refused with a UsageError that names the argument; a parse must give
// options inside the documented ranges that survive a round trip through their canonical
// spelling; and a script path must be accepted only if it is a readable regular file, else be
// refused with a viscache::Exception naming it. Script paths resolve inside a fixture directory
// holding one of each kind of path (file, directory, dangling link, link to a directory), so the
// fuzzer never opens files elsewhere (a FIFO would block the open). The check runs with the
// fixture as the working directory and names its files by relative paths: no byte the code
// under test compares depends on the fixture's (unique, so varying) location, and a seeded run
// is reproducible.
#include "Core/Error.h"
#include "Mogwai/MogwaiOptions.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <fcntl.h>
#include <unistd.h>
#include <vector>

using namespace viscache;
namespace fs = std::filesystem;

namespace {

constexpr size_t kMaxArguments = 64;
fs::path gFixture; ///< absolute, for removal at exit; the checks use paths relative to it (the cwd)

[[noreturn]] void finding(const std::string& what) {
    std::fprintf(stderr, "FuzzMogwaiCommandLine: %s\n", what.c_str());
    std::abort();
}

bool operator==(const MogwaiOptions& a, const MogwaiOptions& b) {
    return a.script == b.script && a.scene == b.scene && a.width == b.width && a.height == b.height &&
           a.frames == b.frames && a.verbosity == b.verbosity && a.outputDir == b.outputDir &&
           a.validation == b.validation && a.logFile == b.logFile && a.listGpus == b.listGpus;
}

/// The options as one canonical command line ("--flag=value" for every value).
std::vector<std::string> canonicalArguments(const MogwaiOptions& o) {
    std::vector<std::string> args{"mogwai", "--width=" + std::to_string(o.width), "--height=" + std::to_string(o.height),
                                  "--verbosity=" + std::to_string(o.verbosity)};
    if (!o.script.empty()) args.push_back("--script=" + o.script);
    if (!o.scene.empty()) args.push_back("--scene=" + o.scene);
    if (o.frames) args.push_back("--frames=" + std::to_string(*o.frames));
    if (!o.outputDir.empty()) args.push_back("--output-dir=" + o.outputDir);
    if (o.validation) args.push_back("--validation");
    if (!o.logFile.empty()) args.push_back("--logfile=" + o.logFile);
    if (o.listGpus) args.push_back("--list-gpus");
    return args;
}

/// Returns false for --help; throws UsageError like the runner's parser.
bool parse(const std::vector<std::string>& args, MogwaiOptions& options) {
    std::vector<const char*> argv;
    for (const std::string& arg : args) argv.push_back(arg.c_str());
    argv.push_back(nullptr); // as in main(): argv[argc] is null
    return parseMogwaiArguments(int(args.size()), argv.data(), options);
}

void checkOptions(const MogwaiOptions& options) {
    if (options.width < 1 || options.width > 16384 || options.height < 1 || options.height > 16384)
        finding("frame size outside 1..16384 accepted");
    if (options.frames && *options.frames > (1u << 30)) finding("--frames above 2^30 accepted");
    if (options.verbosity < 0 || options.verbosity > 5) finding("verbosity outside Falcor's 0..5 accepted");
    MogwaiOptions again;
    try {
        if (!parse(canonicalArguments(options), again)) finding("the canonical spelling parsed as --help");
    } catch (const UsageError& e) {
        finding("the canonical spelling of accepted options was refused: " + e.message);
    }
    if (!(again == options)) finding("the options changed in a round trip through their canonical spelling");
}

/// The working directory is the fixture while it lives; libFuzzer's own relative paths (corpus
/// and artifact files) stay valid outside it.
class InFixture {
public:
    InFixture() : mPrevious(::open(".", O_RDONLY | O_DIRECTORY | O_CLOEXEC)) {
        if (mPrevious < 0 || ::chdir(gFixture.c_str()) != 0) finding("cannot enter the fixture " + gFixture.string());
    }
    ~InFixture() {
        if (::fchdir(mPrevious) != 0) std::abort();
        ::close(mPrevious);
    }
    InFixture(const InFixture&) = delete;
    InFixture& operator=(const InFixture&) = delete;

private:
    int mPrevious;
};

/// The script check against the fixture: the verdict must match what the path is.
void checkScript(const std::string& script) {
    const InFixture inFixture;
    // Only relative paths without "..": everything the check opens lies in the fixture.
    const fs::path relative(script);
    if (relative.is_absolute() || script.find("..") != std::string::npos) return;
    const fs::path path = relative;
    std::error_code ec;
    const bool readableFile = fs::is_regular_file(path, ec) && std::ifstream(path).good();
    try {
        checkScriptFile(path.string());
        if (!readableFile) finding("checkScriptFile accepted '" + path.string() + "', which is not a readable file");
    } catch (const Exception& e) {
        if (readableFile) finding("checkScriptFile refused the readable file '" + path.string() + "': " + e.what());
        if (std::string(e.what()).find(path.string()) == std::string::npos)
            finding(std::string("the script error does not name the path: ") + e.what());
    }
}

} // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    std::string pattern = (fs::temp_directory_path() / "viscache-fuzz-cli-XXXXXX").string();
    if (!::mkdtemp(pattern.data())) {
        std::perror("FuzzMogwaiCommandLine: mkdtemp");
        std::exit(1);
    }
    gFixture = pattern;
    fs::create_directories(gFixture / "graphs");
    std::ofstream(gFixture / "script.py") << "print('a render-graph script')\n";
    std::ofstream(gFixture / "graphs" / "Graph.py") << "\n";
    std::error_code ec;
    fs::create_symlink("missing.py", gFixture / "dangling.py", ec);      // relative targets: the links
    fs::create_directory_symlink("graphs", gFixture / "graphs_link", ec); // resolve inside the fixture
    // Removed at exit, however libFuzzer ends (it calls exit() after a run and on a finding).
    std::atexit([] {
        std::error_code ignored;
        fs::remove_all(gFixture, ignored);
    });
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::vector<std::string> args{"mogwai"};
    std::string current;
    for (size_t i = 0; i < size && args.size() <= kMaxArguments; ++i) {
        if (data[i] == 0) {
            args.push_back(current);
            current.clear();
        } else {
            current.push_back(char(data[i]));
        }
    }
    if (!current.empty() && args.size() <= kMaxArguments) args.push_back(current);

    MogwaiOptions options;
    try {
        if (!parse(args, options)) return 0; // --help
    } catch (const UsageError& e) {
        if (e.message.empty()) finding("a UsageError without a message");
        return 0;
    } catch (const std::exception& e) {
        finding(std::string("an exception other than UsageError escaped the parser: ") + e.what());
    }
    checkOptions(options);
    if (!options.script.empty()) checkScript(options.script);
    return 0;
}
