// Final visibility "Full": a shadow ray every time. The unbiased baseline every other rule is
// measured against.

float finalVisibility(Surface s, LightPoint lp, inout Reservoir r, vec3 contribution, vec2 u, inout uint rays) {
    ++rays;
    gVisCacheDebugValue = vec4(0.0, 0.0, 1.0, 1.0);
    bool visible = traceFinalShadowRay(s, lp, u.y);
    gFinalTracedInvisible = !visible;
    return visible ? 1.0 : 0.0;
}

void finalVisibilityKnown(inout Reservoir r) {}
