#ifndef VISCACHE_RESTIRDI_RESERVOIR_GLSL
#define VISCACHE_RESTIRDI_RESERVOIR_GLSL
// One pixel's reservoir (Bitterli et al. 2020, §3 and Alg. 2): the selected light sample y, its
// unbiased contribution weight W (an estimate of 1/p(y) for the pdf y was effectively drawn
// with, in the common measure described in ReSTIRDICommon.glsl) and the confidence M (how many
// candidates it summarizes). Mirrors kReservoirBytes in Source/RenderPasses/ReSTIRDI/ReSTIRDI.cpp.
#include "Common/Math.glsl"

const uint kNoLight = 0xffffffffu;

struct Reservoir {
    uint lightIndex; // into SceneLights; kNoLight when the reservoir holds no sample
    float W;         // unbiased contribution weight of the sample (0 without one)
    float M;         // confidence: candidates (and reused histories) it stands for
    uint pad0;
    vec2 uv;         // the point on the light, as the random numbers of sampleLight()
    vec2 pad1;
};

Reservoir emptyReservoir(float M) {
    Reservoir r;
    r.lightIndex = kNoLight;
    r.W = 0.0;
    r.M = M;
    r.pad0 = 0u;
    r.uv = vec2(0.0);
    r.pad1 = vec2(0.0);
    return r;
}

/// A reservoir is used only with a light, a positive finite W and M > 0; anything else is "no
/// light" (a corrupted or zero-weight entry never turns into NaN/Inf downstream).
bool hasSample(Reservoir r) {
    return r.lightIndex != kNoLight && r.M > 0.0 && r.W > 0.0 && !isinf(r.W) && !isnan(r.W);
}

/// Weighted reservoir sampling over a stream (Chao 1982; Bitterli et al. 2020, Alg. 1 and 3):
/// keeps one of the candidates seen so far with probability proportional to its weight.
struct ResamplingState {
    Reservoir r;
    float weightSum;
    float selectedTarget; // p̂ of the kept sample at the pixel that resamples
    uint selectedDomain;  // which input the kept sample came from (for the MIS weights)
};

ResamplingState beginResampling() {
    ResamplingState s;
    s.r = emptyReservoir(0.0);
    s.weightSum = 0.0;
    s.selectedTarget = 0.0;
    s.selectedDomain = 0u;
    return s;
}

/// Offers one candidate with resampling weight `weight` (>= 0); `u` uniform in [0, 1).
/// Returns true if it was kept.
bool streamCandidate(inout ResamplingState s, uint lightIndex, vec2 uv, float weight, float target, uint domain, float u) {
    if (!(weight > 0.0) || isinf(weight)) return false;
    s.weightSum += weight;
    if (u * s.weightSum >= weight) return false;
    s.r.lightIndex = lightIndex;
    s.r.uv = uv;
    s.selectedTarget = target;
    s.selectedDomain = domain;
    return true;
}

/// W = weightSum · normalization / p̂(y); zero when there is no sample or it would not be finite.
Reservoir finishResampling(ResamplingState s, float M, float normalization) {
    Reservoir r = s.r;
    r.M = M;
    float W = s.selectedTarget > 0.0 ? s.weightSum * normalization / s.selectedTarget : 0.0;
    if (r.lightIndex == kNoLight || !(W > 0.0) || isinf(W) || isnan(W)) return emptyReservoir(M);
    r.W = W;
    return r;
}

#endif
