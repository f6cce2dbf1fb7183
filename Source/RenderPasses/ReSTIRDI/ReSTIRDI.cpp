#include "RenderPasses/ReSTIRDI/ReSTIRDI.h"
#include "Core/Log.h"
#include "RenderGraph/PluginRegistry.h"
#include "Scene/Scene.h"
#include "RenderPasses/Common/ShadingInputs.h"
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

static_assert(ReSTIRDIOptions::kMaxCacheLevels == shader::kMaxLevels, "cacheSelectionLevels' range is the cache's level count");

// Reservoir in Shaders/RenderPasses/ReSTIRDI/Reservoir.glsl (std430).
constexpr VkDeviceSize kReservoirBytes = 32;
constexpr uint32_t kNoLight = 0xffffffffu;

enum StageIndex : size_t { kStageCandidates = 0, kStageTemporal, kStageSpatial, kStageFinal, kStageFinalTrace };
constexpr const char* kFinalTraceStage = "finalTrace";
// FinalTraceRequest in Shaders/RenderPasses/ReSTIRDI/VisCacheHooks.glsl (std430: seven 16-byte vectors).
constexpr VkDeviceSize kFinalTraceRequestBytes = 112;

/// The script's name of an enumerated option's current value (the table's), for messages.
std::string optionText(const ReSTIRDIOptions& o, const char* key) { return reSTIRDIOptionTable().write(o).toJson().at(key).get<std::string>(); }

template <typename T> void setIfUsed(ComputeVars& vars, const char* name, const T& value) {
    if (vars.hasVariable(name)) vars.set(name, value);
}
} // namespace

std::shared_ptr<ReSTIRDI> ReSTIRDI::create(std::shared_ptr<Device> device, const Properties& props) {
    return std::shared_ptr<ReSTIRDI>(new ReSTIRDI(std::move(device), props));
}

ReSTIRDI::ReSTIRDI(std::shared_ptr<Device> device, const Properties& props)
    : RenderPass(std::move(device)), mOptions(reSTIRDIOptionTable().parse(props)) {
    // The gated test keeps untested samples, which only the cache's final estimate (or a full
    // ray) may shade; the cache learns from both stages' rays.
    if (mOptions.cachedCandidateVisibility && !(mOptions.candidateVisibility && visibilityRules()[mOptions.visibility].cacheEstimator))
        throwError(kType, ": property 'cachedCandidateVisibility' gates the candidate test with the cache: it needs "
                          "'candidateVisibility' true and 'visibility' \"VisCache\" (got candidateVisibility ",
                   mOptions.candidateVisibility ? "true" : "false", ", visibility \"", optionText(mOptions, "visibility"), "\")");
    props.warnUnknownKeys(kType);
    mStages = {Stage{"candidates", "RenderPasses/ReSTIRDI/InitialCandidates.comp", nullptr},
               Stage{"temporal", "RenderPasses/ReSTIRDI/TemporalResampling.comp", nullptr},
               Stage{"spatial", "RenderPasses/ReSTIRDI/SpatialResampling.comp", nullptr},
               Stage{"final", "RenderPasses/ReSTIRDI/FinalShading.comp", nullptr},
               Stage{kFinalTraceStage, "RenderPasses/ReSTIRDI/FinalTrace.comp", nullptr}};
    mCounters = Buffer::create(mDevice, shader::kCounterCount * sizeof(uint64_t), MemoryUsage::Readback);
}

Properties ReSTIRDI::getProperties() const { return reSTIRDIOptionTable().write(mOptions); }

RenderPassReflection ReSTIRDI::reflect(const CompileData& compileData) {
    RenderPassReflection r;
    addShadingInputs(r, compileData, kType);
    addRenderPassInputs(r, {kMotionVectorChannel});
    addRenderPassOutputs(r, kOutputChannels);
    return r;
}

void ReSTIRDI::setScene(RenderContext&, const std::shared_ptr<Scene>& scene) {
    mScene = scene;
    // The stages' programs stay: specializeStages rebuilds them where the new scene's defines
    // differ (its lights, textures, ...), and every resource they read is bound again each frame
    // (bindStage). A scene set again, as each independent run of the tests does, then costs no
    // pipeline compile.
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
    reSTIRDIOptionTable().bind(mOptions, vars);
    setIfUsed(vars, "gHistoryValid", uint32_t(mFrameCount > 0 ? 1 : 0));
    if (mRule && mRule->bind) mRule->bind(vars, *mScene);
}

