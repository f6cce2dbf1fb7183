#ifndef VISCACHE_RESTIRDI_VISCACHE_HOOKS_GLSL
#define VISCACHE_RESTIRDI_VISCACHE_HOOKS_GLSL
// Where ReSTIR DI meets the visibility cache (docs/DESIGN.md, "VisCache in ReSTIR DI"):
//  - selection: the RIS target p̂ carries max(µ, µmin) from a coarse-level lookup, steering
//    candidates toward lights the cache believes visible; µmin > 0 keeps p̂ > 0 wherever the
//    integrand is, so resampling stays unbiased;
//  - final visibility: the control variate + Russian roulette estimate µ + (V - µ)/p, traced
//    with probability p; every traced ray is recorded into the table;
//  - or, as the competitor it is measured against, NEE++'s rule on the same table (voxel-pair
//    keys, µ = 0, p the pair's visible fraction below 0.025: Estimator.glsl neePlusPlusDecide).
// Included by ReSTIRDICommon.glsl after Surface and LightPoint are defined.

// RESTIRDI_VISIBILITY takes the values RESTIRDI_VISIBILITY_* of Constants.glsl.
#ifndef RESTIRDI_VISIBILITY
#define RESTIRDI_VISIBILITY RESTIRDI_VISIBILITY_FULL
#endif
#ifndef RESTIRDI_CACHE_SELECTION
#define RESTIRDI_CACHE_SELECTION 0
#endif
// Values of RESTIRDI_VISCACHE_TRACING (VisCacheTable.h, VisCacheTracing).
#define RESTIRDI_VISCACHE_TRACING_PER_LANE 0
#define RESTIRDI_VISCACHE_TRACING_SUBGROUP 1
#define RESTIRDI_VISCACHE_TRACING_COMPACTED 2
#ifndef RESTIRDI_VISCACHE_TRACING
#define RESTIRDI_VISCACHE_TRACING RESTIRDI_VISCACHE_TRACING_SUBGROUP
#endif
#ifndef RESTIRDI_VISCACHE_KEY_MODE
#define RESTIRDI_VISCACHE_KEY_MODE 1
#endif
// Final visibility decided from the table: the cache's estimator or NEE++'s rule.
#define RESTIRDI_TABLE_FINAL_VISIBILITY (RESTIRDI_VISIBILITY == RESTIRDI_VISIBILITY_VISCACHE || RESTIRDI_VISIBILITY == RESTIRDI_VISIBILITY_NEE_PLUS_PLUS)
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

/// One uniform number per subgroup, per frame and per use: a hash of the frame, the seed, the
/// use and the subgroup's position, so it depends neither on the table nor on any pixel's other
/// random numbers. Each lane traces iff this u < its own p: every lane's estimate stays
/// unbiased, and the lanes that skip skip together.
float visCacheSubgroupUniform(uint use) {
    uint group = gl_WorkGroupID.x + gl_NumWorkGroups.x * (gl_WorkGroupID.y + gl_NumWorkGroups.y * gl_WorkGroupID.z);
    uint h = pcgHashVc(group * gl_NumSubgroups + gl_SubgroupID);
    h = pcgHashVc(h ^ pcgHashVc(gVisCacheParams.frameIndex ^ pcgHashVc(gVisCacheParams.seed ^ use)));
    return float(h >> 8u) * (1.0 / 16777216.0);
}

