// 16M concurrent inserts into 1, 8 and 4,096 keys on the device, with and without subgroup
// combining: every entry update is one 64-bit CAS on the whole word, so no sample may be lost
// unaccounted, no entry may tear or appear twice, and where no count saturates the counts
// must come out exact (docs/DESIGN.md, "The VisCache core" and "Concurrency and pressure").
//
// Each case also proves that it raced, from its CAS retry count. Two kinds of conflict make a
// CAS fail: lanes of ONE subgroup updating one word (they conflict in lockstep, on one thread,
// without any cross-thread race), and invocations on DIFFERENT threads. lavapipe runs each
// workgroup to completion on one of its LP_NUM_THREADS threads, its subgroups one after another
// (Insert.comp has no barrier), so where no two lanes of one subgroup touch the same bucket (or,
// combined, they make a single CAS), a failed CAS can only come from a workgroup running on
// another thread at the same time: those cases must see retries when the device runs several
// threads and none at all on one (ctest runs them again with LP_NUM_THREADS=1 as that control).
#include "GPU/VisCacheKernels.h"
#include "Support/GpuTest.h"
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <thread>

namespace viscache::test {
namespace {

using namespace shader;

/// Which CAS conflicts a case's design admits (the header says why).
enum class Race {
    WithinSubgroup, ///< lanes of one subgroup update one entry: retries on any number of threads
    AcrossThreads,  ///< no two CASes of one subgroup on one bucket: retries only from other threads
    NotAsserted,    ///< both kinds (claims of keys sharing a bucket): the count is only reported
};

struct ContentionCase {
    uint32_t keys;
    bool combine;
    Race race;
};

/// How many threads run the device's workgroups at once: lavapipe's LP_NUM_THREADS (0 behaves
/// as 1), by default one per CPU; a hardware GPU runs many at once.
uint32_t concurrentWorkgroupThreads(const Device& device) {
    if (device.name().find("llvmpipe") == std::string::npos) return 1u << 16;
    if (const char* n = std::getenv("LP_NUM_THREADS")) return std::max(1, std::atoi(n));
    return std::max(1u, std::thread::hardware_concurrency());
}

class VisCacheContentionTest : public GpuTest, public ::testing::WithParamInterface<ContentionCase> {};

// 2^24 samples: with 4,096 keys that is 4,096 per key (1,024 visible), well below
// maxHistory = 65535, so the counts are exact; 1 and 8 keys saturate and rescale many times.
constexpr uint64_t kSamples = 1ull << 24;
constexpr uint32_t kMaxHistory = 65535;
// How far a saturated entry's µ may stray from the exact 1/4. One rescale moves µ by at most
// 1/(2h) with h >= H/2 (Entry.glsl's addToCounts), i.e. 1/H; the samples added before the next
// rescale halve an earlier error, so the rescales add up to at most 2/H. The samples since the
// last rescale are a 1/4 share only up to the pattern's phase (< 1 sample) and the lanes in
// flight on the two cores when it happened (< 2 samples), over at least H/2 samples: 6/H in all.
// (1/H itself is below the counts' resolution: one sample at a total of H/2 is 2/H.)
constexpr double kSaturatedMuTolerance = 6.0 / kMaxHistory;

TEST_P(VisCacheContentionTest, ConcurrentInsertsLoseNoSampleAndTearNoEntry) {
    const ContentionCase c = GetParam();
    const uint32_t buckets = 8192; // 4,096 keys fill 1/16 of the table: no bucket overflows
    auto table = VisCacheTable::create(device, uint64_t(buckets) * kBucketSize);
    VisCacheParams params = syntheticTableParams(buckets, kFlagEviction | (c.combine ? kFlagSubgroupCombine : 0u), kMaxHistory);
    table->setParams(params);
    VisCacheKernels kernels(device);
    SyntheticRun run;
    run.threads = kSamples;
    run.keyCount = c.keys;
    run.salt = 7;
    if (c.race == Race::AcrossThreads) {
        // Thread t takes key t % keys, so the 8 lanes of a subgroup update min(keys, 8) distinct
        // keys, one lane each (with one key and combining on, the 8 make one CAS); only keys in
        // distinct buckets keep their claims from conflicting too.
        std::set<uint32_t> buckets;
        for (uint32_t k = 0; k < c.keys; ++k) buckets.insert(syntheticSlot(k, run.salt, params).bucket);
        ASSERT_EQ(buckets.size(), size_t(c.keys)) << "two keys share a bucket: their lanes could conflict on one thread";
        ASSERT_TRUE(c.keys <= 64u && (c.keys > 1u || c.combine));
    }

    // A first small run JIT-compiles the shader (lavapipe compiles at the first dispatch), so
    // the timed run measures inserts only; the table is cleared after it.
    SyntheticRun warmUp = run;
    warmUp.threads = 4096;
    ctx->begin();
    kernels.recordInserts(*ctx, *table, warmUp);
    ctx->submit();
    ctx->begin();
    table->clear(*ctx);
    ctx->submit();

    ctx->begin();
    auto start = std::chrono::steady_clock::now();
    kernels.recordInserts(*ctx, *table, run);
    ctx->submit();
    double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    VisCacheCounters counters = table->readCounters();
    std::vector<uint64_t> entries = table->readEntries();
    VisCacheTableScan scan = scanTable(entries);

    // Accounting: every sample either landed in a successful CAS or was counted as dropped.
    EXPECT_EQ(counters[kStatSamplesLanded] + counters[kStatSamplesDropped], kSamples);
    // Every insertSamples call ends in one landed or one dropped update; combined lanes ride
    // on another lane's call.
    EXPECT_EQ(counters[kStatInserts] + counters[kStatDroppedUpdates] + counters[kStatCombinedLanes], kSamples);
    EXPECT_EQ(scan.torn, 0u);
    EXPECT_EQ(scan.duplicates, 0u);
    EXPECT_EQ(scan.occupied, uint64_t(c.keys));
    EXPECT_EQ(counters[kStatClaims], uint64_t(c.keys));
    if (!c.combine) {
        EXPECT_EQ(counters[kStatCombinedLanes], 0u);
    }

    double worstMuError = 0.0;
    uint64_t exactKeys = 0;
    const uint64_t perKey = kSamples / c.keys;
    for (uint32_t k = 0; k < c.keys; ++k) {
        uint64_t e = findSyntheticEntry(entries, k, run.salt, params);
        ASSERT_NE(e, 0u) << "key " << k << " is missing";
        uint32_t visible = entryVisible(e), total = entryTotal(e);
        double mu = double(visible) / double(total);
        worstMuError = std::max(worstMuError, std::fabs(mu - 0.25));
        if (perKey <= kMaxHistory) {
            // No rescale ever happened: the counts are the exact sums.
            EXPECT_EQ(total, perKey) << "key " << k;
            EXPECT_EQ(visible, perKey / 4) << "key " << k;
            exactKeys += total == perKey && visible == perKey / 4;
        } else {
            // Saturated: the total stays within (H/2, H]; µ is checked below.
            EXPECT_GT(total, kMaxHistory / 2) << "key " << k;
            EXPECT_LE(total, kMaxHistory) << "key " << k;
        }
    }
    if (perKey <= kMaxHistory) {
        EXPECT_EQ(counters[kStatSamplesDropped], 0u) << "an exact run must drop nothing";
    } else {
        EXPECT_LE(worstMuError, kSaturatedMuTolerance) << "µ strayed from 1/4";
    }

    const uint32_t workgroupThreads = concurrentWorkgroupThreads(*device);
    const uint64_t retries = counters[kStatCasRetries];
    if (c.race == Race::WithinSubgroup) {
        EXPECT_GT(retries, 0u) << "lanes of one subgroup updated one entry, yet no CAS was retried";
    } else if (c.race == Race::AcrossThreads && workgroupThreads > 1) {
        EXPECT_GT(retries, 0u) << "no CAS retry with " << workgroupThreads
                               << " threads running workgroups: the workgroups never raced, so this case proved nothing";
    } else if (c.race == Race::AcrossThreads) {
        EXPECT_EQ(retries, 0u) << "on one thread no lane of another workgroup can interleave, yet CASes were retried";
    }

    std::printf("[ contention ] %u workgroup thread(s), %4u keys, combining %-3s: %.2f M inserts/s (%.2f s), landed %llu + dropped %llu samples, "
                "%llu CAS retries, %llu combined lanes, worst |mu - 1/4| = %.3g = %.2f/H%s\n",
                workgroupThreads, c.keys, c.combine ? "on" : "off", double(kSamples) / seconds * 1e-6, seconds,
                (unsigned long long)counters[kStatSamplesLanded], (unsigned long long)counters[kStatSamplesDropped],
                (unsigned long long)counters[kStatCasRetries], (unsigned long long)counters[kStatCombinedLanes], worstMuError,
                worstMuError * kMaxHistory, perKey <= kMaxHistory ? (exactKeys == c.keys ? ", all counts exact" : ", COUNTS NOT EXACT") : "");
}

class VisCacheContentionWithEvictionTest : public GpuTest {};

TEST_F(VisCacheContentionWithEvictionTest, RacingEvictionsKeepEachKeyInOneSlotAndAccountForEverySample) {
    // The cases above never fill a bucket. Here 48 keys, drawn at random, share 4 buckets (32
    // slots), so most inserts of a new key evict, with combining on (a combined batch makes a
    // new entry that need not be its bucket's weakest, which the race that puts one key in two
    // slots needs: docs/DESIGN-NOTES.md, "Concurrency and pressure"). Every claim and eviction
    // re-checks its bucket and merges a second copy (Table.glsl's mergeDuplicate), the step
    // this run takes through the GPU build.
    constexpr uint32_t kBuckets = 4, kKeys = 48;
    // About 43,700 samples per key (random keys: a few hundred more at most), below maxHistory:
    // no rescale forgets a sample, so the sample accounting below is exact.
    constexpr uint64_t kInserts = 1ull << 21;
    auto table = VisCacheTable::create(device, uint64_t(kBuckets) * kBucketSize);
    VisCacheParams params = syntheticTableParams(kBuckets, kFlagEviction | kFlagSubgroupCombine, kMaxHistory);
    table->setParams(params);
    VisCacheKernels kernels(device);
    SyntheticRun run;
    run.threads = kInserts;
    run.keyCount = kKeys;
    run.randomKeys = true;
    run.salt = 11;
    ctx->begin();
    kernels.recordInserts(*ctx, *table, run);
    ctx->submit();

    VisCacheCounters counters = table->readCounters();
    VisCacheTableScan scan = scanTable(table->readEntries());
    EXPECT_EQ(scan.torn, 0u);
    EXPECT_EQ(scan.duplicates, 0u) << "a key in two slots of its bucket";
    EXPECT_EQ(counters[kStatSamplesLanded] + counters[kStatSamplesDropped], kInserts);
    EXPECT_EQ(counters[kStatInserts] + counters[kStatDroppedUpdates] + counters[kStatCombinedLanes], kInserts);
    EXPECT_EQ(scan.occupied + counters[kStatDuplicatesMerged], counters[kStatClaims])
        << "claims fill slots, evictions reuse them, merges empty them";
    EXPECT_GT(counters[kStatEvictions], 0u);
    EXPECT_EQ(scan.totalSamples + counters[kStatSamplesEvicted], counters[kStatSamplesLanded])
        << "a landed sample is in the table or left it with an evicted entry";
    std::printf("[ contention with eviction ] %llu inserts of %u keys into %u buckets: evictions %llu, claims %llu, "
                "dropped %llu, CAS retries %llu, combined lanes %llu, duplicates merged %llu\n",
                (unsigned long long)kInserts, kKeys, kBuckets, (unsigned long long)counters[kStatEvictions],
                (unsigned long long)counters[kStatClaims], (unsigned long long)counters[kStatDroppedUpdates],
                (unsigned long long)counters[kStatCasRetries], (unsigned long long)counters[kStatCombinedLanes],
                (unsigned long long)counters[kStatDuplicatesMerged]);
}

INSTANTIATE_TEST_SUITE_P(VisCache, VisCacheContentionTest,
                         ::testing::Values(ContentionCase{1, false, Race::WithinSubgroup},
                                           ContentionCase{1, true, Race::AcrossThreads},
                                           ContentionCase{8, false, Race::AcrossThreads},
                                           ContentionCase{8, true, Race::AcrossThreads},
                                           ContentionCase{64, false, Race::AcrossThreads},
                                           ContentionCase{64, true, Race::AcrossThreads},
                                           ContentionCase{4096, false, Race::NotAsserted},
                                           ContentionCase{4096, true, Race::NotAsserted}),
                         [](const ::testing::TestParamInfo<ContentionCase>& info) {
                             return std::to_string(info.param.keys) + "Keys" + (info.param.combine ? "Combined" : "Uncombined");
                         });

} // namespace
} // namespace viscache::test
