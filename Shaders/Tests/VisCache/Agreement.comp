#version 460
#extension GL_GOOGLE_include_directive : require
// Runs the key, slot, cacheability and estimator code of the VisCache core on one query per
// thread and writes every result word, so the C++ build of the same headers can be compared
// with it bit for bit (Tests/GPU/VisCacheAgreementTests.cpp). Floats travel as their bits so
// NaN payloads and signed zeros survive the trip.
#include "VisCache/VisCacheGpu.glsl"

layout(local_size_x = 64) in;

layout(std140) uniform AgreementConstants {
    uint gQueryCount;
};

/// Mirrors viscache::test::AgreementQuery.
struct AgreementQuery {
    uvec4 posMode;        ///< posW.xyz bits, mode
    uvec4 normalDistance; ///< normalW.xyz bits, distance bits
    uvec4 dirLevel;       ///< dirW.xyz bits, level
    uvec4 posBParams;     ///< posB.xyz bits, index into gParamSets
    uvec4 jitterU;        ///< jitter.xyz bits, u bits
    uvec4 counts;         ///< visible, total, contribution bits, unused
};

layout(std430) readonly buffer AgreementQueries { AgreementQuery gQueries[]; };
layout(std430) readonly buffer AgreementParamSets { VisCacheParams gParamSets[]; };
layout(std430) writeonly buffer AgreementResults { uvec4 gResults[]; };

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= gQueryCount) return;
    AgreementQuery a = gQueries[i];
    VisCacheParams p = gParamSets[a.posBParams.w];
    VisCacheQuery q;
    q.posW = uintBitsToFloat(a.posMode.xyz);
    q.mode = a.posMode.w;
    q.normalW = uintBitsToFloat(a.normalDistance.xyz);
    q.distance = uintBitsToFloat(a.normalDistance.w);
    q.dirW = uintBitsToFloat(a.dirLevel.xyz);
    q.posB = uintBitsToFloat(a.posBParams.xyz);
    vec3 jitter = uintBitsToFloat(a.jitterU.xyz);
    uint level = a.dirLevel.w;

    bool cacheable = isCacheableQuery(q);
    KeyFrame f = makeKeyFrame(q, level, p, jitter);
    VisCacheKey key = makeKey(q, level, p, jitter);
    VisCacheSlot slot = slotOfKey(key, p);
    VisCacheDecision d = visCacheDecide(a.counts.x, a.counts.y, uintBitsToFloat(a.counts.z), uintBitsToFloat(a.jitterU.w), p);

    gResults[4u * i + 0u] = key.lo;
    gResults[4u * i + 1u] = key.hi;
    gResults[4u * i + 2u] = uvec4(slot.bucket, slot.fingerprint, cacheable ? 1u : 0u, floatBitsToUint(f.cellSize));
    gResults[4u * i + 3u] = uvec4(floatBitsToUint(d.mu), floatBitsToUint(d.p), (d.trace ? 1u : 0u) | (d.trusted ? 2u : 0u),
                                  uint(distanceLod(q.posW, p)));
}
