// Final visibility "NEE++": NEE++'s rule (NeePlusPlusDecision.glsl) on a VisCache pass's table
// keyed for it, through the table rules' common path (TableRule.glsl). Its grid is the pass's
// gNeeGridOrigin and gNeeGridScale (set by the rule's entry in VisibilityRules.cpp); the table
// must key position × position at one level with fixed cells (the entry checks).
#include "RenderPasses/ReSTIRDI/Visibility/NeePlusPlusDecision.glsl"

/// NEE++'s voxel pair of a shadow ray: the voxels of the shading point and of the light point
/// in a grid of kNeePlusPlusGridSize³ voxels over the scene's bounds (a directional light: the
/// voxel where the ray leaves the grid, NEE++'s boundary layer). Points outside the bounds
/// clamp to the boundary voxels. The table quantizes positions at its level-0 cell size (the
/// VisCache pass runs one level, no jitter, no distance LOD for this rule: ReSTIRDI checks), so
/// the query carries voxel centres scaled by that size, from the table's grid origin, the
/// pair's lower voxel first.
VisCacheQuery tableRuleQuery(vec3 posW, vec3 N, vec3 dir, float lightDistance) {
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
    vec3 va = floor(clamp(a, vec3(0.5), last)), vb = floor(clamp(b, vec3(0.5), last));
    neePlusPlusOrderPair(va, vb, n); // one entry for both directions
    q.posW = gridOrigin + (va + 0.5) * cell;
    q.posB = gridOrigin + (vb + 0.5) * cell;
    q.normalW = N;
    q.dirW = dir;
    q.distance = lightDistance >= FLT_MAX ? kInfiniteDistance : lightDistance;
    q.mode = kModePosPos;
    return q;
}

VisCacheDecision tableRuleDecide(VisCacheLookupResult r, float contribution, float u) { return neePlusPlusDecide(r.visible, r.total, u); }

#include "RenderPasses/ReSTIRDI/Visibility/TableRule.glsl"