#if RESTIRDI_VISIBILITY == RESTIRDI_VISIBILITY_NEE_PLUS_PLUS
/// NEE++'s voxel pair of a shadow ray: the voxels of the shading point and of the light point
/// in a grid of kNeePlusPlusGridSize³ voxels over the scene's bounds (a directional light: the
/// voxel where the ray leaves the grid, NEE++'s boundary layer). Points outside the bounds
/// clamp to the boundary voxels. The table quantizes positions at its level-0 cell size (the
/// VisCache pass runs one level, no jitter, no distance LOD for this rule: ReSTIRDI checks), so
/// the query carries voxel coordinates scaled by that size, from the table's grid origin.
VisCacheQuery visCacheQueryOf(vec3 posW, vec3 N, vec3 dir, float lightDistance) {
    vec3 a = (posW - gNeeGridOrigin.xyz) * gNeeGridScale.xyz;
    vec3 b;
    if (lightDistance < FLT_MAX) {
        b = (posW + dir * lightDistance - gNeeGridOrigin.xyz) * gNeeGridScale.xyz;
    } else {
        vec3 d = dir * gNeeGridScale.xyz;
        float t = FLT_MAX;
        for (int i = 0; i < 3; ++i)
            if (abs(d[i]) > 1e-12) t = min(t, ((d[i] > 0.0 ? gNeeGridOrigin.w : 0.0) - a[i]) / d[i]);
        b = a + d * max(t, 0.0);
    }
    float n = gNeeGridOrigin.w; // voxels per axis
    vec3 last = vec3(n - 0.5);  // the centre of the last voxel: clamped points stay inside the grid
    float cell = cellSize(0u, 0, gVisCacheParams);
    VisCacheQuery q;
    // Voxel centres, one cell apart from the table's grid origin (which it subtracts again).
    vec3 gridOrigin = gVisCacheParams.gridOriginW.xyz;
    q.posW = gridOrigin + clamp(a, vec3(0.5), last) * cell;
    q.posB = gridOrigin + clamp(b, vec3(0.5), last) * cell;
    q.normalW = N;
    q.dirW = dir;
    q.distance = lightDistance >= FLT_MAX ? kInfiniteDistance : lightDistance;
    q.mode = kModePosPos;
    return q;
}
#else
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
#endif

VisCacheQuery visCacheShadowQuery(Surface s, LightPoint lp) { return visCacheQueryOf(s.posW, s.N, lp.dir, lp.distance); }
#else
void visCacheBeginInvocation() {}
void visCacheEndInvocation() {}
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

/// Hook 1: the visibility factor of the RIS target.
float targetVisibilityFactor(Surface s, LightPoint lp) {
#if RESTIRDI_CACHE_SELECTION
    VisCacheLookupResult r = visCacheLookup(visCacheShadowQuery(s, lp), visCacheFrameJitter(), 0u, gVisCacheParams, gVisCacheStats);
    return visCacheSelectionWeight(r.visible, r.total, gVisCacheParams);
#else
    return 1.0;
#endif
}

#if RESTIRDI_CACHED_CANDIDATES
/// Hook 3: the candidate visibility test, gated by the cache (cachedCandidateVisibility). A
/// candidate the cache believes visible (µ >= 0.5) is tested with the cache's probability p
/// (one number per subgroup, so skipped tests skip together); one it believes occluded, or
/// knows nothing about, is always tested, since removing occluded samples before reuse is what
/// the test is for (skipping those too measured 1.2-3x the relMSE: docs/DESIGN.md). Every
/// traced test is recorded into the table; an untested sample stays in the reservoir and the
/// final visibility estimate decides. No 1/p weight is needed: the test only ever removes a
/// sample it found occluded, whose contribution f·V is zero here, and the ray-traced bias
/// correction weights a reused sample by its visibility from the surface it came from
/// (docs/DESIGN.md, "The cache on candidate visibility"). Returns the test's outcome.
const uint kCandidateUntested = 0u, kCandidateVisible = 1u, kCandidateOccluded = 2u;

uint cachedCandidateTest(Surface s, LightPoint lp, float contribution, float uRecord, inout uint rays) {
    VisCacheQuery q = visCacheShadowQuery(s, lp);
    vec3 jitter = visCacheFrameJitter();
    VisCacheLookupResult r = visCacheLookup(q, jitter, kMaxLevels - 1u, gVisCacheParams, gVisCacheStats);
    VisCacheDecision d = visCacheDecide(r.visible, r.total, contribution, visCacheSubgroupUniform(kSubgroupUseCandidate), gVisCacheParams);
    if (!d.trace && d.mu >= 0.5) {
        VC_STAT_ADD(gVisCacheStats, kStatSkipped, 1u);
        return kCandidateUntested;
    }
    VC_STAT_ADD(gVisCacheStats, kStatTraced, 1u);
    ++rays;
    ShadowRay ray = shadowRayOf(s, lp);
    float hitT = traceOcclusionDistance(ray.origin, ray.dir, ray.tMax);
    bool visible = hitT < 0.0;
    visCacheRecord(q, visible, hitT, jitter, uRecord, gVisCacheParams, gVisCacheStats);
    return visible ? kCandidateVisible : kCandidateOccluded;
}
#endif

