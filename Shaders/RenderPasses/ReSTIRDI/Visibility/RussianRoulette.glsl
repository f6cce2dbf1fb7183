// Final visibility "RussianRoulette": the final ray traced with one fixed probability p (the
// option finalVisibilityProbability) and its V weighted 1/p; an untraced ray counts as occluded.
// E[V/p if traced] = V for any p > 0, so it is unbiased: the cache-free way of skipping shadow
// rays (the cache's estimator with µ = 0 and a constant p), which the cache's prediction µ must
// beat.

float finalVisibility(Surface s, LightPoint lp, inout Reservoir r, vec3 contribution, vec2 u, inout uint rays) {
    float p = gFinalVisibilityProbability;
    bool trace = u.x < p;
    gVisCacheDebugValue = vec4(0.0, 0.0, p, trace ? 1.0 : 0.0);
    if (!trace) return 0.0;
    ++rays;
    bool visible = traceFinalShadowRay(s, lp, u.y);
    gFinalTracedInvisible = !visible;
    return visible ? 1.0 / p : 0.0;
}

void finalVisibilityKnown(inout Reservoir r) {}
