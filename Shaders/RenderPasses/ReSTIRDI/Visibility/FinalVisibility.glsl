#ifndef VISCACHE_RESTIRDI_FINAL_VISIBILITY_GLSL
#define VISCACHE_RESTIRDI_FINAL_VISIBILITY_GLSL
// The seam between ReSTIR DI's final shading and the rule that decides the visibility of the
// pixel's selected sample (the pass's `visibility` property). Each rule is one file beside this
// one and one entry of the pass's rule table (Source/RenderPasses/ReSTIRDI/VisibilityRules.cpp),
// which names the file in the define RESTIRDI_VISIBILITY_RULE_FILE; it is included at the end of
// this file (an include named by a define opens the file the define names: the shader compiler's
// includer does that, since GLSL expands no macro in #include). A rule defines
//
//   float finalVisibility(Surface s, LightPoint lp, inout Reservoir r, vec3 contribution, vec2 u, inout uint rays)
//       V(y) for the shading estimate Le + f(y)·V(y)·W: an unbiased estimate of the visibility
//       of lp from s (or, for the rules measured as biased competitors, what they publish).
//       `contribution` is the unshadowed f(y)·W (rgb), `u` two uniform numbers of the pixel's own
//       stream; every ray it traces now adds one to `rays`. It may change `r` (and then sets
//       gFinalStoreReservoir: the buffer is next frame's history).
//   void finalVisibilityKnown(inout Reservoir r)
//       the same-frame skip answered V = 1 exactly (this frame's candidate test traced that very
//       ray from this pixel): what the rule keeps of it.
//
// and reports through the globals below. Included by FinalShading.comp and FinalTrace.comp
// after ReSTIRDICommon.glsl.

/// What the final visibility evaluation did, for the debug channel: (cache level + 1, µ, p, traced).
vec4 gVisCacheDebugValue = vec4(0.0);
/// A final ray traced in this invocation found the sample occluded (for discardInvisibleSamples).
bool gFinalTracedInvisible = false;
/// The rule changed the reservoir, which must be written back.
bool gFinalStoreReservoir = false;
/// A stored visibility answered instead of a ray (statistic reusedVisibility).
uint gFinalReusedVisibility = 0u;

/// The final shadow ray of a rule that traces without the table (Full, RussianRoulette): true if
/// nothing blocks it. Where the cache steers selection (cacheSelection) and no table rule decides
/// final visibility, these rays are what the table learns from, so each is recorded (with
/// `uRecord`, the pixel's eviction number): otherwise µ in the RIS target would stay at "unknown"
/// (weight 1) forever and selection would be that of the unshadowed target. Records are made in
/// the final stage, after every resampling stage of the frame has read the table.
bool traceFinalShadowRay(Surface s, LightPoint lp, float uRecord) {
#if RESTIRDI_CACHE_SELECTION && !RESTIRDI_TABLE_FINAL_VISIBILITY
    ShadowRay ray = shadowRayOf(s, lp);
    float hitT = traceOcclusionDistance(ray.origin, ray.dir, ray.tMax);
    // selectionQuery's query where no table rule decides final visibility (CacheSelection.glsl).
    visCacheRecord(visCacheShadowQuery(s, lp), hitT < 0.0, hitT, visCacheFrameJitter(), uRecord, gVisCacheParams, gVisCacheStats);
    return hitT < 0.0;
#else
    return traceShadowRay(s, lp);
#endif
}

#ifndef RESTIRDI_VISIBILITY_RULE_FILE
#error RESTIRDI_VISIBILITY_RULE_FILE: the pass names its final visibility rule's file (VisibilityRules.cpp)
#endif
#include "RESTIRDI_VISIBILITY_RULE_FILE"

#endif
