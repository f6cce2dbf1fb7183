// The prediction-with-correction estimator (Shaders/VisCache/Estimator.glsl): with µ from the
// cache and trace probability p, X = µ + 1{u<p}·(V-µ)/p is unbiased for E[V] whatever µ and p,
// with Var[X] = (1/p - 1)·E[(V-µ)²] + Var[V]. These tests sample it and compare with the closed
// forms, so a wrong µ, p or correction term fails them.
#include "VisCache/VisCacheConfig.h"
#include "VisCache/VisCacheShared.h"
#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

namespace viscache::test {
namespace {

using namespace viscache::shader;

const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

/// Parameters where p is pinned to `p` for every µ: varThreshold so large that the variance
/// term is ~0, so p = pFloor = pMin; trusted from one sample on; no firefly floor.
VisCacheParams pinnedP(float p) {
    VisCacheParams params = makeShaderParams(VisCacheConfig{}, VisCacheView{}, 1u, 1u, 0u);
    params.varThreshold = 1e30f;
    params.pMin = p;
    params.trustThreshold = 1u;
    params.fireflyBudget = 0.0f;
    return params;
}

/// Counts (visible, total) for the grid's µ (total 100: 0, 0.01, 0.5, 0.99, 1).
uvec2 countsFor(double mu) { return uvec2(uint(std::lround(mu * 100.0)), 100u); }

/// Uniform float in [0, 1) with 24 random bits, as a GPU's u would be.
float uniform01(std::mt19937_64& rng) { return float(rng() >> 40) * 0x1p-24f; }

/// The exact moments of a three-point distribution: X takes µ (not traced), µ+(1-µ)/p (traced,
/// V=1) and µ-µ/p (traced, V=0) with probabilities 1-p, p·q and p·(1-q).
struct Moments {
    double mean, variance, fourthCentral;
};

Moments threePointMoments(const double (&values)[3], double p, double q) {
    const double probs[3] = {1.0 - p, p * q, p * (1.0 - q)};
    Moments m{0, 0, 0};
    for (int i = 0; i < 3; ++i) m.mean += probs[i] * values[i];
    for (int i = 0; i < 3; ++i) {
        double d = values[i] - m.mean;
        m.variance += probs[i] * d * d;
        m.fourthCentral += probs[i] * d * d * d * d;
    }
    return m;
}

Moments exactMoments(double mu, double p, double q) {
    const double values[3] = {mu, mu + (1.0 - mu) / p, mu - mu / p};
    return threePointMoments(values, p, q);
}

/// The moments of the values the estimator actually returns (float arithmetic) for decision d.
Moments realizedMoments(VisCacheDecision d, double q) {
    VisCacheDecision skipped = d, traced = d;
    skipped.trace = false;
    traced.trace = true;
    const double values[3] = {visCacheEstimate(skipped, 0.0f), visCacheEstimate(traced, 1.0f), visCacheEstimate(traced, 0.0f)};
    return threePointMoments(values, d.p, q);
}

/// Exact variance of the sample variance of n iid draws: µ4/n - σ⁴(n-3)/(n(n-1)).
double sampleVarianceVariance(const Moments& m, double n) {
    return m.fourthCentral / n - m.variance * m.variance * (n - 3.0) / (n * (n - 1.0));
}

TEST(VisCacheEstimator, ClosedFormVarianceMatchesTheControlVariateFormula) {
    // Var[X] = (1/p - 1)·E[(V-µ)²] + Var[V] (Szécsi et al. 2003): the three-point distribution
    // above and the formula must agree, or one of them is wrong.
    for (double mu : {0.0, 0.01, 0.5, 0.99, 1.0})
        for (double q : {0.0, 0.01, 0.5, 0.99, 1.0})
            for (double p : {0.05, 0.2, 0.5, 1.0}) {
                Moments m = exactMoments(mu, p, q);
                double evm2 = q * (1 - mu) * (1 - mu) + (1 - q) * mu * mu;
                EXPECT_NEAR(m.mean, q, 1e-12);
                EXPECT_NEAR(m.variance, (1.0 / p - 1.0) * evm2 + q * (1 - q), 1e-12);
            }
}

TEST(VisCacheEstimator, IsUnbiasedAndHasTheClosedFormVarianceOverAGridOfMuQAndP) {
    // For every cell of the grid, N = 200k independent estimates (V ~ Bernoulli(q), u uniform):
    // the mean must lie within 4 standard errors of q and the sample variance within 4 standard
    // errors of Var[X] (the variance of s² is µ4/N - σ⁴(N-3)/(N(N-1)), exact for iid draws). Per check that is a
    // two-sided 4-sigma test (false failure 6e-5); over the 200 checks, < 1.3% — and with the
    // fixed seed the outcome is reproducible. Deterministic cells (σ = 0) must be exact.
    const int n = 200000;
    std::mt19937_64 rng(41);
    double maxMeanZ = 0.0, maxVarZ = 0.0;
    int deterministic = 0;
    for (double mu : {0.0, 0.01, 0.5, 0.99, 1.0})
        for (double q : {0.0, 0.01, 0.5, 0.99, 1.0})
            for (float pTarget : {0.05f, 0.2f, 0.5f, 1.0f}) {
                VisCacheParams params = pinnedP(pTarget);
                uvec2 c = countsFor(mu);
                double sum = 0.0, sumSq = 0.0;
                float usedP = -1.0f, usedMu = -1.0f;
                for (int i = 0; i < n; ++i) {
                    float v = double(uniform01(rng)) < q ? 1.0f : 0.0f;
                    VisCacheDecision d = visCacheDecide(c.x, c.y, 1.0f, uniform01(rng), params);
                    ASSERT_TRUE(d.trusted);
                    usedP = d.p;
                    usedMu = d.mu;
                    double x = visCacheEstimate(d, v);
                    sum += x;
                    sumSq += x * x;
                }
                ASSERT_NEAR(usedP, pTarget, 1e-7) << "p is pinned";
                ASSERT_NEAR(usedMu, mu, 1e-7);
                // The mean is compared with q itself (unbiasedness); the variance with the moments
                // of the float values the estimator returns, so float rounding of µ + (V-µ)/p
                // (~1e-8) does not count against a standard error that can be ~1e-9.
                VisCacheDecision decision = visCacheDecide(c.x, c.y, 1.0f, 0.0f, params);
                Moments m = realizedMoments(decision, q);
                double mean = sum / n;
                double var = (sumSq - sum * sum / n) / (n - 1);
                if (m.variance < 1e-14) {
                    // V is constant and the correction either always applies (p = 1) or is zero (µ = V).
                    EXPECT_EQ(mean, q) << "µ " << mu << " q " << q << " p " << pTarget;
                    EXPECT_EQ(var, 0.0) << "µ " << mu << " q " << q << " p " << pTarget;
                    ++deterministic;
                    continue;
                }
                double meanZ = (mean - q) / std::sqrt(m.variance / n);
                double varSe = std::sqrt(std::max(sampleVarianceVariance(m, n), 0.0));
                double varZ = (var - m.variance) / varSe;
                maxMeanZ = std::max(maxMeanZ, std::abs(meanZ));
                maxVarZ = std::max(maxVarZ, std::abs(varZ));
                EXPECT_LT(std::abs(meanZ), 4.0) << "µ " << mu << " q " << q << " p " << pTarget << " mean " << mean;
                EXPECT_LT(std::abs(varZ), 4.0) << "µ " << mu << " q " << q << " p " << pTarget << " var " << var
                                               << " expected " << m.variance;
            }
    std::printf("[ estimator grid ] max |z| of the mean %.3f, of the variance %.3f; %d deterministic cells exact\n",
                maxMeanZ, maxVarZ, deterministic);
    EXPECT_GT(deterministic, 0);
}

TEST(VisCacheEstimator, TraceProbabilityFollowsTheVarianceClampedToPMinAndOne) {
    // p = clamp(µ(1-µ)/varThreshold, pMin, 1): the trace rate follows the predicted variance.
    VisCacheParams params = pinnedP(0.05f);
    params.varThreshold = 0.1f;
    for (uint visible = 0; visible <= 100; ++visible) {
        VisCacheDecision d = visCacheDecide(visible, 100u, 1.0f, 0.5f, params);
        float mu = visible / 100.0f;
        float expected = std::clamp(mu * (1.0f - mu) / 0.1f, 0.05f, 1.0f);
        EXPECT_NEAR(d.p, expected, 1e-6f) << "µ " << mu;
        EXPECT_EQ(d.trace, 0.5f < d.p);
    }
}

TEST(VisCacheEstimator, TheVarianceDrivenPIsUnbiasedToo) {
    // Same check as the grid but with p set by varThreshold (not pinned), the shipping path.
    VisCacheParams params = pinnedP(0.05f);
    params.varThreshold = 0.1f;
    const int n = 200000;
    std::mt19937_64 rng(42);
    for (uint visible : {1u, 3u, 5u, 97u}) { // p = 0.099, 0.291, 0.475, 0.291
        for (double q : {0.1, 0.6}) {
            double sum = 0.0;
            float p = 0.0f, mu = 0.0f;
            for (int i = 0; i < n; ++i) {
                float v = double(uniform01(rng)) < q ? 1.0f : 0.0f;
                VisCacheDecision d = visCacheDecide(visible, 100u, 1.0f, uniform01(rng), params);
                p = d.p;
                mu = d.mu;
                sum += visCacheEstimate(d, v);
            }
            ASSERT_LT(p, 1.0f);
            Moments m = exactMoments(mu, p, q);
            EXPECT_LT(std::abs(sum / n - q) / std::sqrt(m.variance / n), 4.0) << "µ " << mu << " p " << p << " q " << q;
        }
    }
}

TEST(VisCacheEstimator, TheFireflyFloorBoundsEveryCorrection) {
    // pFloor = clamp(C·max(µ,1-µ)/budget, pMin, 1) ensures C·|V-µ|/p <= budget whenever the
    // floor is below 1 (above it p = 1 and the ray's own value is returned). Up to float
    // rounding of the floor: a relative 1e-6.
    VisCacheParams params = pinnedP(0.05f);
    params.varThreshold = 0.1f;
    std::mt19937 rng(43);
    std::uniform_real_distribution<float> logC(-6.0f, 6.0f);
    int bounded = 0;
    for (int i = 0; i < 200000; ++i) {
        params.fireflyBudget = std::exp2(logC(rng));
        float c = std::exp2(logC(rng));
        uint visible = rng() % 101;
        VisCacheDecision d = visCacheDecide(visible, 100u, c, 0.0f, params);
        ASSERT_TRUE(d.trace);
        float mu = d.mu;
        float floor = std::clamp(c * std::max(mu, 1.0f - mu) / params.fireflyBudget, params.pMin, 1.0f);
        ASSERT_GE(d.p, floor * (1.0f - 1e-6f));
        if (floor >= 1.0f) {
            ASSERT_EQ(d.p, 1.0f);
            continue;
        }
        for (float v : {0.0f, 1.0f}) {
            float amplitude = c * std::abs(v - mu) / d.p;
            ASSERT_LE(amplitude, params.fireflyBudget * (1.0f + 1e-6f)) << "C " << c << " µ " << mu << " p " << d.p;
        }
        ++bounded;
    }
    EXPECT_GT(bounded, 50000);
}

TEST(VisCacheEstimator, NonFiniteOrNegativeContributionsForceATraceWithPOne) {
    // Bad data never skips a ray nor amplifies one: p = 1, so the estimate is the traced V,
    // with the firefly floor on (at any budget, the largest allowed too) or off.
    for (float budget : {0.0f, 1.0f, 3.0e38f}) {
        VisCacheParams params = pinnedP(0.05f);
        params.fireflyBudget = budget;
        params.varThreshold = 0.1f;
        for (float c : {kNaN, kInf, -kInf, -1.0f}) {
            for (uint visible : {0u, 50u, 99u, 100u}) {
                VisCacheDecision d = visCacheDecide(visible, 100u, c, 0.999f, params);
                EXPECT_TRUE(d.trace) << "C " << c << " budget " << budget;
                EXPECT_EQ(d.p, 1.0f) << "C " << c << " budget " << budget << " µ " << d.mu;
                for (float v : {0.0f, 1.0f}) EXPECT_EQ(visCacheEstimate(d, v), v);
            }
        }
    }
}

TEST(VisCacheEstimator, NonFiniteUForcesATraceWithPOne) {
    // A broken random number is not a draw from [0,1): the decision cannot be a roulette, so it
    // traces and returns the ray's own V (finite), not a correction amplified by 1/p.
    VisCacheParams params = pinnedP(0.05f);
    for (float u : {kNaN, kInf, -kInf}) {
        VisCacheDecision d = visCacheDecide(3u, 100u, 1.0f, u, params);
        EXPECT_TRUE(d.trace) << "u " << u;
        EXPECT_EQ(d.p, 1.0f) << "u " << u;
        for (float v : {0.0f, 1.0f}) {
            float x = visCacheEstimate(d, v);
            EXPECT_TRUE(std::isfinite(x));
            EXPECT_EQ(x, v);
        }
    }
}

TEST(VisCacheEstimator, UntrustedCountsTraceWithPOneAndReturnV) {
    VisCacheParams params = pinnedP(0.05f);
    params.trustThreshold = 16u;
    for (uint total : {0u, 1u, 15u}) {
        VisCacheDecision d = visCacheDecide(total, total, 1.0f, 0.99f, params);
        EXPECT_FALSE(d.trusted) << total;
        EXPECT_TRUE(d.trace);
        EXPECT_EQ(d.p, 1.0f);
        EXPECT_EQ(d.mu, 0.0f);
        for (float v : {0.0f, 1.0f}) EXPECT_EQ(visCacheEstimate(d, v), v);
    }
    VisCacheDecision trusted = visCacheDecide(16u, 16u, 1.0f, 0.99f, params);
    EXPECT_TRUE(trusted.trusted);
    EXPECT_FALSE(trusted.trace) << "µ = 1 with variance 0: p = pMin, and u = 0.99 skips";
    EXPECT_EQ(visCacheEstimate(trusted, 0.0f), 1.0f) << "a skipped ray returns the prediction";
}

TEST(VisCacheEstimator, ATrustThresholdOfZeroStillNeedsOneSample) {
    VisCacheParams params = pinnedP(0.05f);
    params.trustThreshold = 0u;
    EXPECT_FALSE(visCacheDecide(0u, 0u, 1.0f, 0.99f, params).trusted) << "no entry is never trusted";
    EXPECT_EQ(visCacheSelectionWeight(0u, 0u, params), 1.0f);
}

TEST(VisCacheEstimator, SelectionWeightIsMuFlooredAtMuMinAndOneWhenUntrusted) {
    VisCacheParams params = pinnedP(0.05f);
    params.trustThreshold = 10u;
    params.muMin = 0.05f;
    for (uint total = 10; total <= 200; total += 19)
        for (uint visible = 0; visible <= total; ++visible) {
            float w = visCacheSelectionWeight(visible, total, params);
            float mu = float(visible) / float(total);
            ASSERT_GE(w, params.muMin);
            ASSERT_EQ(w, std::max(mu, params.muMin));
        }
    EXPECT_EQ(visCacheSelectionWeight(0u, 9u, params), 1.0f) << "untrusted: no belief, full weight";
    params.muMin = 0.0f;
    EXPECT_GT(visCacheSelectionWeight(0u, 100u, params), 0.0f) << "a zero floor is raised: no light may get weight 0";
}

TEST(VisCacheEstimator, FixedProbabilityTracesWithPMinWhateverTheVarianceButKeepsTheFireflyFloor) {
    VisCacheConfig config;
    config.flags |= kFlagFixedProbability;
    config.pMin = 0.25f;
    config.trustThreshold = 1;
    VisCacheParams params = makeShaderParams(config, VisCacheView{}, 1u, 1u, 0u);
    for (uint visible = 0; visible <= 100; ++visible) {
        VisCacheDecision d = visCacheDecide(visible, 100u, 1.0f, 0.5f, params);
        ASSERT_TRUE(d.trusted);
        ASSERT_EQ(d.p, 0.25f) << "µ " << visible / 100.0 << ": the variance rule would give " << (visible * (100 - visible)) / 2000.0;
    }
    EXPECT_EQ(visCacheDecide(0u, 0u, 1.0f, 0.5f, params).p, 1.0f) << "a miss still traces with p = 1";
    params.fireflyBudget = 1.0f;
    EXPECT_EQ(visCacheDecide(50u, 100u, 1.0f, 0.5f, params).p, 0.5f) << "C·max(µ,1-µ)/budget = 0.5 still floors p";
}

} // namespace
} // namespace viscache::test
