// GLSL entry point of the VisCache core: the table, counter and parameter buffers (bound by
// the VisCache pass as "VisCacheTable", "VisCacheCounters", "VisCacheParamsBuffer"), then the
// shared core, with subgroup-combined inserts and subgroup-aggregated statistics.
#ifndef VISCACHE_VISCACHE_GPU_GLSL
#define VISCACHE_VISCACHE_GPU_GLSL
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_ballot : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_KHR_shader_subgroup_shuffle : require
#include "VisCache/Params.glsl"

// coherent: a thread's loads see other threads' compare-and-swaps of this dispatch. lavapipe
// would forgive plain loads (its threads share the CPU's coherent caches); GPUs with per-core
// caches that are not kept coherent do not, and a stale word there means a CAS bound to fail
// or a fingerprint scan that misses an entry another thread just claimed.
layout(std430) coherent buffer VisCacheTable { uint64_t gVisCacheEntries[]; };
layout(std430) buffer VisCacheCounters { uint64_t gVisCacheCounters[]; };
layout(std430) readonly buffer VisCacheParamsBuffer { VisCacheParams gVisCacheParams; };

#include "VisCache/Table.glsl"

/// Lanes of a subgroup that update the same entry (same bucket and fingerprint) add their
/// counts and one lane - the lowest - does a single CAS for all of them. The sums run over
/// every matching lane, so the combined visible count is exact. (lavapipe has no partitioned
/// subgroups.) Every lane compares itself with every active lane (a loop of shuffles over the
/// subgroup, all lanes at once), so the leaders of distinct entries do their CASes in the SAME
/// pass: a ballot loop serving one distinct entry per iteration would serialize them, and on
/// lavapipe made inserts of distinct keys 2-3x slower with combining than without.
uvec2 insertSamplesCombined(VisCacheSlot s, uint addVisible, uint addTotal, float uEvict, VisCacheParams p,
                            inout VisCacheLocalStats stats) {
    uvec4 activeLanes = subgroupBallot(true);
    uint self = gl_SubgroupInvocationID;
    uint leader = self;
    uint sumVisible = 0u;
    uint sumTotal = 0u;
    uint lanes = 0u;
    for (uint i = 0u; i < gl_SubgroupSize; ++i) {
        if (!subgroupBallotBitExtract(activeLanes, i)) continue; // uniform: the same ballot in every lane
        uint bucket = subgroupShuffle(s.bucket, i);
        uint fingerprint = subgroupShuffle(s.fingerprint, i);
        uint visible = subgroupShuffle(addVisible, i);
        uint total = subgroupShuffle(addTotal, i);
        if (bucket == s.bucket && fingerprint == s.fingerprint) {
            leader = min(leader, i);
            sumVisible += visible;
            sumTotal += total;
            lanes += 1u;
        }
    }
    uvec2 result = uvec2(0u, 0xffffffffu);
    if (leader == self) {
        result = insertSamples(s, sumVisible, sumTotal, uEvict, p, stats);
        VC_STAT_ADD(stats, kStatCombinedLanes, lanes - 1u);
    }
    // Every lane learns what its entry held before (for variance-gated refinement).
    return uvec2(subgroupShuffle(result.x, leader), subgroupShuffle(result.y, leader));
}

#include "VisCache/VisCache.glsl"

/// Adds this subgroup's statistics to the counters: one atomic per nonzero counter per subgroup.
void flushVisCacheStats(VisCacheLocalStats s) {
#if VISCACHE_STATISTICS
    for (uint i = 0u; i < kStatCounterCount; ++i) {
        uint sum = subgroupAdd(s.counters[i]);
        if (subgroupElect() && sum != 0u) atomicAdd(gVisCacheCounters[i], uint64_t(sum));
    }
#endif
}

#endif
