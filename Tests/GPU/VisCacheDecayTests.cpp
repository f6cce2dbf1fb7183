// Decay on the device: VisCacheTable::decay sweeps one slice of the table per frame, so after a
// full period every entry has aged once, exactly as the shared decayEntry does it on the CPU:
// counts halve (visible rounded to nearest) and one-sample entries are cleared, after which
// their keys miss (docs/DESIGN.md, "The VisCache core": Decay).
#include "GPU/VisCacheKernels.h"
#include "Support/GpuTest.h"
#include <cstdio>

namespace viscache::test {
namespace {

using namespace shader;

class VisCacheDecayTest : public GpuTest {};

constexpr uint32_t kBuckets = 4096;
constexpr uint32_t kKeys = 4096; // one per bucket on average: no bucket overflows
constexpr uint32_t kSalt = 3;

/// Counts of key k before the decay: totals 1..9 (every ninth key a one-sample entry) plus a
/// few large and saturated ones, visible anywhere in [0, total].
uvec2 initialCounts(uint32_t k) {
    uint32_t total = k % 97 == 0 ? 65535u - k % 5 : 1 + k % 9;
    uint32_t visible = (k * 2654435761u >> 7) % (total + 1);
    return uvec2(visible, total);
}

TEST_F(VisCacheDecayTest, AFullPeriodHalvesEveryEntryLikeTheCpuAndClearedEntriesMiss) {
    auto table = VisCacheTable::create(device, uint64_t(kBuckets) * kBucketSize);
    VisCacheParams params = syntheticTableParams(kBuckets, kDefaultFlags, 65535, 16);
    table->setParams(params);

    // The initial table, built on the CPU with the shared insert code (one insert per key).
    VisCacheCpuTable cpu(kBuckets);
    VisCacheLocalStats stats = makeLocalStats();
    for (uint32_t k = 0; k < kKeys; ++k) {
        uvec2 c = initialCounts(k);
        uvec2 before = insertSamples(cpu.view(), syntheticSlot(k, kSalt, params), c.x, c.y, 0.5f, params, stats);
        ASSERT_EQ(before.y, 0u) << "key " << k << " must be new and fit its bucket";
    }
    const std::vector<uint64_t> initial = cpu.entries();
    table->writeEntries(initial);

    // The CPU's expectation: decayEntry once on every entry.
    uint decayedCpu = 0, clearedCpu = 0;
    for (uint32_t i = 0; i < initial.size(); ++i) decayEntry(cpu.view(), i, params, decayedCpu, clearedCpu);
    const std::vector<uint64_t>& expected = cpu.entries();

    // A period of 7 frames does not divide the table: the last slice is short.
    const uint32_t period = 7;
    ctx->begin();
    for (uint64_t frame = 100; frame < 100 + period; ++frame) table->decay(*ctx, frame, period);
    ctx->submit();
    std::vector<uint64_t> decayed = table->readEntries();
    VisCacheCounters counters = table->readCounters();

    uint64_t differ = 0, clearedKeys = 0, halvedKeys = 0;
    for (size_t i = 0; i < expected.size(); ++i) differ += decayed[i] != expected[i];
    EXPECT_EQ(differ, 0u) << "the GPU sweep must age every entry exactly once, as decayEntry does";
    EXPECT_EQ(counters[kStatDecayed], decayedCpu);
    EXPECT_EQ(counters[kStatDecayCleared], clearedCpu);
    EXPECT_EQ(decayedCpu, kKeys);

    // Key by key: halved counts, and one-sample entries gone.
    for (uint32_t k = 0; k < kKeys; ++k) {
        uvec2 c = initialCounts(k);
        uint64_t e = findSyntheticEntry(decayed, k, kSalt, params);
        if (c.y == 1) {
            EXPECT_EQ(e, 0u) << "key " << k << ": a one-sample entry is cleared";
            ++clearedKeys;
            continue;
        }
        ASSERT_NE(e, 0u) << "key " << k;
        EXPECT_EQ(entryTotal(e), c.y / 2) << "key " << k;
        // round(visible/2) for an even total; nearest to visible·half/total in general.
        uint32_t half = c.y / 2;
        EXPECT_EQ(entryVisible(e), std::min((2 * c.x * half + c.y) / (2 * c.y), half)) << "key " << k;
        ++halvedKeys;
    }
    EXPECT_EQ(clearedKeys, clearedCpu);

    // A cleared entry misses on lookup; a halved one is found with its new counts.
    VisCacheKernels kernels(device);
    std::vector<uint64_t> words = kernels.lookUpEach(*ctx, *table, kKeys, kSalt);
    uint32_t misses = 0, hits = 0;
    for (uint32_t k = 0; k < kKeys; ++k) {
        uint64_t e = findSyntheticEntry(decayed, k, kSalt, params);
        EXPECT_EQ(words[k], e) << "key " << k;
        if (initialCounts(k).y == 1) misses += words[k] == 0;
        else hits += words[k] != 0;
    }
    EXPECT_EQ(misses, clearedKeys);
    EXPECT_EQ(hits, halvedKeys);
    std::printf("[ decay ] %u keys over %u frames: %llu halved, %llu cleared (all miss), GPU == CPU decayEntry\n", kKeys,
                period, (unsigned long long)halvedKeys, (unsigned long long)clearedKeys);
}

TEST_F(VisCacheDecayTest, PeriodZeroLeavesTheTableAlone) {
    auto table = VisCacheTable::create(device, uint64_t(kBuckets) * kBucketSize);
    VisCacheParams params = syntheticTableParams(kBuckets, kDefaultFlags, 65535, 16);
    table->setParams(params);
    std::vector<uint64_t> entries(table->entryCount(), 0);
    for (size_t i = 0; i < entries.size(); i += 3) entries[i] = packEntry(uint32_t(i + 1), 1, 3);
    table->writeEntries(entries);
    ctx->begin();
    table->decay(*ctx, 5, 0);
    ctx->submit();
    EXPECT_EQ(table->readEntries(), entries);
}

} // namespace
} // namespace viscache::test
