#version 460
#extension GL_GOOGLE_include_directive : require
// Stage 1 + 2 of ReSTIR DI: resampled importance sampling of gInitialLightSamples light
// candidates and gInitialBrdfSamples BRDF candidates (Talbot et al. 2005; Bitterli et al. 2020,
// Alg. 3), then the optional candidate visibility test (one shadow ray; an occluded sample's W
// is zeroed, Bitterli et al. 2020 §6 "visibility reuse"), which the cache may gate
// (cachedCandidateVisibility: VisCacheHooks.glsl cachedCandidateTest).
//
// Candidates come from two techniques, combined with the balance heuristic over the candidate
// counts (Veach 1997, Eq. 9.10, as multi-sample MIS in RIS: Talbot 2005 §3.3). In area measure:
//   light technique: p_L(y) = p_select(light) · 1/A          (punctual: p_select)
//   BRDF technique:  p_B(y) = p_ω(ω) · |cos θ_light| / d²     (punctual: 0, a ray cannot hit them)
// Each candidate x_j gets w_j = p̂(x_j) / (M_L p_L(x_j) + M_B p_B(x_j)); the selected y has
// W = Σ w_j / p̂(y) (the 1/M of plain RIS is inside the MIS weights), and M = M_L + M_B.
#include "RenderPasses/ReSTIRDI/SurfaceData.glsl"

#ifndef RESTIRDI_BRDF_CANDIDATES
#define RESTIRDI_BRDF_CANDIDATES 0
#endif

layout(std430) writeonly buffer ReservoirsOut { Reservoir gReservoirsOut[]; };
#if RESTIRDI_BRDF_CANDIDATES
// Light index of triangle 0 of each instance's emissive range, kNoLight for a non-emissive
// instance: SceneLights lists an emissive instance's triangles contiguously, in the mesh's
// presorted order, which is the primitive index a ray query reports.
layout(std430) readonly buffer ReSTIRDIEmissiveInstances { uint gEmissiveInstanceBase[]; };

/// The light sample a BRDF ray found: the emissive triangle it hit, and its hit point as the
/// uv that sampleLight() maps to it (inverse of the square-root warp: b0 = 1 - √u.x, b1 = u.y·√u.x).
/// With the candidate test the ray sees the whole scene, so a BRDF candidate is a visible light
/// point, and the test removes the light candidates that are not: the two techniques' MIS weights
/// are then those of the visible points they both can reach. Without it no visibility may enter
/// the technique (a reservoir occluded where it was drawn is reused where it is visible), so the
/// ray sees only the emissive instances (kInstanceMaskEmitter): it finds the first emitter along
/// its direction whatever occludes it, and p_B is its density at every light point that is
/// first along its own direction (docs/DESIGN.md, "µ in the RIS target").
bool brdfRayLightSample(Surface s, vec3 dir, out uint lightIndex, out vec2 uv) {
    Ray ray;
    ray.origin = offsetFromSurface(s.posW, s.Ng);
    ray.dir = dir;
    ray.tMin = 0.0;
    ray.tMax = FLT_MAX;
    HitInfo hit;
    lightIndex = kNoLight;
    uv = vec2(0.0);
    if (!traceClosestHitMasked(ray, gCandidateVisibility != 0u ? 0xffu : kInstanceMaskEmitter, hit)) return false;
    uint base = gEmissiveInstanceBase[hit.instanceIndex];
    if (base == kNoLight) return false;
    lightIndex = base + hit.primitiveIndex;
    float su = clamp(hit.barycentrics.x + hit.barycentrics.y, 0.0, 1.0);
    uv = vec2(su * su, su > 0.0 ? clamp(hit.barycentrics.x / su, 0.0, 1.0) : 0.0);
    return lightIndex < gSceneConstants.lightCount;
}
#endif

void main() {
    uvec2 pixel;
    ivec2 ip;
    bool inside;
    beginPixelStage(pixel, ip, inside);
    uint shadowRays = 0u, brdfRays = 0u;
    Surface s;
    s.valid = false;
    if (inside) s = loadSurface(ip);
    Reservoir result = emptyReservoir(0.0);
    if (inside && s.valid && gSceneConstants.lightCount > 0u) {
        SampleGenerator sg = createSampleGenerator(pixel, gFrameIndex, gSeed, kStreamInitial);
        float ML = float(gInitialLightSamples);
        float MB = RESTIRDI_BRDF_CANDIDATES != 0 ? float(gInitialBrdfSamples) : 0.0;
        ResamplingState state = beginResampling();
        for (uint j = 0u; j < gInitialLightSamples; ++j) {
            float selectionPdf;
            uint lightIndex = sampleLightIndex(sampleNext2D(sg), selectionPdf);
            vec2 uv = sampleNext2D(sg);
            float u = sampleNext1D(sg);
            if (!(selectionPdf > 0.0)) continue;
            LightPoint lp = evalLightPoint(lightIndex, uv, s.posW);
            float target = targetFunction(s, lp);
            float denominator = ML * selectionPdf * lp.pointPdf + MB * brdfPointPdf(s, lp);
            if (target > 0.0 && denominator > 0.0)
                streamCandidate(state, lightIndex, uv, target / denominator, target, 0u, u);
        }
#if RESTIRDI_BRDF_CANDIDATES
        for (uint j = 0u; j < gInitialBrdfSamples; ++j) {
            vec3 dir = sampleBrdfDirection(s, vec3(sampleNext2D(sg), sampleNext1D(sg)));
            float u = sampleNext1D(sg);
            if (dot(dir, s.Ng) <= 0.0 || brdfDirectionPdf(s, dir) <= 0.0) continue;
            uint lightIndex;
            vec2 uv;
            ++brdfRays;
            if (!brdfRayLightSample(s, dir, lightIndex, uv)) continue;
            LightPoint lp = evalLightPoint(lightIndex, uv, s.posW);
            float target = targetFunction(s, lp);
            float denominator = ML * lightSelectionPdf(lightIndex) * lp.pointPdf + MB * brdfPointPdf(s, lp);
            if (target > 0.0 && denominator > 0.0)
                streamCandidate(state, lightIndex, uv, target / denominator, target, 0u, u);
        }
#endif
        result = finishResampling(state, ML + MB, 1.0);
        if (gCandidateVisibility != 0u && hasSample(result)) {
            LightPoint lp = evalLightPoint(result.lightIndex, result.uv, s.posW);
#if RESTIRDI_CACHED_CANDIDATES
            float contribution = luminance(unshadowedContribution(s, lp) * result.W);
            uint outcome = cachedCandidateTest(s, lp, contribution, sampleNext1D(sg), shadowRays);
            if (outcome == kCandidateVisible) result.flags |= kReservoirVisibleHere;
            else if (outcome == kCandidateOccluded) result = emptyReservoir(result.M);
#else
            ++shadowRays;
            if (traceShadowRay(s, lp)) result.flags |= kReservoirVisibleHere;
            else result = emptyReservoir(result.M);
#endif
        }
    }
    if (inside) gReservoirsOut[pixel.y * gFrameDim.x + pixel.x] = result;
    countRays(kCounterCandidates, shadowRays, ip, inside, true);
    countRays(kCounterBrdfRays, brdfRays, ip, inside, false);
    endStage();
}
