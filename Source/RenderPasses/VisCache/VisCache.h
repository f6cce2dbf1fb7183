#pragma once
#include "RenderGraph/RenderPassHelpers.h"
#include "VisCache/VisCacheConfig.h"
#include "VisCache/VisCacheTable.h"
#include <memory>
#include <string>

namespace viscache {


/// The visibility cache as a render pass: owns the multilevel hash table (8-byte entries),
/// its parameters (cell sizes from the camera's pixel footprint, re-derived every frame), the
/// decay sweep, and the statistics read-back; publishes the table to the graph's dictionary.
/// It renders nothing itself. Properties: see docs/USAGE.md, "VisCache".
class VisCache : public RenderPass {
public:
    static constexpr const char* kType = "VisCache";
    static constexpr const char* kDesc = "Multilevel spatial hash cache of shadow-ray visibility (owner of the table)";
    /// Below this many triangles a shadow ray costs less than the cache's work for it (measured
    /// on lavapipe: docs/DESIGN.md, "What the cache costs"), so by default the pass falls back
    /// to tracing every ray.
    static constexpr uint64_t kDefaultFallbackTriangles = 16384;
    /// ... unless its triangles overlap so much that a random line crosses this many of their
    /// bounding boxes (meanBoxCrossings in Scene.h): there rays are dear however few the
    /// triangles (Gratings: 2,140 triangles, 19.5 crossings, the cache pays; every other small
    /// benchmark scene has 1.7-5.4 and the cache loses or breaks even).
    static constexpr double kDefaultFallbackBoxCrossings = 10.0;

    static std::shared_ptr<VisCache> create(std::shared_ptr<Device> device, const Properties& props);
    void setProperties(const Properties& props) override { remakeFrom<VisCache>(props); }

    RenderPassReflection reflect(const CompileData& compileData) override;
    void execute(RenderContext& ctx, const RenderData& renderData) override;
    void setScene(RenderContext& ctx, const std::shared_ptr<Scene>& scene) override;
    void endFrame(RenderContext& ctx) override;
    Properties getProperties() const override;
    PassStatistics getStatistics() const override;

    const VisCacheConfig& config() const { return mConfig; }
    std::shared_ptr<VisCacheTable> table() const { return mTable; }

private:
    VisCache(std::shared_ptr<Device> device, const Properties& props);
    void createTable(uvec2 frameDims);

    VisCacheConfig mConfig;
    uint32_t mDecayPeriod = 0;        ///< frames per full decay sweep (0 = off)
    uint32_t mMovedDecayPeriod = 8;   ///< faster sweep for a while after geometry moved
    uint64_t mCapacityEntries = 0;    ///< 0 = defaultEntryCount(frame, levels)
    uint32_t mKeyMode = shader::kModePosNormDirDist;
    uint32_t mSeed = 0;
    bool mStatistics = false;         ///< consumers count (VISCACHE_STATISTICS); off: only the decay sweep counts
    VisCacheTracing mTracing = VisCacheTracing::Compacted;
    bool mFallbackEnabled = true;     ///< trace everything where the scene is small and uncluttered
    uint64_t mFallbackTriangles = kDefaultFallbackTriangles;
    double mFallbackBoxCrossings = kDefaultFallbackBoxCrossings;
    bool mFallback = false;           ///< in effect for the current scene
    std::shared_ptr<Scene> mScene;
    std::shared_ptr<VisCacheTable> mTable;
    uvec2 mTableFrameDims{0, 0};
    bool mClearPending = true;
    uint32_t mFramesSinceMotion = UINT32_MAX;
    bool mExecuted = false;
    VisCacheCounters mFrameCounters{};   ///< the last completed frame's
    VisCacheCounters mTotalCounters{};   ///< since the table was created or cleared
};

} // namespace viscache
