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
/// Properties (Falcor's names and defaults):
///   enabled        bool, default true: false copies the input to the output unchanged.
///   maxFrameCount  integer >= 0, frames, default 0 (unlimited): what happens after that many
///                  frames is overflowMode's.
///   overflowMode   "Stop" (default: the mean is held, further inputs are ignored), "Reset" (a
///                  new mean starts), "EMA" (an exponential moving average with weight
///                  1 / maxFrameCount from then on).
///   precisionMode  "Single" (default), "SingleCompensated", "Double": the mean is always
///                  updated incrementally in single precision (Accumulate.comp says why that
///                  is enough); the other two are accepted with a warning.
///   autoReset, outputSize, outputFormat: Falcor's, accepted; a value other than Falcor's
///                  default is warned about and has no effect.
/// Statistics: "accumulatedFrames", the number of frames in the current mean.
class AccumulatePass : public RenderPass {
public:
    static constexpr const char* kType = "AccumulatePass";
    static constexpr const char* kDesc = "Temporal accumulation: running mean of the input over frames";

    static std::shared_ptr<AccumulatePass> create(std::shared_ptr<Device> device, const Properties& props);
    void setProperties(const Properties& props) override { remakeFrom<AccumulatePass>(props); }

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
    /// What happens once maxFrameCount frames are in the mean (the property overflowMode).
    enum class Overflow : uint32_t { Stop = 0, Reset = 1, Ema = 2 };
    Overflow getOverflowMode() const { return mOverflow; }

private:
    AccumulatePass(std::shared_ptr<Device> device, const Properties& props);
    void prepareProgram(ResourceFormat inputFormat);

    bool mEnabled = true;
    uint32_t mMaxFrameCount = 0;
    Overflow mOverflow = Overflow::Stop;
    uint32_t mFrameCount = 0;

    std::shared_ptr<ComputePass> mPass;
    ResourceFormat mProgramInputFormat = ResourceFormat::RGBA32Float;
    /// The running mean, kept apart from the output because the graph may alias or clear the
    /// output between frames.
    std::shared_ptr<Texture> mMean;
};

} // namespace viscache
