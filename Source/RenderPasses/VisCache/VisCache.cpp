#include "RenderPasses/VisCache/VisCache.h"
#include "Core/Log.h"
#include "RenderGraph/PluginRegistry.h"
#include "Scene/Scene.h"

namespace viscache {

namespace {

using namespace shader;

/// Counters the VisCache pass's own decay sweep maintains: reported with statistics off too.
bool isDecayCounter(uint32_t counter) { return counter == kStatDecayed || counter == kStatDecayCleared; }

} // namespace

std::shared_ptr<VisCache> VisCache::create(std::shared_ptr<Device> device, const Properties& props) {
    return std::shared_ptr<VisCache>(new VisCache(std::move(device), props));
}

VisCache::VisCache(std::shared_ptr<Device> device, const Properties& props)
    : RenderPass(std::move(device)), mOptions(visCacheOptionTable().parse(props)) {
    mOptions.validate();
    props.warnUnknownKeys(kType);
}

Properties VisCache::getProperties() const { return visCacheOptionTable().write(mOptions); }

RenderPassReflection VisCache::reflect(const CompileData&) {
    // The table is not a texture: it reaches consumers through the dictionary, and the graph
    // orders them after this pass by execution edges.
    return {};
}

void VisCache::setScene(RenderContext&, const std::shared_ptr<Scene>& scene) {
    mScene = scene;
    mClearPending = true; // predictions of another scene are meaningless here
    // A deterministic decision (the scene's size, never a timer), so images stay reproducible.
    mFallback = mOptions.fallback && scene && scene->triangleCount() < mOptions.fallbackTriangles &&
                scene->boxCrossings() < mOptions.fallbackBoxCrossings;
    if (mFallback) {
        mTable = nullptr; // its memory is not needed; a larger scene later makes a new one
        mFrameCounters.fill(0);
        mTotalCounters.fill(0);
    }
    if (mFallback)
        logInfo(kType, ": the scene has ", scene->triangleCount(), " triangles (fewer than fallbackTriangles = ",
                mOptions.fallbackTriangles, ") and a random line crosses ", scene->boxCrossings(), " of their boxes (fewer than fallbackBoxCrossings = ",
                mOptions.fallbackBoxCrossings, "): its shadow rays cost less than caching them, so every final ray is traced "
                "(statistics: fallback = 1)");
    mFramesSinceMotion = UINT32_MAX;
}

void VisCache::createTable(uvec2 frameDims) {
    uint64_t entries = mOptions.capacity ? mOptions.capacity : defaultEntryCount(frameDims, mOptions.levels);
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
        binding.keyMode = mOptions.keyMode;
        binding.fallback = true;
        renderData.getDictionary().set(kVisCacheDictionaryKey, binding);
        return;
    }
    uvec2 dims = renderData.getDefaultTextureDims();
    // The default capacity follows the frame size; an explicit capacity does not.
    if (!mTable || (mOptions.capacity == 0 && dims != mTableFrameDims)) createTable(dims);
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
    mTable->setParams(makeShaderParams(mOptions, view, mTable->bucketCount(), mOptions.seed, uint32_t(renderData.getFrameIndex())));

    // After geometry moved, sweep fast for a while so stale predictions age out quickly; the
    // estimator stays unbiased meanwhile (stale µ only costs variance).
    uint32_t period = mOptions.decayPeriod;
    if (mFramesSinceMotion < 2 * mMovedDecayPeriod) period = period ? std::min(period, mMovedDecayPeriod) : mMovedDecayPeriod;
    if (mFramesSinceMotion != UINT32_MAX) ++mFramesSinceMotion;
    mTable->decay(ctx, renderData.getFrameIndex(), period);

    renderData.getDictionary().set(kVisCacheDictionaryKey, VisCacheBinding{mTable, mTable->params(), mOptions.keyMode,
                                                                            mOptions.statistics, mFallback});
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
    s["statistics"] = mOptions.statistics ? 1.0 : 0.0;
    s["fallback"] = mFallback ? 1.0 : 0.0;
    for (uint32_t i = 0; i < kStatCounterCount; ++i) {
        // Without `statistics` the consumers count nothing: no zeros that would read as "no lookups".
        if (!mOptions.statistics && !isDecayCounter(i)) continue;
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
