#ifndef VISCACHE_RESTIRDI_VISCACHE_HOOKS_GLSL
#define VISCACHE_RESTIRDI_VISCACHE_HOOKS_GLSL
// Where ReSTIR DI meets the visibility cache (docs/DESIGN.md, "VisCache in ReSTIR DI"), apart
// from final visibility (a rule of its own: Visibility/VisCache.glsl):
// the table's bindings, the frame's quantization jitter, the subgroup's shared number, the
// cache's query of a shadow ray and the compacted trace queue, which the table rules of final
// visibility (Visibility/) and the cache's hooks into selection (CacheSelection.glsl) share.
// Included by ReSTIRDICommon.glsl after Surface and LightPoint are defined.

#ifndef RESTIRDI_CACHE_SELECTION
#define RESTIRDI_CACHE_SELECTION 0
#endif
#include "RenderPasses/ReSTIRDI/Constants.glsl" // the values of RESTIRDI_VISCACHE_TRACING
#ifndef RESTIRDI_VISCACHE_TRACING
#define RESTIRDI_VISCACHE_TRACING RESTIRDI_VISCACHE_TRACING_SUBGROUP
#endif
#ifndef RESTIRDI_VISCACHE_KEY_MODE
#define RESTIRDI_VISCACHE_KEY_MODE 1
#endif
// Final visibility decided from the table (the rules VisCache and NEE++): set by the pass from
// its rule table.
#ifndef RESTIRDI_TABLE_FINAL_VISIBILITY
#define RESTIRDI_TABLE_FINAL_VISIBILITY 0
#endif
#ifndef RESTIRDI_CACHED_CANDIDATES
#define RESTIRDI_CACHED_CANDIDATES 0
#endif
#define RESTIRDI_USES_VISCACHE (RESTIRDI_TABLE_FINAL_VISIBILITY || RESTIRDI_CACHE_SELECTION != 0 || RESTIRDI_CACHED_CANDIDATES != 0)

#if RESTIRDI_USES_VISCACHE
#include "VisCache/VisCacheGpu.glsl"

/// This invocation's cache statistics; visCacheBeginInvocation() resets, visCacheEndInvocation()
/// flushes them (both from uniform control flow, at the start and end of main()).
VisCacheLocalStats gVisCacheStats;

void visCacheBeginInvocation() { gVisCacheStats = makeLocalStats(); }
void visCacheEndInvocation() { flushVisCacheStats(gVisCacheStats); }

/// Quantization jitter shared by every query of a frame: p̂ must be one deterministic function
/// of (sample, shading point) within a frame for the MIS weights of reuse to be consistent, so
/// the grid shifts per frame (jitter over time) rather than per query.
vec3 visCacheFrameJitter() {
    uint h = pcgHashVc(gVisCacheParams.frameIndex ^ pcgHashVc(gVisCacheParams.seed));
    uint h2 = pcgHashVc(h), h3 = pcgHashVc(h2);
    return vec3(float(h >> 8u), float(h2 >> 8u), float(h3 >> 8u)) * (1.0 / 16777216.0);
}

/// The uses of a subgroup's shared number: each is a different number (reusing one across
/// stages would correlate a pixel's candidate test with its final ray).
const uint kSubgroupUseFinal = 0x53554247u;
const uint kSubgroupUseCandidate = 0x43414e44u;

/// One uniform number per subgroup, per frame and per use: a hash of the frame, ReSTIRDI's seed
/// (so that runs with different seeds are independent, as every other random number of theirs),
/// the use and the subgroup's position, so it depends neither on the table nor on any pixel's
/// other random numbers. Each lane traces iff this u < its own p: every lane's estimate stays
/// unbiased, and the lanes that skip skip together.
float visCacheSubgroupUniform(uint use) {
    uint group = gl_WorkGroupID.x + gl_NumWorkGroups.x * (gl_WorkGroupID.y + gl_NumWorkGroups.y * gl_WorkGroupID.z);
    uint h = pcgHashVc(group * gl_NumSubgroups + gl_SubgroupID);
    h = pcgHashVc(h ^ pcgHashVc(gVisCacheParams.frameIndex ^ pcgHashVc(gSeed ^ use)));
    return float(h >> 8u) * (1.0 / 16777216.0);
}

/// A record that waits until every lane of the subgroup has looked the table up. Where lanes
/// share one number (Subgroup tracing, the gated candidate test), whether a lane traced, and so
/// what it records, depends on that number; a lane of the same subgroup that looked up after
/// that record would get a µ that depends on its own number too, and µ + (V - µ)/p is unbiased
/// only for a number independent of µ. Lavapipe runs a subgroup's lanes in lock step, so every
/// lookup of a statement precedes every record of a later one, but a GPU with independent thread
/// scheduling need not. So those records are kept here and made at the end of the stage, after a
/// subgroup barrier in uniform control flow (flushDeferredRecord, from endStage): on any
/// scheduling, every lookup of the subgroup then precedes every record of it. Other subgroups'
/// numbers are independent of this one's, so their records may land before or after. One record
/// per invocation and stage is all a stage makes.
bool gDeferredRecordWanted = false;
VisCacheQuery gDeferredQuery;
vec4 gDeferredJitterHitT; // xyz the frame's jitter, w the hit distance
vec2 gDeferredVisibleU;   // x visible (1/0), y the eviction number

