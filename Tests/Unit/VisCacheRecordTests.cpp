// The multilevel cache (Shaders/VisCache/VisCache.glsl): records write coarse-to-fine with
// coupled adaptation (variance decides how fine), lookups return the finest trusted level, one
// ray also updates the distance bins it implies, and bad queries never touch the table.
#include "VisCache/VisCacheConfig.h"
#include "VisCache/VisCacheTable.h"
#include <gtest/gtest.h>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

namespace viscache::test {
namespace {

using namespace viscache::shader;

const float kNaN = std::numeric_limits<float>::quiet_NaN();
const uint kTrust = 4u;
const uint kLevels = 4u;
const uint kQueryBin = 30u;
const vec3 kJitter(0.5f);
/// Distance monotonicity is off by default (it extrapolates across a whole direction cone);
/// its tests switch it on.
const uint kWithMonotonicity = kDefaultFlags | kFlagMonotonicity;

VisCacheParams recordParams(uint flags = kDefaultFlags) {
    VisCacheConfig c;
    c.levels = kLevels;
    c.trustThreshold = kTrust;
    c.refineVariance = 0.01f;
    c.maxMonotoneBins = 4;
    c.flags = flags;
    return makeShaderParams(c, VisCacheView{}, 4096u, 1u, 0u);
}

/// Distance inside `bin` of the given level (the geometric middle of its range).
float distanceInBin(const VisCacheQuery& q, uint level, uint bin, const VisCacheParams& p) {
    vec2 r = distanceBinRange(bin, makeKeyFrame(q, level, p, kJitter).cellSize, p);
    if (bin == 0) return 0.5f * r.y;
    if (bin == kDistanceBinCount - 1) return 2.0f * r.x; // the last finite bin never ends
    return std::sqrt(r.x) * std::sqrt(r.y);
}

/// A surface query whose light lies in distance bin kQueryBin at the finest level.
VisCacheQuery surfaceQuery(const VisCacheParams& p) {
    VisCacheQuery q{};
    q.posW = vec3(1.0f, 2.0f, 3.0f);
    q.normalW = vec3(0.0f, 0.0f, 1.0f);
    q.dirW = glm::normalize(vec3(0.3f, 0.4f, 0.8f));
    q.posB = vec3(0.0f);
    q.mode = kModePosNormDirDist;
    q.distance = distanceInBin(q, kLevels - 1, kQueryBin, p);
    return q;
}

struct Cache {
    VisCacheCpuTable table{4096u};
    VisCacheParams p;
    explicit Cache(uint flags = kDefaultFlags) : p(recordParams(flags)) {}

