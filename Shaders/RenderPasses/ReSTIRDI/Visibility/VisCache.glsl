// Final visibility "VisCache": the cache's prediction with correction, µ + (V - µ)/p traced with
// probability p (Shaders/VisCache/Estimator.glsl), unbiased whatever the table holds; every
// traced ray is recorded into the table. The table rules' common path is TableRule.glsl; this
// file gives it the cache's query (shading point × query, or position × position with keyMode
// PosPos) and the cache's decision.

VisCacheQuery tableRuleQuery(vec3 posW, vec3 N, vec3 dir, float lightDistance) { return visCacheQueryOf(posW, N, dir, lightDistance); }

VisCacheDecision tableRuleDecide(VisCacheLookupResult r, float contribution, float u) {
    return visCacheDecide(r.visible, r.total, contribution, u, gVisCacheParams);
}

#include "RenderPasses/ReSTIRDI/Visibility/TableRule.glsl"
