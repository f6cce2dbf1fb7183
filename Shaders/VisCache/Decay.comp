#version 460
#extension GL_GOOGLE_include_directive : require
// The decay sweep: ages one slice of the table per frame so a dynamic scene forgets; entries
// that fall below one sample are cleared (they miss from then on).
#include "VisCache/VisCacheGpu.glsl"

layout(local_size_x = 64) in;

layout(std140) uniform DecayParams {
    uint gFirstEntry;
    uint gEntryCount;
};

void main() {
    uint i = gl_GlobalInvocationID.x;
    uint decayed = 0u, cleared = 0u;
    if (i < gEntryCount) decayEntry(gFirstEntry + i, gVisCacheParams, decayed, cleared);
    uint sumDecayed = subgroupAdd(decayed), sumCleared = subgroupAdd(cleared);
    if (subgroupElect()) {
        if (sumDecayed != 0u) atomicAdd(gVisCacheCounters[kStatDecayed], uint64_t(sumDecayed));
        if (sumCleared != 0u) atomicAdd(gVisCacheCounters[kStatDecayCleared], uint64_t(sumCleared));
    }
}
