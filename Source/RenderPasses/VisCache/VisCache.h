#pragma once
#include "RenderGraph/RenderPassHelpers.h"
#include "RenderPasses/VisCache/VisCacheOptions.h"
#include "VisCache/VisCacheTable.h"
#include <memory>
#include <string>

namespace viscache {

/// The visibility cache as a render pass: owns the multilevel hash table (8-byte entries),
/// its parameters (cell sizes from the camera's pixel footprint, re-derived every frame), the
/// decay sweep, and the statistics read-back; publishes the table to the graph's dictionary.
/// It renders nothing itself. Properties: VisCacheOptions.h; docs/USAGE.md, "VisCache".
class VisCache : public RenderPass {
public:
    static constexpr const char* kType = "VisCache";
    static constexpr const char* kDesc = "Multilevel spatial hash cache of shadow-ray visibility (owner of the table)";

    static std::shared_ptr<VisCache> create(std::shared_ptr<Device> device, const Properties& props);
    void setProperties(const Properties& props) override { remakeFrom<VisCache>(props); }

    RenderPassReflection reflect(const CompileData& compileData) override;
    void execute(RenderContext& ctx, const RenderData& renderData) override;
    void setScene(RenderContext& ctx, const std::shared_ptr<Scene>& scene) override;
    void endFrame(RenderContext& ctx) override;
    Properties getProperties() const override;
    PassStatistics getStatistics() const override;

    const VisCacheConfig& config() const { return mOptions; }
    std::shared_ptr<VisCacheTable> table() const { return mTable; }

private:
    VisCache(std::shared_ptr<Device> device, const Properties& props);
    void createTable(uvec2 frameDims);

    VisCacheOptions mOptions;
    uint32_t mMovedDecayPeriod = 8;   ///< faster sweep for a while after geometry moved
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
