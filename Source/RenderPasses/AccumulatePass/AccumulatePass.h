#pragma once
#include "RenderGraph/RenderPass.h"
#include <cstdint>
#include <memory>

namespace viscache {

/// Temporal accumulation (Falcor's AccumulatePass): the output is the mean of the input over
/// every frame since the last reset, which turns a noisy one-sample-per-pixel estimator into a
/// converged image (the reference the error measurements compare against).
///
/// The mean restarts when the frame size changes, when a scene is set, when the pass is
/// disabled (it resumes from scratch when enabled again), and when reset() is called.
/// Non-finite inputs are accumulated like any other value: a NaN makes the mean NaN, which is
/// the honest answer for a broken sample (the ToneMapper keeps its display finite).
///
/// Properties:
///   enabled        bool, default true: false copies the input to the output unchanged.
///   maxFrameCount  integer >= 0, frames, default 0 (unlimited): after that many frames the
///                  mean is held and further inputs are ignored.
/// Statistics: "accumulatedFrames", the number of frames in the current mean.
class AccumulatePass : public RenderPass {
public:
    static constexpr const char* kType = "AccumulatePass";
    static constexpr const char* kDesc = "Temporal accumulation: running mean of the input over frames";

    static std::shared_ptr<AccumulatePass> create(std::shared_ptr<Device> device, const Properties& props);

    RenderPassReflection reflect(const CompileData& compileData) override;
    void execute(RenderContext& ctx, const RenderData& renderData) override;
    void setScene(RenderContext& ctx, const std::shared_ptr<Scene>& scene) override;
    Properties getProperties() const override;
    PassStatistics getStatistics() const override;

    // The controls below are inline: code that got the pass from the plugin registry cannot
    // link against the plugin library, but can call these through the header.

    /// Starts a new mean with the next frame.
    void reset() { mFrameCount = 0; }
    void setEnabled(bool enabled) {
        // Frames that went by while disabled are not in the mean, so resuming the old mean
        // would blend in an image that may no longer match the scene.
        if (enabled != mEnabled) reset();
        mEnabled = enabled;
    }
    bool isEnabled() const { return mEnabled; }
    /// 0 means unlimited. Lowering it below the current count holds the mean from now on.
    void setMaxFrameCount(uint32_t maxFrameCount) { mMaxFrameCount = maxFrameCount; }
    uint32_t getMaxFrameCount() const { return mMaxFrameCount; }
    /// Frames in the current mean.
    uint32_t getFrameCount() const { return mFrameCount; }

private:
    AccumulatePass(std::shared_ptr<Device> device, const Properties& props);
    void prepareProgram(ResourceFormat inputFormat);

    bool mEnabled = true;
    uint32_t mMaxFrameCount = 0;
    uint32_t mFrameCount = 0;

    std::shared_ptr<ComputePass> mPass;
    ResourceFormat mProgramInputFormat = ResourceFormat::RGBA32Float;
    /// The running mean, kept apart from the output because the graph may alias or clear the
    /// output between frames.
    std::shared_ptr<Texture> mMean;
};

} // namespace viscache
