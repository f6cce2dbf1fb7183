#pragma once
#include "Core/RenderContext.h"
#include "Mogwai/Clock.h"
#include "Mogwai/FrameCapture.h"
#include "RenderGraph/RenderGraph.h"
#include "Scene/SceneImporter.h"
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace viscache {

class Scene;

/// What the runner measured for one rendered frame.
struct FrameStatistics {
    uint64_t frame = 0;   ///< the clock frame that was rendered
    double frameMs = 0.0; ///< host wall-clock time of renderFrame() (update, record, submit, wait, read-backs)
    /// GPU timer regions of the frame in milliseconds, in the order they began ("<passName>" per pass).
    std::vector<std::pair<std::string, double>> timings;
    /// What each executed pass reported after the frame (RenderPass::getStatistics()).
    std::map<std::string, PassStatistics> passStatistics;
    /// Sum of the passes' "shadowRays" counters.
    double shadowRays = 0.0;
};

/// Falcor's camera values beyond the scene camera's pose and field of view, kept per loaded
/// scene so that scripts read back what they set (m.scene.camera), with Falcor's defaults.
struct CameraLens {
    float frameHeight = 24.0f;       ///< film height in mm: with the focal length, the field of view
    float focalDistance = 10000.0f;  ///< scene units; the scene's thin lens (Scene::setLens)
    float apertureRadius = 0.0f;     ///< scene units; 0 is a pinhole
    float shutterSpeed = 0.004f;     ///< seconds; only kept: exposure is the ToneMapper's
    float isoSpeed = 100.0f;         ///< only kept
};

/// The headless runner (Falcor's Mogwai without a window): one device and render context, an
/// optional scene, the graphs added by scripts (one of them active), a clock and frame capture.
/// The `mogwai` executable and the Python type falcor.Mogwai both drive this class.
class Mogwai {
public:
    static std::shared_ptr<Mogwai> create(std::shared_ptr<Device> device, uvec2 frameDims);
    ~Mogwai();
    Mogwai(const Mogwai&) = delete;
    Mogwai& operator=(const Mogwai&) = delete;

    std::shared_ptr<Device> device() const { return mDevice; }
    RenderContext& renderContext() { return *mContext; }

    /// Loads a glTF scene and hands it to every graph; replaces the previous scene.
    /// How later loadScene() calls import (e.g. allowFilesOutsideSceneFolder, --allow-outside-files).
    void setImportOptions(const ImportOptions& options) { mImportOptions = options; }
    void loadScene(const std::string& path);
    /// Falcor's unloadScene: the graphs render without a scene (their outputs cleared).
    void unloadScene();
    std::shared_ptr<Scene> scene() const { return mScene; }
    /// The loaded scene's camera lens (reset to Falcor's defaults by each loadScene).
    CameraLens& cameraLens() { return mCameraLens; }

    /// Falcor's m.ui: there is no window, so it is only remembered.
    bool uiEnabled() const { return mUiEnabled; }
    void setUiEnabled(bool enabled) { mUiEnabled = enabled; }
    /// The path given to loadScene ("" without a scene).
    const std::string& scenePath() const { return mScenePath; }

    /// Adds a graph and makes it the active one (a graph of the same name is replaced).
    void addGraph(const std::shared_ptr<RenderGraph>& graph);
    void removeGraph(const std::string& name);
    /// Throws naming the graph if it was not added.
    void setActiveGraph(const std::string& name);
    std::shared_ptr<RenderGraph> activeGraph() const { return mActiveGraph; }
    std::shared_ptr<RenderGraph> getGraph(const std::string& name) const;
    const std::vector<std::shared_ptr<RenderGraph>>& graphs() const { return mGraphs; }

    /// Renders the clock's current frame with the active graph, captures it if scheduled, and
    /// advances the clock. Errors name the graph and the frame.
    void renderFrame();
    /// Changes the frame size of every graph (they recompile on their next execute).
    void resizeFrameBuffer(uint32_t width, uint32_t height);
    uvec2 frameDims() const { return mFrameDims; }

    Clock& clock() { return mClock; }
    FrameCapture& frameCapture() { return mFrameCapture; }
    /// Captures the marked outputs of the active graph as of the last rendered frame now.
    std::vector<std::string> capture();

    /// Statistics of the last rendered frame; throws if no frame was rendered yet.
    const FrameStatistics& lastFrame() const;
    uint64_t framesRendered() const { return mFrameMs.size(); }
    /// Mean wall-clock ms over all frames after the first (the first compiles shaders and
    /// builds pipelines, so it measures start-up, not rendering); the first frame's time when
    /// only one was rendered, 0 when none was.
    double meanFrameMs() const;

private:
    Mogwai(std::shared_ptr<Device> device, uvec2 frameDims);

    std::shared_ptr<Device> mDevice;
    std::unique_ptr<RenderContext> mContext;
    ImportOptions mImportOptions;
    uvec2 mFrameDims;
    std::shared_ptr<Scene> mScene;
    std::string mScenePath;
    CameraLens mCameraLens;
    bool mUiEnabled = false;
    std::vector<std::shared_ptr<RenderGraph>> mGraphs;
    std::shared_ptr<RenderGraph> mActiveGraph;
    Clock mClock;
    FrameCapture mFrameCapture;
    FrameStatistics mLastFrame;
    std::vector<double> mFrameMs;
};

} // namespace viscache
