#ifndef VISCACHE_RESTIRDI_CACHE_SELECTION_GLSL
#define VISCACHE_RESTIRDI_CACHE_SELECTION_GLSL
// The cache in ReSTIR DI's selection (docs/DESIGN.md, "VisCache in ReSTIR DI"):
//  - the RIS target p̂ carries max(µ, µmin) from a lookup (cacheSelection, down to the finest trusted
//    level within cacheSelectionLevels), steering
//    candidates toward lights the cache believes visible; µmin > 0 keeps p̂ > 0 wherever the
//    integrand is, so resampling stays unbiased;
//  - the candidate test gated by the cache (cachedCandidateVisibility).
// Included by ReSTIRDICommon.glsl after the final visibility rule, whose table query selection
// reads where the rule decides from the table.

#if RESTIRDI_CACHE_SELECTION
/// The query selection looks up: the final visibility rule's where it keys the table (NEE++'s
/// voxel pairs are what its table holds), else the cache's.
VisCacheQuery selectionQuery(Surface s, LightPoint lp) {
#if RESTIRDI_TABLE_FINAL_VISIBILITY
    return tableRuleQuery(s.posW, s.N, lp.dir, lp.distance);
#else
    return visCacheShadowQuery(s, lp);
#endif
}
#endif

/// The visibility factor of the RIS target: max(µ, µmin) with cacheSelection, else 1.
float targetVisibilityFactor(Surface s, LightPoint lp) {
#if RESTIRDI_CACHE_SELECTION
    // The finest trusted level within gCacheSelectionLevels: the walk stops at the first smooth
    // level (variance-gated writes), so where visibility is uniform it costs one or two probes.
    VisCacheLookupResult r = visCacheLookup(selectionQuery(s, lp), visCacheFrameJitter(), gCacheSelectionLevels - 1u, gVisCacheParams,
                                            gVisCacheStats);
    return visCacheSelectionWeight(r.visible, r.total, gVisCacheParams);
#else
    return 1.0;
#endif
}

#if RESTIRDI_CACHED_CANDIDATES
/// The candidate visibility test, gated by the cache (cachedCandidateVisibility). A
/// candidate the cache believes visible (µ >= 0.5) is tested with the cache's probability p
/// (one number per subgroup, so skipped tests skip together); one it believes occluded, or
/// knows nothing about, is always tested, since removing occluded samples before reuse is what
/// the test is for (skipping those too measured 1.2-3x the relMSE: docs/DESIGN-NOTES.md). Every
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
    deferRecord(q, visible, hitT, jitter, uRecord); // the test's number is its subgroup's
    return visible ? kCandidateVisible : kCandidateOccluded;
}
#endif

#endif
