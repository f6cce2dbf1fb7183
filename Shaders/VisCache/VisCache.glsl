// The multilevel cache on top of the table: coarse-to-fine lookups, records with coupled
// adaptation (variance gates how fine an insert writes) and distance monotonicity.
// GLSL consumers include VisCache/VisCacheGpu.glsl (which declares the buffers first);
// C++ includes this file (through Source/VisCache/VisCacheShared.h).
#ifndef VISCACHE_VISCACHE_GLSL
#define VISCACHE_VISCACHE_GLSL
#include "VisCache/Estimator.glsl"
#include "VisCache/Table.glsl"

VC_BEGIN_NAMESPACE

/// Inserts with subgroup combining where the GPU has subgroups and the flag asks for it.
VC_FUNC uvec2 visCacheInsert(VC_TABLE_PARAM VisCacheSlot s, uint addVisible, uint addTotal, float uEvict, VisCacheParams p,
                             VC_INOUT(VisCacheLocalStats) stats) {
#ifndef __cplusplus
    if ((p.flags & kFlagSubgroupCombine) != 0u) return insertSamplesCombined(s, addVisible, addTotal, uEvict, p, stats);
#endif
    return insertSamples(VC_TABLE_ARG s, addVisible, addTotal, uEvict, p, stats);
}

struct VisCacheLookupResult {
    uint visible;  ///< counts of the finest trusted level
    uint total;    ///< 0: no trusted level (a miss)
    int level;     ///< finest trusted level, -1 for a miss
};

VC_FUNC VisCacheLookupResult makeMiss() {
    VisCacheLookupResult r;
    r.visible = 0u;
    r.total = 0u;
    r.level = -1;
    return r;
}

/// Walks the levels coarse to fine while they are trusted and returns the finest trusted one
/// (a finer level exists only where inserts refined, i.e. below high-variance parents).
/// `maxLevel` < levelCount limits the walk (RIS selection looks at level 0 only).
VC_FUNC VisCacheLookupResult visCacheLookup(VC_TABLE_PARAM VisCacheQuery q, vec3 jitter, uint maxLevel, VisCacheParams p,
                                            VC_INOUT(VisCacheLocalStats) stats) {
    VisCacheLookupResult r = makeMiss();
    VC_STAT_ADD(stats, kStatLookups, 1u);
    if (!isCacheableQuery(q)) {
        VC_STAT_ADD(stats, kStatRejectedNonFinite, 1u);
        return r;
    }
    uint levels = min(p.levelCount, kMaxLevels);
    if (maxLevel < levels) levels = maxLevel + 1u; // (maxLevel + 1 would wrap for ~0u = "all levels")
    KeyBasis basis = makeKeyBasis(q, p, jitter);
    for (uint level = 0u; level < levels; ++level) {
        uint64_t e = findEntry(VC_TABLE_ARG slotOfKey(keyAt(basis, q, level, p), p), stats);
        if (e == 0ul || entryTotal(e) < max(p.trustThreshold, 1u)) break;
        r.visible = entryVisible(e);
        r.total = entryTotal(e);
        r.level = int(level);
        // Below a smooth level, gated records stop writing (visCacheRecord): a finer entry
        // there holds only bootstrap samples and goes stale, and probing it costs a bucket scan.
        if ((p.flags & kFlagVarianceGatedWrites) != 0u) {
            VC_PRECISE float mu = float(r.visible) / float(r.total);
            VC_PRECISE float variance = mu * (1.0f - mu);
            if (variance < p.refineVariance) break;
        }
    }
    VC_STAT_ADD_LOOKUP_RESULT(stats, r.level);
    return r;
}

/// A ray from the query's shading point occluded at (any-hit) distance hitT implies V = 0 for
/// every farther distance bin of the same direction cell; an unoccluded ray of length D implies
/// V = 1 for every bin entirely nearer than D. At most maxMonotoneBins extra bins, at the
/// finest level the record wrote.
VC_FUNC void applyDistanceMonotonicity(VC_TABLE_PARAM VisCacheQuery q, KeyFrame f, bool visible, float hitT, float uEvict,
                                       VisCacheParams p, VC_INOUT(VisCacheLocalStats) stats) {
    uint queryBin = distanceBin(q.distance, f.cellSize, p);
    uint budget = p.maxMonotoneBins;
    if (!visible) {
        if (!isFiniteFloat(hitT) || !(hitT >= 0.0f)) return;
        for (uint b = distanceBin(hitT, f.cellSize, p) + 1u; b < kDistanceBinCount && budget > 0u; ++b) {
            if (b == queryBin) continue;
            visCacheInsert(VC_TABLE_ARG slotOfKey(withDistanceBin(f.key, b), p), 0u, 1u, uEvict, p, stats);
            VC_STAT_ADD(stats, kStatMonotoneUpdates, 1u);
            budget -= 1u;
        }
    } else {
        uint nearest = queryBin == kInfiniteDistanceBin ? kDistanceBinCount : queryBin;
        for (uint b = nearest; b > 0u && budget > 0u; --b) {
            visCacheInsert(VC_TABLE_ARG slotOfKey(withDistanceBin(f.key, b - 1u), p), 1u, 1u, uEvict, p, stats);
            VC_STAT_ADD(stats, kStatMonotoneUpdates, 1u);
            budget -= 1u;
        }
    }
}

/// Records one traced visibility sample. Coupled adaptation: level 0 is always written; a
/// finer level is written only while the level above it is untrusted (bootstrap) or has high
/// variance µ(1-µ) >= refineVariance — smooth regions stay coarse, shadow edges refine.
/// Returns the number of levels written (0 for an uncacheable query).
VC_FUNC uint visCacheRecord(VC_TABLE_PARAM VisCacheQuery q, bool visible, float hitT, vec3 jitter, float uEvict,
                            VisCacheParams p, VC_INOUT(VisCacheLocalStats) stats) {
    if (!isCacheableQuery(q)) {
        VC_STAT_ADD(stats, kStatRejectedNonFinite, 1u);
        return 0u;
    }
    uint levels = min(p.levelCount, kMaxLevels);
    uint written = 0u;
    KeyFrame finest;
    KeyBasis basis = makeKeyBasis(q, p, jitter);
    for (uint level = 0u; level < levels; ++level) {
        KeyFrame f = keyFrameAt(basis, q, level, p);
        VisCacheKey key = q.mode == kModePosPos ? f.key : withDistanceBin(f.key, distanceBin(q.distance, f.cellSize, p));
        uvec2 before = visCacheInsert(VC_TABLE_ARG slotOfKey(key, p), visible ? 1u : 0u, 1u, uEvict, p, stats);
        written += 1u;
        finest = f;
        if ((p.flags & kFlagVarianceGatedWrites) == 0u) continue;
        if (before.y == 0xffffffffu) break;                  // dropped: the bucket is contested
        if (before.y < max(p.trustThreshold, 1u)) continue;  // bootstrap: write every level
        // f literals and VC_PRECISE: the refinement decision must be the same in both builds.
        VC_PRECISE float mu = float(before.x) / float(before.y);
        VC_PRECISE float variance = mu * (1.0f - mu);
        if (variance < p.refineVariance) break;              // smooth: finer levels are not needed
    }
    if ((p.flags & kFlagMonotonicity) != 0u && q.mode == kModePosNormDirDist && written > 0u)
        applyDistanceMonotonicity(VC_TABLE_ARG q, finest, visible, hitT, uEvict, p, stats);
    return written;
}

VC_END_NAMESPACE

#endif