void ReSTIRDI::runStage(RenderContext& ctx, Stage& stage, uvec2 dims) {
    const std::string timer = std::string(kType) + "." + stage.name;
    ctx.beginTimer(timer);
    stage.pass->execute(ctx, dims.x, dims.y);
    ctx.endTimer(timer);
}

bool ReSTIRDI::specializeStages(const RenderData& renderData) {
    // Specialize to the scene's lights, the light sampler and the connected channels.
    DefineList defines = mScene->getDefines();
    defines["LIGHT_SAMPLER_POWER"] = mOptions.lightSampler == LightSamplerType::Power ? "1" : "0";
    defines["RESTIRDI_OPTION_UNIFORMS"] = reSTIRDIOptionTable().uniformDeclarations(); // in ReSTIRDIParams
    defines["RESTIRDI_BRDF_CANDIDATES"] = mOptions.initialBrdfSamples > 0 && mScene->emissiveTriangleCount() > 0 ? "1" : "0";
    for (auto& [k, v] : getValidResourceDefines(shadingInputChannels(), renderData)) defines[k] = v;
    for (auto& [k, v] : getValidResourceDefines({kMotionVectorChannel}, renderData)) defines[k] = v;
    for (auto& [k, v] : getValidResourceDefines(kOutputChannels, renderData)) defines[k] = v;

    // The cache is found through the graph's dictionary (the VisCache pass runs first, ordered
    // by an execution edge). Without it, visibility falls back to full shadow rays, said once.
    const VisibilityRule& chosen = visibilityRules()[mOptions.visibility];
    const bool wantsCache = chosen.readsTable || mOptions.cacheSelection;
    VisCacheBinding binding = renderData.getDictionary().getOr<VisCacheBinding>(kVisCacheDictionaryKey, VisCacheBinding{});
    if (wantsCache && !binding.table && !binding.fallback && !mWarnedNoCache) {
        logWarning(kType, " '", getName(), "': visibility '", chosen.name, "'", mOptions.cacheSelection ? " with cacheSelection" : "",
                   " needs a VisCache pass in the graph (ordered before this pass by an execution edge); using full shadow rays");
        mWarnedNoCache = true;
    }
    // Where the VisCache pass fell back (a scene too small for the cache to pay), trace as Full.
    mCacheTable = wantsCache && !binding.fallback ? binding.table : nullptr;
    mRule = chosen.readsTable && !mCacheTable ? &visibilityRules().front() : &chosen;
    if (mRule->checkTable) mRule->checkTable(binding);
    mFallback = wantsCache && binding.fallback;
    defines["RESTIRDI_VISIBILITY_RULE_FILE"] = mRule->shaderFile; // FinalVisibility.glsl includes it
    defines["RESTIRDI_TABLE_FINAL_VISIBILITY"] = mRule->readsTable ? "1" : "0";
    // Without candidate visibility no reservoir is marked, so there is nothing to skip.
    defines["RESTIRDI_SAME_FRAME_SKIP"] = mOptions.sameFrameSkip && mOptions.candidateVisibility ? "1" : "0";
    defines["RESTIRDI_DISCARD_INVISIBLE"] = mOptions.discardInvisibleSamples ? "1" : "0";
    defines["RESTIRDI_FINAL_WRITES_RESERVOIRS"] = mOptions.discardInvisibleSamples || mRule->writesReservoirs ? "1" : "0";
    defines["RESTIRDI_CACHE_SELECTION"] = mOptions.cacheSelection && mCacheTable ? "1" : "0";
    defines["RESTIRDI_CACHED_CANDIDATES"] = mOptions.cachedCandidateVisibility && mRule->cacheEstimator ? "1" : "0";
    defines["RESTIRDI_VISCACHE_KEY_MODE"] = std::to_string(binding.keyMode);
    defines["VISCACHE_STATISTICS"] = binding.statistics ? "1" : "0";
    defines["RESTIRDI_VISCACHE_TRACING"] = std::to_string(uint32_t(mOptions.cacheTracing));
    const bool compacted = mRule->readsTable && mOptions.cacheTracing == ReSTIRDIOptions::CacheTracing::Compacted;
    if (defines != mStageDefines) {
        for (auto& stage : mStages)
            stage.pass = stage.name == kFinalTraceStage && !compacted ? nullptr : ComputePass::create(mDevice, stage.shaderFile, defines);
        mFinalTraceArgsPass = compacted ? ComputePass::create(mDevice, "RenderPasses/ReSTIRDI/FinalTraceArgs.comp", defines) : nullptr;
        mStageDefines = defines;
    }
    return compacted;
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
    const bool compacted = specializeStages(renderData);

    const bool temporal = mOptions.mode == Mode::Temporal || mOptions.mode == Mode::Spatiotemporal;
    const bool spatial = mOptions.mode == Mode::Spatial || mOptions.mode == Mode::Spatiotemporal;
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
    if (spatial) runSpatialStages(ctx, renderData, dims, temporal ? 1 : mOptions.spatialIterations,
                                  temporal ? mTemporalReservoirs : mInitialReservoirs, finalReservoirs);
    runFinalStages(ctx, renderData, dims, finalReservoirs, compacted);
    ++mFrameCount;
    mExecuted = true;
}

