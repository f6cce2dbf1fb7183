// The VisCache hash table (Shaders/VisCache/Table.glsl) on the CPU table: buckets of 8 entries
// scanned whole, every change one 64-bit CAS, bounded retries, eviction of the weakest entry
// under pressure, decay — and every outcome counted.
#include "VisCache/VisCacheConfig.h"
#include "VisCache/VisCacheTable.h"
#include <gtest/gtest.h>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <random>
#include <thread>
#include <vector>

namespace viscache::test {
namespace {

using namespace viscache::shader;

VisCacheParams tableParams(uint bucketCount, uint flags = kDefaultFlags, uint maxHistory = 65535u, uint maxCasRetries = 16u) {
    VisCacheConfig c;
    c.flags = flags;
    c.maxHistory = maxHistory;
    c.maxCasRetries = maxCasRetries;
    return makeShaderParams(c, VisCacheView{}, bucketCount, 1u, 0u);
}

/// Key number i: distinct for distinct i (a plain PosNormDirDist key of cell (i, 0, 0)).
VisCacheKey keyNumber(uint i) { return {uvec4(kModePosNormDirDist, i, 7u, 9u), uvec4(0u)}; }

VisCacheSlot slotNumber(uint i, const VisCacheParams& p) { return slotOfKey(keyNumber(i), p); }

uint64_t counter(const VisCacheCpuTable& t, uint c) { return t.counters()[c]; }

/// Inserts and flushes the thread-local statistics to the table's counters.
uvec2 insert(VisCacheCpuTable& t, VisCacheSlot s, uint visible, uint total, float uEvict, const VisCacheParams& p) {
    VisCacheLocalStats stats = makeLocalStats();
    uvec2 before = insertSamples(t.view(), s, visible, total, uEvict, p, stats);
    flushVisCacheStats(t.view(), stats);
    return before;
}

uint64_t find(VisCacheCpuTable& t, VisCacheSlot s) {
    VisCacheLocalStats stats = makeLocalStats();
    return findEntry(t.view(), s, stats);
}

const uvec2 kDropped(0u, 0xffffffffu);

TEST(VisCacheTable, InsertThenFindReturnsTheCounts) {
    VisCacheCpuTable t(64);
    VisCacheParams p = tableParams(64);
    VisCacheSlot s = slotNumber(1, p);
    EXPECT_EQ(find(t, s), 0u) << "an empty table misses";
    EXPECT_EQ(insert(t, s, 3, 5, 0.5f, p), uvec2(0u, 0u)) << "a new entry had no counts before";
    uint64_t e = find(t, s);
    ASSERT_NE(e, 0u);
    EXPECT_EQ(entryFingerprint(e), s.fingerprint);
    EXPECT_EQ(entryVisible(e), 3u);
    EXPECT_EQ(entryTotal(e), 5u);
    EXPECT_EQ(find(t, slotNumber(2, p)), 0u) << "another key misses";
    EXPECT_EQ(counter(t, kStatClaims), 1u);
    EXPECT_EQ(counter(t, kStatInserts), 1u);
}

TEST(VisCacheTable, RepeatedInsertsAccumulateAndReturnThePreviousCounts) {
    VisCacheCpuTable t(64);
    VisCacheParams p = tableParams(64);
    VisCacheSlot s = slotNumber(1, p);
    insert(t, s, 1, 1, 0.5f, p);
    EXPECT_EQ(insert(t, s, 0, 1, 0.5f, p), uvec2(1u, 1u));
    EXPECT_EQ(insert(t, s, 2, 2, 0.5f, p), uvec2(1u, 2u));
    uint64_t e = find(t, s);
    EXPECT_EQ(entryVisible(e), 3u);
    EXPECT_EQ(entryTotal(e), 4u);
    EXPECT_EQ(counter(t, kStatClaims), 1u) << "one entry, claimed once";
    EXPECT_EQ(scanTable(t.entries()).occupied, 1u);
}

TEST(VisCacheTable, KeysSharingABucketKeepSeparateEntries) {
    VisCacheCpuTable t(1); // one bucket: every key shares it
    VisCacheParams p = tableParams(1);
    for (uint i = 0; i < kBucketSize; ++i) insert(t, slotNumber(i, p), i, i + 1, 0.5f, p);
    for (uint i = 0; i < kBucketSize; ++i) {
        uint64_t e = find(t, slotNumber(i, p));
        ASSERT_NE(e, 0u);
        EXPECT_EQ(entryVisible(e), i);
        EXPECT_EQ(entryTotal(e), i + 1);
    }
    VisCacheTableScan scan = scanTable(t.entries());
    EXPECT_EQ(scan.occupied, kBucketSize);
    EXPECT_EQ(scan.duplicates, 0u);
}

/// N threads insert M samples each, round-robin over `keyCount` keys, starting together.
struct HammerResult {
    std::vector<uint64_t> expectedVisible, expectedTotal;
};

HammerResult hammer(VisCacheCpuTable& t, const VisCacheParams& p, uint threads, uint perThread, uint keyCount) {
    HammerResult r{std::vector<uint64_t>(keyCount, 0), std::vector<uint64_t>(keyCount, 0)};
    auto sample = [&](uint thread, uint i) {
        uint n = thread * perThread + i;
        return std::pair<uint, uint>(n % keyCount, (n * 2654435761u >> 7) % 3 == 0 ? 1u : 0u); // (key, visible)
    };
    for (uint th = 0; th < threads; ++th)
        for (uint i = 0; i < perThread; ++i) {
            auto [key, visible] = sample(th, i);
            r.expectedVisible[key] += visible;
            r.expectedTotal[key] += 1;
        }
    std::vector<VisCacheSlot> slots(keyCount);
    for (uint k = 0; k < keyCount; ++k) slots[k] = slotNumber(k, p);
    std::atomic<uint> ready{0};
    std::vector<std::thread> pool;
    for (uint th = 0; th < threads; ++th)
        pool.emplace_back([&, th] {
            VisCacheLocalStats stats = makeLocalStats();
            ready.fetch_add(1);
            while (ready.load() < threads) std::this_thread::yield(); // start together, so the CASes race
            for (uint i = 0; i < perThread; ++i) {
                auto [key, visible] = sample(th, i);
                insertSamples(t.view(), slots[key], visible, 1u, 0.5f, p, stats);
            }
            flushVisCacheStats(t.view(), stats);
        });
    for (std::thread& th : pool) th.join();
    return r;
}

/// What came of rounds repeated until they saw a race.
struct RaceRounds {
    uint64_t evidence = 0; ///< summed over the rounds: CAS retries, dropped updates...
    int rounds = 0;
};

/// Runs `round` (which returns how much race evidence it saw) until some has been seen or 20 s
/// have passed: on a loaded 2-core machine the threads of one round may run one after the other.
template <class Round>
RaceRounds repeatUntilRaced(Round round) {
    RaceRounds result;
    const auto start = std::chrono::steady_clock::now();
    do {
        result.evidence += round();
        ++result.rounds;
    } while (result.evidence == 0 && std::chrono::steady_clock::now() - start < std::chrono::seconds(20));
    return result;
}

TEST(VisCacheTable, ConcurrentInsertsLoseNoSampleAndTearNoEntry) {
    // Racing threads update the same entries: every CAS that loses a race rescans and retries,
    // so with enough retries every sample lands, each key's counts are exact (below maxHistory),
    // and no entry is ever torn or duplicated. One key maximizes contention; 4096 keys exercise
    // racing claims of new entries. Whether a race actually happens is up to the scheduler, so
    // rounds repeat until CAS retries have been seen (repeatUntilRaced); the invariants are
    // checked in every round, and a key count that never saw a retry fails: without a race it
    // proved nothing.
    // (Each thread is a std::thread, so every retry here is a race between two threads.)
    const uint threads = std::max(2u, std::min(4u, std::thread::hardware_concurrency()));
    const uint perThread = 64000 / threads;
    for (uint keyCount : {1u, 8u, 4096u}) {
        const RaceRounds raced = repeatUntilRaced([&]() -> uint64_t {
            VisCacheCpuTable t(16384);
            VisCacheParams p = tableParams(16384, kDefaultFlags & ~kFlagEviction, 65535u, 1024u);
            HammerResult r = hammer(t, p, threads, perThread, keyCount);
            for (uint k = 0; k < keyCount; ++k) {
                uint64_t e = find(t, slotNumber(k, p));
                EXPECT_NE(e, 0u) << "key " << k;
                EXPECT_EQ(entryTotal(e), r.expectedTotal[k]) << keyCount << " keys, key " << k;
                EXPECT_EQ(entryVisible(e), r.expectedVisible[k]) << keyCount << " keys, key " << k;
            }
            const uint64_t samples = uint64_t(threads) * perThread;
            EXPECT_EQ(counter(t, kStatSamplesLanded) + counter(t, kStatSamplesDropped), samples);
            EXPECT_EQ(counter(t, kStatSamplesDropped), 0u);
            EXPECT_EQ(counter(t, kStatInserts), samples);
            EXPECT_EQ(counter(t, kStatClaims), keyCount) << "each key claimed exactly once";
            VisCacheTableScan scan = scanTable(t.entries());
            EXPECT_EQ(scan.occupied, keyCount);
            EXPECT_EQ(scan.torn, 0u);
            EXPECT_EQ(scan.duplicates, 0u);
            EXPECT_EQ(scan.totalSamples, samples);
            return counter(t, kStatCasRetries);
        });
        std::printf("[ %u threads, %u keys ] %d round(s), CAS retries observed: %llu\n", threads, keyCount,
                    raced.rounds, (unsigned long long)raced.evidence);
        EXPECT_GT(raced.evidence, 0u) << keyCount << " keys: no CAS retry in " << raced.rounds
                                      << " rounds: the threads never raced, so the invariants were not tested under a race";
    }
}

TEST(VisCacheTable, ConcurrentInsertsWithOneRetryCountWhatTheyDrop) {
    // With retries cut to 1, lost races give up: the samples are then counted as dropped, and
    // landed + dropped still accounts for every sample (and the table holds exactly the landed).
    // Rounds repeat (up to 20 s) until some update was dropped: a round without a lost race
    // never exercises the dropping path this test is about.
    const uint threads = 4, perThread = 16000;
    const RaceRounds raced = repeatUntilRaced([&]() -> uint64_t {
        VisCacheCpuTable t(16);
        VisCacheParams p = tableParams(16, kDefaultFlags & ~kFlagEviction, 65535u, 1u);
        hammer(t, p, threads, perThread, 1);
        EXPECT_EQ(counter(t, kStatSamplesLanded) + counter(t, kStatSamplesDropped), uint64_t(threads) * perThread);
        EXPECT_EQ(counter(t, kStatInserts) + counter(t, kStatDroppedUpdates), uint64_t(threads) * perThread);
        VisCacheTableScan scan = scanTable(t.entries());
        EXPECT_EQ(scan.totalSamples, counter(t, kStatSamplesLanded));
        EXPECT_EQ(scan.torn + scan.duplicates, 0u);
        return counter(t, kStatDroppedUpdates);
    });
    std::printf("[ %u threads, 1 key, 1 retry ] %d round(s), dropped updates observed: %llu\n", threads, raced.rounds,
                (unsigned long long)raced.evidence);
    EXPECT_GT(raced.evidence, 0u) << "no update was dropped in " << raced.rounds << " rounds: the threads never raced";
}

/// What one round of racing inserts with eviction on attempted, per key and in all.
struct EvictionRaceRound {
    uint64_t attempts = 0, samples = 0;
    std::vector<uint64_t> visible, total; ///< per key
};

/// `threads` threads, started together, insert batches of 1..4 samples (as combined lanes do:
/// with one sample each, a newly placed entry is the bucket's weakest, and the race that
/// AKeyThatTwoRacingEvictionsPutInTwoSlots... plays needs it not to be) of keys drawn from the
/// same `keyCount` keys, each with its own uEvict.
EvictionRaceRound evictionRace(VisCacheCpuTable& t, const VisCacheParams& p, uint threads, uint perThread, uint keyCount,
                               uint seed) {
    EvictionRaceRound r;
    r.visible.assign(keyCount, 0);
    r.total.assign(keyCount, 0);
    std::vector<VisCacheSlot> slots(keyCount);
    for (uint k = 0; k < keyCount; ++k) slots[k] = slotNumber(k, p);
    struct Update {
        uint key, visible, total;
        float uEvict;
    };
    auto update = [&](uint th, uint i) {
        uint h = pcgHashVc(pcgHashVc(seed * 7919u + th) + i);
        Update u;
        u.key = h % keyCount;
        u.total = 1u + (h >> 24) % 4u;
        u.visible = ((h >> 16) & 255u) % (u.total + 1u);
        u.uEvict = float(pcgHashVc(h) >> 8) * (1.0f / 16777216.0f);
        return u;
    };
    for (uint th = 0; th < threads; ++th)
        for (uint i = 0; i < perThread; ++i) {
            Update u = update(th, i);
            r.visible[u.key] += u.visible;
            r.total[u.key] += u.total;
            r.samples += u.total;
        }
    r.attempts = uint64_t(threads) * perThread;
    std::atomic<uint> ready{0};
    std::vector<std::thread> pool;
    for (uint th = 0; th < threads; ++th)
        pool.emplace_back([&, th] {
            VisCacheTableView view = t.view();
            VisCacheLocalStats stats = makeLocalStats();
            ready.fetch_add(1);
            while (ready.load() < threads) std::this_thread::yield(); // start together, so the evictions race
            for (uint i = 0; i < perThread; ++i) {
                Update u = update(th, i);
                insertSamples(view, slots[u.key], u.visible, u.total, u.uEvict, p, stats);
            }
            flushVisCacheStats(view, stats);
        });
    for (std::thread& th : pool) th.join();
    return r;
}

TEST(VisCacheTable, RacingInsertsWithEvictionKeepEachKeyInOneSlotAndAccountForEverySample) {
    // Four threads insert into 2 buckets (16 slots) from the same 24 keys, so most inserts of a
    // new key evict, and two threads often want one new key at once. A thread delayed inside its
    // bucket scan can miss a copy of its key that another thread just put into a slot it had
    // read already, and evict a later slot for the same key; every claim and eviction therefore
    // re-checks the bucket and merges a second copy (Table.glsl's mergeDuplicate). Between CPU
    // threads that gap is rare (docs/DESIGN-NOTES.md, "Concurrency and pressure"), so the next two
    // tests make it happen step by step; this one holds the invariants to real races of
    // claims, updates, evictions and merges. After each round, with no thread running:
    //  - no entry is torn, no key sits in two slots of its bucket;
    //  - every attempt landed or was dropped, and so did every sample;
    //  - every landed sample is in the table or left it with an evicted entry (maxHistory is
    //    not reached, so no rescale forgets any);
    //  - occupied slots = claims - merged copies (an eviction reuses a slot, a merge empties one);
    //  - no key holds more samples, or more visible ones, than were inserted for it.
    // Rounds repeat until CAS retries have been seen (up to 20 s): without a race the
    // invariants were not tested under one.
    const uint threads = 4, bucketCount = 2, keyCount = 24, perThread = 20000, minRounds = 16;
    uint64_t merged = 0, evictions = 0;
    int rounds = 0;
    const auto start = std::chrono::steady_clock::now();
    const RaceRounds raced = repeatUntilRaced([&]() -> uint64_t {
        uint64_t retries = 0;
        for (uint i = 0; i < minRounds; ++i, ++rounds) {
            VisCacheCpuTable t(bucketCount);
            VisCacheParams p = tableParams(bucketCount, kDefaultFlags, 65535u, 64u);
            EXPECT_NE(p.flags & kFlagEviction, 0u);
            EvictionRaceRound r = evictionRace(t, p, threads, perThread, keyCount, uint(rounds));
            EXPECT_LT(*std::max_element(r.total.begin(), r.total.end()), uint64_t(p.maxHistory))
                << "no key may reach maxHistory: a rescale forgets samples uncounted";
            VisCacheTableScan scan = scanTable(t.entries());
            EXPECT_EQ(scan.torn, 0u) << "round " << rounds;
            EXPECT_EQ(scan.duplicates, 0u) << "round " << rounds << ": a key in two slots of its bucket";
            EXPECT_EQ(counter(t, kStatInserts) + counter(t, kStatDroppedUpdates), r.attempts) << "round " << rounds;
            EXPECT_EQ(counter(t, kStatSamplesLanded) + counter(t, kStatSamplesDropped), r.samples) << "round " << rounds;
            EXPECT_EQ(scan.totalSamples + counter(t, kStatSamplesEvicted), counter(t, kStatSamplesLanded))
                << "round " << rounds << ": landed samples must be in the table or evicted";
            EXPECT_EQ(scan.occupied + counter(t, kStatDuplicatesMerged), counter(t, kStatClaims)) << "round " << rounds;
            EXPECT_GT(counter(t, kStatEvictions), 0u) << "round " << rounds;
            for (uint k = 0; k < keyCount; ++k) {
                uint64_t e = find(t, slotNumber(k, p));
                EXPECT_LE(entryTotal(e), r.total[k]) << "round " << rounds << ", key " << k;
                EXPECT_LE(entryVisible(e), r.visible[k]) << "round " << rounds << ", key " << k;
            }
            merged += counter(t, kStatDuplicatesMerged);
            evictions += counter(t, kStatEvictions);
            retries += counter(t, kStatCasRetries);
        }
        return retries;
    });
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("[ %u threads, %u keys, %u buckets ] %d rounds in %.2f s: evictions %llu, CAS retries %llu, duplicates merged %llu\n",
                threads, keyCount, bucketCount, rounds, seconds, (unsigned long long)evictions,
                (unsigned long long)raced.evidence, (unsigned long long)merged);
    EXPECT_GT(raced.evidence, 0u) << "no CAS retry in " << rounds
                                  << " rounds: the threads never raced, so the invariants were not tested under a race";
}

/// A VisCacheTableView::beforeAccess hook that runs `interrupt` once, just before the insert's
/// `at`-th table access (1: its first load): the interleaving of a thread delayed there while
/// other threads update the bucket, made exact.
struct Interruption {
    uint at = 0;
    std::function<void()> interrupt;
    uint accesses = 0;
};

void interruptAt(void* context) {
    Interruption& i = *static_cast<Interruption*>(context);
    if (++i.accesses == i.at) i.interrupt();
}

/// Fills a one-bucket table with keys 100.. of the given totals (visible 1 each), in slot order.
void fillBucket(VisCacheCpuTable& t, const VisCacheParams& p, const std::vector<uint>& totals) {
    for (uint i = 0; i < totals.size(); ++i) insert(t, slotNumber(100 + i, p), 1, totals[i], 0.0f, p);
    for (uint i = 0; i < totals.size(); ++i) ASSERT_EQ(entryFingerprint(t.entries()[i]), slotNumber(100 + i, p).fingerprint);
}

TEST(VisCacheTable, AKeyThatTwoRacingEvictionsPutInTwoSlotsEndsInOneWithAllItsSamples) {
    // The race the concurrent test above waits for, step by step. Thread A inserts key K into a
    // full bucket and has read slot 0 (total 2, the weakest) when it is delayed; meanwhile B
    // inserts K too, evicting slot 0, and C inserts W, evicting the now weakest slot 7 (total 3)
    // with a one-sample entry. A reads on: to A, slot 0 still holds the old key and slot 7 is
    // the weakest, so A evicts W there for K - a second copy of K. A's re-check of the bucket
    // finds B's copy in the earlier slot and merges its own into it.
    VisCacheCpuTable t(1);
    VisCacheParams p = tableParams(1);
    fillBucket(t, p, {2, 10, 10, 10, 10, 10, 10, 3});
    const VisCacheSlot k = slotNumber(200, p), w = slotNumber(201, p);
    Interruption between;
    between.at = 2; // A has loaded slot 0 only
    between.interrupt = [&] {
        EXPECT_EQ(insert(t, k, 3, 5, 0.0f, p), uvec2(0u, 0u)) << "B evicts slot 0 for K";
        EXPECT_EQ(insert(t, w, 0, 1, 0.0f, p), uvec2(0u, 0u)) << "C evicts slot 7 for W";
        ASSERT_EQ(entryFingerprint(t.entries()[0]), k.fingerprint);
        ASSERT_EQ(entryFingerprint(t.entries()[7]), w.fingerprint);
    };
    VisCacheTableView a = t.view();
    a.beforeAccess = interruptAt;
    a.accessContext = &between;
    VisCacheLocalStats stats = makeLocalStats();
    const uvec2 before = insertSamples(a, k, 1, 2, 0.0f, p, stats);
    flushVisCacheStats(t.view(), stats);
    ASSERT_GT(between.accesses, 2u) << "the interruption happened";

    VisCacheTableScan scan = scanTable(t.entries());
    EXPECT_EQ(scan.duplicates, 0u) << "K sits in one slot";
    EXPECT_EQ(t.entries()[0], packEntry(k.fingerprint, 4, 7)) << "the earlier copy holds all of K's samples (B's 3/5, A's 1/2)";
    EXPECT_EQ(t.entries()[7], 0u) << "the later copy's slot is free again";
    EXPECT_EQ(before, uvec2(3u, 5u)) << "A's samples joined B's entry, which held 3/5";
    EXPECT_EQ(find(t, w), 0u) << "A's eviction of W stands";
    EXPECT_EQ(counter(t, kStatDuplicatesMerged), 1u);
    EXPECT_EQ(counter(t, kStatEvictions), 3u);
    EXPECT_EQ(counter(t, kStatSamplesEvicted), 2u + 3u + 1u) << "slot 0's old key, slot 7's, then W";
    EXPECT_EQ(scan.totalSamples + counter(t, kStatSamplesEvicted), counter(t, kStatSamplesLanded));
    EXPECT_EQ(scan.occupied + counter(t, kStatDuplicatesMerged), counter(t, kStatClaims));
}

TEST(VisCacheTable, AnEvictionThatRacesAClaimOfItsKeyInALaterSlotMergesTheClaimedCopy) {
    // The copy to merge need not be the re-checking thread's own. Thread A inserts K into a full
    // bucket, has read all of it (slot 0, total 1, is the weakest) and is about to evict slot 0
    // when slot 7 is emptied (by decay here; a merge empties slots too) and B claims it for K
    // and re-checks, finding no other copy. Then A's eviction lands: K in slots 0 and 7. A's
    // re-check finds B's copy in the later slot and merges it into its own.
    VisCacheCpuTable t(1);
    VisCacheParams p = tableParams(1);
    fillBucket(t, p, {1, 10, 10, 10, 10, 10, 10, 1});
    const VisCacheSlot k = slotNumber(200, p);
    Interruption beforeCas;
    beforeCas.at = kBucketSize + 1; // A has loaded every slot, its CAS is next
    beforeCas.interrupt = [&] {
        uint decayed = 0, cleared = 0;
        decayEntry(t.view(), 7, p, decayed, cleared);
        ASSERT_EQ(cleared, 1u);
        EXPECT_EQ(insert(t, k, 1, 3, 0.0f, p), uvec2(0u, 0u)) << "B claims slot 7 for K";
        ASSERT_EQ(entryFingerprint(t.entries()[7]), k.fingerprint);
    };
    VisCacheTableView a = t.view();
    a.beforeAccess = interruptAt;
    a.accessContext = &beforeCas;
    VisCacheLocalStats stats = makeLocalStats();
    EXPECT_EQ(insertSamples(a, k, 2, 2, 0.0f, p, stats), uvec2(0u, 0u)) << "A's own entry is new";
    flushVisCacheStats(t.view(), stats);

    VisCacheTableScan scan = scanTable(t.entries());
    EXPECT_EQ(scan.duplicates, 0u) << "K sits in one slot";
    EXPECT_EQ(t.entries()[0], packEntry(k.fingerprint, 3, 5)) << "A's 2/2 and B's 1/3";
    EXPECT_EQ(t.entries()[7], 0u);
    EXPECT_EQ(counter(t, kStatDuplicatesMerged), 1u);
    EXPECT_EQ(counter(t, kStatSamplesEvicted), 1u) << "slot 0's old key";
    EXPECT_EQ(scan.totalSamples + counter(t, kStatSamplesEvicted) + 1u, counter(t, kStatSamplesLanded))
        << "and the one sample decay took";
}

TEST(VisCacheTable, AFullBucketWithEvictionOffDropsTheNewcomer) {
    VisCacheCpuTable t(1);
    VisCacheParams p = tableParams(1, kDefaultFlags & ~kFlagEviction);
    for (uint i = 0; i < kBucketSize; ++i) insert(t, slotNumber(i, p), 0, 1, 0.0f, p);
    std::vector<uint64_t> before = t.entries();
    VisCacheLocalStats stats = makeLocalStats();
    EXPECT_EQ(insertSamples(t.view(), slotNumber(100, p), 2, 3, 0.0f, p, stats), kDropped);
    EXPECT_EQ(t.entries(), before) << "a rejected update changes nothing";
    EXPECT_EQ(stats.counters[kStatDroppedUpdates], 1u);
    EXPECT_EQ(stats.counters[kStatSamplesDropped], 3u);
    EXPECT_EQ(stats.counters[kStatEvictions], 0u);
    EXPECT_EQ(stats.counters[kStatProbeSlots], kBucketSize) << "all probes examined, all full";
    EXPECT_EQ(find(t, slotNumber(100, p)), 0u);
}

TEST(VisCacheTable, AFullBucketEvictsTheWeakestEntryWithProbabilityOneOverItsTotal) {
    VisCacheParams p = tableParams(1);
    auto fill = [&](VisCacheCpuTable& t) {
        for (uint i = 0; i < kBucketSize; ++i) insert(t, slotNumber(i, p), 1, 10 - i % 7, 0.0f, p); // key 6 is weakest (4)
    };
    // uEvict·total < 1 evicts: with weakest total 4, u = 0.24 evicts and u = 0.26 does not.
    VisCacheCpuTable t(1);
    fill(t);
    EXPECT_EQ(insert(t, slotNumber(100, p), 1, 1, 0.26f, p), kDropped);
    EXPECT_EQ(insert(t, slotNumber(100, p), 1, 1, 0.24f, p), uvec2(0u, 0u)) << "an evicting newcomer starts fresh";
    EXPECT_EQ(find(t, slotNumber(6, p)), 0u) << "the weakest entry is gone";
    for (uint i = 0; i < kBucketSize; ++i)
        if (i != 6) {
            EXPECT_NE(find(t, slotNumber(i, p)), 0u) << "entry " << i << " was not the weakest";
        }
    uint64_t e = find(t, slotNumber(100, p));
    EXPECT_EQ(entryTotal(e), 1u);
    EXPECT_EQ(counter(t, kStatEvictions), 1u);
    EXPECT_EQ(counter(t, kStatDroppedUpdates), 1u);
    EXPECT_EQ(counter(t, kStatClaims), kBucketSize) << "an eviction is not a claim";
}

TEST(VisCacheTable, AnUpdateOfAPresentKeyNeverEvicts) {
    // Even when the key's own entry is the weakest of a full bucket, updating it is an update.
    VisCacheCpuTable t(1);
    VisCacheParams p = tableParams(1);
    for (uint i = 0; i < kBucketSize; ++i) insert(t, slotNumber(i, p), 0, i == 5 ? 1 : 50, 0.0f, p);
    std::vector<uint64_t> before = t.entries();
    EXPECT_EQ(insert(t, slotNumber(5, p), 1, 1, 0.0f, p), uvec2(0u, 1u));
    EXPECT_EQ(counter(t, kStatEvictions), 0u);
    for (uint i = 0; i < kBucketSize; ++i) {
        uint64_t e = find(t, slotNumber(i, p));
        EXPECT_EQ(entryTotal(e), i == 5 ? 2u : 50u);
    }
    size_t changed = 0;
    for (size_t i = 0; i < before.size(); ++i) changed += before[i] != t.entries()[i];
    EXPECT_EQ(changed, 1u) << "one word changed: the key's own";
}

TEST(VisCacheTable, AKeyBehindAClearedSlotIsStillFound) {
    // No tombstones: a slot cleared by decay in front of an entry must not hide it, and a
    // re-insert of that entry's key must update it rather than claim the empty slot twice.
    VisCacheCpuTable t(1);
    VisCacheParams p = tableParams(1);
    insert(t, slotNumber(0, p), 1, 1, 0.0f, p);
    insert(t, slotNumber(1, p), 1, 4, 0.0f, p);
    uint decayed = 0, cleared = 0;
    decayEntry(t.view(), 0, p, decayed, cleared);
    ASSERT_EQ(cleared, 1u);
    ASSERT_EQ(t.entries()[0], 0u);
    EXPECT_NE(find(t, slotNumber(1, p)), 0u);
    EXPECT_EQ(insert(t, slotNumber(1, p), 1, 1, 0.0f, p), uvec2(1u, 4u)) << "the existing entry was updated";
    EXPECT_EQ(scanTable(t.entries()).duplicates, 0u);
    EXPECT_EQ(scanTable(t.entries()).occupied, 1u);
}

struct PressureResult {
    double strongSurvival;
    uint64_t attempts, maxProbeSlots;
};

/// Inserts `strong` keys with 32 samples each, then floods the table with 1-sample keys until
/// distinct keys / entries reaches `loadFactor` (each flood key inserted twice, as a record and
/// a later frame would).
PressureResult pressure(double loadFactor, uint bucketCount) {
    VisCacheCpuTable t(bucketCount);
    VisCacheParams p = tableParams(bucketCount);
    const uint entries = bucketCount * kBucketSize;
    const uint strong = entries / 4;
    const uint distinct = uint(loadFactor * entries);
    std::mt19937 rng(31);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    PressureResult r{0.0, 0, 0};
    uint64_t samples = 0;
    auto op = [&](uint key, uint visible, uint total) {
        VisCacheLocalStats stats = makeLocalStats();
        insertSamples(t.view(), slotNumber(key, p), visible, total, u(rng), p, stats);
        r.maxProbeSlots = std::max<uint64_t>(r.maxProbeSlots, stats.counters[kStatProbeSlots]);
        flushVisCacheStats(t.view(), stats);
        ++r.attempts;
        samples += total;
    };
    for (uint k = 0; k < strong; ++k) op(k, 16, 32);
    for (int pass = 0; pass < 2; ++pass)
        for (uint k = strong; k < distinct; ++k) op(k, k & 1u, 1);
    uint survivors = 0;
    for (uint k = 0; k < strong; ++k) survivors += entryTotal(find(t, slotNumber(k, p))) >= 32u;
    r.strongSurvival = double(survivors) / strong;

    EXPECT_EQ(counter(t, kStatInserts) + counter(t, kStatDroppedUpdates), r.attempts) << "every attempt lands or is dropped";
    EXPECT_EQ(counter(t, kStatSamplesLanded) + counter(t, kStatSamplesDropped), samples);
    EXPECT_LE(counter(t, kStatProbeSlots), r.attempts * kBucketSize);
    VisCacheTableScan scan = scanTable(t.entries());
    EXPECT_EQ(scan.occupied, counter(t, kStatClaims)) << "evictions reuse slots, claims fill them";
    EXPECT_EQ(scan.torn + scan.duplicates, 0u);
    if (loadFactor > 1.0) {
        EXPECT_GT(counter(t, kStatEvictions), 0u) << "an overfull table must evict";
    }
    std::printf("[ load %.1f ] strong survival %.4f, claims %llu, evictions %llu, dropped %llu, occupancy %.3f\n", loadFactor,
                r.strongSurvival, (unsigned long long)counter(t, kStatClaims), (unsigned long long)counter(t, kStatEvictions),
                (unsigned long long)counter(t, kStatDroppedUpdates), scan.occupancy);
    return r;
}

TEST(VisCacheTable, StrongEntriesSurviveAFloodOfOneSampleKeys) {
    // Eviction replaces the weakest entry with probability 1/total, so entries with many
    // samples outlive a flood of new keys at any load factor (>= 95% of them, by requirement),
    // and no operation examines more than one bucket (8 slots) — single-threaded, no retries.
    for (double loadFactor : {0.5, 1.0, 1.5, 2.0}) {
        PressureResult r = pressure(loadFactor, 4096);
        EXPECT_GE(r.strongSurvival, 0.95) << "load factor " << loadFactor;
        EXPECT_LE(r.maxProbeSlots, kBucketSize) << "load factor " << loadFactor;
    }
}

TEST(VisCacheTable, AMissExaminesOneBucketAndAHitStopsAtItsSlot) {
    VisCacheCpuTable t(1);
    VisCacheParams p = tableParams(1);
    for (uint i = 0; i < kBucketSize; ++i) insert(t, slotNumber(i, p), 0, 1, 0.0f, p);
    VisCacheLocalStats stats = makeLocalStats();
    findEntry(t.view(), slotNumber(3, p), stats);
    EXPECT_EQ(stats.counters[kStatProbeSlots], 4u) << "the 4th slot holds key 3";
    stats = makeLocalStats();
    findEntry(t.view(), slotNumber(100, p), stats);
    EXPECT_EQ(stats.counters[kStatProbeSlots], kBucketSize);
}

TEST(VisCacheTable, DecayHalvesCountsRoundingVisibleToNearest) {
    VisCacheCpuTable t(1);
    VisCacheParams p = tableParams(1);
    const uvec2 cases[][2] = {{uvec2(7, 10), uvec2(4, 5)},   // 3.5 rounds up
                              {uvec2(3, 10), uvec2(2, 5)},   // 1.5 rounds up
                              {uvec2(0, 9), uvec2(0, 4)},
                              {uvec2(9, 9), uvec2(4, 4)},    // never above the halved total
                              {uvec2(65535, 65535), uvec2(32767, 32767)},
                              {uvec2(1, 2), uvec2(1, 1)}};
    for (const auto& c : cases) {
        t.entries()[0] = packEntry(0xabcdu, c[0].x, c[0].y);
        uint decayed = 0, cleared = 0;
        decayEntry(t.view(), 0, p, decayed, cleared);
        EXPECT_EQ(entryFingerprint(t.entries()[0]), 0xabcdu);
        EXPECT_EQ(entryVisible(t.entries()[0]), c[1].x) << c[0].x << "/" << c[0].y;
        EXPECT_EQ(entryTotal(t.entries()[0]), c[1].y) << c[0].x << "/" << c[0].y;
        EXPECT_EQ(decayed, 1u);
        EXPECT_EQ(cleared, 0u);
    }
}

TEST(VisCacheTable, DecayClearsEntriesWithOneSampleAndTheyMissThen) {
    VisCacheCpuTable t(4);
    VisCacheParams p = tableParams(4);
    VisCacheSlot s = slotNumber(1, p);
    insert(t, s, 1, 1, 0.0f, p);
    uint index = s.bucket * kBucketSize; // the first slot of its bucket
    ASSERT_NE(t.entries()[index], 0u);
    uint decayed = 0, cleared = 0;
    decayEntry(t.view(), index, p, decayed, cleared);
    EXPECT_EQ(t.entries()[index], 0u);
    EXPECT_EQ(decayed, 1u);
    EXPECT_EQ(cleared, 1u);
    EXPECT_EQ(find(t, s), 0u) << "a cleared entry misses";
    decayEntry(t.view(), index, p, decayed, cleared);
    EXPECT_EQ(decayed, 1u) << "an empty slot is not aged again";
    EXPECT_EQ(insert(t, s, 0, 1, 0.0f, p), uvec2(0u, 0u)) << "and its key starts over";
}

TEST(VisCacheTable, RepeatedDecayForgetsEveryEntry) {
    VisCacheCpuTable t(64);
    VisCacheParams p = tableParams(64);
    std::mt19937 rng(32);
    for (uint k = 0; k < 200; ++k) insert(t, slotNumber(k, p), 0, 1 + rng() % 1000, 0.0f, p);
    uint64_t before = scanTable(t.entries()).occupied;
    ASSERT_GT(before, 150u);
    uint decayed = 0, cleared = 0;
    for (int sweep = 0; sweep < 10; ++sweep)
        for (uint i = 0; i < t.entries().size(); ++i) decayEntry(t.view(), i, p, decayed, cleared);
    EXPECT_EQ(scanTable(t.entries()).occupied, 0u) << "ten halvings take any total below 1024 to zero";
    EXPECT_EQ(cleared, before);
}

} // namespace
} // namespace viscache::test
