// Counter slots of the statistics buffer (64-bit each). Threads count locally and flush once.
//
// Counting is compiled out of GLSL builds with VISCACHE_STATISTICS 0 (the render passes' default
// unless the VisCache pass's `statistics` property asks for them): the per-thread array, its
// updates and the flush (a subgroup sum and an atomic per counter) cost a cache-evaluating
// shader more than its hash lookups on lavapipe (docs/DESIGN.md, "What the cache costs"). The
// C++ build always counts (the CPU tests check the counters).
#ifndef VISCACHE_STATISTICS_GLSL
#define VISCACHE_STATISTICS_GLSL
#include "VisCache/Params.glsl"

#ifndef VISCACHE_STATISTICS
#define VISCACHE_STATISTICS 1
#endif

VC_BEGIN_NAMESPACE

const uint kStatLookups = 0u;
const uint kStatTraced = 1u;
const uint kStatSkipped = 2u;
const uint kStatMisses = 3u;          ///< no trusted level: traced unconditionally
const uint kStatInserts = 4u;         ///< entry updates that landed (one per CAS success)
const uint kStatCasRetries = 5u;
const uint kStatDroppedUpdates = 6u;  ///< gave up after maxCasRetries, or rejected by a full bucket
const uint kStatEvictions = 7u;
const uint kStatClaims = 8u;          ///< new entries
const uint kStatProbeSlots = 9u;      ///< bucket slots examined by lookups + inserts
const uint kStatMonotoneUpdates = 10u;
const uint kStatCombinedLanes = 11u;  ///< lanes whose samples rode on another lane's CAS
const uint kStatRejectedNonFinite = 12u;
const uint kStatDecayed = 13u;        ///< entries aged by the decay sweep
const uint kStatDecayCleared = 14u;
const uint kStatSamplesLanded = 15u;  ///< samples carried by successful CASes (combined lanes included)
const uint kStatHitsLevel0 = 16u;     ///< + level: lookups answered by that level
const uint kStatSamplesDropped = 24u; ///< samples of dropped updates
/// Samples that left the table with an evicted entry (its total), and those of a merged duplicate
/// whose merge could not land (Table.glsl's mergeDuplicate). Without saturation or decay,
/// samplesLanded = the table's samples + samplesEvicted.
const uint kStatSamplesEvicted = 25u;
const uint kStatDuplicatesMerged = 26u; ///< second copies of a key found after a claim or eviction, emptied
const uint kStatCounterCount = 27u;

/// Per-thread counters, flushed to the statistics buffer once per thread (or per subgroup).
struct VisCacheLocalStats {
    uint counters[kStatCounterCount];
};

VC_FUNC VisCacheLocalStats makeLocalStats() {
    VisCacheLocalStats s;
    for (uint i = 0u; i < kStatCounterCount; ++i) s.counters[i] = 0u;
    return s;
}

#if VISCACHE_STATISTICS
#define VC_STAT_ADD(stats, slot, n) stats.counters[slot] += (n)
/// A lookup's outcome: the level that answered it, or a miss (level -1). The level is counted
/// through constant indices only: one dynamically indexed update keeps a compiler from keeping
/// the array in registers, and every other counter then goes through memory too.
VC_FUNC void countLookupResult(VC_INOUT(VisCacheLocalStats) stats, int level) {
    stats.counters[kStatMisses] += level < 0 ? 1u : 0u;
    for (uint i = 0u; i < kMaxLevels; ++i) stats.counters[kStatHitsLevel0 + i] += level == int(i) ? 1u : 0u;
}
#define VC_STAT_ADD_LOOKUP_RESULT(stats, level) countLookupResult(stats, level)
#else
#define VC_STAT_ADD(stats, slot, n)
#define VC_STAT_ADD_LOOKUP_RESULT(stats, level)
#endif

VC_END_NAMESPACE

#endif
