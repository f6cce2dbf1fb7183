#pragma once
#include "Core/RenderContext.h"
#include "VisCache/VisCacheShared.h"
#include <array>
#include <memory>
#include <vector>

namespace viscache {

using VisCacheCounters = std::array<uint64_t, shader::kStatCounterCount>;

/// The name of a statistics counter slot (shader::kStat*), e.g. "lookups", "hitsLevel2".
const char* visCacheCounterName(uint32_t counter);

/// What an invariant scan of a table's entries finds.
struct VisCacheTableScan {
    uint64_t occupied = 0;
    uint64_t duplicates = 0;   ///< entries whose fingerprint appears earlier in the same bucket
    uint64_t torn = 0;         ///< entries with visible > total or total == 0
    uint64_t totalSamples = 0;
    double occupancy = 0.0;    ///< occupied / entries
};
VisCacheTableScan scanTable(const std::vector<uint64_t>& entries);

/// The cache table on the CPU: the same entries and counters the GPU has, driven by the same
/// header code through shader::VisCacheTableView (for tests and host-side tools).
class VisCacheCpuTable {
public:
    explicit VisCacheCpuTable(uint32_t bucketCount);
    shader::VisCacheTableView view() { return {mEntries.data(), mCounters.data()}; }
    uint32_t bucketCount() const { return mBucketCount; }
    std::vector<uint64_t>& entries() { return mEntries; }
    const VisCacheCounters& counters() const { return mCounters; }
    void clear();

private:
    uint32_t mBucketCount;
    std::vector<uint64_t> mEntries;
    VisCacheCounters mCounters{};
};

/// The cache table on the GPU: entries (8 bytes each, buckets of 8), the statistics counters
/// and the parameter buffer, bound by block name ("VisCacheTable", "VisCacheCounters",
/// "VisCacheParamsBuffer") into any program that includes VisCache/VisCacheGpu.glsl.
class VisCacheTable {
public:
    /// Rounds `entryCount` up to whole buckets. Throws, naming the size and the limit, when the
    /// table exceeds what one storage buffer may address or the device's memory.
    static std::shared_ptr<VisCacheTable> create(std::shared_ptr<Device> device, uint64_t entryCount);

    uint32_t bucketCount() const { return mBucketCount; }
    uint64_t entryCount() const { return uint64_t(mBucketCount) * shader::kBucketSize; }
    uint64_t sizeBytes() const { return entryCount() * sizeof(uint64_t); }

    void setParams(const shader::VisCacheParams& params);
    const shader::VisCacheParams& params() const { return mParams; }
    /// Binds the table's buffers to the variables the program has.
    void bind(ComputeVars& vars) const;

    void clear(RenderContext& ctx);
    void clearCounters(RenderContext& ctx);
    /// Ages the slice of the table that belongs to `frameIndex` when a full sweep takes
    /// `periodFrames` frames (0 = no decay).
    void decay(RenderContext& ctx, uint64_t frameIndex, uint32_t periodFrames);

    /// Waits for the GPU.
    VisCacheCounters readCounters() const;
    std::vector<uint64_t> readEntries() const;
    void writeEntries(const std::vector<uint64_t>& entries);

    std::shared_ptr<Buffer> entries() const { return mEntries; }
    std::shared_ptr<Buffer> counters() const { return mCounters; }

private:
    VisCacheTable() = default;
    std::shared_ptr<Device> mDevice;
    uint32_t mBucketCount = 0;
    std::shared_ptr<Buffer> mEntries;
    std::shared_ptr<Buffer> mCounters;
    std::shared_ptr<Buffer> mParamsBuffer;
    shader::VisCacheParams mParams{};
    std::shared_ptr<ComputePass> mDecayPass;
};


/// What the VisCache pass publishes in the graph dictionary for its consumers (ReSTIRDI …).
/// Consumers order themselves after the pass with an execution edge "VisCache" -> "Consumer".
struct VisCacheBinding {
    std::shared_ptr<VisCacheTable> table;
    shader::VisCacheParams params;
    uint32_t keyMode = shader::kModePosNormDirDist; ///< the key mode consumers use for shadow rays
    bool statistics = false;                        ///< consumers count lookups and updates (VISCACHE_STATISTICS)
    /// The scene is too small for the cache to pay (VisCache `fallback`): consumers trace every
    /// final ray and do not look the cache up.
    bool fallback = false;
};
constexpr const char* kVisCacheDictionaryKey = "VisCache.binding";

} // namespace viscache
