#include "Mogwai/Mogwai.h"
#include "Core/Log.h"
#include "Scene/Scene.h"
#include <algorithm>
#include <chrono>
#include <numeric>

namespace viscache {
namespace {
// Far beyond what a CPU device renders in reasonable time, small enough that a typo
// (an extra digit) is caught before it tries to allocate gigabytes of textures.
constexpr uint32_t kMaxFrameSize = 16384;

void checkFrameSize(uint32_t width, uint32_t height, const char* where) {
    if (width == 0 || height == 0 || width > kMaxFrameSize || height > kMaxFrameSize)
        throwError(where, ": frame size ", width, "x", height, " is outside 1..", kMaxFrameSize);
}
} // namespace

std::shared_ptr<Mogwai> Mogwai::create(std::shared_ptr<Device> device, uvec2 frameDims) {
    if (!device) throwError("Mogwai: no device");
    checkFrameSize(frameDims.x, frameDims.y, "Mogwai");
    return std::shared_ptr<Mogwai>(new Mogwai(std::move(device), frameDims));
}

Mogwai::Mogwai(std::shared_ptr<Device> device, uvec2 frameDims)
    : mDevice(std::move(device)), mContext(std::make_unique<RenderContext>(mDevice)), mFrameDims(frameDims) {}

Mogwai::~Mogwai() {
    // Every frame waits for its submission, but a frame that threw mid-way may not have.
    if (mDevice) mDevice->waitIdle();
}

void Mogwai::loadScene(const std::string& path) {
    std::shared_ptr<Scene> scene = Scene::load(mDevice, path, mImportOptions);
    mScene = scene;
    mScenePath = path;
    mCameraLens = CameraLens{};
    for (const auto& graph : mGraphs) graph->setScene(*mContext, mScene);
    logInfo("loaded scene ", path, " (", scene->triangleCount(), " triangles, ", scene->loadMs(), " ms)");
}

void Mogwai::unloadScene() {
    // A frame still in flight may read the scene's buffers.
    mDevice->waitIdle();
    mScene = nullptr;
    mScenePath.clear();
    mCameraLens = CameraLens{};
    for (const auto& graph : mGraphs) graph->setScene(*mContext, nullptr);
}

void Mogwai::addGraph(const std::shared_ptr<RenderGraph>& graph) {
    if (!graph) throwError("addGraph: expected a RenderGraph, got None");
    auto same = std::find_if(mGraphs.begin(), mGraphs.end(),
                             [&](const auto& g) { return g->getName() == graph->getName(); });
    if (same != mGraphs.end()) {
        logInfo("addGraph: replacing graph '", graph->getName(), "'");
        *same = graph;
    } else {
        mGraphs.push_back(graph);
    }
    graph->onResize(mFrameDims);
    if (mScene) graph->setScene(*mContext, mScene);
    mActiveGraph = graph;
}

void Mogwai::removeGraph(const std::string& name) {
    auto it = std::find_if(mGraphs.begin(), mGraphs.end(), [&](const auto& g) { return g->getName() == name; });
    if (it == mGraphs.end()) throwError("removeGraph: no graph named '", name, "'");
    if (mActiveGraph == *it) mActiveGraph = nullptr;
    mGraphs.erase(it);
    if (!mActiveGraph && !mGraphs.empty()) mActiveGraph = mGraphs.back();
}

std::shared_ptr<RenderGraph> Mogwai::getGraph(const std::string& name) const {
    for (const auto& graph : mGraphs)
        if (graph->getName() == name) return graph;
    return nullptr;
}

void Mogwai::setActiveGraph(const std::string& name) {
    std::shared_ptr<RenderGraph> graph = getGraph(name);
    if (!graph) throwError("setActiveGraph: no graph named '", name, "' was added");
    mActiveGraph = graph;
}

void Mogwai::resizeFrameBuffer(uint32_t width, uint32_t height) {
    checkFrameSize(width, height, "resizeFrameBuffer");
    uvec2 dims(width, height);
    if (dims == mFrameDims) return; // graphs recompile on resize; skip when nothing changes
    mFrameDims = dims;
    for (const auto& graph : mGraphs) graph->onResize(mFrameDims);
}

void Mogwai::renderFrame() {
    if (!mActiveGraph) throwError("renderFrame: no render graph was added (call m.addGraph(g) first)");
    RenderGraph& graph = *mActiveGraph;
    const uint64_t frame = mClock.frame();
    auto start = std::chrono::steady_clock::now();
    try {
        if (mScene) mScene->update(mClock.time());
        mContext->begin();
        try {
            graph.execute(*mContext);
        } catch (...) {
            // Close the half-recorded frame so the context can record the next one if the caller
            // (a Python script) catches the error and goes on.
            try {
                mContext->submit();
            } catch (const std::exception& e) {
                logDebug("renderFrame: submitting the failed frame also failed: ", e.what());
            }
            throw;
        }
        mContext->submit();
        graph.endFrame(*mContext);
    } catch (const Exception& e) {
        throwError("renderFrame (graph '", graph.getName(), "', frame ", frame, "): ", e.what());
    }
    double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

    FrameStatistics stats;
    stats.frame = frame;
    stats.frameMs = ms;
    stats.timings = mContext->timings();
    stats.passStatistics = graph.getStatistics();
    for (const auto& [pass, counters] : stats.passStatistics) {
        auto it = counters.find("shadowRays");
        if (it != counters.end()) stats.shadowRays += it->second;
    }
    mLastFrame = std::move(stats);
    mFrameMs.push_back(ms);
    logDebug("frame ", frame, ": ", ms, " ms");

    if (mFrameCapture.takeScheduled(graph.getName(), frame)) mFrameCapture.capture(graph, frame);
    mClock.tick();
}

std::vector<std::string> Mogwai::capture() {
    if (!mActiveGraph) throwError("frameCapture.capture: no render graph was added");
    if (mFrameMs.empty()) throwError("frameCapture.capture: no frame was rendered yet (call m.renderFrame() first)");
    return mFrameCapture.capture(*mActiveGraph, mLastFrame.frame);
}

const FrameStatistics& Mogwai::lastFrame() const {
    if (mFrameMs.empty()) throwError("stats: no frame was rendered yet");
    return mLastFrame;
}

double Mogwai::meanFrameMs() const {
    if (mFrameMs.empty()) return 0.0;
    if (mFrameMs.size() == 1) return mFrameMs.front();
    return std::accumulate(mFrameMs.begin() + 1, mFrameMs.end(), 0.0) / double(mFrameMs.size() - 1);
}

} // namespace viscache
