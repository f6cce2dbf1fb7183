// The path the rules that decide from a VisCache pass's table share (VisCache.glsl and
// NeePlusPlus.glsl): look the ray's query up, decide with the rule's tableRuleDecide, trace
// with the decision's probability and record what was traced. The including rule defines
//   VisCacheQuery tableRuleQuery(vec3 posW, vec3 N, vec3 dir, float lightDistance)
//   VisCacheDecision tableRuleDecide(VisCacheLookupResult r, float contribution, float u)
// (FinalTrace.comp rebuilds the query from the first). The pass sets
// RESTIRDI_TABLE_FINAL_VISIBILITY for these rules, which declares the table and, with compacted
// tracing, the trace queue (VisCacheHooks.glsl).
#if !RESTIRDI_TABLE_FINAL_VISIBILITY
#error a table rule needs RESTIRDI_TABLE_FINAL_VISIBILITY 1 (the pass's rule table sets it)
#endif

float finalVisibility(Surface s, LightPoint lp, inout Reservoir r, vec3 contribution, vec2 u, inout uint rays) {
    VisCacheQuery q = tableRuleQuery(s.posW, s.N, lp.dir, lp.distance);
    vec3 jitter = visCacheFrameJitter();
    VisCacheLookupResult found = visCacheLookup(q, jitter, kMaxLevels - 1u, gVisCacheParams, gVisCacheStats);
#if RESTIRDI_VISCACHE_TRACING == RESTIRDI_VISCACHE_TRACING_SUBGROUP
    u.x = visCacheSubgroupUniform(kSubgroupUseFinal);
#endif
    VisCacheDecision d = tableRuleDecide(found, luminance(contribution), u.x);
    gVisCacheDebugValue = vec4(float(found.level + 1), d.mu, d.p, d.trace ? 1.0 : 0.0);
    float V = 0.0;
    if (d.trace) {
        VC_STAT_ADD(gVisCacheStats, kStatTraced, 1u);
        ShadowRay ray = shadowRayOf(s, lp);
#ifdef RESTIRDI_FINAL_TRACE_QUEUE
        // Deferred: shaded with µ now, corrected by FinalTrace.comp (which counts the ray).
        uvec2 pixel = gl_GlobalInvocationID.xy;
        gFinalTraceWanted = true;
        gFinalTraceRequest.originTMax = vec4(ray.origin, ray.tMax);
        gFinalTraceRequest.rayDir = vec4(ray.dir, 0.0);
        gFinalTraceRequest.dirDistance = vec4(lp.dir, lp.distance);
        gFinalTraceRequest.posMu = vec4(s.posW, d.mu); // the query is rebuilt from it
        gFinalTraceRequest.normalP = vec4(s.N, d.p);
        gFinalTraceRequest.weight = vec4(contribution, 0.0);
        gFinalTraceRequest.pixelU = uvec4(pixel.x | (pixel.y << 16u), floatBitsToUint(u.y), 0u, 0u);
        return d.mu;
#else
        ++rays;
        float hitT = traceOcclusionDistance(ray.origin, ray.dir, ray.tMax);
        bool visible = hitT < 0.0;
        V = visible ? 1.0 : 0.0;
        gFinalTracedInvisible = !visible;
#if RESTIRDI_VISCACHE_TRACING == RESTIRDI_VISCACHE_TRACING_SUBGROUP
        deferRecord(q, visible, hitT, jitter, u.y); // u.x is the subgroup's
#else
        visCacheRecord(q, visible, hitT, jitter, u.y, gVisCacheParams, gVisCacheStats);
#endif
#endif
    } else {
        VC_STAT_ADD(gVisCacheStats, kStatSkipped, 1u);
    }
    return visCacheEstimate(d, V);
}

void finalVisibilityKnown(inout Reservoir r) {}
