#version 460
#extension GL_GOOGLE_include_directive : require
// One visibility sample per thread, inserted through the core's visCacheInsert (subgroup
// combining when the parameters' flags ask for it), for the contention, pressure and
// throughput measurements. Thread t of a run (several dispatches may make one run, each
// starting at gFirstThread) inserts one sample into synthetic key k(t) (SyntheticKey.glsl).
#include "VisCache/VisCacheGpu.glsl"
#include "Tests/VisCache/SyntheticKey.glsl"

layout(local_size_x = 64) in;

layout(std140) uniform InsertConstants {
    uint gFirstThread;
    uint gThreadCount; ///< threads of this dispatch
    uint gKeyCount;
    uint gRandomKeys;  ///< 0: k = t % gKeyCount; 1: k = hash(t) mapped onto [0, gKeyCount)
    uint gKeySalt;
};

void main() {
    VisCacheLocalStats stats = makeLocalStats();
    uint local = gl_GlobalInvocationID.x;
    if (local < gThreadCount) {
        uint t = gFirstThread + local;
        uint k = syntheticKeyIndex(t, gKeyCount, gRandomKeys != 0u, gKeySalt);
        uint visible = syntheticVisible(t, gKeyCount);
        float uEvict = float(pcgHashVc(t + gVisCacheParams.seed) >> 8u) * (1.0f / 16777216.0f);
        visCacheInsert(slotOfKey(syntheticKey(k, gKeySalt), gVisCacheParams), visible, 1u, uEvict, gVisCacheParams, stats);
    }
    flushVisCacheStats(stats);
}
