#version 460
#extension GL_GOOGLE_include_directive : require
// Looks up synthetic key k(t) (the same keys as Insert.comp) in the table and writes the entry
// word found (0 for a miss), for the decay, pressure and throughput measurements.
#include "VisCache/VisCacheGpu.glsl"
#include "Tests/VisCache/SyntheticKey.glsl"

layout(local_size_x = 64) in;

layout(std140) uniform LookupConstants {
    uint gFirstThread;
    uint gThreadCount;
    uint gKeyCount;
    uint gRandomKeys;
    uint gKeySalt;
};

layout(std430) writeonly buffer LookupResults { uint64_t gFound[]; };

void main() {
    VisCacheLocalStats stats = makeLocalStats();
    uint local = gl_GlobalInvocationID.x;
    if (local < gThreadCount) {
        uint t = gFirstThread + local;
        uint k = syntheticKeyIndex(t, gKeyCount, gRandomKeys != 0u, gKeySalt);
        gFound[local] = findEntry(slotOfKey(syntheticKey(k, gKeySalt), gVisCacheParams), stats);
        VC_STAT_ADD(stats, kStatLookups, 1u);
    }
    flushVisCacheStats(stats);
}
