#version 460
#extension GL_GOOGLE_include_directive : require
// Stage 6 of ReSTIR DI: shading with the pixel's final reservoir, L = Le + f(y)·V(y)·W
// (Bitterli et al. 2020, Eq. 6/Alg. 3: the RIS estimator with one visibility evaluation), and
// the surface history the next frame's temporal reuse compares against. With compacted cache
// tracing the final rays it decides to trace are traced by FinalTrace.comp.
#define RESTIRDI_SURFACE_HISTORY
#include "RenderPasses/ReSTIRDI/SurfaceData.glsl"

layout(std430) readonly buffer ReservoirsIn { Reservoir gReservoirsIn[]; };
layout(rgba32f) uniform writeonly image2D gColor;
#ifndef is_valid_gVisCacheDebug
#define is_valid_gVisCacheDebug 0
#endif
#if is_valid_gVisCacheDebug
layout(rgba32f) uniform writeonly image2D gVisCacheDebug;
#endif

const uint kStreamFinal = 0x52490004u;
#if is_valid_gEmissive
layout(rgba32f) uniform readonly image2D gEmissive;
#endif

void main() {
    visCacheBeginInvocation();
    uvec2 pixel = gl_GlobalInvocationID.xy;
    bool inside = all(lessThan(pixel, gFrameDim));
    ivec2 ip = ivec2(pixel);
    uint rays = 0u;
    vec3 L = vec3(0.0);
    Surface s;
    s.valid = false;
    if (inside) s = loadSurface(ip);
    if (inside && s.valid) {
#if is_valid_gEmissive
        L += imageLoad(gEmissive, ip).rgb;
#endif
        Reservoir r = gReservoirsIn[pixel.y * gFrameDim.x + pixel.x];
        if (hasSample(r)) {
            LightPoint lp = evalLightPoint(r.lightIndex, r.uv, s.posW);
            vec3 contribution = unshadowedContribution(s, lp) * r.W;
            if (isFiniteVec(contribution) && any(greaterThan(contribution, vec3(0.0)))) {
                SampleGenerator sg = createSampleGenerator(pixel, gFrameIndex, gSeed, kStreamFinal);
                L += contribution * finalVisibilityEstimate(s, lp, contribution, sampleNext2D(sg), rays);
#ifdef RESTIRDI_FINAL_TRACE_QUEUE
                gFinalTraceRequest.pixelU.x = pixel.x | (pixel.y << 16u);
#endif
            }
        }
    }
    if (inside) {
        if (!isFiniteVec(L)) L = vec3(0.0);
        imageStore(gColor, ip, vec4(L, 1.0));
        storePrevSurface(ip, s);
#if is_valid_gVisCacheDebug
        imageStore(gVisCacheDebug, ip, gVisCacheDebugValue);
#endif
    }
    countRays(kCounterFinal, rays, ip, inside, false);
    submitFinalTraceRequest(); // compacted tracing: the rays this stage decided to trace
    visCacheEndInvocation();
}
