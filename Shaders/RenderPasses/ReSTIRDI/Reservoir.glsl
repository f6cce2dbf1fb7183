#ifndef VISCACHE_RESTIRDI_RESERVOIR_GLSL
#define VISCACHE_RESTIRDI_RESERVOIR_GLSL
// One pixel's reservoir (Bitterli et al. 2020, §3 and Alg. 2): the selected light sample y, its
// unbiased contribution weight W (an estimate of 1/p(y) for the pdf y was effectively drawn
// with, in the common measure described in ReSTIRDICommon.glsl) and the confidence M (how many
// candidates it summarizes). Mirrors kReservoirBytes in Source/RenderPasses/ReSTIRDI/ReSTIRDI.cpp.
#include "Common/Math.glsl"

const uint kNoLight = 0xffffffffu;

// Reservoir.flags and spatialOffset: what is known about the sample's visibility.
/// This frame's candidate visibility ray, traced from this very pixel toward this very sample,
/// found it visible. The final ray from the pixel would be the same ray (same surface, light point
/// and offsets), so its answer is known exactly (the same-frame skip). Inputs from the history or
/// a neighbour never carry it (historyInput, neighbourInput).
const uint kReservoirVisibleHere = 1u;
/// The last final visibility traced for this sample (visibility "Reuse", after RTXDI's
/// reuseFinalVisibility): 1 visible. With it, its age in frames (bits 8-15: 0 = traced this frame,
/// grown by one each time the sample is reused temporally, capped at 255) and, in spatialOffset,
/// the screen-space distance the sample travelled by spatial reuse since (motion not counted).
const uint kReservoirStoredVisible = 2u;
const uint kReservoirAgeShift = 8u;
const uint kReservoirAgeMask = 0xff00u;

struct Reservoir {
    uint lightIndex; // into SceneLights; kNoLight when the reservoir holds no sample
    float W;         // unbiased contribution weight of the sample (0 without one)
    float M;         // confidence: candidates (and reused histories) it stands for
    uint flags;      // kReservoir* bits
    vec2 uv;         // the point on the light, as the random numbers of sampleLight()
    vec2 spatialOffset; // px the sample moved by spatial reuse since its final visibility was traced
};

Reservoir emptyReservoir(float M) {
    Reservoir r;
    r.lightIndex = kNoLight;
    r.W = 0.0;
    r.M = M;
    r.flags = 0u;
    r.uv = vec2(0.0);
    r.spatialOffset = vec2(0.0);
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

uint reservoirAge(Reservoir r) { return (r.flags & kReservoirAgeMask) >> kReservoirAgeShift; }

/// Records a final visibility just traced (or known exactly) at this pixel: age 0, no offset.
void storeFinalVisibility(inout Reservoir r, bool visible) {
    r.flags = (r.flags & kReservoirVisibleHere) | (visible ? kReservoirStoredVisible : 0u);
    r.spatialOffset = vec2(0.0);
}

/// Last frame's reservoir as this frame's temporal input: a frame older, and no longer tested here.
Reservoir historyInput(Reservoir r) {
    uint age = min(reservoirAge(r) + 1u, 255u);
    r.flags = (r.flags & kReservoirStoredVisible) | (age << kReservoirAgeShift);
    return r;
}

/// A neighbour's reservoir as a spatial input: its sample moves by `offset` pixels to get here.
Reservoir neighbourInput(Reservoir r, ivec2 offset) {
    r.flags &= ~kReservoirVisibleHere;
    r.spatialOffset += vec2(offset);
    return r;
}

/// The resampled reservoir keeps what the input its sample came from (`selected`, prepared by
/// historyInput / neighbourInput unless it is the pixel's own) knew about that sample's visibility.
void inheritVisibilityRecord(inout Reservoir r, Reservoir selected) {
    bool same = hasSample(r) && r.lightIndex == selected.lightIndex && r.uv == selected.uv;
    r.flags = same ? selected.flags : 0u;
    r.spatialOffset = same ? selected.spatialOffset : vec2(0.0);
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
