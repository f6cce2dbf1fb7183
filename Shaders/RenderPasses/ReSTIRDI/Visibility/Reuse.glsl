// Final visibility "Reuse": RTXDI's final-visibility reuse. The reservoir carries the last final
// visibility traced for its sample, its age in frames and how far spatial reuse has moved the
// sample since (Reservoir.glsl). A visibility traced 1..finalVisibilityMaxAge frames ago, which
// spatial reuse has moved less than finalVisibilityMaxDistance pixels, stands in for the ray:
// biased wherever visibility changed meanwhile, which no bias correction removes. Its knobs are
// the pass's finalVisibilityMaxAge and finalVisibilityMaxDistance (gFinalVisibilityMax*).

float finalVisibility(Surface s, LightPoint lp, inout Reservoir r, vec3 contribution, vec2 u, inout uint rays) {
    bool visible;
    uint age = reservoirAge(r);
    bool reused = age > 0u && age <= gFinalVisibilityMaxAge && length(r.spatialOffset) < gFinalVisibilityMaxDistance;
    if (reused) {
        visible = (r.flags & kReservoirStoredVisible) != 0u;
        gFinalReusedVisibility = 1u;
    } else {
        ++rays;
        visible = traceShadowRay(s, lp);
        storeFinalVisibility(r, visible);
        gFinalTracedInvisible = !visible;
        gFinalStoreReservoir = true;
    }
    gVisCacheDebugValue = vec4(0.0, visible ? 1.0 : 0.0, reused ? 0.0 : 1.0, reused ? 0.0 : 1.0);
    return visible ? 1.0 : 0.0;
}

/// The same-frame skip's V = 1 is a visibility traced this frame: stored with age 0.
void finalVisibilityKnown(inout Reservoir r) {
    storeFinalVisibility(r, true);
    gFinalStoreReservoir = true;
}
