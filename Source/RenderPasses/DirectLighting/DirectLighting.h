#pragma once
#include "RenderGraph/RenderPassHelpers.h"
#include "Scene/LightCollection.h"
#include <memory>

namespace viscache {

/// Next-event estimation of direct lighting from a G-buffer: N light samples per pixel, one
/// shadow ray each, each light chosen by the scene's LightCollection (uniformly or in
/// proportion to its power) and weighted by 1/pdf. With AccumulatePass behind it, this
/// converges to the reference every other estimator is measured against.
///
/// Properties:
///   samplesPerPixel  integer >= 1, default 1: light samples (and shadow rays) per pixel per frame.
///   seed             integer, default 0: separates independent runs.
///   lightSampler     "Uniform" | "Power", default "Power": how a light is chosen (both unbiased;
///                    Power puts samples where the flux is).
/// Statistics: "shadowRays" (rays traced in the last frame).
class DirectLighting : public RenderPass {
public:
    static constexpr const char* kType = "DirectLighting";
    static constexpr const char* kDesc = "Direct lighting by next-event estimation with shadow rays";

    static std::shared_ptr<DirectLighting> create(std::shared_ptr<Device> device, const Properties& props);
    void setProperties(const Properties& props) override { remakeFrom<DirectLighting>(props); }

    RenderPassReflection reflect(const CompileData& compileData) override;
    void execute(RenderContext& ctx, const RenderData& renderData) override;
    void setScene(RenderContext& ctx, const std::shared_ptr<Scene>& scene) override;
    void endFrame(RenderContext& ctx) override;
    Properties getProperties() const override;
    PassStatistics getStatistics() const override;

private:
    DirectLighting(std::shared_ptr<Device> device, const Properties& props);
    uint32_t mSamplesPerPixel = 1;
    uint32_t mSeed = 0;
    LightSamplerType mLightSampler = LightSamplerType::Power;
    std::shared_ptr<Scene> mScene;
    std::shared_ptr<ComputePass> mPass;
    DefineList mPassDefines;
    std::shared_ptr<Texture> mFallbackInput;
    std::shared_ptr<Buffer> mCounters;   ///< [0]: shadow rays this frame
    uint64_t mLastShadowRays = 0;
    bool mExecuted = false;
};

} // namespace viscache
