#version 460
#extension GL_GOOGLE_include_directive : require
// Stage 6 of ReSTIR DI: shading with the pixel's final reservoir, L = Le + f(y)·V(y)·W
// (Bitterli et al. 2020, Eq. 6/Alg. 3: the RIS estimator with one visibility evaluation), and
// the surface history the next frame's temporal reuse compares against.
#define RESTIRDI_SURFACE_HISTORY
#include "RenderPasses/ReSTIRDI/SurfaceData.glsl"

layout(std430) readonly buffer ReservoirsIn { Reservoir gReservoirsIn[]; };
layout(rgba32f) uniform writeonly image2D gColor;
#if is_valid_gEmissive
layout(rgba32f) uniform readonly image2D gEmissive;
#endif

// ---- VisCache hook 2: the final visibility evaluation ------------------------------------------
/// V(y) for the shading estimate: one shadow ray (counted in `rays`). A visibility cache plugs
/// in here with its control variate + Russian roulette estimate µ + (V - µ)/p, traced with
/// probability p (ANCHORS.md §5), which keeps the estimate unbiased.
float finalVisibility(Surface s, LightPoint lp, inout uint rays) {
    ++rays;
    return traceShadowRay(s, lp) ? 1.0 : 0.0;
}

void main() {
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
            if (isFiniteVec(contribution) && any(greaterThan(contribution, vec3(0.0))))
                L += contribution * finalVisibility(s, lp, rays);
        }
    }
    if (inside) {
        if (!isFiniteVec(L)) L = vec3(0.0);
        imageStore(gColor, ip, vec4(L, 1.0));
        storePrevSurface(ip, s);
    }
    countRays(kCounterFinal, rays, ip, inside, false);
}
