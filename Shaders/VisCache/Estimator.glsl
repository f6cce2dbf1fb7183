// The prediction-with-correction estimator (control variate + variance-driven Russian
// roulette; Szécsi et al. 2003, Szirmay-Kalos et al. 2005, Kugelmann 2006):
//   var = µ(1-µ) from the counts (binary visibility is Bernoulli: no variance storage),
//   p = clamp(var / varThreshold, pFloor, 1),
//   pFloor = clamp(C·max(µ, 1-µ) / fireflyBudget, pMin, 1)   (bounds C·|V-µ|/p <= budget),
//   trace iff u < p, then return µ + (V-µ)/p, else return µ.
// E[estimate] = µ + p·(E[V]-µ)/p = E[V] for ANY µ and any p > 0: the cache can be wrong
// without biasing the image; its quality only changes the variance, (1/p - 1)·E[(V-µ)²].
#ifndef VISCACHE_ESTIMATOR_GLSL
#define VISCACHE_ESTIMATOR_GLSL
#include "VisCache/Params.glsl"
#include "VisCache/Key.glsl"

VC_BEGIN_NAMESPACE

struct VisCacheDecision {
    float mu;      ///< prediction (0 when untrusted)
    float p;       ///< trace probability, in [pMin, 1]
    bool trace;    ///< whether to trace the shadow ray
    bool trusted;  ///< the counts were trusted (false: a miss, traced with p = 1)
};

/// Decides for counts (visible, total) of the finest trusted level (total 0 = no entry).
/// `contribution` is C, the unshadowed contribution (e.g. luminance of f·Li/pdf); `u` in [0,1).
/// Non-finite or negative C, and non-finite u, force a trace with p = 1: bad data never skips
/// a ray nor amplifies one.
VC_FUNC VisCacheDecision visCacheDecide(uint visible, uint total, float contribution, float u, VisCacheParams p) {
    VisCacheDecision d;
    d.trusted = total >= max(p.trustThreshold, 1u);
    d.mu = 0.0f;
    d.p = 1.0f;
    d.trace = true;
    if (!d.trusted) return d;
    // Float literals carry the f suffix: in C++ a bare 1.0 would turn µ(1-µ) into double
    // arithmetic and the two builds would round differently (see Portable.glsl).
    VC_PRECISE float mu = float(min(visible, total)) / float(total);
    VC_PRECISE float notMu = 1.0f - mu;
    VC_PRECISE float var = mu * notMu;
    float pMin = clamp(p.pMin, 1e-6f, 1.0f);
    VC_PRECISE float pFloor = pMin;
    bool badContribution = !isFiniteFloat(contribution) || !(contribution >= 0.0f);
    if (badContribution || !isFiniteFloat(u)) {
        // Bad data traces with p = 1 whatever the budget (standing in C = 3e38 let a budget
        // near 3e38 give p < 1), and returns the ray's own V rather than a 1/p-weighted one.
        pFloor = 1.0f;
    } else if (p.fireflyBudget > 0.0f) {
        VC_PRECISE float bound = contribution * max(mu, notMu) / p.fireflyBudget;
        pFloor = clamp(bound, pMin, 1.0f);
    }
    VC_PRECISE float ratio = p.varThreshold > 0.0f ? var / p.varThreshold : 1.0f;
    // The fixed-probability control variate of Szécsi et al. 2003 is the baseline the variance
    // rule is measured against: same µ, but every trusted query traces with one constant p.
    if ((p.flags & kFlagFixedProbability) != 0u) ratio = 0.0f;
    d.mu = mu;
    d.p = clamp(ratio, pFloor, 1.0f);
    if (!(d.p >= pMin)) d.p = 1.0f; // NaN guard
    d.trace = !isFiniteFloat(u) || u < d.p;
    return d;
}

/// The unbiased visibility estimate: µ + (V-µ)/p if traced, µ otherwise. Always finite.
VC_FUNC float visCacheEstimate(VisCacheDecision d, float V) {
    if (!d.trace) return d.mu;
    return d.mu + (V - d.mu) / d.p;
}

/// RIS selection weight: the prediction floored at muMin (so a light that the cache believes
/// occluded keeps a nonzero chance and the resampling stays unbiased); 1 when untrusted.
VC_FUNC float visCacheSelectionWeight(uint visible, uint total, VisCacheParams p) {
    if (total < max(p.trustThreshold, 1u)) return 1.0f;
    float mu = float(min(visible, total)) / float(total);
    return max(mu, clamp(p.muMin, 1e-6f, 1.0f));
}

VC_END_NAMESPACE

#endif
