// The headless runner: `mogwai [--headless] [-S scene] [-s script] [--frames N] [--output-dir DIR]`.
// It creates the device, loads the scene, runs the script with `m` predefined, renders the
// remaining frames, captures, and prints one stats line. Every failure ends in one message on
// stderr (a full traceback for Python errors) and exit code 1; bad flags exit with 2.
#include "Core/Device.h"
#include "Core/Log.h"
#include "Core/LogOutput.h"
#include "Mogwai/FalcorBindings.h"
#include "Mogwai/Interrupt.h"
#include "Mogwai/Mogwai.h"
#include "Mogwai/MogwaiOptions.h"
#include <pybind11/embed.h>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>

namespace py = pybind11;

PYBIND11_EMBEDDED_MODULE(falcor, module) { viscache::bindFalcor(module); }

namespace viscache {
namespace {

/// Outcome of running the script: go on, stop rendering (the script called exit()), or fail.
struct ScriptResult {
    bool exitRequested = false;
    int exitCode = 0;
};

/// Python buffers sys.stdout apart from C's stdout: flushed here, a script's prints come before
/// the runner's own lines instead of at interpreter shutdown.
void flushPythonStreams() {
    try {
        py::module_ sys = py::module_::import("sys");
        for (const char* stream : {"stdout", "stderr"}) {
            py::object file = sys.attr(stream);
            if (!file.is_none()) file.attr("flush")();
        }
    } catch (py::error_already_set&) {
        // A script that replaced or closed sys.stdout leaves nothing to flush.
    }
}

/// The exit status python3 gives for SystemExit(code) with an int code: the code as a C long
/// (-1 where it does not fit), truncated to an int and by the OS to its low 8 bits. A code the
/// status does not show as it is gets a line on stderr saying what became of it.
int exitStatusOfCode(py::handle code, const std::string& path) {
    int overflow = 0;
    const long long value = PyLong_AsLongLongAndOverflow(code.ptr(), &overflow);
    const int status = overflow ? 255 : static_cast<int>(static_cast<unsigned>(static_cast<int>(value)) & 0xffu);
    if (overflow || value != status) {
        std::string text = py::str(code).cast<std::string>();
        if (text.size() > 40) text = concat(text.substr(0, 20), "...(", text.size(), " digits)");
        std::cerr << "mogwai: script '" << path << "' exited with code " << text << ", outside the exit statuses 0..255"
                  << (overflow ? " and beyond a 64-bit integer" : "") << "; the exit status is " << status
                  << ", as python3 gives for the same script" << std::endl;
    }
    return status;
}

/// Falcor runs scripts with the working directory on the import path, so that a test run in
/// its own folder imports its neighbours (`from graphs.X import ...`); the embedded interpreter
/// does not put it there by itself.
void putWorkingDirectoryOnImportPath() {
    py::list path = py::module_::import("sys").attr("path");
    py::object cwd = py::module_::import("os").attr("getcwd")();
    if (!path.contains(cwd)) path.insert(0, cwd);
}

/// Runs the script in __main__ with `m` defined. Python errors print their traceback and
/// become exit code 1; SystemExit ends the run with the status python3 would give (Falcor
/// scripts end with exit()).
ScriptResult runScript(const std::string& path, const std::shared_ptr<Mogwai>& mogwai) {
    ScriptResult result;
    try {
        py::module_ falcor = py::module_::import("falcor");
        setCurrentDevice(mogwai->device());
        py::dict globals = py::module_::import("__main__").attr("__dict__");
        globals["m"] = py::cast(mogwai);
        putWorkingDirectoryOnImportPath();
        runScriptFile(path);
        flushPythonStreams();
    } catch (py::error_already_set& e) {
        result.exitRequested = true;
        flushPythonStreams();
        if (e.matches(PyExc_KeyboardInterrupt)) {
            InterruptHandler::noteKeyboardInterrupt(); // run() reports it like any stop signal
        } else if (e.matches(PyExc_SystemExit)) {
            py::object code = e.value().attr("code");
            if (code.is_none()) result.exitCode = 0;
            else if (py::isinstance<py::int_>(code)) result.exitCode = exitStatusOfCode(code, path);
            else {
                std::cerr << py::str(code).cast<std::string>() << std::endl;
                result.exitCode = 1;
            }
        } else {
            logAlways(concat("error: script '", path, "' failed:"));
            e.restore();  // hands the exception back to Python so PyErr_Print shows the full traceback
            PyErr_Print();
            flushPythonStreams();
            result.exitCode = 1;
        }
    }
    return result;
}

/// Frames still to render after the script: --frames counts the script's frames too; without
/// it, render up to the last scheduled capture of the active graph, and at least one frame.
uint64_t framesToRender(const MogwaiOptions& options, Mogwai& mogwai) {
    uint64_t done = mogwai.framesRendered();
    if (options.frames) return *options.frames > done ? *options.frames - done : 0;
    uint64_t remaining = done == 0 ? 1 : 0;
    if (auto graph = mogwai.activeGraph()) {
        std::vector<uint64_t> pending = mogwai.frameCapture().pendingFrames(graph->getName());
        uint64_t now = mogwai.clock().frame();
        if (!pending.empty() && !mogwai.clock().isPaused() && pending.back() >= now)
            remaining = std::max(remaining, pending.back() + 1 - now);
    }
    return remaining;
}

void printStats(const MogwaiOptions& options, Mogwai& mogwai) {
    auto graph = mogwai.activeGraph();
    uvec2 dims = mogwai.frameDims();
    double raysPerPixel = mogwai.framesRendered() ? mogwai.lastFrame().shadowRays / (double(dims.x) * dims.y) : 0.0;
    std::printf("stats: graph=%s scene=%s resolution=%ux%u frames=%llu ms/frame=%.3f shadow rays/pixel=%.4f\n",
                graph ? graph->getName().c_str() : "none",
                mogwai.scenePath().empty() ? "none" : mogwai.scenePath().c_str(), dims.x, dims.y,
                (unsigned long long)mogwai.framesRendered(), mogwai.meanFrameMs(), raysPerPixel);
    std::fflush(stdout);
}

/// With validation on, reports what the layer said; a clean run says nothing.
void reportValidation(const Device& device) {
    if (!device.validationEnabled() || device.validationMessageCount() == 0) return;
    std::vector<std::string> messages = device.validationMessages();
    logWarning("the Vulkan validation layer reported ", device.validationMessageCount(), " message(s)");
    for (size_t i = 0; i < messages.size() && i < 5; ++i) logWarning("  ", messages[i]);
}

/// After SIGINT/SIGTERM (Mogwai/Interrupt.h): one line on what the stopped run left behind.
int reportInterrupted(const Mogwai& mogwai) {
    const int signal = InterruptHandler::received();
    std::fprintf(stderr,
                 "mogwai: interrupted by %s after %llu frame(s); every capture written so far is complete, "
                 "the end-of-run capture was skipped\n",
                 InterruptHandler::signalName(signal), (unsigned long long)mogwai.framesRendered());
    return 128 + signal;
}

int run(const MogwaiOptions& options) {
    InterruptHandler interrupt;
    // Checked before the device exists so a mistyped path fails in milliseconds.
    if (!options.script.empty()) checkScriptFile(options.script);
    if (!options.outputDir.empty()) FrameCapture::prepareOutputDirectory(options.outputDir);
    DeviceDesc desc;
    desc.enableValidation = options.validation;
    std::shared_ptr<Device> device = Device::create(desc);
    std::shared_ptr<Mogwai> mogwai = Mogwai::create(device, uvec2(options.width, options.height));
    if (!options.outputDir.empty()) mogwai->frameCapture().setOutputDir(options.outputDir);
    ImportOptions importOptions;
    importOptions.allowFilesOutsideSceneFolder = options.allowOutsideFiles;
    mogwai->setImportOptions(importOptions);
    if (!options.scene.empty()) mogwai->loadScene(options.scene);

    // The interpreter lives until the end of the run: the script's objects (and `m`) must stay
    // valid while the remaining frames render and are only released before the device is.
    std::optional<py::scoped_interpreter> interpreter;
    ScriptResult script;
    if (!options.script.empty()) {
        const char* scriptArgv[] = {options.script.c_str()};
        interrupt.letPythonHandleSigint(true);
        interpreter.emplace(true, 1, scriptArgv);
        if (!InterruptHandler::received()) script = runScript(options.script, mogwai);
        interrupt.letPythonHandleSigint(false);
        interrupt.adoptPendingPythonInterrupt();
        if (InterruptHandler::received()) return reportInterrupted(*mogwai);
        if (script.exitRequested && script.exitCode != 0) return script.exitCode;
    }

    try {
        if (!script.exitRequested) {
            uint64_t frames = framesToRender(options, *mogwai);
            if (frames > 0 && !mogwai->activeGraph())
                throwError(options.script.empty() ? "no render graph: give a script (-s) that calls m.addGraph(g)"
                                                  : concat("no render graph: script '", options.script,
                                                           "' did not call m.addGraph(g)"));
            for (uint64_t i = 0; i < frames && !InterruptHandler::received(); ++i) mogwai->renderFrame();
        }
        if (InterruptHandler::received()) return reportInterrupted(*mogwai);
        if (!options.outputDir.empty() && mogwai->framesRendered() > 0) {
            mogwai->frameCapture().setOutputDir(options.outputDir);
            mogwai->capture();
        }
        printStats(options, *mogwai);
    } catch (py::error_already_set& e) {
        // Python code reached from C++ (there is none in the frame loop today) still reports fully.
        e.restore();
        PyErr_Print();
        return 1;
    }
    reportValidation(*device);
    return script.exitCode;
}

/// Opens the log file, then says which of Falcor's options were accepted without effect.
void startLog(const MogwaiOptions& options) {
    if (!options.logFile.empty()) setLogFile(options.logFile);
    for (const std::string& note : options.notes) logWarning(note);
}

/// Falcor's --list-gpus: one line per device, then exit.
int listGpus(const MogwaiOptions& options) {
    DeviceDesc desc;
    desc.enableValidation = options.validation;
    std::shared_ptr<Device> device = Device::create(desc);
    std::printf("GPU 0: %s\n", device->name().c_str());
    return 0;
}

} // namespace
} // namespace viscache

int main(int argc, char** argv) {
    using namespace viscache;
    MogwaiOptions options;
    try {
        if (!parseMogwaiArguments(argc, argv, options)) {
            std::fputs(kMogwaiUsage, stdout);
            return 0;
        }
    } catch (const UsageError& e) {
        std::fprintf(stderr, "mogwai: %s\n%s", e.message.c_str(), kMogwaiUsage);
        return 2;
    }
    setLogVerbosity(logLevelOfVerbosity(options.verbosity));
    try {
        startLog(options);
        if (options.listGpus) return listGpus(options);
        return run(options);
    } catch (const Exception& e) {
        logAlways(concat("error: ", e.what()));
    } catch (const std::exception& e) {
        logAlways(concat("error: ", e.what()));
    } catch (...) {
        logAlways("error: unknown exception");
    }
    return 1;
}