    uint record(const VisCacheQuery& q, bool visible, float hitT = 0.0f) {
        VisCacheLocalStats stats = makeLocalStats();
        uint written = visCacheRecord(table.view(), q, visible, hitT, kJitter, 0.5f, p, stats);
        flushVisCacheStats(table.view(), stats);
        return written;
    }
    VisCacheLookupResult lookup(const VisCacheQuery& q, uint maxLevel = kLevels - 1) {
        VisCacheLocalStats stats = makeLocalStats();
        VisCacheLookupResult r = visCacheLookup(table.view(), q, kJitter, maxLevel, p, stats);
        flushVisCacheStats(table.view(), stats);
        return r;
    }
    VisCacheSlot slot(const VisCacheQuery& q, uint level, uint bin) const {
        return slotOfKey(withDistanceBin(makeKeyFrame(q, level, p, kJitter).key, bin), p);
    }
    /// (visible, total) of the entry of `q` at `level` in distance bin `bin`; (0,0) if absent.
    uvec2 counts(const VisCacheQuery& q, uint level, uint bin) {
        VisCacheLocalStats stats = makeLocalStats();
        uint64_t e = findEntry(table.view(), slot(q, level, bin), stats);
        return uvec2(entryVisible(e), entryTotal(e));
    }
    uvec2 counts(const VisCacheQuery& q, uint level) { return counts(q, level, distanceBin(q.distance, cellSizeAt(q, level), p)); }
    float cellSizeAt(const VisCacheQuery& q, uint level) const { return makeKeyFrame(q, level, p, kJitter).cellSize; }
    void put(const VisCacheQuery& q, uint level, uint visible, uint total) {
        VisCacheLocalStats stats = makeLocalStats();
        insertSamples(table.view(), slot(q, level, distanceBin(q.distance, cellSizeAt(q, level), p)), visible, total, 0.5f, p, stats);
    }
    uint64_t counter(uint c) const { return table.counters()[c]; }
    uint64_t occupied() { return scanTable(table.entries()).occupied; }
};

TEST(VisCacheRecord, TheQueryDistanceIsInTheIntendedBinAtEveryLevel) {
    // Fixture check: the distance bins are relative to each level's cell size, so the query's
    // bin shifts by binsPerOctave per level; the monotonicity tests use the finest level's.
    Cache c;
    VisCacheQuery q = surfaceQuery(c.p);
    EXPECT_EQ(distanceBin(q.distance, c.cellSizeAt(q, kLevels - 1), c.p), kQueryBin);
    for (uint level = 0; level + 1 < kLevels; ++level)
        EXPECT_EQ(distanceBin(q.distance, c.cellSizeAt(q, level), c.p), kQueryBin - (kLevels - 1 - level) * c.p.distanceBinsPerOctave);
}

TEST(VisCacheRecord, BootstrapWritesEveryLevel) {
    Cache c(kDefaultFlags & ~kFlagMonotonicity);
    VisCacheQuery q = surfaceQuery(c.p);
    EXPECT_EQ(c.record(q, true), kLevels);
    for (uint level = 0; level < kLevels; ++level) EXPECT_EQ(c.counts(q, level), uvec2(1u, 1u)) << "level " << level;
    EXPECT_EQ(c.occupied(), kLevels);
    // Until level 0 is trusted, every record keeps writing every level.
    for (uint i = 1; i < kTrust; ++i) EXPECT_EQ(c.record(q, true), kLevels);
    for (uint level = 0; level < kLevels; ++level) EXPECT_EQ(c.counts(q, level), uvec2(kTrust, kTrust));
}

TEST(VisCacheRecord, ATrustedSmoothCoarseLevelStopsTheWriteAtLevelZero) {
    Cache c(kDefaultFlags & ~kFlagMonotonicity);
    VisCacheQuery q = surfaceQuery(c.p);
    for (uint i = 0; i < kTrust; ++i) c.record(q, true);
    EXPECT_EQ(c.record(q, true), 1u) << "µ = 1, variance 0 < refineVariance: coarse is enough";
    EXPECT_EQ(c.counts(q, 0), uvec2(kTrust + 1, kTrust + 1));
    for (uint level = 1; level < kLevels; ++level) EXPECT_EQ(c.counts(q, level), uvec2(kTrust, kTrust)) << "level " << level;
}

TEST(VisCacheRecord, HighVarianceRefinesToTheFinestLevel) {
    Cache c(kDefaultFlags & ~kFlagMonotonicity);
    VisCacheQuery q = surfaceQuery(c.p);
    for (uint i = 0; i < kTrust; ++i) c.record(q, i % 2 == 0);
    for (uint i = 0; i < 6; ++i) EXPECT_EQ(c.record(q, i % 2 == 0), kLevels) << "µ(1-µ) = 0.25 >= refineVariance";
    for (uint level = 0; level < kLevels; ++level) EXPECT_EQ(c.counts(q, level).y, kTrust + 6);
}

TEST(VisCacheRecord, RefinementStopsBelowTheFirstSmoothLevel) {
    // A shadow edge seen coarsely (level 0 mixed) may be smooth one level finer: the write
    // descends to level 1 and stops there.
    Cache c(kDefaultFlags & ~kFlagMonotonicity);
    VisCacheQuery q = surfaceQuery(c.p);
    c.put(q, 0, kTrust, 2 * kTrust); // µ = 0.5
    c.put(q, 1, kTrust, kTrust);     // µ = 1
    EXPECT_EQ(c.record(q, true), 2u);
    EXPECT_EQ(c.counts(q, 2), uvec2(0u, 0u)) << "level 2 untouched";
}

TEST(VisCacheRecord, WithoutVarianceGatingEveryRecordWritesEveryLevel) {
    Cache c(kDefaultFlags & ~(kFlagMonotonicity | kFlagVarianceGatedWrites));
    VisCacheQuery q = surfaceQuery(c.p);
    for (uint i = 0; i < 3 * kTrust; ++i) EXPECT_EQ(c.record(q, true), kLevels);
}

TEST(VisCacheRecord, LookupReturnsTheFinestTrustedLevelOfAnUnbrokenChain) {
    // Levels 0 and 1 trusted (and mixed, so the walk goes on), level 2 one sample short, level 3
    // trusted: the walk stops at the first untrusted level (a finer entry below an untrusted one
    // is not used).
    Cache c;
    VisCacheQuery q = surfaceQuery(c.p);
    c.put(q, 0, 2, kTrust);
    c.put(q, 1, 1, kTrust);
    c.put(q, 2, 2, kTrust - 1);
    c.put(q, 3, 3, kTrust);
    VisCacheLookupResult r = c.lookup(q);
    EXPECT_EQ(r.level, 1);
    EXPECT_EQ(r.visible, 1u);
    EXPECT_EQ(r.total, kTrust);
    EXPECT_EQ(c.counter(kStatHitsLevel0 + 1), 1u);
    c.put(q, 2, 0, 1);
    r = c.lookup(q);
    EXPECT_EQ(r.level, 3) << "all levels trusted: the finest answers";
    EXPECT_EQ(r.visible, 3u);
    EXPECT_EQ(c.lookup(q, 0).level, 0) << "maxLevel limits the walk";
    EXPECT_EQ(c.lookup(q, kLevels + 3).level, 3) << "a maxLevel beyond the levels does not";
    EXPECT_EQ(c.lookup(q, 0xffffffffu).level, 3) << "nor does the largest, as 'no limit'";
}

TEST(VisCacheRecord, LookupStopsAtASmoothLevelWhoseFinerEntriesGatedRecordsNoLongerWrite) {
    Cache c;
    VisCacheQuery q = surfaceQuery(c.p);
    c.put(q, 0, kTrust, kTrust);     // µ = 1: variance 0 < refineVariance
    c.put(q, 1, 0, kTrust);          // a stale bootstrap entry below it
    EXPECT_EQ(c.lookup(q).level, 0) << "the smooth level answers";
    Cache ungated(kDefaultFlags & ~kFlagVarianceGatedWrites);
    ungated.put(q, 0, kTrust, kTrust);
    ungated.put(q, 1, 0, kTrust);
    EXPECT_EQ(ungated.lookup(q).level, 1) << "ungated records write every level, so every level is current";
}

TEST(VisCacheRecord, LookupOfAnUnknownOrUntrustedQueryMisses) {
    Cache c;
    VisCacheQuery q = surfaceQuery(c.p);
    VisCacheLookupResult r = c.lookup(q);
    EXPECT_EQ(r.level, -1);
    EXPECT_EQ(r.total, 0u);
    c.put(q, 0, 1, kTrust - 1);
    EXPECT_EQ(c.lookup(q).level, -1);
    EXPECT_EQ(c.counter(kStatMisses), 2u);
}

TEST(VisCacheRecord, RecordsThenLookupsAgree) {
    // After bootstrap in a smooth region every level holds the same trusted µ; the walk stops
    // at the coarsest (smooth), and without gating it reaches the finest.
    for (uint flags : {kDefaultFlags, kDefaultFlags & ~kFlagVarianceGatedWrites}) {
        Cache c(flags);
        VisCacheQuery q = surfaceQuery(c.p);
        for (uint i = 0; i < kTrust; ++i) c.record(q, false, 0.5f * q.distance);
        VisCacheLookupResult r = c.lookup(q);
        EXPECT_EQ(r.level, flags == kDefaultFlags ? 0 : int(kLevels) - 1);
        EXPECT_EQ(r.visible, 0u);
        EXPECT_EQ(r.total, kTrust);
        for (uint level = 0; level < kLevels; ++level) EXPECT_EQ(c.counts(q, level), uvec2(0u, kTrust)) << "level " << level;
    }
}

TEST(VisCacheRecord, AnOccludedRayMarksFartherBinsOccluded) {
    // Occluder at hitT (bin kQueryBin-2): the bins beyond it get V = 0, up to maxMonotoneBins of
    // them; the query's own bin is skipped (it has its one sample from the record itself), bins
    // up to the hit's bin are untouched. Only the finest level written gets them.
    Cache c(kWithMonotonicity);
    VisCacheQuery q = surfaceQuery(c.p);
    const uint finest = kLevels - 1, hitBin = kQueryBin - 2;
    float hitT = distanceInBin(q, finest, hitBin, c.p);
    ASSERT_EQ(c.record(q, false, hitT), kLevels);
    EXPECT_EQ(c.counts(q, finest, kQueryBin), uvec2(0u, 1u)) << "the query's own bin once, not twice";
    for (uint bin : {hitBin + 1, kQueryBin + 1, kQueryBin + 2, kQueryBin + 3})
        EXPECT_EQ(c.counts(q, finest, bin), uvec2(0u, 1u)) << "bin " << bin;
    for (uint bin = 0; bin <= hitBin; ++bin) EXPECT_EQ(c.counts(q, finest, bin).y, 0u) << "nearer bin " << bin;
    for (uint bin = kQueryBin + 4; bin <= kInfiniteDistanceBin; ++bin) EXPECT_EQ(c.counts(q, finest, bin).y, 0u) << "bin " << bin;
    EXPECT_EQ(c.counter(kStatMonotoneUpdates), 4u);
    EXPECT_EQ(c.occupied(), kLevels + 4) << "coarser levels got only their query bin";
}

TEST(VisCacheRecord, AnOccludedRayFarNearerThanTheLightMarksTheBinsJustBeyondTheHit) {
    Cache c(kWithMonotonicity);
    VisCacheQuery q = surfaceQuery(c.p);
    const uint finest = kLevels - 1, hitBin = kQueryBin - 10;
    c.record(q, false, distanceInBin(q, finest, hitBin, c.p));
    for (uint bin = hitBin + 1; bin <= hitBin + 4; ++bin) EXPECT_EQ(c.counts(q, finest, bin), uvec2(0u, 1u)) << "bin " << bin;
    EXPECT_EQ(c.counts(q, finest, hitBin + 5).y, 0u) << "the budget is spent";
    EXPECT_EQ(c.counts(q, finest, hitBin).y, 0u);
}

TEST(VisCacheRecord, AnUnoccludedRayMarksNearerBinsVisible) {
    Cache c(kWithMonotonicity);
    VisCacheQuery q = surfaceQuery(c.p);
    const uint finest = kLevels - 1;
    c.record(q, true, q.distance);
    EXPECT_EQ(c.counts(q, finest, kQueryBin), uvec2(1u, 1u));
    for (uint bin = kQueryBin - 4; bin < kQueryBin; ++bin) EXPECT_EQ(c.counts(q, finest, bin), uvec2(1u, 1u)) << "bin " << bin;
    EXPECT_EQ(c.counts(q, finest, kQueryBin - 5).y, 0u) << "the budget is spent";
    for (uint bin = kQueryBin + 1; bin <= kInfiniteDistanceBin; ++bin) EXPECT_EQ(c.counts(q, finest, bin).y, 0u) << "farther bin " << bin;
    EXPECT_EQ(c.counter(kStatMonotoneUpdates), 4u);
}

TEST(VisCacheRecord, AnUnoccludedRayToInfinityMarksTheFarthestFiniteBinsVisible) {
    Cache c(kWithMonotonicity);
    VisCacheQuery q = surfaceQuery(c.p);
    q.distance = std::numeric_limits<float>::infinity();
    c.record(q, true, q.distance);
    const uint finest = kLevels - 1;
    EXPECT_EQ(c.counts(q, finest, kInfiniteDistanceBin), uvec2(1u, 1u));
    for (uint bin = kDistanceBinCount - 4; bin < kDistanceBinCount; ++bin) EXPECT_EQ(c.counts(q, finest, bin), uvec2(1u, 1u)) << bin;
    EXPECT_EQ(c.counts(q, finest, kDistanceBinCount - 5).y, 0u);
}

TEST(VisCacheRecord, NoBinIsImpliedBeyondTheEdgesOfTheBinRange) {
    Cache c(kWithMonotonicity);
    VisCacheQuery q = surfaceQuery(c.p);
    const uint finest = kLevels - 1;
    q.distance = distanceInBin(q, finest, 0, c.p);
    c.record(q, true, q.distance);
    EXPECT_EQ(c.counter(kStatMonotoneUpdates), 0u) << "nothing is nearer than bin 0";
    q.distance = distanceInBin(q, finest, kDistanceBinCount - 1, c.p);
    c.record(q, false, q.distance);
    EXPECT_EQ(c.counter(kStatMonotoneUpdates), 0u) << "no finite bin is farther than the last";
}

TEST(VisCacheRecord, AnOccludedRayWithoutAFiniteHitDistanceImpliesNothing) {
    Cache c(kWithMonotonicity);
    VisCacheQuery q = surfaceQuery(c.p);
    for (float hitT : {kNaN, std::numeric_limits<float>::infinity(), -1.0f}) c.record(q, false, hitT);
    EXPECT_EQ(c.counter(kStatMonotoneUpdates), 0u);
    EXPECT_EQ(c.occupied(), kLevels);
}

TEST(VisCacheRecord, MonotonicityOffOrWithoutBudgetUpdatesOnlyTheQueryBins) {
    for (bool flagOff : {true, false}) {
        Cache c(flagOff ? kDefaultFlags & ~kFlagMonotonicity : kWithMonotonicity);
        if (!flagOff) c.p.maxMonotoneBins = 0;
        VisCacheQuery q = surfaceQuery(c.p);
        c.record(q, false, distanceInBin(q, kLevels - 1, kQueryBin - 3, c.p));
        c.record(q, true, q.distance);
        EXPECT_EQ(c.counter(kStatMonotoneUpdates), 0u);
        EXPECT_EQ(c.occupied(), kLevels);
    }
}

TEST(VisCacheRecord, PointPairQueriesHaveNoDistanceBinsToImply) {
    Cache c;
    VisCacheQuery q = surfaceQuery(c.p);
    q.mode = kModePosPos;
    q.posB = vec3(-4.0f, 0.5f, 2.0f);
    EXPECT_EQ(c.record(q, false, 0.1f), kLevels);
    EXPECT_EQ(c.counter(kStatMonotoneUpdates), 0u);
    EXPECT_EQ(c.occupied(), kLevels);
    EXPECT_EQ(c.lookup(q).level, -1) << "one sample is not trusted";
}

TEST(VisCacheRecord, UncacheableQueriesAreNeitherLookedUpNorInserted) {
    Cache c;
    VisCacheQuery good = surfaceQuery(c.p);
    std::vector<VisCacheQuery> bad(4, good);
    bad[0].posW.x = kNaN;
    bad[1].normalW.y = kNaN;
    bad[2].dirW.z = std::numeric_limits<float>::infinity();
    bad[3].distance = kNaN;
    for (const VisCacheQuery& q : bad) {
        EXPECT_EQ(c.record(q, true, 1.0f), 0u);
        EXPECT_EQ(c.lookup(q).level, -1);
    }
    EXPECT_EQ(c.occupied(), 0u) << "nothing inserted";
    EXPECT_EQ(c.counter(kStatRejectedNonFinite), 2 * bad.size());
    EXPECT_EQ(c.counter(kStatInserts) + c.counter(kStatDroppedUpdates), 0u);
    EXPECT_EQ(c.counter(kStatProbeSlots), 0u) << "no bucket was read";
    EXPECT_EQ(c.counter(kStatMisses), 0u) << "a rejected lookup is not a miss";
}

TEST(VisCacheRecord, EveryLookupIsCountedExactlyOnce) {
    // lookups = rejected + misses + hits of every level, for any mix of queries.
    Cache c;
    std::mt19937 rng(51);
    std::uniform_real_distribution<float> u(-3.0f, 3.0f);
    VisCacheQuery base = surfaceQuery(c.p);
    for (int i = 0; i < 3000; ++i) {
        VisCacheQuery q = base;
        q.posW = vec3(u(rng), u(rng), u(rng));
        if (i % 5 == 0) q.posW.y = kNaN; // rejected lookups (i % 10 == 0) and records (i % 10 == 5)
        if (i % 2) c.record(q, i % 3 == 0, 0.5f * q.distance);
        else c.lookup(q);
    }
    uint64_t answered = c.counter(kStatRejectedNonFinite) + c.counter(kStatMisses);
    for (uint level = 0; level < kMaxLevels; ++level) answered += c.counter(kStatHitsLevel0 + level);
    uint64_t recordRejects = 0;
    for (int i = 1; i < 3000; i += 2) recordRejects += i % 5 == 0;
    EXPECT_EQ(c.counter(kStatLookups), 1500u);
    EXPECT_EQ(answered - recordRejects, c.counter(kStatLookups));
}

} // namespace
} // namespace viscache::test