/// What the final visibility evaluation did, for the debug channel: (level + 1, µ, p, traced).
vec4 gVisCacheDebugValue = vec4(0.0);
/// A final ray traced in this invocation found the sample occluded (for discardInvisibleSamples).
bool gFinalTracedInvisible = false;

/// Hook 2: V(y) for the shading estimate. `contribution` is the pixel's unshadowed f·W (its
/// luminance bounds fireflies); `u` are two uniform numbers; traced rays are counted in `rays`.
float finalVisibilityEstimate(Surface s, LightPoint lp, vec3 contribution, vec2 u, inout uint rays) {
#if RESTIRDI_VISIBILITY == RESTIRDI_VISIBILITY_NONE
    return 1.0; // no ray at all: biased wherever the light is occluded (a reference point only)
#elif RESTIRDI_TABLE_FINAL_VISIBILITY
    VisCacheQuery q = visCacheShadowQuery(s, lp);
    vec3 jitter = visCacheFrameJitter();
    VisCacheLookupResult r = visCacheLookup(q, jitter, kMaxLevels - 1u, gVisCacheParams, gVisCacheStats);
#if RESTIRDI_VISCACHE_TRACING == RESTIRDI_VISCACHE_TRACING_SUBGROUP
    u.x = visCacheSubgroupUniform(kSubgroupUseFinal);
#endif
#if RESTIRDI_VISIBILITY == RESTIRDI_VISIBILITY_NEE_PLUS_PLUS
    VisCacheDecision d = neePlusPlusDecide(r.visible, r.total, u.x);
#else
    VisCacheDecision d = visCacheDecide(r.visible, r.total, luminance(contribution), u.x, gVisCacheParams);
#endif
    gVisCacheDebugValue = vec4(float(r.level + 1), d.mu, d.p, d.trace ? 1.0 : 0.0);
    float V = 0.0;
    if (d.trace) {
        VC_STAT_ADD(gVisCacheStats, kStatTraced, 1u);
        ShadowRay ray = shadowRayOf(s, lp);
#ifdef RESTIRDI_FINAL_TRACE_QUEUE
        // Deferred: shaded with µ now, corrected by FinalTrace.comp (which counts the ray).
        gFinalTraceWanted = true;
        gFinalTraceRequest.originTMax = vec4(ray.origin, ray.tMax);
        gFinalTraceRequest.rayDir = vec4(ray.dir, 0.0);
        gFinalTraceRequest.dirDistance = vec4(lp.dir, lp.distance);
        gFinalTraceRequest.posMu = vec4(s.posW, d.mu); // the query is rebuilt from it (NEE++: in voxels)
        gFinalTraceRequest.normalP = vec4(s.N, d.p);
        gFinalTraceRequest.weight = vec4(contribution, 0.0);
        gFinalTraceRequest.pixelU = uvec4(0u, floatBitsToUint(u.y), 0u, 0u); // pixel: set by the caller
        return d.mu;
#else
        ++rays;
        float hitT = traceOcclusionDistance(ray.origin, ray.dir, ray.tMax);
        bool visible = hitT < 0.0;
        V = visible ? 1.0 : 0.0;
        gFinalTracedInvisible = !visible;
        visCacheRecord(q, visible, hitT, jitter, u.y, gVisCacheParams, gVisCacheStats);
#endif
    } else {
        VC_STAT_ADD(gVisCacheStats, kStatSkipped, 1u);
    }
    return visCacheEstimate(d, V);
#else
    ++rays;
    gVisCacheDebugValue = vec4(0.0, 0.0, 1.0, 1.0);
    bool visible = traceShadowRay(s, lp);
    gFinalTracedInvisible = !visible;
    return visible ? 1.0 : 0.0;
#endif
}

#endif
