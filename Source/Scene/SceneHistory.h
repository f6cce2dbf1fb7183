#pragma once
#include "Core/ComputeProgram.h"
#include "Core/RenderContext.h"
#include <memory>

namespace viscache {

class Scene;

/// The camera and the instance transforms as a primary-ray pass (GBufferRT, VBufferRT) saw
/// them last frame, kept on the GPU (block SceneHistory, Shaders/Scene/SceneHistory.glsl) so
/// its shader can compute motion vectors. Each pass keeps its own: "last frame" is the last
/// frame that pass ran, whatever else the graph does.
class SceneHistory {
public:
    SceneHistory(std::shared_ptr<Device> device, const std::shared_ptr<Scene>& scene);

    /// Binds the history for this frame's dispatch. The first frame has no previous one: it
    /// becomes its own history, so its motion is zero.
    void bind(RenderContext& ctx, ComputeVars& vars);
    /// Records this frame's camera and transforms as the next frame's "previous"; call after
    /// the dispatch that read them.
    void save(RenderContext& ctx);

private:
    std::shared_ptr<Scene> mScene;
    std::shared_ptr<ComputePass> mSavePass;
    std::shared_ptr<Buffer> mBuffer;
    uint32_t mInstanceCapacity = 0;
    bool mValid = false;
};

} // namespace viscache
