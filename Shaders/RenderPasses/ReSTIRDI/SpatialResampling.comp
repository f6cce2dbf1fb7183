#version 460
#extension GL_GOOGLE_include_directive : require
// Stage 4 of ReSTIR DI: spatial reuse (Bitterli et al. 2020, §4, Alg. 4-6). The pixel's
// reservoir is combined with those of gSpatialSamples random neighbours within gSpatialRadius
// pixels whose surfaces are similar (relative depth ≤ gDepthThreshold, normal cosine ≥
// gNormalThreshold: Falcor's RTXDIPass defaults 0.1 / 0.5). The combination and its bias
// correction are those of TemporalResampling.comp with k = 0 the pixel, k ≥ 1 the neighbours;
// under RayTraced each neighbour that holds confidence costs one shadow ray from its surface.
// Pairwise compares the pixel's input with each neighbour's alone (ReSTIRDICommon.glsl).
#include "RenderPasses/ReSTIRDI/SurfaceData.glsl"

const uint kMaxSpatialSamples = 32u; // ReSTIRDI.cpp clamps spatialSamples to this

layout(std430) readonly buffer ReservoirsIn { Reservoir gReservoirsIn[]; };
layout(std430) writeonly buffer ReservoirsOut { Reservoir gReservoirsOut[]; };

/// A neighbour at offset `offset` from `pixel`, each coordinate mirrored (to -offset) where it
/// leaves the frame, so a pixel near a border or corner still finds a neighbour; false if a
/// coordinate is outside either way (a radius above half the frame).
bool neighbourPixel(ivec2 pixel, ivec2 offset, out ivec2 neighbour) {
    ivec2 dim = ivec2(gFrameDim);
    neighbour = pixel + offset;
    if (neighbour.x < 0 || neighbour.x >= dim.x) neighbour.x = pixel.x - offset.x;
    if (neighbour.y < 0 || neighbour.y >= dim.y) neighbour.y = pixel.y - offset.y;
    return all(greaterThanEqual(neighbour, ivec2(0))) && all(lessThan(neighbour, dim));
}

/// The neighbours a pixel reuses: up to gSpatialSamples in a disk of gSpatialRadius pixels,
/// with similar surfaces and confidence, each with its confidence and its selection number.
struct SpatialInputs {
    ivec2 pixel[kMaxSpatialSamples];
    float M[kMaxSpatialSamples];
    float u[kMaxSpatialSamples];
    uint count;
    float totalM; ///< with the pixel's own confidence
};

SpatialInputs chooseNeighbours(ivec2 ip, Surface s, float currentM, inout SampleGenerator sg) {
    SpatialInputs inputs;
    inputs.count = 0u;
    inputs.totalM = currentM;
    uint samples = min(gSpatialSamples, kMaxSpatialSamples);
    for (uint k = 0u; k < samples; ++k) {
        // Uniform in the disk of radius gSpatialRadius; never the pixel itself.
        vec2 u = sampleNext2D(sg);
        float r = gSpatialRadius * sqrt(u.x), phi = 2.0 * M_PI * u.y;
        ivec2 offset = ivec2(round(r * vec2(cos(phi), sin(phi))));
        if (offset == ivec2(0)) offset = ivec2(1, 0);
        float uSelect = sampleNext1D(sg);
        ivec2 q;
        if (!neighbourPixel(ip, offset, q)) continue;
        if (!similarSurfaces(s, loadSurface(q))) continue;
        float neighbourConfidence = gReservoirsIn[q.y * gFrameDim.x + q.x].M;
        if (!(neighbourConfidence > 0.0)) continue;
        inputs.pixel[inputs.count] = q;
        inputs.M[inputs.count] = neighbourConfidence;
        inputs.u[inputs.count] = uSelect;
        ++inputs.count;
        inputs.totalM += neighbourConfidence;
    }
    return inputs;
}

Reservoir reservoirAt(ivec2 q) { return gReservoirsIn[q.y * gFrameDim.x + q.x]; }

