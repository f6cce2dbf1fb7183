// NEE++'s decision (Shaders/RenderPasses/ReSTIRDI/Visibility/NeePlusPlusDecision.glsl), the
// rule of ReSTIRDI's visibility "NEE++", compiled as C++: the thresholds, probabilities and
// weights it publishes, its unbiasedness while a pair's visible fraction is positive, and the
// bias it keeps where a pair learned v = 0.
#include "VisCache/VisCacheShared.h"
#include "RenderPasses/ReSTIRDI/Visibility/NeePlusPlusDecision.glsl"
#include <gtest/gtest.h>
#include <limits>

namespace viscache::test {
namespace {

using namespace viscache::shader;

const float kNaN = std::numeric_limits<float>::quiet_NaN();

// NEE++'s matrix is symmetric: a shadow ray from voxel A to voxel B and one from B to A name
// one pair, in one order.
TEST(NeePlusPlusRule, APairIsOneEntryFromEitherEnd) {
    const float n = 16.0f;
    const vec3 voxels[] = {vec3(0, 0, 0), vec3(15, 15, 15), vec3(3, 7, 1), vec3(7, 3, 1), vec3(1, 0, 2), vec3(0, 1, 2)};
    for (vec3 a : voxels)
        for (vec3 b : voxels) {
            vec3 a1 = a, b1 = b, a2 = b, b2 = a;
            neePlusPlusOrderPair(a1, b1, n);
            neePlusPlusOrderPair(a2, b2, n);
            EXPECT_TRUE(a1 == a2 && b1 == b2) << "(" << a.x << "," << a.y << "," << a.z << ") and (" << b.x << "," << b.y
                                              << "," << b.z << ") are one pair";
            EXPECT_TRUE((a1 == a && b1 == b) || (a1 == b && b1 == a)) << "ordering keeps the pair's voxels";
        }
}

// NEE++'s rule: p = 1 for a pair without samples or with visible fraction v >= 0.025, else p = v,
// and the estimate V/p when traced, 0 when not (µ = 0).
TEST(NeePlusPlusRule, TracesAlwaysAboveItsThresholdAndWithTheVisibleFractionBelow) {
    for (float u : {0.0f, 0.5f, 0.999f}) {
        VisCacheDecision miss = neePlusPlusDecide(0u, 0u, u);
        EXPECT_TRUE(miss.trace && miss.p == 1.0f && !miss.trusted) << "a pair without samples traces";
        VisCacheDecision above = neePlusPlusDecide(1u, 40u, u); // v = 0.025 exactly
        EXPECT_TRUE(above.trace && above.p == 1.0f && above.mu == 0.0f) << "v = 0.025 traces always";
        EXPECT_EQ(visCacheEstimate(above, 1.0f), 1.0f);
        EXPECT_EQ(visCacheEstimate(above, 0.0f), 0.0f);
    }
    // v = 1/100: traced iff u < 0.01, weighted 100.
    VisCacheDecision below = neePlusPlusDecide(1u, 100u, 0.005f);
    EXPECT_TRUE(below.trace);
    EXPECT_FLOAT_EQ(below.p, 0.01f);
    EXPECT_FLOAT_EQ(visCacheEstimate(below, 1.0f), 100.0f);
    VisCacheDecision skipped = neePlusPlusDecide(1u, 100u, 0.02f);
    EXPECT_FALSE(skipped.trace);
    EXPECT_EQ(visCacheEstimate(skipped, 1.0f), 0.0f) << "an untraced ray counts as occluded";
    // Unbiased for any V while v > 0: the exact mean over a fine grid of u.
    const int n = 100000;
    for (uint visible : {1u, 2u}) {
        double sum = 0.0;
        for (int i = 0; i < n; ++i) sum += visCacheEstimate(neePlusPlusDecide(visible, 100u, (i + 0.5f) / n), 1.0f);
        EXPECT_NEAR(sum / n, 1.0, 1e-3) << "visible " << visible << " of 100";
    }
    // Every sample occluded: never traced again, so a visible ray there is lost (the published
    // rule's bias, which the benchmark measures).
    for (float u : {0.0f, 0.5f}) EXPECT_FALSE(neePlusPlusDecide(0u, 7u, u).trace);
    // Bad data traces with p = 1 and returns the ray's own V.
    VisCacheDecision bad = neePlusPlusDecide(0u, 7u, kNaN);
    EXPECT_TRUE(bad.trace && bad.p == 1.0f);
    EXPECT_EQ(visCacheEstimate(bad, 1.0f), 1.0f);
}

} // namespace
} // namespace viscache::test
