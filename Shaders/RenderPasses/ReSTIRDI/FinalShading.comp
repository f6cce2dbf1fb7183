#version 460
#extension GL_GOOGLE_include_directive : require
// Stage 6 of ReSTIR DI: shading with the pixel's final reservoir, L = Le + f(y)·V(y)·W
// (Bitterli et al. 2020, Eq. 6/Alg. 3: the RIS estimator with one visibility evaluation), and
// the surface history the next frame's temporal reuse compares against. With compacted cache
// tracing the final rays it decides to trace are traced by FinalTrace.comp. Where this frame's
// candidate test already traced the very same ray (the pixel kept its own visible candidate),
// V = 1 is known and no final ray is traced or looked up (the same-frame skip, exact). Elsewhere
// V(y) is the pass's final visibility rule's (Visibility/FinalVisibility.glsl).
#define RESTIRDI_SURFACE_HISTORY
#include "RenderPasses/ReSTIRDI/SurfaceData.glsl"

#if RESTIRDI_FINAL_WRITES_RESERVOIRS
// A rule may store into the reservoir (Reuse: each traced final visibility), and
// discardInvisibleSamples empties a reservoir whose traced sample is occluded: this buffer is
// next frame's history.
layout(std430) buffer ReservoirsIn { Reservoir gReservoirsIn[]; };
#else
layout(std430) readonly buffer ReservoirsIn { Reservoir gReservoirsIn[]; };
#endif
layout(rgba32f) uniform writeonly image2D gColor;
#ifndef is_valid_gEmission
#define is_valid_gEmission 0
#endif
#if is_valid_gEmission
layout(rgba32f) uniform writeonly image2D gEmission;
#endif
#ifndef is_valid_gVisCacheDebug
#define is_valid_gVisCacheDebug 0
#endif
#if is_valid_gVisCacheDebug
layout(rgba32f) uniform writeonly image2D gVisCacheDebug;
#endif

const uint kStreamFinal = 0x52490004u;

void main() {
    uvec2 pixel;
    ivec2 ip;
    bool inside;
    beginPixelStage(pixel, ip, inside);
    uint rays = 0u, skips = 0u;
    vec3 L = vec3(0.0);
    Surface s;
    s.valid = false;
    vec3 emissive = vec3(0.0);
    if (inside) s = loadSurfaceEmitting(ip, emissive);
    if (inside && s.valid) {
        L += emissive;
        uint index = pixel.y * gFrameDim.x + pixel.x;
        Reservoir r = gReservoirsIn[index];
        if (hasSample(r)) {
            LightPoint lp = evalLightPoint(r.lightIndex, r.uv, s.posW);
            vec3 contribution = finiteOrZero(unshadowedContribution(s, lp) * r.W);
            if (any(greaterThan(contribution, vec3(0.0)))) {
#if RESTIRDI_SAME_FRAME_SKIP
                if ((r.flags & kReservoirVisibleHere) != 0u) {
                    // This frame's candidate test traced this very ray and found it visible.
                    L += contribution;
                    skips = 1u;
                    gVisCacheDebugValue = vec4(0.0, 1.0, 0.0, 0.0);
                    finalVisibilityKnown(r);
                } else
#endif
                {
                    SampleGenerator sg = createSampleGenerator(pixel, gFrameIndex, gSeed, kStreamFinal);
                    L += contribution * finalVisibility(s, lp, r, contribution, sampleNext2D(sg), rays);
                }
            }
        }
#if RESTIRDI_DISCARD_INVISIBLE
        // discardInvisibleSamples: a sample a final ray found occluded leaves the reservoir (its
        // confidence M stays), so reuse stops propagating it (RTXDI's discardInvisibleSamples).
        if (gFinalTracedInvisible) {
            r = emptyReservoir(r.M);
            gFinalStoreReservoir = true;
        }
#endif
#if RESTIRDI_FINAL_WRITES_RESERVOIRS
        if (gFinalStoreReservoir) gReservoirsIn[index] = r;
#endif
    }
    if (inside) {
        L = finiteOrZero(L); // never written non-finite; counted (nonFiniteValues) instead
        imageStore(gColor, ip, vec4(L, 1.0));
#if is_valid_gEmission
        imageStore(gEmission, ip, vec4(emissive, 1.0));
#endif
        storePrevSurface(ip, s);
#if is_valid_gVisCacheDebug
        imageStore(gVisCacheDebug, ip, gVisCacheDebugValue);
#endif
    }
    countRays(kCounterFinal, rays, ip, inside, false);
    countEvents(kCounterSameFrameSkips, skips);
    countEvents(kCounterReusedVisibility, gFinalReusedVisibility);
    submitFinalTraceRequest(); // compacted tracing: the rays this stage decided to trace
    endStage();
}
