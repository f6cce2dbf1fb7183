#ifndef VISCACHE_RESTIRDI_VISCACHE_HOOKS_GLSL
#define VISCACHE_RESTIRDI_VISCACHE_HOOKS_GLSL
// Where ReSTIR DI meets the visibility cache (ARCHITECTURE.md, "ReSTIR DI"):
//  - selection: the RIS target p̂ carries max(µ, µmin) from a coarse-level lookup, steering
//    candidates toward lights the cache believes visible; µmin > 0 keeps p̂ > 0 wherever the
//    integrand is, so resampling stays unbiased;
//  - final visibility: the control variate + Russian roulette estimate µ + (V - µ)/p, traced
//    with probability p; every traced ray is recorded into the table.
// Included by ReSTIRDICommon.glsl after Surface and LightPoint are defined.

// Values of RESTIRDI_VISIBILITY (ReSTIRDI.h, Visibility).
#define RESTIRDI_VISIBILITY_FULL 0
#define RESTIRDI_VISIBILITY_VISCACHE 1
#define RESTIRDI_VISIBILITY_NONE 2
#ifndef RESTIRDI_VISIBILITY
#define RESTIRDI_VISIBILITY RESTIRDI_VISIBILITY_FULL
#endif
#ifndef RESTIRDI_CACHE_SELECTION
#define RESTIRDI_CACHE_SELECTION 0
#endif
#ifndef RESTIRDI_VISCACHE_KEY_MODE
#define RESTIRDI_VISCACHE_KEY_MODE 1
#endif
#define RESTIRDI_USES_VISCACHE (RESTIRDI_VISIBILITY == RESTIRDI_VISIBILITY_VISCACHE || RESTIRDI_CACHE_SELECTION != 0)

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

/// The cache query of a shadow ray from s toward lp. PosPos keys need a finite light point;
/// directional lights always use PosNormDirDist (their infinite distance bin).
VisCacheQuery visCacheShadowQuery(Surface s, LightPoint lp) {
    VisCacheQuery q;
    q.posW = s.posW;
    q.normalW = s.N;
    q.dirW = lp.dir;
    q.distance = lp.distance >= FLT_MAX ? kInfiniteDistance : lp.distance;
    q.posB = s.posW + lp.dir * (lp.distance >= FLT_MAX ? 0.0 : lp.distance);
    q.mode = RESTIRDI_VISCACHE_KEY_MODE == 2 && lp.distance < FLT_MAX ? kModePosPos : kModePosNormDirDist;
    return q;
}
#else
void visCacheBeginInvocation() {}
void visCacheEndInvocation() {}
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

/// What the final visibility evaluation did, for the debug channel: (level + 1, µ, p, traced).
vec4 gVisCacheDebugValue = vec4(0.0);

/// Hook 2: V(y) for the shading estimate. `contribution` is the pixel's unshadowed f·W (its
/// luminance bounds fireflies); `u` are two uniform numbers; traced rays are counted in `rays`.
float finalVisibilityEstimate(Surface s, LightPoint lp, vec3 contribution, vec2 u, inout uint rays) {
#if RESTIRDI_VISIBILITY == RESTIRDI_VISIBILITY_NONE
    return 1.0; // no ray at all: biased wherever the light is occluded (a reference point only)
#elif RESTIRDI_VISIBILITY == RESTIRDI_VISIBILITY_VISCACHE
    VisCacheQuery q = visCacheShadowQuery(s, lp);
    vec3 jitter = visCacheFrameJitter();
    VisCacheLookupResult r = visCacheLookup(q, jitter, kMaxLevels - 1u, gVisCacheParams, gVisCacheStats);
    VisCacheDecision d = visCacheDecide(r.visible, r.total, luminance(contribution), u.x, gVisCacheParams);
    float V = 0.0;
    if (d.trace) {
        ++rays;
        gVisCacheStats.counters[kStatTraced] += 1u;
        float tMax = lp.distance == FLT_MAX ? FLT_MAX : lp.distance * (1.0 - 1e-4);
        float hitT = traceOcclusionDistance(offsetRayOrigin(s.posW, s.Ng), lp.dir, tMax);
        bool visible = hitT < 0.0;
        V = visible ? 1.0 : 0.0;
        visCacheRecord(q, visible, hitT, jitter, u.y, gVisCacheParams, gVisCacheStats);
    } else {
        gVisCacheStats.counters[kStatSkipped] += 1u;
    }
    gVisCacheDebugValue = vec4(float(r.level + 1), d.mu, d.p, d.trace ? 1.0 : 0.0);
    return visCacheEstimate(d, V);
#else
    ++rays;
    gVisCacheDebugValue = vec4(0.0, 0.0, 1.0, 1.0);
    return traceShadowRay(s, lp) ? 1.0 : 0.0;
#endif
}

#endif
