#pragma once
#include "RenderGraph/RenderPass.h"
#include <memory>

namespace viscache {

/// ReSTIR DI under Falcor's name and options (Falcor's RTXDIPass), so Falcor's own scripts run
/// unchanged: inputs `vbuffer` (VBufferRT's) and `mvec`, outputs `color` and `emission`. The
/// work is done by a ReSTIRDI pass made from the translated options; this pass is the mapping.
///
/// Properties: `options`, a dict of Falcor's RTXDI::Options with Falcor's keys and defaults:
///   mode                     RTXDIMode: NoResampling, SpatialResampling, TemporalResampling,
///                            SpatiotemporalResampling (default)
///   localLightCandidateCount 24 (1..64): light candidates per pixel, all lights in one pool
///   brdfCandidateCount       1 (0 or 1; more is warned about and runs as 1)
///   testCandidateVisibility  true;  biasCorrection RTXDIBiasCorrection: Off, Basic (default),
///                            Pairwise, RayTraced
///   depthThreshold 0.1, normalThreshold 0.5, samplingRadius 30, spatialSampleCount 1,
///   spatialIterations 5 (mode SpatialResampling only), maxHistoryLength 20
///   rayEpsilon, boilingFilterStrength, brdfCutoff, infiniteLightCandidateCount,
///   envLightCandidateCount, presampledTileCount, presampledTileSize, storeCompactLightInfo,
///   enableVisibilityShortcut, enablePermutationSampling: not modelled, warned about where a
///   script sets them to something other than Falcor's default; useEmissiveTextures: emissive
///   textures are always evaluated.
/// Our own ReSTIRDI options go in the same dict (docs/USAGE.md "RTXDIPass"): `visibility`
/// ("Full" by default, so the pass renders what Falcor's does; "VisCache" for the cache),
/// `seed`, `lightSampler`, `cacheSelection`, ... Any other key is warned about.
class RTXDIPass : public RenderPass {
public:
    static constexpr const char* kType = "RTXDIPass";
    static constexpr const char* kDesc = "ReSTIR DI with Falcor's RTXDIPass name, channels and options";

    static std::shared_ptr<RTXDIPass> create(std::shared_ptr<Device> device, const Properties& props);
    void setProperties(const Properties& props) override { remakeFrom<RTXDIPass>(props); }

    RenderPassReflection reflect(const CompileData& compileData) override;
    void compile(RenderContext& ctx, const CompileData& compileData) override;
    void execute(RenderContext& ctx, const RenderData& renderData) override;
    void setScene(RenderContext& ctx, const std::shared_ptr<Scene>& scene) override;
    void endFrame(RenderContext& ctx) override;
    Properties getProperties() const override;
    PassStatistics getStatistics() const override;

private:
    RTXDIPass(std::shared_ptr<Device> device, const Properties& props);
    Properties::json mOptions;              ///< Falcor's options with every default filled in
    std::shared_ptr<RenderPass> mReSTIRDI;  ///< does the work
};

} // namespace viscache