void ReSTIRDI::runSpatialStages(RenderContext& ctx, const RenderData& renderData, uvec2 dims, uint32_t iterations,
                                std::shared_ptr<Buffer> in, const std::shared_ptr<Buffer>& finalReservoirs) {
    // Spatial-only mode may resample several times (RTXDI's spatialIterations), each pass
    // reading the last one's reservoirs; the initial and temporal buffers take turns.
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

void ReSTIRDI::runFinalStages(RenderContext& ctx, const RenderData& renderData, uvec2 dims, const std::shared_ptr<Buffer>& finalReservoirs,
                              bool compacted) {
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
    if (!compacted) return;
    Stage& trace = mStages[kStageFinalTrace];
    bindStage(trace, renderData, dims);
    trace.pass->vars().setBuffer("FinalTraceQueue", mFinalTraceQueue);
    trace.pass->vars().setBuffer("FinalTraceArgs", mFinalTraceArgs);
    if (mOptions.discardInvisibleSamples) trace.pass->vars().setBuffer("ReservoirsIn", finalReservoirs);
    const std::string timer = std::string(kType) + "." + trace.name;
    ctx.beginTimer(timer);
    mFinalTraceArgsPass->vars().setBuffer("FinalTraceArgs", mFinalTraceArgs);
    mFinalTraceArgsPass->execute(ctx, 1);
    trace.pass->executeIndirect(ctx, mFinalTraceArgs);
    ctx.endTimer(timer);
}

void ReSTIRDI::endFrame(RenderContext&) {
    if (!mExecuted) return;
    auto counts = mCounters->read<uint64_t>(shader::kCounterCount);
    for (uint32_t i = 0; i < shader::kCounterCount; ++i) mLastCounts[i] = counts[i];
    mExecuted = false;
}

PassStatistics ReSTIRDI::getStatistics() const {
    using namespace shader;
    const double candidates = double(mLastCounts[kCounterCandidates]), temporal = double(mLastCounts[kCounterTemporal]),
                 spatial = double(mLastCounts[kCounterSpatial]), final = double(mLastCounts[kCounterFinal]);
    return {{"shadowRays", candidates + temporal + spatial + final},
            {"shadowRays.candidates", candidates},
            {"shadowRays.temporal", temporal},
            {"shadowRays.spatial", spatial},
            {"shadowRays.final", final},
            {"brdfRays", double(mLastCounts[kCounterBrdfRays])},
            {"sameFrameSkips", double(mLastCounts[kCounterSameFrameSkips])},
            {"reusedVisibility", double(mLastCounts[kCounterReusedVisibility])},
            {"nonFiniteValues", double(mLastCounts[kCounterNonFinite])},
            {"cacheFallback", mFallback ? 1.0 : 0.0}};
}

} // namespace viscache

VISCACHE_REGISTER_PASS(viscache::ReSTIRDI)
