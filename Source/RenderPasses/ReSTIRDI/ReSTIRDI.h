#pragma once
#include "RenderGraph/RenderPassHelpers.h"
#include "Scene/LightCollection.h"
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
/// Properties (units and ranges in docs/USAGE.md, "ReSTIRDI"):
///   mode                 "NoResampling" | "Temporal" | "Spatial" | "Spatiotemporal" (default)
///   lightSampler         "Uniform" | "Power" (default)
///   initialLightSamples  1..64, default 8;  initialBrdfSamples 0..1, default 1
///   candidateVisibility  bool, default true
///   cachedCandidateVisibility bool, default false: the cache gates the candidate test (traced
///                        with the cache's probability and recorded; an untested sample stays);
///                        needs candidateVisibility and visibility "VisCache"
///   sameFrameSkip        bool, default true: no final ray where this frame's candidate test
///                        already traced the same ray (the pixel kept its own visible sample)
///   biasCorrection       "Off" | "Basic" (default) | "Pairwise" (RTXDI's ray-free pairwise MIS:
///                        the pixel's own input weighed against each reused input alone, with
///                        unshadowed targets, so biased like Basic) | "RayTraced"
///   maxHistoryLength     default 20;  spatialSamples 1..32, default 1;  spatialRadius px, default 30
///   spatialIterations    1..16, default 1: spatial passes per frame, each resampling the last
///                        one's result (mode "Spatial" only, as in RTXDI; Spatiotemporal runs one)
///   depthThreshold       default 0.1;  normalThreshold default 0.5;  seed default 0
///   visibility           "Full" (default: a shadow ray every time) | "Reuse" (RTXDI's
///                        final-visibility reuse: biased) | "VisCache" (the cache's unbiased
///                        control-variate estimate; needs a VisCache pass) | "NEE++" (NEE++'s
///                        rule on the same table: voxel-pair counts, traced with the visible
///                        fraction below 0.025; needs a VisCache pass set up for it, docs/USAGE.md)
///                        | "None" (no final ray: biased, a reference point)
///   finalVisibilityMaxAge 1..255, default 4; finalVisibilityMaxDistance px, default 16 (Reuse)
///   discardInvisibleSamples bool, default false: a traced final ray that finds the sample
///                        occluded empties the reservoir (next frame's history)
///   cacheSelection       bool, default false: RIS target p̂·max(µ, µmin) from the cache
/// Statistics: "shadowRays" (all stages), "shadowRays.candidates", "shadowRays.temporal",
/// "shadowRays.spatial", "shadowRays.final", "brdfRays" (closest-hit rays of the BRDF
/// candidates, not shadow rays), "sameFrameSkips" (final evaluations the same-frame skip
/// answered) and "reusedVisibility" (those a stored visibility answered, Reuse). GPU timers "ReSTIRDI.<stage>".
class ReSTIRDI : public RenderPass {
public:
    static constexpr const char* kType = "ReSTIRDI";
    static constexpr const char* kDesc = "Direct lighting by spatiotemporal reservoir resampling (ReSTIR DI)";

    enum class Mode : uint32_t { NoResampling, Temporal, Spatial, Spatiotemporal };
    enum class BiasCorrection : uint32_t { Off = 0, Basic = 1, RayTraced = 2, Pairwise = 3 }; // = kBiasCorrection* in the shaders
    enum class Visibility : uint32_t { Full = 0, VisCache = 1, None = 2, Reuse = 3, NeePlusPlus = 4 }; // = RESTIRDI_VISIBILITY_* in VisCacheHooks.glsl
    /// NEE++'s voxel grid: voxels per axis over the scene's bounds, as its open implementation
    /// runs it (a constant: the competitor is measured as published, never tuned).
    static constexpr uint32_t kNeePlusPlusGridSize = 16;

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

    Mode mMode = Mode::Spatiotemporal;
    LightSamplerType mLightSampler = LightSamplerType::Power;
    uint32_t mInitialLightSamples = 8;
    uint32_t mInitialBrdfSamples = 1;
    bool mCandidateVisibility = true;
    bool mCachedCandidateVisibility = false; ///< the cache gates the candidate test (needs visibility VisCache)
    bool mSameFrameSkip = true;
    BiasCorrection mBiasCorrection = BiasCorrection::Basic;
    double mMaxHistoryLength = 20.0; ///< double: round-trips through the JSON properties exactly
    uint32_t mSpatialSamples = 1;
    uint32_t mSpatialIterations = 1; ///< spatial passes per frame in mode Spatial (RTXDI's spatialIterations)
    double mSpatialRadius = 30.0; ///< double: round-trips through the JSON properties exactly
    double mDepthThreshold = 0.1; ///< double: round-trips through the JSON properties exactly
    double mNormalThreshold = 0.5; ///< double: round-trips through the JSON properties exactly
    uint32_t mSeed = 0;
    Visibility mVisibility = Visibility::Full;
    bool mCacheSelection = false;
    uint32_t mFinalVisibilityMaxAge = 4;
    double mFinalVisibilityMaxDistance = 16.0; ///< double: round-trips through the JSON properties exactly
    bool mDiscardInvisibleSamples = false;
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
    std::array<uint64_t, 7> mLastCounts{};
};

} // namespace viscache
