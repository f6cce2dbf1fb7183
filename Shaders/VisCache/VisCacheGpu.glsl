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

layout(std430) buffer VisCacheTable { uint64_t gVisCacheEntries[]; };
layout(std430) buffer VisCacheCounters { uint64_t gVisCacheCounters[]; };
layout(std430) readonly buffer VisCacheParamsBuffer { VisCacheParams gVisCacheParams; };

#include "VisCache/Table.glsl"

/// Lanes of a subgroup that update the same entry (same bucket and fingerprint) add their
/// counts and one lane — the lowest — does a single CAS for all of them. The sums run over
/// every matching lane, so the combined visible count is exact. (lavapipe has no partitioned
/// subgroups: lanes are matched with a ballot loop, one distinct entry per iteration.)
uvec2 insertSamplesCombined(VisCacheSlot s, uint addVisible, uint addTotal, float uEvict, VisCacheParams p,
                            inout VisCacheLocalStats stats) {
    bool pending = true;
    uvec2 before = uvec2(0u, 0xffffffffu);
    for (;;) {
        uvec4 ballot = subgroupBallot(pending);
        if (subgroupBallotBitCount(ballot) == 0u) break;
        uint leader = subgroupBallotFindLSB(ballot);
        uint leaderBucket = subgroupShuffle(s.bucket, leader);
        uint leaderFingerprint = subgroupShuffle(s.fingerprint, leader);
        bool match = pending && s.bucket == leaderBucket && s.fingerprint == leaderFingerprint;
        uint sumVisible = subgroupAdd(match ? addVisible : 0u);
        uint sumTotal = subgroupAdd(match ? addTotal : 0u);
        uint lanes = subgroupBallotBitCount(subgroupBallot(match));
        uvec2 result = uvec2(0u);
        if (gl_SubgroupInvocationID == leader) {
            result = insertSamples(s, sumVisible, sumTotal, uEvict, p, stats);
            stats.counters[kStatCombinedLanes] += lanes - 1u;
        }
        // Every matching lane learns what the entry held before (for variance-gated refinement).
        uvec2 leaderBefore = uvec2(subgroupShuffle(result.x, leader), subgroupShuffle(result.y, leader));
        if (match) {
            before = leaderBefore;
            pending = false;
        }
    }
    return before;
}

#include "VisCache/VisCache.glsl"

/// Adds this subgroup's statistics to the counters: one atomic per nonzero counter per subgroup.
void flushVisCacheStats(VisCacheLocalStats s) {
    for (uint i = 0u; i < kStatCounterCount; ++i) {
        uint sum = subgroupAdd(s.counters[i]);
        if (subgroupElect() && sum != 0u) atomicAdd(gVisCacheCounters[i], uint64_t(sum));
    }
}

#endif