/// Pairwise MIS (ReSTIRDICommon.glsl): each neighbour's sample against the pixel's, the pixel's
/// own sample last, once its weight has a term from every neighbour. The weights sum to one, so
/// the normalization is 1.
void resamplePairwise(Surface s, Reservoir current, float uCurrent, SpatialInputs inputs, inout ResamplingState state,
                      inout uint rays) {
    float M = inputs.totalM;
    float targetCurrent = 0.0, canonicalWeight = current.M / M;
    if (hasSample(current)) targetCurrent = targetFunction(s, evalLightPoint(current.lightIndex, current.uv, s.posW));
    for (uint k = 0u; k < inputs.count; ++k) {
        Surface n = loadSurface(inputs.pixel[k]);
        if (hasSample(current)) {
            float atNeighbour = domainTarget(n, current.lightIndex, current.uv, rays);
            canonicalWeight += pairwiseCanonicalTerm(current.M, inputs.M[k], M, targetCurrent, atNeighbour);
        }
        Reservoir neighbour = reservoirAt(inputs.pixel[k]);
        if (!hasSample(neighbour)) continue;
        float t = targetFunction(s, evalLightPoint(neighbour.lightIndex, neighbour.uv, s.posW));
        float own = domainTarget(n, neighbour.lightIndex, neighbour.uv, rays);
        float m = pairwiseWeightOfInput(current.M, inputs.M[k], M, own, t);
        streamCandidate(state, neighbour.lightIndex, neighbour.uv, m * t * neighbour.W, t, k + 1u, inputs.u[k]);
    }
    if (hasSample(current))
        streamCandidate(state, current.lightIndex, current.uv, canonicalWeight * targetCurrent * current.W, targetCurrent, 0u, uCurrent);
}

/// Off, Basic and RayTraced: every input weighted by p̂_c·W·M, then the normalization of W (the
/// table in TemporalResampling.comp's header), which this returns.
float resampleConfidenceWeighted(Surface s, Reservoir current, float uCurrent, SpatialInputs inputs, inout ResamplingState state,
                                 inout uint rays) {
    if (hasSample(current)) {
        float t = targetFunction(s, evalLightPoint(current.lightIndex, current.uv, s.posW));
        streamCandidate(state, current.lightIndex, current.uv, t * current.W * current.M, t, 0u, uCurrent);
    }
    for (uint k = 0u; k < inputs.count; ++k) {
        Reservoir neighbour = reservoirAt(inputs.pixel[k]);
        if (!hasSample(neighbour)) continue;
        float t = targetFunction(s, evalLightPoint(neighbour.lightIndex, neighbour.uv, s.posW));
        streamCandidate(state, neighbour.lightIndex, neighbour.uv, t * neighbour.W * neighbour.M, t, k + 1u, inputs.u[k]);
    }
    float M = inputs.totalM;
    if (gBiasCorrection == kBiasCorrectionOff || state.r.lightIndex == kNoLight) return M > 0.0 ? 1.0 / M : 0.0;
    float targetCurrent = state.selectedTarget;
    float selected = state.selectedDomain == 0u ? targetCurrent : 0.0;
    float denominator = current.M * targetCurrent;
    for (uint k = 0u; k < inputs.count; ++k) {
        float t = domainTarget(loadSurface(inputs.pixel[k]), state.r.lightIndex, state.r.uv, rays);
        if (state.selectedDomain == k + 1u) selected = t;
        denominator += inputs.M[k] * t;
    }
    return denominator > 0.0 ? selected / denominator : 0.0;
}

void main() {
    uvec2 pixel;
    ivec2 ip;
    bool inside;
    beginPixelStage(pixel, ip, inside);
    uint rays = 0u;
    Surface s;
    s.valid = false;
    if (inside) s = loadSurface(ip);
    Reservoir result = emptyReservoir(0.0);
    if (inside && s.valid) {
        Reservoir current = reservoirAt(ip);
        // Each spatial pass of the frame draws its own neighbours (the first keeps kStreamSpatial).
        SampleGenerator sg = createSampleGenerator(pixel, gFrameIndex, gSeed, kStreamSpatial ^ (gSpatialIteration << 16));
        float uCurrent = hasSample(current) ? sampleNext1D(sg) : 0.0;
        SpatialInputs inputs = chooseNeighbours(ip, s, current.M, sg);
        ResamplingState state = beginResampling();
        float normalization = 1.0;
        if (gBiasCorrection == kBiasCorrectionPairwise) resamplePairwise(s, current, uCurrent, inputs, state, rays);
        else normalization = resampleConfidenceWeighted(s, current, uCurrent, inputs, state, rays);
        result = finishResampling(state, inputs.totalM, normalization);
        if (state.selectedDomain == 0u) {
            inheritVisibilityRecord(result, current);
        } else {
            ivec2 q = inputs.pixel[state.selectedDomain - 1u];
            inheritVisibilityRecord(result, neighbourInput(reservoirAt(q), q - ip));
        }
    }
    if (inside) gReservoirsOut[pixel.y * gFrameDim.x + pixel.x] = result;
    countRays(kCounterSpatial, rays, ip, inside, false);
    endStage();
}
