#pragma once
#include "RenderGraph/RenderPassHelpers.h"
#include <cstdint>
#include <memory>
#include <string>

namespace viscache {

/// Measures an image against a reference (Falcor's ErrorMeasurePass), every frame, on the GPU:
///
///   mse        mean over pixels and RGB of (a - b)^2
///   relMSE     mean over pixels and RGB of (a - b)^2 / (b^2 + eps), eps = property `epsilon`
///              (default 1e-2); the per-channel values are averaged over R, G, B
///   mae        mean over pixels and RGB of |a - b|
///   nonFinite  pixels whose source or reference RGB holds a NaN or an infinity (counted once);
///              they are left out of the three means above, which average the other pixels
///              (NaN when no pixel is finite)
///
/// a is `source`, b the reference: the `reference` input when it is connected, otherwise the
/// EXR named by `referenceImagePath`. Alpha is ignored.
///
/// It also accumulates the source over frames (per pixel, the running mean and sum of squared
/// deviations, in two internal RGBA32F textures) so that an estimator's bias can be told from
/// its noise: per pixel and channel, bias = mean(x) - b and biasStdErr = sqrt(s^2 / n) with the
/// sample variance s^2 (0 while n = 1). Statistics: `biasFrames` (n), `biasMean` (mean over
/// pixels and RGB of bias), `biasWithinSigma` (fraction of pixels with |bias_c| <= k * stderr_c
/// in all three channels, k = property `biasSigma`; about 0.99 or more for an unbiased
/// estimator against an exact reference). Pixels with a non-finite bias are left out of both.
/// The accumulation restarts when the frame size changes, when a scene is set, and on reset().
///
/// Properties:
///   referenceImagePath  string, default "": EXR loaded at creation (float RGBA), used when the
///                       `reference` input is not connected; must have the frame's size.
///   epsilon             number > 0, default 0.01: relMSE's guard against dark references.
///   biasSigma           number > 0, default 3: k of biasWithinSigma.
class ErrorMeasure : public RenderPass {
public:
    static constexpr const char* kType = "ErrorMeasure";
    static constexpr const char* kDesc = "MSE, relative MSE, MAE and non-finite pixels against a reference; per-pixel bias over frames";

    static std::shared_ptr<ErrorMeasure> create(std::shared_ptr<Device> device, const Properties& props);
    void setProperties(const Properties& props) override { remakeFrom<ErrorMeasure>(props); }

    RenderPassReflection reflect(const CompileData& compileData) override;
    void compile(RenderContext& ctx, const CompileData& compileData) override;
    void execute(RenderContext& ctx, const RenderData& renderData) override;
    void setScene(RenderContext& ctx, const std::shared_ptr<Scene>& scene) override;
    void endFrame(RenderContext& ctx) override;
    Properties getProperties() const override;
    /// Empty until a frame was measured; then mse, relMSE, mae, nonFinite, biasFrames,
    /// biasMean, biasWithinSigma of the last frame.
    PassStatistics getStatistics() const override;

    // Inline: callable by code that got the pass from the plugin registry (which cannot link
    // against the plugin library).

    /// The next frame starts a new accumulation of the source (bias and standard error).
    void reset() { mBiasFrames = 0; }
    /// Frames in the current accumulation.
    uint32_t getBiasFrames() const { return mBiasFrames; }
    float getEpsilon() const { return mEpsilon; }
    float getBiasSigma() const { return mBiasSigma; }
    const std::string& getReferenceImagePath() const { return mReferenceImagePath; }

private:
    ErrorMeasure(std::shared_ptr<Device> device, const Properties& props);
    void loadReferenceImage();
    std::string passName() const { return getName().empty() ? kType : getName(); }

    std::string mReferenceImagePath;
    float mEpsilon = 1e-2f;
    float mBiasSigma = 3.0f;

    uint32_t mBiasFrames = 0;
    std::shared_ptr<Texture> mLoadedReference; ///< from referenceImagePath, or null
    std::shared_ptr<Texture> mMomentMean;
    std::shared_ptr<Texture> mMomentM2;
    std::shared_ptr<Buffer> mPartials;
    std::shared_ptr<Buffer> mResult; ///< host-visible, read in endFrame

    std::shared_ptr<ComputePass> mMeasurePass;
    std::shared_ptr<ComputePass> mReducePass;
    DefineList mMeasureDefines;

    bool mExecuted = false;
    PassStatistics mStatistics;
};

} // namespace viscache
