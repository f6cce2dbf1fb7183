// libFuzzer target for render-graph construction, the path a Python graph script takes: the
// input is a small line-oriented program, one graph edit per line,
//
//   pass <name> <type> [properties as JSON]    createPass (the JSON is what a Python dict becomes)
//   edge <src> <dst>        removeEdge <src> <dst>        removePass <name>
//   output <Pass.field>     unmark <Pass.field>           resize <width> <height>
//   compile                 execute                       (one frame: begin, execute, submit, endFrame)
//
// run against one real lavapipe device created once per process (graph compilation allocates
// textures and execution records and submits work, so a device cannot be left out). The pass
// types are the configurable graph-test passes (ChannelPass declares whatever channels its
// properties list, CopyPass has fixed ones); any other type name goes through the registry's
// plugin search, which must fail naming the paths it searched. Every edit may be refused, but
// only with a viscache::Exception, and a refused edit must leave the graph usable: the
// program carries on after it. A crash, a sanitizer report, a leak, another exception type, or
// a compiled graph that breaks an invariant below is a finding.
#include "../Graph/plugins/ChannelPass.h"
#include "../Graph/plugins/CopyPass.h"
#include "Core/Device.h"
#include "Core/Log.h"
#include "RenderGraph/PluginRegistry.h"
#include "RenderGraph/RenderGraph.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

using namespace viscache;

// The graph-test plugin library's entry point, linked in rather than dlopen'ed: the fuzzer is
// one statically instrumented executable.
extern "C" void registerPlugin(PluginRegistry& registry);

namespace {

// Bounds that keep one input in the millisecond range; they limit the decoder, not the graph.
constexpr size_t kMaxLines = 64;
constexpr uint32_t kMaxFrameSize = 64;

struct Process {
    std::shared_ptr<Device> device;
    std::unique_ptr<RenderContext> ctx;
};
Process* gProcess = nullptr;

[[noreturn]] void finding(const std::string& what) {
    std::fprintf(stderr, "FuzzRenderGraph: %s\n", what.c_str());
    std::abort();
}

/// The edits the graph accepted, mirrored here so that a compiled graph can be checked against
/// them (the graph does not expose its edges).
struct AcceptedEdits {
    std::set<std::pair<std::string, std::string>> passEdges; ///< source pass -> destination pass
    std::set<std::pair<std::string, std::string>> edges;     ///< the edge texts as given

