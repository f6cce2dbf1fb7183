// Vulkan ray queries on the device (lavapipe) answer shadow-ray visibility exactly as Embree 3
// does, over a cluttered 50k-triangle scene whose BLAS is built from presorted triangles.
//
// Two float32 ray/triangle tests may legitimately disagree only where the exact answer is
// within rounding of a boundary. Each mismatch is therefore re-decided in double precision
// (Möller–Trumbore against every triangle) and accepted only if a triangle lies within
// kEpsilon of a boundary: its hit distance within kEpsilon·tMax of tMax or of 0 (the segment
// ends on a surface), or its smallest barycentric coordinate within kEpsilon of 0 (the ray
// grazes an edge or vertex). float32 rounding of coordinates up to ~140 units is ~1e-5 units,
// so for triangles ≥ 0.1 units across, 1e-4 covers it with margin and little else.
#include "Core/TrianglePresort.h"
#include "Support/EmbreeOracle.h"
#include "Support/GpuShadowRays.h"
#include "Support/GpuTest.h"
#include "Support/RandomScene.h"
#include <algorithm>
#include <chrono>
#include <iostream>
#include <map>
#include <numeric>
#include <random>
#include <string>

namespace viscache::test {
namespace {

constexpr double kEpsilon = 1e-4;

enum class ExactVisibility { Clear, Occluded, Borderline };

struct ExactAnswer {
    ExactVisibility visibility = ExactVisibility::Clear;
    const char* boundary = "";   ///< which boundary a Borderline ray is near
};

/// The exact (double-precision) visibility of `ray`, or Borderline when some triangle is
/// within kEpsilon of deciding it the other way.
ExactAnswer exactVisibility(const TriangleSoup& scene, const ShadowRay& ray) {
    using glm::dvec3;
    const dvec3 o(ray.origin), d(ray.direction);
    const double tMax = ray.tMax;
    ExactAnswer answer;
    for (size_t tri = 0; tri < scene.triangleCount(); ++tri) {
        dvec3 a(scene.positions[scene.indices[3 * tri]]), b(scene.positions[scene.indices[3 * tri + 1]]),
            c(scene.positions[scene.indices[3 * tri + 2]]);
        dvec3 e1 = b - a, e2 = c - a, p = glm::cross(d, e2);
        double det = glm::dot(e1, p);
        if (det == 0.0) continue; // the ray is parallel to the plane: a miss except on a set of measure zero
        double inv = 1.0 / det;
        dvec3 s = o - a, q = glm::cross(s, e1);
        double u = glm::dot(s, p) * inv, v = glm::dot(d, q) * inv, t = glm::dot(e2, q) * inv;
        double minBary = std::min({u, v, 1.0 - u - v});
        bool insideT = t >= kEpsilon * tMax && t <= tMax * (1.0 - kEpsilon);
        bool nearT = !insideT && t > -kEpsilon * tMax && t < tMax * (1.0 + kEpsilon);
        bool insideBary = minBary >= kEpsilon;
        bool nearBary = std::abs(minBary) < kEpsilon;
        if (insideT && insideBary) return {ExactVisibility::Occluded, ""};
        if ((insideT || nearT) && (insideBary || nearBary)) {
            answer.visibility = ExactVisibility::Borderline;
            answer.boundary = nearT ? (t > 0.5 * tMax ? "hit distance ~ tMax" : "hit distance ~ 0") : "grazes an edge";
        }
    }
    return answer;
}

/// The scene of the main comparison, built once: generation, Embree's BVH and its answers
/// take about a second and three tests share them.
struct LargeCase {
    TriangleSoup scene = makeClutteredScene(50000, 1234);
    std::vector<ShadowRay> rays = makeShadowRays(scene, 100000, 5678);
    EmbreeOracle embree{scene};
    std::vector<uint8_t> reference = embree.occluded(rays, EmbreeQueryMode::Single, 2);
};

const LargeCase& largeCase() {
    static LargeCase c;
    return c;
}

class RayQueryOracleTest : public GpuTest {};

/// Counts how `result` differs from `reference`, failing the test on every mismatch the
/// double-precision answer does not put within kEpsilon of a boundary.
struct MismatchReport {
    size_t mismatches = 0, unexplained = 0;
    std::map<std::string, size_t> explainedBy;
    std::string summary() const {
        std::string s = std::to_string(mismatches) + " mismatches, " + std::to_string(unexplained) + " unexplained";
        for (const auto& [boundary, n] : explainedBy) s += ", " + std::to_string(n) + " explained (" + boundary + ")";
        return s;
    }
};

MismatchReport classifyMismatches(const TriangleSoup& scene, const std::vector<ShadowRay>& rays,
                                  const std::vector<uint8_t>& result, const std::vector<uint8_t>& reference) {
    MismatchReport report;
    for (size_t i = 0; i < rays.size(); ++i) {
        if (result[i] == reference[i]) continue;
        ++report.mismatches;
        ExactAnswer exact = exactVisibility(scene, rays[i]);
        if (exact.visibility == ExactVisibility::Borderline) {
            ++report.explainedBy[exact.boundary];
            continue;
        }
        ++report.unexplained;
        const auto& r = rays[i];
        ADD_FAILURE() << "ray " << i << " (origin " << r.origin.x << "," << r.origin.y << "," << r.origin.z << " dir "
                      << r.direction.x << "," << r.direction.y << "," << r.direction.z << " tMax " << r.tMax
                      << "): lavapipe " << int(result[i]) << ", Embree " << int(reference[i]) << ", exact "
                      << (exact.visibility == ExactVisibility::Occluded ? "occluded" : "clear");
    }
    return report;
}

TEST(RayQueryOracleReference, DecidesClearCasesAndFlagsBoundaries) {
    // One triangle in the plane z = 0 spanning (0,0)-(2,0)-(0,2); rays travel along -z from z = 1.
    TriangleSoup s;
    s.positions = {vec3(0, 0, 0), vec3(2, 0, 0), vec3(0, 2, 0)};
    s.indices = {0, 1, 2};
    auto ray = [](float x, float y, float tMax) { return ShadowRay{vec3(x, y, 1), vec3(0, 0, -1), tMax}; };
    EXPECT_EQ(exactVisibility(s, ray(0.5f, 0.5f, 2.0f)).visibility, ExactVisibility::Occluded);
    EXPECT_EQ(exactVisibility(s, ray(0.5f, 0.5f, 0.9f)).visibility, ExactVisibility::Clear) << "ends before the surface";
    EXPECT_EQ(exactVisibility(s, ray(1.5f, 1.5f, 2.0f)).visibility, ExactVisibility::Clear) << "passes beside it";
    ExactAnswer endsOn = exactVisibility(s, ray(0.5f, 0.5f, 1.0f));
    EXPECT_EQ(endsOn.visibility, ExactVisibility::Borderline);
    EXPECT_STREQ(endsOn.boundary, "hit distance ~ tMax");
    ExactAnswer edge = exactVisibility(s, ray(1.0f, 1.0f, 2.0f));   // on the hypotenuse
    EXPECT_EQ(edge.visibility, ExactVisibility::Borderline);
    EXPECT_STREQ(edge.boundary, "grazes an edge");
    EXPECT_EQ(exactVisibility(s, ray(1.0f, 1.001f, 2.0f)).visibility, ExactVisibility::Clear) << "1e-3 outside is no graze";
}

TEST(RayQueryOracleScene, PresortOrderOfTheLargeSceneIsAPermutation) {
    const auto& c = largeCase();
    ASSERT_GE(c.scene.triangleCount(), 50000u);
    auto order = presortTriangles(c.scene.positions, c.scene.indices);
    ASSERT_EQ(order.size(), c.scene.triangleCount());
    std::vector<uint32_t> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    std::vector<uint32_t> identity(order.size());
    std::iota(identity.begin(), identity.end(), 0u);
    EXPECT_EQ(sorted, identity) << "every triangle must appear exactly once";
    EXPECT_NE(order, identity) << "a cluttered scene in generation order is not already median-split sorted";
}

TEST(RayQueryOracleScene, RaysMixOccludedAndUnoccludedCases) {
    const auto& c = largeCase();
    size_t occluded = std::count(c.reference.begin(), c.reference.end(), uint8_t(1));
    double fraction = double(occluded) / double(c.rays.size());
    std::cout << "[ oracle   ] Embree: " << occluded << " of " << c.rays.size() << " rays occluded (" << fraction * 100.0
              << "%)\n";
    // A comparison on rays that are (almost) all blocked or all free would prove little.
    EXPECT_GT(fraction, 0.35);
    EXPECT_LT(fraction, 0.65);
}

TEST(RayQueryOracleScene, EmbreeAgreesWithTheDoublePrecisionReference) {
    // The oracle is only as good as Embree itself: check it on a sample against the exact answer.
    const auto& c = largeCase();
    size_t checked = 0, borderline = 0, disagreements = 0;
    for (size_t i = 0; i < c.rays.size(); i += 200) {
        ExactAnswer exact = exactVisibility(c.scene, c.rays[i]);
        if (exact.visibility == ExactVisibility::Borderline) { ++borderline; continue; }
        ++checked;
        bool exactOccluded = exact.visibility == ExactVisibility::Occluded;
        if (exactOccluded != (c.reference[i] != 0)) {
            ++disagreements;
            ADD_FAILURE() << "ray " << i << ": exact " << exactOccluded << ", Embree " << int(c.reference[i]);
        }
    }
    std::cout << "[ oracle   ] double-precision reference vs Embree: " << disagreements << " disagreements on " << checked
              << " rays (" << borderline << " borderline skipped)\n";
    EXPECT_GE(checked, 490u);
}

TEST_F(RayQueryOracleTest, PresortedLavapipeVisibilityMatchesEmbreeOn100kShadowRays) {
    const auto& c = largeCase();
    GpuShadowRays gpu(device, c.scene, /*presort=*/true);
    gpu.setRays(c.rays);
    double coldMs = gpu.trace(*ctx);   // includes lavapipe's JIT compile at the first dispatch
    double warmMs = gpu.trace(*ctx);
    std::vector<uint8_t> result = gpu.occluded();
    ASSERT_EQ(result.size(), c.rays.size());

    MismatchReport report = classifyMismatches(c.scene, c.rays, result, c.reference);
    std::cout << "[ oracle   ] " << c.scene.triangleCount() << " presorted triangles, " << c.rays.size()
              << " rays: BLAS build " << gpu.blasBuildMs() << " ms, trace " << coldMs << " ms cold, " << warmMs
              << " ms warm\n";
    std::cout << "[ oracle   ] lavapipe vs Embree: " << report.summary() << "\n";
    EXPECT_EQ(report.unexplained, 0u);
    EXPECT_LT((report.mismatches - report.unexplained) * 10000, c.rays.size())
        << "borderline mismatches must stay below 0.01% of rays";
}

TEST_F(RayQueryOracleTest, RaysThroughEdgesAndEndingOnSurfacesDisagreeOnlyWithinEpsilon) {
    // The cases random rays almost never produce: segments through a triangle edge (where a
    // non-watertight test leaks between the two triangles sharing it) and segments ending
    // exactly on a surface (where tMax is compared with the hit distance). Here mismatches are
    // expected to be possible; each must still be explained.
    const auto& c = largeCase();
    std::mt19937 rng(99);
    auto uniform = [&](float lo, float hi) { return lo + (hi - lo) * float(rng() >> 8) * (1.0f / 16777216.0f); };
    std::vector<ShadowRay> rays;
    while (rays.size() < 20000) {
        uint32_t t = rng() % uint32_t(c.scene.triangleCount());
        vec3 v[3];
        for (int k = 0; k < 3; ++k) v[k] = c.scene.positions[c.scene.indices[3 * t + k]];
        vec3 target;
        bool throughEdge = rays.size() % 2 == 0;
        if (throughEdge) {
            int k = int(rng() % 3);
            target = glm::mix(v[k], v[(k + 1) % 3], uniform(0.0f, 1.0f));
        } else {
            float a = uniform(0.0f, 1.0f), b = uniform(0.0f, 1.0f);
            if (a + b > 1.0f) { a = 1.0f - a; b = 1.0f - b; }
            target = v[0] + a * (v[1] - v[0]) + b * (v[2] - v[0]);
        }
        vec3 origin = target + vec3(uniform(-3.0f, 3.0f), uniform(0.5f, 4.0f), uniform(-3.0f, 3.0f));
        if (std::any_of(c.scene.solids.begin(), c.scene.solids.end(), [&](const SolidBox& b) { return b.contains(origin); })) continue;
        vec3 toTarget = target - origin;
        float distance = glm::length(toTarget);
        rays.push_back({origin, toTarget / distance, throughEdge ? distance * 1.5f : distance});
    }
    std::vector<uint8_t> reference = c.embree.occluded(rays, EmbreeQueryMode::Single, 2);
    GpuShadowRays gpu(device, c.scene, /*presort=*/true);
    std::vector<uint8_t> result = gpu.occluded(*ctx, rays);
    MismatchReport report = classifyMismatches(c.scene, rays, result, reference);
    std::cout << "[ oracle   ] " << rays.size() << " edge / surface-ending rays, lavapipe vs Embree: " << report.summary() << "\n";
    EXPECT_EQ(report.unexplained, 0u);
}

TEST_F(RayQueryOracleTest, PresortedAndUnsortedBlasGiveIdenticalVisibility) {
    // The presort changes only the order of triangles (so the BVH), never the geometry: the
    // answers must be bit-identical. Small, because unsorted order is slow on lavapipe.
    TriangleSoup scene = makeClutteredScene(5000, 42);
    std::vector<ShadowRay> rays = makeShadowRays(scene, 4000, 43);
    GpuShadowRays presorted(device, scene, true), unsorted(device, scene, false);
    std::vector<uint8_t> a = presorted.occluded(*ctx, rays);
    auto start = std::chrono::steady_clock::now();
    std::vector<uint8_t> b = unsorted.occluded(*ctx, rays);
    double unsortedMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    size_t differ = 0;
    for (size_t i = 0; i < rays.size(); ++i) differ += a[i] != b[i];
    size_t occluded = std::count(a.begin(), a.end(), uint8_t(1));
    std::cout << "[ oracle   ] " << scene.triangleCount() << " triangles, " << rays.size() << " rays: presorted vs unsorted "
              << differ << " differ (" << occluded << " occluded; unsorted trace " << unsortedMs << " ms)\n";
    EXPECT_EQ(differ, 0u);
    EXPECT_GT(occluded, rays.size() / 5);
    EXPECT_LT(occluded, rays.size() * 4 / 5);
    EXPECT_NE(presorted.order(), unsorted.order());
}

} // namespace
} // namespace viscache::test
