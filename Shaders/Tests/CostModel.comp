#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_ray_query : require
// One part of a cache-evaluated shadow query per pipeline (COST_PART), over the same queries:
// Tests/Bench/CostModelBench.cpp times each part and subtracts the baseline (loading the query
// and writing a result), so every part's cost is per query, on this device. The table holds
// what recording these queries left there (the bench records them first).
#include "VisCache/VisCacheGpu.glsl"

#define COST_BASELINE 0     // load the query, write a word
#define COST_SHADOW_RAY 1   // one visibility ray (terminate on first hit), as a renderer's shadow ray
#define COST_LOOKUP 2       // the coarse-to-fine lookup of every level
#define COST_DECISION 3     // lookup + the estimator's decision
#define COST_RECORD 4       // recording the query's (precomputed) visibility, coupled adaptation
#define COST_LOOKUP_COUNTED 5 // lookup with statistics counted and flushed (VISCACHE_STATISTICS 1)
#ifndef COST_PART
#define COST_PART COST_BASELINE
#endif

layout(local_size_x = 64) in;

layout(std140) uniform CostParams {
    uint gQueryCount;
    uint gFrame;
};
// Three vec4 per query: (origin, tMax), (direction, 0), (surface normal, visibility 1/0).
layout(std430) readonly buffer Queries { vec4 gQueries[]; };
layout(std430) writeonly buffer Results { uint gResults[]; };
#if COST_PART == COST_SHADOW_RAY
uniform accelerationStructureEXT gScene;
#endif

void main() {
    VisCacheLocalStats stats = makeLocalStats();
    uint i = gl_GlobalInvocationID.x;
    if (i < gQueryCount) {
        vec4 originTMax = gQueries[3u * i];
        vec3 dir = gQueries[3u * i + 1u].xyz;
        vec4 normalV = gQueries[3u * i + 2u];
        VisCacheQuery q;
        q.posW = originTMax.xyz;
        q.normalW = normalV.xyz;
        q.dirW = dir;
        q.distance = originTMax.w;
        q.posB = q.posW + dir * q.distance;
        q.mode = kModePosNormDirDist;
        const vec3 jitter = vec3(0.5);
        uint result = floatBitsToUint(originTMax.x);
#if COST_PART == COST_SHADOW_RAY
        rayQueryEXT rq;
        rayQueryInitializeEXT(rq, gScene, gl_RayFlagsTerminateOnFirstHitEXT | gl_RayFlagsOpaqueEXT, 0xff, q.posW, 0.0, dir,
                              originTMax.w);
        while (rayQueryProceedEXT(rq)) {}
        result = rayQueryGetIntersectionTypeEXT(rq, true) == gl_RayQueryCommittedIntersectionNoneEXT ? 0u : 1u;
#elif COST_PART == COST_LOOKUP || COST_PART == COST_LOOKUP_COUNTED
        VisCacheLookupResult r = visCacheLookup(q, jitter, kMaxLevels - 1u, gVisCacheParams, stats);
        result = r.visible ^ (r.total << 16u) ^ uint(r.level);
#elif COST_PART == COST_DECISION
        VisCacheLookupResult r = visCacheLookup(q, jitter, kMaxLevels - 1u, gVisCacheParams, stats);
        float u = float(pcgHashVc(i ^ pcgHashVc(gFrame)) >> 8u) * (1.0 / 16777216.0);
        VisCacheDecision d = visCacheDecide(r.visible, r.total, 1.0, u, gVisCacheParams);
        result = (d.trace ? 1u : 0u) ^ floatBitsToUint(d.p) ^ floatBitsToUint(d.mu);
#elif COST_PART == COST_RECORD
        float uEvict = float(pcgHashVc(i ^ pcgHashVc(gFrame ^ 0x5eedu)) >> 8u) * (1.0 / 16777216.0);
        bool visible = normalV.w > 0.5;
        result = visCacheRecord(q, visible, visible ? -1.0 : 0.5 * originTMax.w, jitter, uEvict, gVisCacheParams, stats);
#endif
        gResults[i] = result;
    }
#if COST_PART == COST_LOOKUP_COUNTED
    flushVisCacheStats(stats);
#endif
}