    static std::string passOf(const std::string& text) { return text.substr(0, text.find('.')); }
    void addEdge(const std::string& src, const std::string& dst) { edges.insert({src, dst}); rebuild(); }
    void removeEdge(const std::string& src, const std::string& dst) { edges.erase({src, dst}); rebuild(); }
    void removePass(const std::string& name) {
        for (auto it = edges.begin(); it != edges.end();)
            it = (passOf(it->first) == name || passOf(it->second) == name) ? edges.erase(it) : std::next(it);
        rebuild();
    }
    void rebuild() {
        passEdges.clear();
        for (const auto& [src, dst] : edges) passEdges.insert({passOf(src), passOf(dst)});
    }
};

/// What a successful compile promises: the execution order respects every edge between kept
/// passes, every marked output is kept and has a texture of the frame's size.
void checkCompiledGraph(const RenderGraph& graph, const AcceptedEdits& edits) {
    const std::vector<std::string>& order = graph.getExecutionOrder();
    auto position = [&](const std::string& pass) { return std::find(order.begin(), order.end(), pass); };
    if (std::set<std::string>(order.begin(), order.end()).size() != order.size())
        finding("a pass appears twice in the execution order");
    for (const auto& [src, dst] : edits.passEdges) {
        auto dstIt = position(dst);
        if (dstIt == order.end()) continue;
        auto srcIt = position(src);
        if (srcIt == order.end()) finding("pass '" + dst + "' is kept but its predecessor '" + src + "' is not");
        if (srcIt > dstIt) finding("pass '" + src + "' runs after '" + dst + "', which depends on it");
    }
    for (const std::string& output : graph.getOutputs()) {
        if (position(AcceptedEdits::passOf(output)) == order.end()) finding("marked output '" + output + "' is culled");
        std::shared_ptr<Texture> texture = graph.getOutput(output);
        if (!texture) finding("marked output '" + output + "' has no texture");
        if (texture->width() != graph.getFrameDims().x || texture->height() != graph.getFrameDims().y)
            finding("marked output '" + output + "' does not have the frame's size");
    }
}

uint32_t parseFrameSize(const std::string& text) {
    uint32_t value = 0;
    for (char c : text.substr(0, 4))
        if (c >= '0' && c <= '9') value = value * 10 + uint32_t(c - '0');
    return value % (kMaxFrameSize + 1); // 0 stays possible: compiling must then refuse by name
}

/// Applies one line; a viscache::Exception from the graph propagates to the caller.
void apply(const std::string& line, RenderGraph& graph, AcceptedEdits& edits) {
    std::istringstream in(line);
    std::string command, a, b;
    in >> command >> a >> b;
    if (command == "pass") {
        std::string rest;
        std::getline(in, rest);
        // The JSON stands for a Python dict; bytes that are not JSON are not something a script
        // can produce, so they mean "no properties" rather than a finding.
        Properties::json props = Properties::json::parse(rest, nullptr, /*allow_exceptions=*/false);
        if (props.is_discarded()) props = nullptr;
        graph.createPass(a, b, Properties(std::move(props)));
    } else if (command == "edge") {
        graph.addEdge(a, b);
        edits.addEdge(a, b);
    } else if (command == "removeEdge") {
        graph.removeEdge(a, b);
        edits.removeEdge(a, b);
    } else if (command == "removePass") {
        graph.removePass(a);
        edits.removePass(a);
    } else if (command == "output") {
        graph.markOutput(a);
    } else if (command == "unmark") {
        graph.unmarkOutput(a);
    } else if (command == "resize") {
        graph.onResize({parseFrameSize(a), parseFrameSize(b)});
    } else if (command == "compile") {
        graph.compile(*gProcess->ctx);
        checkCompiledGraph(graph, edits);
    } else if (command == "execute") {
        RenderContext& ctx = *gProcess->ctx;
        ctx.begin();
        try {
            graph.execute(ctx);
        } catch (const Exception&) {
            ctx.submit(); // a failed frame still ends, so the next one can begin
            throw;
        }
        ctx.submit();
        graph.endFrame(ctx);
        checkCompiledGraph(graph, edits);
    }
    // Anything else is a comment or a mutation that broke a keyword: skipped.
}

} // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    // Pass warnings (unknown properties) are expected on most inputs and cost more than the edit.
    setLogVerbosity(LogLevel::Error);
    // No plugin library may load from the environment: unknown types must exercise the
    // search-and-fail path, not someone's plugins.
    unsetenv("VISCACHE_PLUGIN_PATH");
    if (!std::filesystem::is_directory(VISCACHE_SOURCE_SHADER_DIR)) {
        std::fprintf(stderr, "FuzzRenderGraph: run from the repository root (no %s here)\n", VISCACHE_SOURCE_SHADER_DIR);
        std::exit(1);
    }
    try {
        DeviceDesc desc;
        desc.shaderCacheDir = "none";
        static Process process{Device::create(desc), nullptr};
        process.ctx = std::make_unique<RenderContext>(process.device);
        gProcess = &process;
        registerPlugin(PluginRegistry::instance());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "FuzzRenderGraph: cannot create the lavapipe device: %s\n", e.what());
        std::exit(1);
    }
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::shared_ptr<RenderGraph> graph = RenderGraph::create(gProcess->device, "FuzzGraph");
    graph->onResize({8, 4});
    AcceptedEdits edits;
    std::istringstream lines(std::string(reinterpret_cast<const char*>(data), size));
    std::string line;
    for (size_t i = 0; i < kMaxLines && std::getline(lines, line); ++i) {
        try {
            apply(line, *graph, edits);
        } catch (const Exception&) {
            // Refused with a message: the graph did its job.
        } catch (const std::exception& e) {
            finding(std::string("an exception other than viscache::Exception escaped: ") + e.what());
        }
    }
    return 0;
}
