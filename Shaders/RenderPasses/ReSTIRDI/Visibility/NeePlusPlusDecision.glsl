// NEE++'s decision (Guo, Eisemann & Eisemann 2020, as its open implementation runs it), the
// competitor the cache is measured against, as a function of a voxel pair's counts. Compiles as
// GLSL and as C++ (through VisCache/Portable.glsl), so Tests/Unit/NeePlusPlusTests.cpp runs the
// code the GPU runs.
//
// From the counts, the visible fraction v; trace always where the pair has no samples or
// v >= kNeePlusPlusThreshold, otherwise trace with probability v and weight the traced V by 1/v;
// an untraced ray counts as occluded. It is the cache's estimator with µ = 0 and p = v, so the
// same traced path serves both (visCacheEstimate). Where every sample of a pair was occluded,
// v = 0: the pair is never traced again and its visible part is lost. The published rule is
// biased there, and this implementation keeps that: the benchmark measures the competitor as
// published.
#ifndef VISCACHE_RESTIRDI_NEE_PLUS_PLUS_DECISION_GLSL
#define VISCACHE_RESTIRDI_NEE_PLUS_PLUS_DECISION_GLSL
#include "VisCache/Estimator.glsl"

VC_BEGIN_NAMESPACE

const float kNeePlusPlusThreshold = 0.025f;

VC_FUNC VisCacheDecision neePlusPlusDecide(uint visible, uint total, float u) {
    VisCacheDecision d;
    d.trusted = total > 0u;
    d.mu = 0.0f;
    d.p = 1.0f;
    if (d.trusted) {
        float v = float(min(visible, total)) / float(total);
        if (v < kNeePlusPlusThreshold) d.p = v;
    }
    d.trace = !isFiniteFloat(u) || u < d.p;
    if (d.trace && !(d.p > 0.0f)) d.p = 1.0f; // a non-finite u traces as a miss does
    return d;
}

/// NEE++'s matrix is symmetric: the voxel pair (A, B) and the pair (B, A) are one entry, so a ray
/// from either end counts for both. Orders a pair of voxels (integer coordinates in a grid of n
/// per axis) so that the one of lower linear index comes first.
VC_FUNC void neePlusPlusOrderPair(VC_INOUT(vec3) a, VC_INOUT(vec3) b, float n) {
    float ia = a.x + n * (a.y + n * a.z), ib = b.x + n * (b.y + n * b.z);
    if (ib < ia) {
        vec3 t = a;
        a = b;
        b = t;
    }
}

VC_END_NAMESPACE

#endif
