#include "VisCache/VisCacheTable.h"
#include "Core/Error.h"
#include <algorithm>

namespace viscache {

using namespace shader;

namespace {
const char* const kCounterNames[kStatCounterCount] = {
    "lookups", "traced", "skipped", "misses", "inserts", "casRetries", "droppedUpdates", "evictions", "claims",
    "probeSlots", "monotoneUpdates", "combinedLanes", "rejectedNonFinite", "decayed", "decayCleared", "samplesLanded",
    "hitsLevel0", "hitsLevel1", "hitsLevel2", "hitsLevel3", "hitsLevel4", "hitsLevel5", "hitsLevel6", "hitsLevel7",
    "samplesDropped", "samplesEvicted", "duplicatesMerged"};
} // namespace

const char* visCacheCounterName(uint32_t counter) {
    if (counter >= kStatCounterCount) throwError("VisCache: no statistics counter ", counter);
    return kCounterNames[counter];
}

VisCacheTableScan scanTable(const std::vector<uint64_t>& entries) {
    VisCacheTableScan scan;
    for (size_t base = 0; base + kBucketSize <= entries.size(); base += kBucketSize) {
        for (uint i = 0; i < kBucketSize; ++i) {
            uint64_t e = entries[base + i];
            if (e == 0) continue;
            ++scan.occupied;
            scan.totalSamples += entryTotal(e);
            if (entryTotal(e) == 0 || entryVisible(e) > entryTotal(e)) ++scan.torn;
            for (uint j = 0; j < i; ++j)
                if (entries[base + j] != 0 && entryFingerprint(entries[base + j]) == entryFingerprint(e)) {
                    ++scan.duplicates;
                    break;
                }
        }
    }
    scan.occupancy = entries.empty() ? 0.0 : double(scan.occupied) / double(entries.size());
    return scan;
}

VisCacheCpuTable::VisCacheCpuTable(uint32_t bucketCount) : mBucketCount(bucketCount) {
    if (bucketCount == 0) throwError("VisCacheCpuTable: needs at least one bucket");
    mEntries.assign(size_t(bucketCount) * kBucketSize, 0);
}

void VisCacheCpuTable::clear() {
    std::fill(mEntries.begin(), mEntries.end(), 0);
    mCounters.fill(0);
}

std::shared_ptr<VisCacheTable> VisCacheTable::create(std::shared_ptr<Device> device, uint64_t entryCount) {
    const uint64_t maxRange = device->properties().limits.maxStorageBufferRange;
    const uint64_t maxEntries = maxRange / sizeof(uint64_t) / kBucketSize * kBucketSize;
    // Compared as a count, before rounding up to whole buckets: a count near 2^64 (capacity -1
    // from a script) would wrap to a tiny table there.
    if (entryCount > maxEntries)
        throwError("VisCache: a table of ", entryCount, " entries (8 bytes each) exceeds the largest storage buffer ", device->name(),
                   " can address (maxStorageBufferRange = ", maxRange, " bytes, ", maxEntries, " entries)");
    uint64_t buckets = std::max<uint64_t>((entryCount + kBucketSize - 1) / kBucketSize, 1);
    uint64_t bytes = buckets * kBucketSize * sizeof(uint64_t);
    if (bytes > device->deviceLocalMemoryBytes())
        throwError("VisCache: a table of ", bytes, " bytes exceeds the device-local memory of ", device->name(), " (",
                   device->deviceLocalMemoryBytes(), " bytes)");
    std::shared_ptr<VisCacheTable> table(new VisCacheTable());
    table->mDevice = device;
    table->mBucketCount = uint32_t(buckets);
    table->mEntries = Buffer::create(device, bytes, MemoryUsage::GpuOnly);
    table->mCounters = Buffer::create(device, kStatCounterCount * sizeof(uint64_t), MemoryUsage::Readback);
    table->mParamsBuffer = Buffer::create(device, sizeof(VisCacheParams), MemoryUsage::Upload);
    std::vector<uint64_t> zeros(kStatCounterCount, 0);
    table->mCounters->setData(zeros.data(), zeros.size() * 8);
    device->submitAndWait([&](VkCommandBuffer cmd) { vkCmdFillBuffer(cmd, table->mEntries->vk(), 0, VK_WHOLE_SIZE, 0); });
    return table;
}

void VisCacheTable::setParams(const VisCacheParams& params) {
    if (params.bucketCount != mBucketCount)
        throwError("VisCache: parameters for ", params.bucketCount, " buckets given to a table of ", mBucketCount);
    mParams = params;
    mParamsBuffer->setData(&mParams, sizeof(mParams));
}

void VisCacheTable::bind(ComputeVars& vars) const {
    if (vars.hasVariable("VisCacheTable")) vars.setBuffer("VisCacheTable", mEntries);
    if (vars.hasVariable("VisCacheCounters")) vars.setBuffer("VisCacheCounters", mCounters);
    if (vars.hasVariable("VisCacheParamsBuffer")) vars.setBuffer("VisCacheParamsBuffer", mParamsBuffer);
}

void VisCacheTable::clear(RenderContext& ctx) {
    ctx.clearBuffer(*mEntries, 0);
    ctx.clearBuffer(*mCounters, 0);
}

void VisCacheTable::clearCounters(RenderContext& ctx) { ctx.clearBuffer(*mCounters, 0); }

void VisCacheTable::decay(RenderContext& ctx, uint64_t frameIndex, uint32_t periodFrames) {
    if (periodFrames == 0) return;
    if (!mDecayPass) mDecayPass = ComputePass::create(mDevice, "VisCache/Decay.comp");
    uint64_t entries = entryCount();
    uint64_t slice = (entries + periodFrames - 1) / periodFrames;
    uint64_t first = (frameIndex % periodFrames) * slice;
    if (first >= entries) return;
    uint32_t count = uint32_t(std::min<uint64_t>(slice, entries - first));
    auto& vars = mDecayPass->vars();
    bind(vars);
    vars.set("gFirstEntry", uint32_t(first));
    vars.set("gEntryCount", count);
    mDecayPass->execute(ctx, count);
}

VisCacheCounters VisCacheTable::readCounters() const {
    VisCacheCounters c{};
    mCounters->getData(c.data(), sizeof(c));
    return c;
}

std::vector<uint64_t> VisCacheTable::readEntries() const { return mEntries->read<uint64_t>(); }

void VisCacheTable::writeEntries(const std::vector<uint64_t>& entries) {
    if (entries.size() != entryCount()) throwError("VisCache: writeEntries got ", entries.size(), " entries for a table of ", entryCount());
    mEntries->setData(entries.data(), entries.size() * 8);
}

} // namespace viscache
