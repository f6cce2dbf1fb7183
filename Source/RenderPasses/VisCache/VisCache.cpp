#include "RenderPasses/VisCache/VisCache.h"
#include "Core/Log.h"
#include "RenderGraph/PluginRegistry.h"
#include "Scene/Scene.h"

namespace viscache {

namespace {

using namespace shader;

/// An ablation switch: property name, flag bit, what it does (docs/USAGE.md mirrors this).
struct FlagProperty {
    const char* name;
    uint32_t bit;
};
const FlagProperty kFlagProperties[] = {
    {"jitter", kFlagJitter},
    {"distanceLod", kFlagDistanceLod},
    {"varianceGatedWrites", kFlagVarianceGatedWrites},
    {"subgroupCombining", kFlagSubgroupCombine},
    {"eviction", kFlagEviction},
    {"distanceMonotonicity", kFlagMonotonicity},
    {"fixedProbability", kFlagFixedProbability},
};

uint32_t parseKeyMode(const std::string& name) {
    if (name == "PosNormDirDist") return kModePosNormDirDist;
    if (name == "PosPos") return kModePosPos;
    throwError(VisCache::kType, ": property 'keyMode' must be \"PosNormDirDist\" or \"PosPos\", got \"", name, "\"");
}

const char* keyModeName(uint32_t mode) { return mode == kModePosPos ? "PosPos" : "PosNormDirDist"; }

const char* tracingName(VisCacheTracing t) {
    return t == VisCacheTracing::PerLane ? "PerLane" : t == VisCacheTracing::Subgroup ? "Subgroup" : "Compacted";
}

VisCacheTracing parseTracing(const std::string& name) {
    for (VisCacheTracing t : {VisCacheTracing::PerLane, VisCacheTracing::Subgroup, VisCacheTracing::Compacted})
        if (name == tracingName(t)) return t;
    throwError(VisCache::kType, ": property 'tracing' must be \"PerLane\", \"Subgroup\" or \"Compacted\", got \"", name, "\"");
}

/// Counters the VisCache pass's own decay sweep maintains: reported with statistics off too.
bool isDecayCounter(uint32_t counter) { return counter == kStatDecayed || counter == kStatDecayCleared; }


} // namespace

std::shared_ptr<VisCache> VisCache::create(std::shared_ptr<Device> device, const Properties& props) {
    return std::shared_ptr<VisCache>(new VisCache(std::move(device), props));
}

VisCache::VisCache(std::shared_ptr<Device> device, const Properties& props) : RenderPass(std::move(device)) {
    VisCacheConfig c;
    c.levels = props.get<uint32_t>("levels", c.levels);
    c.cellPixels = props.get<float>("cellPixels", c.cellPixels);
    c.varThreshold = props.get<float>("varThreshold", c.varThreshold);
    c.pMin = props.get<float>("pMin", c.pMin);
    c.fireflyBudget = props.get<float>("fireflyBudget", c.fireflyBudget);
    c.muMin = props.get<float>("muMin", c.muMin);
    c.trustThreshold = props.get<uint32_t>("trustThreshold", c.trustThreshold);
    c.maxHistory = props.get<uint32_t>("maxHistory", c.maxHistory);
    c.refineVariance = props.get<float>("refineVariance", c.refineVariance);
    c.dirResolution = props.get<uint32_t>("dirResolution", c.dirResolution);
    c.normalResolution = props.get<uint32_t>("normalResolution", c.normalResolution);
    c.distanceBinsPerOctave = props.get<uint32_t>("distanceBinsPerOctave", c.distanceBinsPerOctave);
    c.maxMonotoneBins = props.get<uint32_t>("maxMonotoneBins", c.maxMonotoneBins);
    c.flags = 0;
    for (const auto& f : kFlagProperties)
        if (props.get<bool>(f.name, (kDefaultFlags & f.bit) != 0)) c.flags |= f.bit;
    c.validate();
    mConfig = c;
    mDecayPeriod = props.get<uint32_t>("decayPeriod", 0);
    mCapacityEntries = props.get<uint64_t>("capacity", 0);
    mKeyMode = parseKeyMode(props.get<std::string>("keyMode", "PosNormDirDist"));
    mSeed = props.get<uint32_t>("seed", 0);
    mStatistics = props.get<bool>("statistics", false);
    mTracing = parseTracing(props.get<std::string>("tracing", tracingName(mTracing)));
    mFallbackEnabled = props.get<bool>("fallback", mFallbackEnabled);
    mFallbackTriangles = props.get<uint64_t>("fallbackTriangles", mFallbackTriangles);
    mFallbackBoxCrossings = props.get<double>("fallbackBoxCrossings", mFallbackBoxCrossings);
    if (!(mFallbackBoxCrossings >= 0.0 && mFallbackBoxCrossings <= 1e30))
        throwError(kType, ": property 'fallbackBoxCrossings' must be a number >= 0, got ", mFallbackBoxCrossings);
    props.warnUnknownKeys(kType);
}

Properties VisCache::getProperties() const {
    Properties p;
    p.set("levels", mConfig.levels);
    p.set("cellPixels", mConfig.cellPixels);
    p.set("varThreshold", mConfig.varThreshold);
    p.set("pMin", mConfig.pMin);
    p.set("fireflyBudget", mConfig.fireflyBudget);
    p.set("muMin", mConfig.muMin);
    p.set("trustThreshold", mConfig.trustThreshold);
    p.set("maxHistory", mConfig.maxHistory);
    p.set("refineVariance", mConfig.refineVariance);
    p.set("dirResolution", mConfig.dirResolution);
    p.set("normalResolution", mConfig.normalResolution);
    p.set("distanceBinsPerOctave", mConfig.distanceBinsPerOctave);
    p.set("maxMonotoneBins", mConfig.maxMonotoneBins);
    for (const auto& f : kFlagProperties) p.set(f.name, (mConfig.flags & f.bit) != 0);
    p.set("decayPeriod", mDecayPeriod);
    p.set("capacity", mCapacityEntries);
    p.set("keyMode", keyModeName(mKeyMode));
    p.set("seed", mSeed);
    p.set("statistics", mStatistics);
    p.set("tracing", std::string(tracingName(mTracing)));
    p.set("fallback", mFallbackEnabled);
    p.set("fallbackTriangles", mFallbackTriangles);
    p.set("fallbackBoxCrossings", mFallbackBoxCrossings);
    return p;
}

RenderPassReflection VisCache::reflect(const CompileData&) {
    // The table is not a texture: it reaches consumers through the dictionary, and the graph
    // orders them after this pass by execution edges.
    return {};
}

void VisCache::setScene(RenderContext&, const std::shared_ptr<Scene>& scene) {
    mScene = scene;
    mClearPending = true; // predictions of another scene are meaningless here
    // A deterministic decision (the scene's size, never a timer), so images stay reproducible.
    mFallback = mFallbackEnabled && scene && scene->triangleCount() < mFallbackTriangles &&
                scene->boxCrossings() < mFallbackBoxCrossings;
    if (mFallback) {
        mTable = nullptr; // its memory is not needed; a larger scene later makes a new one
        mFrameCounters.fill(0);
        mTotalCounters.fill(0);
    }
    if (mFallback)
        logInfo(kType, ": the scene has ", scene->triangleCount(), " triangles (fewer than fallbackTriangles = ", mFallbackTriangles,
                ") and a random line crosses ", scene->boxCrossings(), " of their boxes (fewer than fallbackBoxCrossings = ",
                mFallbackBoxCrossings, "): its shadow rays cost less than caching them, so every final ray is traced "
                "(statistics: fallback = 1)");
    mFramesSinceMotion = UINT32_MAX;
}

void VisCache::createTable(uvec2 frameDims) {
    uint64_t entries = mCapacityEntries ? mCapacityEntries : defaultEntryCount(frameDims, mConfig.levels);
    mTable = VisCacheTable::create(mDevice, entries);
    mTableFrameDims = frameDims;
    mClearPending = false;
    mTotalCounters.fill(0);
    logInfo(kType, ": table of ", mTable->entryCount(), " entries (", mTable->sizeBytes(), " bytes, ", mTable->bucketCount(),
            " buckets of ", kBucketSize, ")");
}

void VisCache::execute(RenderContext& ctx, const RenderData& renderData) {
    if (mFallback) {
        // Nothing to keep: no table, no decay, no counters; consumers trace every ray.
        VisCacheBinding binding{};
        binding.keyMode = mKeyMode;
        binding.fallback = true;
        renderData.getDictionary().set(kVisCacheDictionaryKey, binding);
        return;
    }
    uvec2 dims = renderData.getDefaultTextureDims();
    // The default capacity follows the frame size; an explicit capacity does not.
    if (!mTable || (mCapacityEntries == 0 && dims != mTableFrameDims)) createTable(dims);
    if (mClearPending) {
        mTable->clear(ctx);
        mTotalCounters.fill(0);
        mClearPending = false;
    } else {
        mTable->clearCounters(ctx);
    }

    VisCacheView view;
    if (mScene) {
        const Camera& cam = mScene->camera();
        view.cameraPosW = cam.position;
        view.verticalFovRadians = cam.verticalFovRadians;
        view.referenceDistance = mScene->sceneRadius();
        view.gridOriginW = mScene->boundsMin();
        if (mScene->lastUpdateFlags().geometryMoved) mFramesSinceMotion = 0;
    }
    view.heightPixels = dims.y;
    mTable->setParams(makeShaderParams(mConfig, view, mTable->bucketCount(), mSeed, uint32_t(renderData.getFrameIndex())));

    // After geometry moved, sweep fast for a while so stale predictions age out quickly; the
    // estimator stays unbiased meanwhile (stale µ only costs variance).
    uint32_t period = mDecayPeriod;
    if (mFramesSinceMotion < 2 * mMovedDecayPeriod) period = period ? std::min(period, mMovedDecayPeriod) : mMovedDecayPeriod;
    if (mFramesSinceMotion != UINT32_MAX) ++mFramesSinceMotion;
    mTable->decay(ctx, renderData.getFrameIndex(), period);

    renderData.getDictionary().set(kVisCacheDictionaryKey, VisCacheBinding{mTable, mTable->params(), mKeyMode, mStatistics, mTracing, mFallback});
    mExecuted = true;
}

void VisCache::endFrame(RenderContext&) {
    if (!mExecuted || !mTable) return;
    // The counters live in host-visible memory and the frame has completed: reading them does
    // not stall anything.
    mFrameCounters = mTable->readCounters();
    for (uint32_t i = 0; i < kStatCounterCount; ++i) mTotalCounters[i] += mFrameCounters[i];
    mExecuted = false;
}

PassStatistics VisCache::getStatistics() const {
    PassStatistics s;
    s["statistics"] = mStatistics ? 1.0 : 0.0;
    s["fallback"] = mFallback ? 1.0 : 0.0;
    for (uint32_t i = 0; i < kStatCounterCount; ++i) {
        // Without `statistics` the consumers count nothing: no zeros that would read as "no lookups".
        if (!mStatistics && !isDecayCounter(i)) continue;
        s[visCacheCounterName(i)] = double(mFrameCounters[i]);
        s[std::string("total.") + visCacheCounterName(i)] = double(mTotalCounters[i]);
    }
    if (mTable) {
        s["tableBytes"] = double(mTable->sizeBytes());
        s["tableEntries"] = double(mTable->entryCount());
    }
    return s;
}

} // namespace viscache

VISCACHE_REGISTER_PASS(viscache::VisCache)
