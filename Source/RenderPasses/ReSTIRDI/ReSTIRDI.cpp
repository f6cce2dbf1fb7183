#include "RenderPasses/ReSTIRDI/ReSTIRDI.h"
#include "Core/Log.h"
#include "RenderGraph/PluginRegistry.h"
#include "Scene/Scene.h"
#include "Scene/ShadingInputs.h"
#include <cmath>

namespace viscache {

namespace {
const ChannelDesc kMotionVectorChannel = {"mvec", "gMotionVector", "Screen-space motion to the previous frame in pixels (default: none)",
                                         true, ResourceFormat::RG32Float};
const ChannelList kOutputChannels = {
    {"color", "gColor", "Direct illumination (emission + reflected light)"},
    {"emission", "gEmission", "Emitted radiance of the surface (the part of color no light sample gives)", true},
    {"shadowRays", "gShadowRays", "Shadow rays this pixel traced this frame, all stages", true, ResourceFormat::R32Uint},
    {"visCacheDebug", "gVisCacheDebug", "Final visibility: cache level used + 1 (0 = miss), µ, p, traced (1/0)", true},
};

// Reservoir in Shaders/RenderPasses/ReSTIRDI/Reservoir.glsl (std430).
constexpr VkDeviceSize kReservoirBytes = 32;
// Slots of ReSTIRDICounters (kCounter* in ReSTIRDICommon.glsl).
enum CounterSlot : uint32_t { kCandidates = 0, kTemporal, kSpatial, kFinal, kBrdfRays, kSameFrameSkips, kReusedVisibility, kCounterCount };
constexpr uint32_t kNoLight = 0xffffffffu;
constexpr uint32_t kMaxSpatialSamples = 32; // = kMaxSpatialSamples in SpatialResampling.comp
constexpr uint32_t kMaxSpatialIterations = 16;

enum StageIndex : size_t { kStageCandidates = 0, kStageTemporal, kStageSpatial, kStageFinal, kStageFinalTrace };
constexpr const char* kFinalTraceStage = "finalTrace";
// FinalTraceRequest in Shaders/RenderPasses/ReSTIRDI/VisCacheHooks.glsl (std430: seven 16-byte vectors).
constexpr VkDeviceSize kFinalTraceRequestBytes = 112; // FinalTraceRequest in VisCacheHooks.glsl

const char* toString(ReSTIRDI::Mode mode) {
    switch (mode) {
    case ReSTIRDI::Mode::NoResampling: return "NoResampling";
    case ReSTIRDI::Mode::Temporal: return "Temporal";
    case ReSTIRDI::Mode::Spatial: return "Spatial";
    default: return "Spatiotemporal";
    }
}

const char* toString(ReSTIRDI::Visibility v) {
    switch (v) {
    case ReSTIRDI::Visibility::Full: return "Full";
    case ReSTIRDI::Visibility::VisCache: return "VisCache";
    case ReSTIRDI::Visibility::None: return "None";
    case ReSTIRDI::Visibility::Reuse: return "Reuse";
    case ReSTIRDI::Visibility::NeePlusPlus: return "NEE++";
    }
    return "?";
}

const char* toString(ReSTIRDI::BiasCorrection b) {
    switch (b) {
    case ReSTIRDI::BiasCorrection::Off: return "Off";
    case ReSTIRDI::BiasCorrection::Basic: return "Basic";
    case ReSTIRDI::BiasCorrection::RayTraced: return "RayTraced";
    default: return "Pairwise";
    }
}

template <typename T> T parseChoice(const Properties& props, const char* key, T defaultValue, std::initializer_list<T> choices) {
    std::string value = props.get<std::string>(key, toString(defaultValue));
    std::string names;
    for (T c : choices) {
        if (value == toString(c)) return c;
        names += std::string(names.empty() ? "" : ", ") + "\"" + toString(c) + "\"";
    }
    throwError(ReSTIRDI::kType, ": property '", key, "' must be one of ", names, ", got \"", value, "\"");
}

template <typename T> T parseRange(const Properties& props, const char* key, T defaultValue, T lo, T hi) {
    T value = props.get<T>(key, defaultValue);
    if (!(value >= lo && value <= hi)) // also rejects NaN
        throwError(ReSTIRDI::kType, ": property '", key, "' must be in [", lo, ", ", hi, "], got ", value);
    return value;
}

/// NEE++'s rule reads voxel-pair counts: the VisCache pass must key position × position at one
/// level, with fixed cells (no jitter, no distance LOD) and every count trusted. Anything else
/// would be a different rule, so it stops here naming the property.
void requireNeePlusPlusTable(const VisCacheBinding& binding) {
    const shader::VisCacheParams& p = binding.params;
    const char* wrong = binding.keyMode != shader::kModePosPos ? "keyMode \"PosPos\""
                        : p.levelCount != 1                   ? "levels 1"
                        : (p.flags & shader::kFlagJitter)      ? "jitter false"
                        : (p.flags & shader::kFlagDistanceLod) ? "distanceLod false"
                        : p.trustThreshold != 1                ? "trustThreshold 1"
                        : p.maxHistory != 255                  ? "maxHistory 255 (NEE++'s 8-bit counters)"
                                                               : nullptr;
    if (wrong)
        throwError(ReSTIRDI::kType, ": visibility \"NEE++\" keeps voxel-pair counts in the VisCache pass's table, which needs ", wrong,
                   " (scripts/graphs/ReSTIRDI_VisCache.py sets them up for visibility \"NEE++\")");
}

template <typename T> void setIfUsed(ComputeVars& vars, const char* name, const T& value) {
    if (vars.hasVariable(name)) vars.set(name, value);
}
} // namespace

std::shared_ptr<ReSTIRDI> ReSTIRDI::create(std::shared_ptr<Device> device, const Properties& props) {
    return std::shared_ptr<ReSTIRDI>(new ReSTIRDI(std::move(device), props));
}

ReSTIRDI::ReSTIRDI(std::shared_ptr<Device> device, const Properties& props) : RenderPass(std::move(device)) {
    mMode = parseChoice(props, "mode", Mode::Spatiotemporal,
                        {Mode::NoResampling, Mode::Temporal, Mode::Spatial, Mode::Spatiotemporal});
    std::string sampler = props.get<std::string>("lightSampler", toString(LightSamplerType::Power));
    try {
        mLightSampler = parseLightSamplerType(sampler);
    } catch (const Exception& e) {
        throwError(kType, ": property 'lightSampler': ", e.what());
    }
    mInitialLightSamples = uint32_t(parseRange<int64_t>(props, "initialLightSamples", 8, 1, 64));
    mInitialBrdfSamples = uint32_t(parseRange<int64_t>(props, "initialBrdfSamples", 1, 0, 1));
    mCandidateVisibility = props.get<bool>("candidateVisibility", true);
    mSameFrameSkip = props.get<bool>("sameFrameSkip", true);
    mBiasCorrection = parseChoice(props, "biasCorrection", BiasCorrection::Basic,
                                  {BiasCorrection::Off, BiasCorrection::Basic, BiasCorrection::RayTraced, BiasCorrection::Pairwise});
    mMaxHistoryLength = parseRange<double>(props, "maxHistoryLength", 20.0, 0.0, 1.0e6);
    mSpatialSamples = uint32_t(parseRange<int64_t>(props, "spatialSamples", 1, 1, kMaxSpatialSamples));
    mSpatialIterations = uint32_t(parseRange<int64_t>(props, "spatialIterations", 1, 1, kMaxSpatialIterations));
    mSpatialRadius = parseRange<double>(props, "spatialRadius", 30.0, 1.0, 1024.0);
    mDepthThreshold = parseRange<double>(props, "depthThreshold", 0.1, 0.0, 1.0e6);
    mNormalThreshold = parseRange<double>(props, "normalThreshold", 0.5, -1.0, 1.0);
    mSeed = props.get<uint32_t>("seed", 0);
    mVisibility = parseChoice(props, "visibility", Visibility::Full,
                              {Visibility::Full, Visibility::Reuse, Visibility::VisCache, Visibility::NeePlusPlus, Visibility::None});
    mFinalVisibilityMaxAge = uint32_t(parseRange<int64_t>(props, "finalVisibilityMaxAge", 4, 1, 255));
    mFinalVisibilityMaxDistance = parseRange<double>(props, "finalVisibilityMaxDistance", 16.0, 0.0, 1.0e6);
    mDiscardInvisibleSamples = props.get<bool>("discardInvisibleSamples", false);
    mCacheSelection = props.get<bool>("cacheSelection", false);
    mCachedCandidateVisibility = props.get<bool>("cachedCandidateVisibility", false);
    // The gated test keeps untested samples, which only the cache's final estimate (or a full
    // ray) may shade; the cache learns from both stages' rays.
    if (mCachedCandidateVisibility && !(mCandidateVisibility && mVisibility == Visibility::VisCache))
        throwError(kType, ": property 'cachedCandidateVisibility' gates the candidate test with the cache: it needs "
                          "'candidateVisibility' true and 'visibility' \"VisCache\" (got candidateVisibility ",
                   mCandidateVisibility ? "true" : "false", ", visibility \"", toString(mVisibility), "\")");
    props.warnUnknownKeys(kType);
    mStages = {Stage{"candidates", "RenderPasses/ReSTIRDI/InitialCandidates.comp", nullptr},
               Stage{"temporal", "RenderPasses/ReSTIRDI/TemporalResampling.comp", nullptr},
               Stage{"spatial", "RenderPasses/ReSTIRDI/SpatialResampling.comp", nullptr},
               Stage{"final", "RenderPasses/ReSTIRDI/FinalShading.comp", nullptr},
               Stage{kFinalTraceStage, "RenderPasses/ReSTIRDI/FinalTrace.comp", nullptr}};
    mCounters = Buffer::create(mDevice, 8 * sizeof(uint64_t), MemoryUsage::Readback);
}

Properties ReSTIRDI::getProperties() const {
    Properties p;
    p.set("mode", std::string(toString(mMode)));
    p.set("lightSampler", std::string(toString(mLightSampler)));
    p.set("initialLightSamples", mInitialLightSamples);
    p.set("initialBrdfSamples", mInitialBrdfSamples);
    p.set("candidateVisibility", mCandidateVisibility);
    p.set("cachedCandidateVisibility", mCachedCandidateVisibility);
    p.set("sameFrameSkip", mSameFrameSkip);
    p.set("biasCorrection", std::string(toString(mBiasCorrection)));
    p.set("maxHistoryLength", mMaxHistoryLength);
    p.set("spatialSamples", mSpatialSamples);
    p.set("spatialIterations", mSpatialIterations);
    p.set("spatialRadius", mSpatialRadius);
    p.set("depthThreshold", mDepthThreshold);
    p.set("normalThreshold", mNormalThreshold);
    p.set("seed", mSeed);
    p.set("visibility", std::string(toString(mVisibility)));
    p.set("finalVisibilityMaxAge", mFinalVisibilityMaxAge);
    p.set("finalVisibilityMaxDistance", mFinalVisibilityMaxDistance);
    p.set("discardInvisibleSamples", mDiscardInvisibleSamples);
    p.set("cacheSelection", mCacheSelection);
    return p;
}

RenderPassReflection ReSTIRDI::reflect(const CompileData& compileData) {
    RenderPassReflection r;
    addShadingInputs(r, compileData, kType);
    addRenderPassInputs(r, {kMotionVectorChannel});
    addRenderPassOutputs(r, kOutputChannels);
    return r;
}

void ReSTIRDI::setScene(RenderContext&, const std::shared_ptr<Scene>& scene) {
    mScene = scene;
    for (auto& stage : mStages) stage.pass = nullptr;
    mStageDefines.clear();
    mFrameCount = 0; // reservoirs of another scene mean nothing here
    if (scene) buildEmissiveInstanceMap();
}

void ReSTIRDI::buildEmissiveInstanceMap() {
    // A BRDF ray reports (instance, primitive); its light is the emissive range of that instance.
    // LightCollection lists each emissive instance's triangles contiguously in primitive order,
    // so one base index per instance is the whole map (checked here, not assumed).
    const auto& lights = *mScene->lights();
    const uint32_t instanceCount = uint32_t(mScene->data().instances.size());
    std::vector<uint32_t> base(std::max<uint32_t>(1, instanceCount), kNoLight);
    const uint32_t first = lights.punctualLightCount();
    for (uint32_t k = 0; k < lights.emissiveTriangleCount(); ++k) {
        uvec2 source = lights.emissiveTriangleSource(k); // (instance, triangle)
        if (source.x >= instanceCount) throwError(kType, ": emissive triangle ", k, " names instance ", source.x);
        if (base[source.x] == kNoLight) base[source.x] = first + k - source.y;
        if (base[source.x] + source.y != first + k)
            throwError(kType, ": the emissive triangles of instance ", source.x,
                       " are not one contiguous range in primitive order; BRDF candidates cannot find their light");
    }
    mEmissiveInstanceBase = Buffer::createFrom(mDevice, base);
}

void ReSTIRDI::allocateFrameResources(uvec2 dims) {
    if (dims == mDims && mInitialReservoirs) return;
    mDims = dims;
    const VkDeviceSize bytes = std::max<VkDeviceSize>(1, VkDeviceSize(dims.x) * dims.y) * kReservoirBytes;
    mInitialReservoirs = Buffer::create(mDevice, bytes);
    mTemporalReservoirs = Buffer::create(mDevice, bytes);
    for (auto& b : mFinalReservoirs) b = Buffer::create(mDevice, bytes);
    for (auto* t : {&mPrevPosW, &mPrevNormW, &mPrevFaceNormW, &mPrevViewW, &mPrevAlbedo})
        *t = Texture::create(mDevice, dims.x, dims.y, ResourceFormat::RGBA32Float);
    mFallbackInput = Texture::create(mDevice, dims.x, dims.y, ResourceFormat::RGBA32Float);
    mFrameCount = 0; // new buffers hold no history
}

void ReSTIRDI::bindStage(Stage& stage, const RenderData& renderData, uvec2 dims) {
    auto& vars = stage.pass->vars();
    mScene->bindShaderData(vars);
    bindChannels(vars, shadingInputChannels(), renderData, mFallbackInput);
    bindChannels(vars, {kMotionVectorChannel}, renderData, mFallbackInput);
    if (vars.hasVariable("gShadowRays")) vars.setTexture("gShadowRays", renderData["shadowRays"]);
    if (vars.hasVariable("gColor")) vars.setTexture("gColor", renderData["color"]);
    if (vars.hasVariable("gEmission")) vars.setTexture("gEmission", renderData["emission"]);
    if (vars.hasVariable("gVisCacheDebug")) vars.setTexture("gVisCacheDebug", renderData["visCacheDebug"]);
    if (mCacheTable) mCacheTable->bind(vars);
    const std::pair<const char*, std::shared_ptr<Texture>> history[] = {
        {"gPrevPosW", mPrevPosW}, {"gPrevNormW", mPrevNormW}, {"gPrevFaceNormW", mPrevFaceNormW},
        {"gPrevViewW", mPrevViewW}, {"gPrevAlbedo", mPrevAlbedo}};
    for (const auto& [name, tex] : history)
        if (vars.hasVariable(name)) vars.setTexture(name, tex);
    if (vars.hasVariable("ReSTIRDIEmissiveInstances")) vars.setBuffer("ReSTIRDIEmissiveInstances", mEmissiveInstanceBase);
    vars.setBuffer("ReSTIRDICounters", mCounters);
    setIfUsed(vars, "gFrameDim", dims);
    setIfUsed(vars, "gFrameIndex", uint32_t(renderData.getFrameIndex()));
    setIfUsed(vars, "gSeed", mSeed);
    setIfUsed(vars, "gInitialLightSamples", mInitialLightSamples);
    setIfUsed(vars, "gInitialBrdfSamples", mInitialBrdfSamples);
    setIfUsed(vars, "gCandidateVisibility", uint32_t(mCandidateVisibility ? 1 : 0));
    setIfUsed(vars, "gBiasCorrection", uint32_t(mBiasCorrection));
    setIfUsed(vars, "gMaxHistoryLength", float(mMaxHistoryLength));
    setIfUsed(vars, "gSpatialSamples", mSpatialSamples);
    setIfUsed(vars, "gSpatialRadius", float(mSpatialRadius));
    setIfUsed(vars, "gDepthThreshold", float(mDepthThreshold));
    setIfUsed(vars, "gNormalThreshold", float(mNormalThreshold));
    setIfUsed(vars, "gHistoryValid", uint32_t(mFrameCount > 0 ? 1 : 0));
    setIfUsed(vars, "gFinalVisibilityMaxAge", mFinalVisibilityMaxAge);
    setIfUsed(vars, "gFinalVisibilityMaxDistance", float(mFinalVisibilityMaxDistance));
    if (vars.hasVariable("gNeeGridOrigin")) {
        // NEE++'s grid: kNeePlusPlusGridSize voxels along each axis of the scene's bounds (a flat
        // axis gets voxels of the longest axis's size, so it is never divided by zero).
        vec3 lo = mScene->boundsMin(), extent = mScene->boundsMax() - lo;
        float floorExtent = std::max(std::max(extent.x, std::max(extent.y, extent.z)), 1e-30f);
        vec3 scale = float(kNeePlusPlusGridSize) / glm::max(extent, vec3(floorExtent / float(kNeePlusPlusGridSize)));
        vars.set("gNeeGridOrigin", vec4(lo, float(kNeePlusPlusGridSize)));
        vars.set("gNeeGridScale", vec4(scale, 0.0f));
    }
}

void ReSTIRDI::runStage(RenderContext& ctx, Stage& stage, uvec2 dims) {
    const std::string timer = std::string(kType) + "." + stage.name;
    ctx.beginTimer(timer);
    stage.pass->execute(ctx, dims.x, dims.y);
    ctx.endTimer(timer);
}

void ReSTIRDI::execute(RenderContext& ctx, const RenderData& renderData) {
    auto color = renderData["color"];
    if (!mScene) {
        ctx.clearTexture(*color, vec4(0.0f));
        if (auto rays = renderData["shadowRays"]) ctx.clearTextureUint(*rays, uvec4(0));
        return;
    }
    const uvec2 dims = renderData.getDefaultTextureDims();
    allocateFrameResources(dims);

    // Specialize to the scene's lights, the light sampler and the connected channels.
    DefineList defines = mScene->getDefines();
    defines["LIGHT_SAMPLER_POWER"] = mLightSampler == LightSamplerType::Power ? "1" : "0";
    defines["RESTIRDI_BRDF_CANDIDATES"] = mInitialBrdfSamples > 0 && mScene->emissiveTriangleCount() > 0 ? "1" : "0";
    for (auto& [k, v] : getValidResourceDefines(shadingInputChannels(), renderData)) defines[k] = v;
    for (auto& [k, v] : getValidResourceDefines({kMotionVectorChannel}, renderData)) defines[k] = v;
    for (auto& [k, v] : getValidResourceDefines(kOutputChannels, renderData)) defines[k] = v;

    // The cache is found through the graph's dictionary (the VisCache pass runs first, ordered
    // by an execution edge). Without it, visibility falls back to full shadow rays, said once.
    const bool tableVisibility = mVisibility == Visibility::VisCache || mVisibility == Visibility::NeePlusPlus;
    const bool wantsCache = tableVisibility || mCacheSelection;
    VisCacheBinding binding = renderData.getDictionary().getOr<VisCacheBinding>(kVisCacheDictionaryKey, VisCacheBinding{});
    if (wantsCache && !binding.table && !binding.fallback && !mWarnedNoCache) {
        logWarning(kType, " '", getName(), "': visibility '", toString(mVisibility), "'", mCacheSelection ? " with cacheSelection" : "",
                   " needs a VisCache pass in the graph (ordered before this pass by an execution edge); using full shadow rays");
        mWarnedNoCache = true;
    }
    // Where the VisCache pass fell back (a scene too small for the cache to pay), trace as Full.
    mCacheTable = wantsCache && !binding.fallback ? binding.table : nullptr;
    Visibility visibility = tableVisibility && !mCacheTable ? Visibility::Full : mVisibility;
    if (visibility == Visibility::NeePlusPlus) requireNeePlusPlusTable(binding);
    mFallback = wantsCache && binding.fallback;
    defines["RESTIRDI_VISIBILITY"] = std::to_string(uint32_t(visibility));
    // Without candidate visibility no reservoir is marked, so there is nothing to skip.
    defines["RESTIRDI_SAME_FRAME_SKIP"] = mSameFrameSkip && mCandidateVisibility ? "1" : "0";
    defines["RESTIRDI_DISCARD_INVISIBLE"] = mDiscardInvisibleSamples ? "1" : "0";
    defines["RESTIRDI_FINAL_WRITES_RESERVOIRS"] = mDiscardInvisibleSamples || visibility == Visibility::Reuse ? "1" : "0";
    defines["RESTIRDI_CACHE_SELECTION"] = mCacheSelection && mCacheTable ? "1" : "0";
    defines["RESTIRDI_CACHED_CANDIDATES"] = mCachedCandidateVisibility && visibility == Visibility::VisCache ? "1" : "0";
    defines["RESTIRDI_VISCACHE_KEY_MODE"] = std::to_string(binding.keyMode);
    defines["VISCACHE_STATISTICS"] = binding.statistics ? "1" : "0";
    defines["RESTIRDI_VISCACHE_TRACING"] = std::to_string(uint32_t(binding.tracing));
    const bool compacted = (visibility == Visibility::VisCache || visibility == Visibility::NeePlusPlus) &&
                           binding.tracing == VisCacheTracing::Compacted;
    if (defines != mStageDefines) {
        for (auto& stage : mStages)
            stage.pass = stage.name == kFinalTraceStage && !compacted ? nullptr : ComputePass::create(mDevice, stage.shaderFile, defines);
        mFinalTraceArgsPass = compacted ? ComputePass::create(mDevice, "RenderPasses/ReSTIRDI/FinalTraceArgs.comp", defines) : nullptr;
        mStageDefines = defines;
    }

    const bool temporal = mMode == Mode::Temporal || mMode == Mode::Spatiotemporal;
    const bool spatial = mMode == Mode::Spatial || mMode == Mode::Spatiotemporal;
    const auto& finalReservoirs = mFinalReservoirs[mFrameCount % 2];
    const auto& historyReservoirs = mFinalReservoirs[(mFrameCount + 1) % 2];

    ctx.clearBuffer(*mCounters, 0);
    // Each stage reads the previous stage's reservoirs and writes its own; the last one writes
    // this frame's final reservoirs, which the next frame's temporal reuse reads as history.
    Stage& candidates = mStages[kStageCandidates];
    bindStage(candidates, renderData, dims);
    candidates.pass->vars().setBuffer("ReservoirsOut", temporal || spatial ? mInitialReservoirs : finalReservoirs);
    runStage(ctx, candidates, dims);
    if (temporal) {
        Stage& stage = mStages[kStageTemporal];
        bindStage(stage, renderData, dims);
        stage.pass->vars().setBuffer("ReservoirsIn", mInitialReservoirs);
        stage.pass->vars().setBuffer("HistoryReservoirs", historyReservoirs);
        stage.pass->vars().setBuffer("ReservoirsOut", spatial ? mTemporalReservoirs : finalReservoirs);
        runStage(ctx, stage, dims);
    }
    if (spatial) {
        // Spatial-only mode may resample several times (RTXDI's spatialIterations), each pass
        // reading the last one's reservoirs; the initial and temporal buffers take turns.
        const uint32_t iterations = temporal ? 1 : mSpatialIterations;
        std::shared_ptr<Buffer> in = temporal ? mTemporalReservoirs : mInitialReservoirs;
        Stage& stage = mStages[kStageSpatial];
        for (uint32_t i = 0; i < iterations; ++i) {
            const bool last = i + 1 == iterations;
            std::shared_ptr<Buffer> out = last ? finalReservoirs : (in == mInitialReservoirs ? mTemporalReservoirs : mInitialReservoirs);
            bindStage(stage, renderData, dims);
            stage.pass->vars().setBuffer("ReservoirsIn", in);
            stage.pass->vars().setBuffer("ReservoirsOut", out);
            setIfUsed(stage.pass->vars(), "gSpatialIteration", i);
            runStage(ctx, stage, dims);
            in = out;
        }
    }
    Stage& shading = mStages[kStageFinal];
    bindStage(shading, renderData, dims);
    shading.pass->vars().setBuffer("ReservoirsIn", finalReservoirs);
    if (compacted) {
        // FinalShading appends the rays it decides to trace; FinalTrace traces exactly those.
        const VkDeviceSize queueBytes = std::max<VkDeviceSize>(1, VkDeviceSize(dims.x) * dims.y) * kFinalTraceRequestBytes;
        if (!mFinalTraceQueue || mFinalTraceQueue->size() < queueBytes) mFinalTraceQueue = Buffer::create(mDevice, queueBytes);
        if (!mFinalTraceArgs) mFinalTraceArgs = Buffer::create(mDevice, 4 * sizeof(uint32_t));
        ctx.clearBuffer(*mFinalTraceArgs, 0);
        shading.pass->vars().setBuffer("FinalTraceQueue", mFinalTraceQueue);
        shading.pass->vars().setBuffer("FinalTraceArgs", mFinalTraceArgs);
    }
    runStage(ctx, shading, dims);
    if (compacted) {
        Stage& trace = mStages[kStageFinalTrace];
        bindStage(trace, renderData, dims);
        trace.pass->vars().setBuffer("FinalTraceQueue", mFinalTraceQueue);
        trace.pass->vars().setBuffer("FinalTraceArgs", mFinalTraceArgs);
        if (mDiscardInvisibleSamples) trace.pass->vars().setBuffer("ReservoirsIn", finalReservoirs);
        const std::string timer = std::string(kType) + "." + trace.name;
        ctx.beginTimer(timer);
        mFinalTraceArgsPass->vars().setBuffer("FinalTraceArgs", mFinalTraceArgs);
        mFinalTraceArgsPass->execute(ctx, 1);
        trace.pass->executeIndirect(ctx, mFinalTraceArgs);
        ctx.endTimer(timer);
    }
    ++mFrameCount;
    mExecuted = true;
}

void ReSTIRDI::endFrame(RenderContext&) {
    if (!mExecuted) return;
    auto counts = mCounters->read<uint64_t>(kCounterCount);
    for (uint32_t i = 0; i < kCounterCount; ++i) mLastCounts[i] = counts[i];
    mExecuted = false;
}

PassStatistics ReSTIRDI::getStatistics() const {
    const double candidates = double(mLastCounts[kCandidates]), temporal = double(mLastCounts[kTemporal]),
                 spatial = double(mLastCounts[kSpatial]), final = double(mLastCounts[kFinal]);
    return {{"shadowRays", candidates + temporal + spatial + final},
            {"shadowRays.candidates", candidates},
            {"shadowRays.temporal", temporal},
            {"shadowRays.spatial", spatial},
            {"shadowRays.final", final},
            {"brdfRays", double(mLastCounts[kBrdfRays])},
            {"sameFrameSkips", double(mLastCounts[kSameFrameSkips])},
            {"reusedVisibility", double(mLastCounts[kReusedVisibility])},
            {"cacheFallback", mFallback ? 1.0 : 0.0}};
}

} // namespace viscache

VISCACHE_PLUGIN_EXPORT void registerPlugin(viscache::PluginRegistry& registry) {
    registry.registerPass(viscache::ReSTIRDI::kType, viscache::ReSTIRDI::kDesc,
                          [](std::shared_ptr<viscache::Device> d, const viscache::Properties& p) { return viscache::ReSTIRDI::create(d, p); });
}
