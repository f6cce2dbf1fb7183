#pragma once
#include "RenderGraph/RenderPassHelpers.h"
#include "Scene/LightCollection.h"
#include "RenderPasses/ReSTIRDI/ReSTIRDIOptions.h"
#include "RenderPasses/ReSTIRDI/VisibilityRules.h"
#include "VisCache/VisCacheTable.h"
#include <array>
#include <memory>

namespace viscache {

/// Direct lighting by spatiotemporal reservoir resampling (ReSTIR DI: Bitterli et al. 2020;
/// stages and defaults after Falcor's RTXDIPass and the RTXDI SDK). One compute shader per
/// stage in Shaders/RenderPasses/ReSTIRDI/:
///   InitialCandidates   RIS over light + BRDF candidates, optional candidate visibility
///   TemporalResampling  last frame's reservoir at the reprojected pixel (mvec)
///   SpatialResampling   neighbours within a radius
///   FinalShading        one visibility evaluation with the selected sample
/// Reservoirs live in structured buffers, the final one double-buffered across frames; the
/// previous frame's surfaces are kept in history images for reprojection and MIS weights.
///
/// Properties: the members of ReSTIRDIOptions, declared with their names, ranges and docs in
/// ReSTIRDIOptions.h and described in docs/USAGE.md, "ReSTIRDI"; the final visibility rules
/// (property `visibility`) are VisibilityRules.cpp's.
/// Statistics: "shadowRays" (all stages), "shadowRays.candidates", "shadowRays.temporal",
/// "shadowRays.spatial", "shadowRays.final", "brdfRays" (closest-hit rays of the BRDF
/// candidates, not shadow rays), "sameFrameSkips" (final evaluations the same-frame skip
/// answered), "reusedVisibility" (those a stored visibility answered, Reuse) and
/// "nonFiniteValues" (NaN or Inf values the stages met and wrote as zero: a finite image proves
/// nothing, this count does). GPU timers "ReSTIRDI.<stage>".
class ReSTIRDI : public RenderPass {
public:
    static constexpr const char* kType = "ReSTIRDI";
    static constexpr const char* kDesc = "Direct lighting by spatiotemporal reservoir resampling (ReSTIR DI)";

    using Mode = ReSTIRDIOptions::Mode;
    using BiasCorrection = ReSTIRDIOptions::BiasCorrection;

    static std::shared_ptr<ReSTIRDI> create(std::shared_ptr<Device> device, const Properties& props);
    void setProperties(const Properties& props) override { remakeFrom<ReSTIRDI>(props); }

    RenderPassReflection reflect(const CompileData& compileData) override;
    void execute(RenderContext& ctx, const RenderData& renderData) override;
    void setScene(RenderContext& ctx, const std::shared_ptr<Scene>& scene) override;
    void endFrame(RenderContext& ctx) override;
    Properties getProperties() const override;
    PassStatistics getStatistics() const override;

private:
    ReSTIRDI(std::shared_ptr<Device> device, const Properties& props);
    struct Stage {
        const char* name;        ///< timer suffix, e.g. "candidates"
        const char* shaderFile;
        std::shared_ptr<ComputePass> pass;
    };
    void allocateFrameResources(uvec2 dims);
    void buildEmissiveInstanceMap();
    void bindStage(Stage& stage, const RenderData& renderData, uvec2 dims);
    void runStage(RenderContext& ctx, Stage& stage, uvec2 dims);
    /// Compiles the stages for this frame's scene, channels and cache (when any of them
    /// changed); returns whether the final rays are traced compacted (FinalTrace.comp).
    bool specializeStages(const RenderData& renderData);
    void runSpatialStages(RenderContext& ctx, const RenderData& renderData, uvec2 dims, uint32_t iterations, std::shared_ptr<Buffer> in,
                          const std::shared_ptr<Buffer>& finalReservoirs);
    void runFinalStages(RenderContext& ctx, const RenderData& renderData, uvec2 dims, const std::shared_ptr<Buffer>& finalReservoirs,
                        bool compacted);

    ReSTIRDIOptions mOptions;
    const VisibilityRule* mRule = nullptr; ///< this frame's final visibility rule (Full where a table rule has no table)
    bool mWarnedNoCache = false;
    bool mFallback = false; ///< the VisCache pass fell back to tracing (reported as statistic cacheFallback)
    std::shared_ptr<VisCacheTable> mCacheTable; ///< this frame's, when the cache is in use

    std::shared_ptr<Scene> mScene;
    std::array<Stage, 5> mStages;
    DefineList mStageDefines;
    uvec2 mDims{0, 0};
    std::shared_ptr<Buffer> mInitialReservoirs;   ///< candidates' output
    std::shared_ptr<Buffer> mTemporalReservoirs;  ///< temporal output when spatial reuse follows
    std::array<std::shared_ptr<Buffer>, 2> mFinalReservoirs; ///< this frame's / last frame's (by parity)
    std::shared_ptr<Texture> mPrevPosW, mPrevNormW, mPrevFaceNormW, mPrevViewW, mPrevAlbedo;
    std::shared_ptr<Texture> mFallbackInput;
    std::shared_ptr<Buffer> mEmissiveInstanceBase;
    std::shared_ptr<Buffer> mCounters; ///< uint64 per CounterSlot
    std::shared_ptr<Buffer> mFinalTraceQueue; ///< compacted cache tracing: the final rays to trace
    std::shared_ptr<Buffer> mFinalTraceArgs;  ///< its indirect dispatch arguments and count
    std::shared_ptr<ComputePass> mFinalTraceArgsPass; ///< turns the count into the dispatch arguments
    uint32_t mFrameCount = 0;      ///< executions since the history was last invalidated
    bool mExecuted = false;
    std::array<uint64_t, shader::kCounterCount> mLastCounts{};
};

} // namespace viscache
