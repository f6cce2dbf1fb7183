// The table under pressure on the device: more distinct keys than entries. Probing is bounded
// to one 64-byte bucket, a full bucket evicts its weakest entry (or drops the update), and all
// of it is counted; strong entries survive a flood of one-sample newcomers, and the dispatch
// terminates however full the table is (docs/DESIGN.md, "The VisCache core": Buckets, and
// "Concurrency and pressure").
#include "GPU/VisCacheKernels.h"
#include "Support/GpuTest.h"
#include <cstdio>

namespace viscache::test {
namespace {

using namespace shader;

class VisCachePressureTest : public GpuTest, public ::testing::WithParamInterface<double> {};

constexpr uint32_t kBuckets = 4096;
constexpr uint32_t kEntries = kBuckets * kBucketSize;
// Strong keys: one per 16 entries, 64 samples each. A strong entry is the weakest of its
// bucket only if all 8 entries of the bucket are strong, which these few keys never produce.
constexpr uint32_t kStrongKeys = kEntries / 16;
constexpr uint32_t kStrongSamples = 64;
constexpr uint32_t kStrongSalt = 1;
constexpr uint32_t kFloodSalt = 2;

TEST_P(VisCachePressureTest, BoundedProbingCountedEvictionsAndStrongEntriesSurvive) {
    const double loadFactor = GetParam();
    auto table = VisCacheTable::create(device, kEntries);
    VisCacheParams params = syntheticTableParams(kBuckets, kDefaultFlags, 1024, 16);
    table->setParams(params);
    VisCacheKernels kernels(device);

    // Strong keys first, into the empty table: key k takes samples in turn, 64 each.
    SyntheticRun strong;
    strong.threads = uint64_t(kStrongKeys) * kStrongSamples;
    strong.keyCount = kStrongKeys;
    strong.salt = kStrongSalt;
    // Then a flood of distinct keys, one sample each, up to the load factor (distinct keys /
    // entries, the strong keys included).
    SyntheticRun flood;
    flood.keyCount = uint32_t(loadFactor * kEntries) - kStrongKeys;
    flood.threads = flood.keyCount;
    flood.salt = kFloodSalt;

    ctx->begin();
    kernels.recordInserts(*ctx, *table, strong);
    ctx->submit();
    VisCacheCounters afterStrong = table->readCounters();
    ASSERT_EQ(afterStrong[kStatSamplesLanded], strong.threads) << "the strong keys alone fit without a drop";

    ctx->begin();
    table->clearCounters(*ctx);
    ctx->submit();
    ctx->begin();
    kernels.recordInserts(*ctx, *table, flood);
    ctx->submit();

    VisCacheCounters counters = table->readCounters();
    std::vector<uint64_t> entries = table->readEntries();
    VisCacheTableScan scan = scanTable(entries);

    // Every attempted update (one per flood thread; distinct keys never combine) either landed
    // or was dropped, and so did every sample.
    uint64_t attempts = flood.threads - counters[kStatCombinedLanes];
    EXPECT_EQ(counters[kStatInserts] + counters[kStatDroppedUpdates], attempts);
    EXPECT_EQ(counters[kStatSamplesLanded] + counters[kStatSamplesDropped], flood.threads);
    EXPECT_EQ(counters[kStatCombinedLanes], 0u);
    // A landed newcomer either claimed an empty slot or evicted an entry: there are no updates
    // of existing flood keys.
    EXPECT_EQ(counters[kStatClaims] + counters[kStatEvictions], counters[kStatInserts]);
    // Claims fill empty slots, evictions replace occupied ones: the occupancy is exactly the
    // strong keys plus the claims.
    EXPECT_EQ(scan.occupied, uint64_t(kStrongKeys) + counters[kStatClaims]);
    EXPECT_EQ(scan.torn, 0u);
    EXPECT_EQ(scan.duplicates, 0u);
    EXPECT_EQ(counters[kStatDuplicatesMerged], 0u) << "distinct keys: no two inserts place one key";
    // No count reaches maxHistory (1024), so no rescale forgets a sample: the table holds the
    // strong samples and the flood's landed ones, less what evictions took.
    EXPECT_EQ(scan.totalSamples + counters[kStatSamplesEvicted],
              uint64_t(kStrongKeys) * kStrongSamples + counters[kStatSamplesLanded]);

    // Probing reads at most one bucket (8 slots) per scan, and a scan repeats only after a
    // lost CAS: slots per insert stay <= 8 but for the rare retry.
    uint64_t scans = attempts + counters[kStatCasRetries];
    double probesPerOp = double(counters[kStatProbeSlots]) / double(attempts);
    EXPECT_LE(counters[kStatProbeSlots], uint64_t(kBucketSize) * scans);

    if (loadFactor > 1.0) {
        EXPECT_GT(counters[kStatEvictions], 0u) << "more keys than entries must evict";
        EXPECT_GT(scan.occupancy, 0.95) << "an overfull table stays nearly full";
    }

    // Strong entries survive the flood untouched: one-sample newcomers always find a weaker
    // victim in the bucket.
    uint32_t strongIntact = 0;
    for (uint32_t k = 0; k < kStrongKeys; ++k) {
        uint64_t e = findSyntheticEntry(entries, k, kStrongSalt, params);
        strongIntact += entryTotal(e) == kStrongSamples && entryVisible(e) == kStrongSamples / 4;
    }
    EXPECT_EQ(strongIntact, kStrongKeys);

    // And they are what lookups find (misses: none).
    std::vector<uint64_t> words = kernels.lookUpEach(*ctx, *table, kStrongKeys, kStrongSalt);
    uint32_t hits = 0;
    for (uint32_t k = 0; k < kStrongKeys; ++k) hits += entryTotal(words[k]) == kStrongSamples;
    EXPECT_EQ(hits, kStrongKeys);

    std::printf("[ pressure ] load %.2f: %llu keys into %u entries: occupancy %.3f, probe slots/op %.2f, inserts %llu "
                "(claims %llu, evictions %llu), drops %llu, CAS retries %llu, strong entries intact %u/%u\n",
                loadFactor, (unsigned long long)(flood.keyCount + kStrongKeys), kEntries, scan.occupancy, probesPerOp,
                (unsigned long long)counters[kStatInserts], (unsigned long long)counters[kStatClaims],
                (unsigned long long)counters[kStatEvictions], (unsigned long long)counters[kStatDroppedUpdates],
                (unsigned long long)counters[kStatCasRetries], strongIntact, kStrongKeys);
}

INSTANTIATE_TEST_SUITE_P(VisCache, VisCachePressureTest, ::testing::Values(0.5, 0.75, 1.0, 1.5, 2.0),
                         [](const ::testing::TestParamInfo<double>& info) {
                             return "Load" + std::to_string(int(info.param * 100 + 0.5));
                         });

} // namespace
} // namespace viscache::test
