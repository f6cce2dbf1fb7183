#version 460
#extension GL_GOOGLE_include_directive : require
// Stage 3 of ReSTIR DI: temporal reuse (Bitterli et al. 2020, §4, Alg. 4-6). The pixel's new
// reservoir is combined with last frame's final reservoir at the reprojected pixel (motion
// vector), if that pixel saw a similar surface (depth, normal). The history's M is capped at
// gMaxHistoryLength × the current M so old samples cannot dominate forever (Bitterli §6).
//
// Combination: input k (k = 0 current, 1 history) with sample y_k, W_k, M_k enters with
// w_k = p̂_c(y_k)·W_k·M_k; y is selected ∝ w_k. Then
//   Off:              W = Σ w_k / (p̂_c(y) · Σ M_k)                       (1/M; biased)
//   Basic/RayTraced:  W = Σ w_k · p̂_s(y) / (p̂_c(y) · Σ_k M_k p̂_k(y))       (MIS weights)
// where s is the input y came from and p̂_k(y) the target at input k's own shading point
// (last frame's surface for the history; Bitterli §4.3, Alg. 6 with the MIS form of 1/Z).
// Basic evaluates p̂_k unshadowed; RayTraced multiplies it by the visibility at that point
// (one shadow ray for the history when it holds confidence) — the unbiased variant. The
// history's p̂ is last frame's target: last frame's lights and, for its ray, last frame's
// occluders (SCENE_PREVIOUS_FRAME), so the estimate stays unbiased under motion.
//   Pairwise:         input k enters with m_k(y_k)·p̂_c(y_k)·W_k, m the pairwise MIS weights of
//                     ReSTIRDICommon.glsl (c = the current reservoir, the history its one
//                     partner), and W = Σ weights / p̂_c(y).
// Measure: the history's sample keeps its (light, uv) and so lands on this frame's triangle.
// Where an animated scale changed a triangle's area, W_1 (last frame's area measure) enters
// every formula above times J(y_1) and p̂_1(y) of either sample times 1 / J(y), J(y) =
// A_now / A_prev of y's triangle, so that all is in this frame's area measure (shiftJacobian,
// previousDomainTarget); J = 1 under rigid motion and for punctual lights.
#define RESTIRDI_SURFACE_HISTORY
#define SCENE_PREVIOUS_FRAME
#include "RenderPasses/ReSTIRDI/SurfaceData.glsl"

layout(std430) readonly buffer ReservoirsIn { Reservoir gReservoirsIn[]; };
layout(std430) readonly buffer HistoryReservoirs { Reservoir gHistoryReservoirs[]; };
layout(std430) writeonly buffer ReservoirsOut { Reservoir gReservoirsOut[]; };
#if is_valid_gMotionVector
layout(rg32f) uniform readonly image2D gMotionVector;
#endif

/// Last frame's pixel of this surface (by the motion vector) and its surface there; false where
/// there is no history or it falls outside the frame.
bool historyPixel(uvec2 pixel, ivec2 ip, out ivec2 prevPixel, out Surface prevSurface) {
    vec2 motion = vec2(0.0);
#if is_valid_gMotionVector
    motion = imageLoad(gMotionVector, ip).xy;
#endif
    prevPixel = ivec2(floor(vec2(pixel) + 0.5 + motion));
    bool prevInside = gHistoryValid != 0u && all(greaterThanEqual(prevPixel, ivec2(0))) && all(lessThan(prevPixel, ivec2(gFrameDim)));
    prevSurface.valid = false;
    if (prevInside) prevSurface = loadPrevSurface(prevPixel);
    return prevInside;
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
        uint index = pixel.y * gFrameDim.x + pixel.x;
        Reservoir current = gReservoirsIn[index];
        result = current;
        // Where was this surface last frame?
        ivec2 prevPixel;
        Surface prevSurface;
        bool prevInside = historyPixel(pixel, ip, prevPixel, prevSurface);
        // Depth in last frame's camera against depth in this frame's: a relative test that
        // tolerates the few-percent change a moving camera makes between two frames.
        if (prevInside && similarSurfaces(s, prevSurface)) {
            Reservoir history = historyInput(gHistoryReservoirs[prevPixel.y * gFrameDim.x + prevPixel.x]);
            history.M = min(history.M, gMaxHistoryLength * max(current.M, 1.0));
            if (history.M > 0.0 && gBiasCorrection == kBiasCorrectionPairwise) {
                SampleGenerator sg = createSampleGenerator(pixel, gFrameIndex, gSeed, kStreamTemporal);
                ResamplingState state = beginResampling();
                float M = current.M + history.M;
                if (hasSample(current)) {
                    float t = targetFunction(s, evalLightPoint(current.lightIndex, current.uv, s.posW));
                    float atHistory = previousDomainTarget(prevSurface, current.lightIndex, current.uv, rays);
                    float m = current.M / M + pairwiseCanonicalTerm(current.M, history.M, M, t, atHistory);
                    streamCandidate(state, current.lightIndex, current.uv, m * t * current.W, t, 0u, sampleNext1D(sg));
                }
                if (hasSample(history)) {
                    float t = targetFunction(s, evalLightPoint(history.lightIndex, history.uv, s.posW));
                    float own = previousDomainTarget(prevSurface, history.lightIndex, history.uv, rays);
                    float m = pairwiseWeightOfInput(current.M, history.M, M, own, t);
                    float W = history.W * shiftJacobian(history.lightIndex);
                    streamCandidate(state, history.lightIndex, history.uv, m * t * W, t, 1u, sampleNext1D(sg));
                }
                result = finishResampling(state, M, 1.0);
                inheritVisibilityRecord(result, state.selectedDomain == 0u ? current : history);
            } else if (history.M > 0.0) {
                SampleGenerator sg = createSampleGenerator(pixel, gFrameIndex, gSeed, kStreamTemporal);
                ResamplingState state = beginResampling();
                if (hasSample(current)) {
                    float t = targetFunction(s, evalLightPoint(current.lightIndex, current.uv, s.posW));
                    streamCandidate(state, current.lightIndex, current.uv, t * current.W * current.M, t, 0u, sampleNext1D(sg));
                }
                if (hasSample(history)) {
                    float t = targetFunction(s, evalLightPoint(history.lightIndex, history.uv, s.posW));
                    float W = history.W * shiftJacobian(history.lightIndex);
                    streamCandidate(state, history.lightIndex, history.uv, t * W * history.M, t, 1u, sampleNext1D(sg));
                }
                float M = current.M + history.M;
                float normalization = 1.0 / M;
                if (gBiasCorrection != kBiasCorrectionOff && state.r.lightIndex != kNoLight) {
                    // p̂_c(y) is the selection's own target; visibility at the current pixel is not
                    // needed: where y is occluded here, f(y) = 0 and W is never used by this pixel.
                    float targetCurrent = state.selectedTarget;
                    float targetHistory = previousDomainTarget(prevSurface, state.r.lightIndex, state.r.uv, rays);
                    float selected = state.selectedDomain == 0u ? targetCurrent : targetHistory;
                    float denominator = current.M * targetCurrent + history.M * targetHistory;
                    normalization = denominator > 0.0 ? selected / denominator : 0.0;
                }
                result = finishResampling(state, M, normalization);
                inheritVisibilityRecord(result, state.selectedDomain == 0u ? current : history);
            }
        }
    }
    if (inside) gReservoirsOut[pixel.y * gFrameDim.x + pixel.x] = result;
    countRays(kCounterTemporal, rays, ip, inside, false);
    endStage();
}