void deferRecord(VisCacheQuery q, bool visible, float hitT, vec3 jitter, float u) {
    gDeferredRecordWanted = true;
    gDeferredQuery = q;
    gDeferredJitterHitT = vec4(jitter, hitT);
    gDeferredVisibleU = vec2(visible ? 1.0 : 0.0, u);
}

/// From uniform control flow, once, at the end of the stage.
void flushDeferredRecord() {
    subgroupBarrier();
    if (gDeferredRecordWanted)
        visCacheRecord(gDeferredQuery, gDeferredVisibleU.x != 0.0, gDeferredJitterHitT.w, gDeferredJitterHitT.xyz, gDeferredVisibleU.y,
                       gVisCacheParams, gVisCacheStats);
}

/// The cache query of a shadow ray from s toward lp. PosPos keys need a finite light point;
/// directional lights always use PosNormDirDist (their infinite distance bin).
/// `lightDistance` is LightPoint.distance (FLT_MAX for a directional light).
VisCacheQuery visCacheQueryOf(vec3 posW, vec3 N, vec3 dir, float lightDistance) {
    VisCacheQuery q;
    q.posW = posW;
    q.normalW = N;
    q.dirW = dir;
    q.distance = lightDistance >= FLT_MAX ? kInfiniteDistance : lightDistance;
    q.posB = posW + dir * (lightDistance >= FLT_MAX ? 0.0 : lightDistance);
    q.mode = RESTIRDI_VISCACHE_KEY_MODE == 2 && lightDistance < FLT_MAX ? kModePosPos : kModePosNormDirDist;
    return q;
}

VisCacheQuery visCacheShadowQuery(Surface s, LightPoint lp) { return visCacheQueryOf(s.posW, s.N, lp.dir, lp.distance); }
#else
void visCacheBeginInvocation() {}
void visCacheEndInvocation() {}
void flushDeferredRecord() {}
#endif

#if RESTIRDI_TABLE_FINAL_VISIBILITY && RESTIRDI_VISCACHE_TRACING == RESTIRDI_VISCACHE_TRACING_COMPACTED
// Compacted tracing: the shading pass decides every pixel's final ray and shades it with µ;
// the rays it decided to trace are appended to a dense queue, and FinalTrace.comp traces them
// (an indirect dispatch of exactly that many threads), records them and adds the correction
// (V - µ)/p·f·W. Rays then cost what tracing them costs: inline, a subgroup in which any lane
// traces pays the whole traversal (lavapipe: 8 lanes), and skipped rays save little.
#define RESTIRDI_FINAL_TRACE_QUEUE 1
struct FinalTraceRequest {
    vec4 originTMax;  ///< the shadow ray (shadowRayOf): origin, length
    vec4 rayDir;      ///< and its unit direction (xyz)
    vec4 dirDistance; ///< the query's: unit direction toward the light, LightPoint.distance (FLT_MAX: directional)
    vec4 posMu;       ///< shading point, µ
    vec4 normalP;     ///< shading normal, p
    vec4 weight;      ///< the unshadowed contribution f·W (rgb)
    uvec4 pixelU;     ///< x | y << 16, the eviction number's float bits
};
layout(std430) buffer FinalTraceQueue { FinalTraceRequest gFinalTraceQueue[]; };
/// Indirect dispatch arguments (groups of 64 requests, written by FinalTraceArgs.comp from the
/// count) and the request count; zero at the start of the frame's final stage.
layout(std430) buffer FinalTraceArgs {
    uint gFinalTraceGroupsX;
    uint gFinalTraceGroupsY;
    uint gFinalTraceGroupsZ;
    uint gFinalTraceCount;
};
const uint kFinalTraceGroupSize = 64u; // = 8 × 8, the local size of the ReSTIR DI shaders

bool gFinalTraceWanted = false;
FinalTraceRequest gFinalTraceRequest;

/// Appends this lane's request, if it has one: one atomic per subgroup, lanes in order. Call from
/// uniform control flow at the end of the shading pass.
/// (The group count is not maintained here with an atomicMax per subgroup: on lavapipe that
/// second contended atomic cost as much as the first, about 1 ms per 256x256 frame.)
void submitFinalTraceRequest() {
    uvec4 ballot = subgroupBallot(gFinalTraceWanted);
    uint n = subgroupBallotBitCount(ballot);
    if (n == 0u) return;
    uint base = 0u;
    if (subgroupElect()) base = atomicAdd(gFinalTraceCount, n);
    base = subgroupBroadcastFirst(base);
    if (gFinalTraceWanted) gFinalTraceQueue[base + subgroupBallotExclusiveBitCount(ballot)] = gFinalTraceRequest;
}
#else
void submitFinalTraceRequest() {}
#endif

#endif
