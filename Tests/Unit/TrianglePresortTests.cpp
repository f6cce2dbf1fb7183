// presortTriangles: the order lavapipe's index-midpoint BVH builder needs. It must be a
// permutation (every triangle kept once), spatially coherent at every midpoint split, and
// refuse input that would make its sort undefined.
#include "Core/Error.h"
#include "Core/TrianglePresort.h"
#include "Support/RandomScene.h"
#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

namespace viscache::test {
namespace {

struct Bounds {
    vec3 lo{std::numeric_limits<float>::max()}, hi{-std::numeric_limits<float>::max()};
    void add(vec3 p) { lo = glm::min(lo, p); hi = glm::max(hi, p); }
    void add(const Bounds& b) { add(b.lo); add(b.hi); }
    float area() const {
        vec3 e = glm::max(hi - lo, vec3(0.0f));
        return 2.0f * (e.x * e.y + e.y * e.z + e.z * e.x);
    }
};

Bounds triangleBounds(const TriangleSoup& s, uint32_t t) {
    Bounds b;
    for (int k = 0; k < 3; ++k) b.add(s.positions[s.indices[3 * t + k]]);
    return b;
}

/// The surface-area cost of the BVH an index-midpoint builder makes from `order`: the sum of
/// every inner node's bounds area relative to the root's (the SAH traversal term). This is
/// what lavapipe's ray throughput follows.
double midpointBvhCost(const TriangleSoup& s, const std::vector<uint32_t>& order) {
    std::vector<Bounds> leaf(order.size());
    for (size_t i = 0; i < order.size(); ++i) leaf[i] = triangleBounds(s, order[i]);
    double total = 0, rootArea = 0;
    struct Range { size_t begin, end; };
    std::vector<Range> stack{{0, order.size()}};
    while (!stack.empty()) {
        Range r = stack.back();
        stack.pop_back();
        if (r.end - r.begin <= 2) continue;
        Bounds b;
        for (size_t i = r.begin; i < r.end; ++i) b.add(leaf[i]);
        if (r.begin == 0 && r.end == order.size()) rootArea = b.area();
        total += b.area();
        size_t mid = r.begin + (r.end - r.begin) / 2;
        stack.push_back({r.begin, mid});
        stack.push_back({mid, r.end});
    }
    return total / rootArea;
}

/// Volume of the intersection of the centroid bounds of order[0, n/2) and order[n/2, n),
/// relative to the volume of the whole: 0 for a perfect spatial split, ~1 for a random order.
double halvesOverlap(const TriangleSoup& s, const std::vector<uint32_t>& order) {
    auto centroid = [&](uint32_t t) {
        return (s.positions[s.indices[3 * t]] + s.positions[s.indices[3 * t + 1]] + s.positions[s.indices[3 * t + 2]]) / 3.0f;
    };
    Bounds first, second, all;
    size_t mid = order.size() / 2;
    for (size_t i = 0; i < order.size(); ++i) (i < mid ? first : second).add(centroid(order[i]));
    all.add(first);
    all.add(second);
    auto volume = [](vec3 lo, vec3 hi) {
        vec3 e = glm::max(hi - lo, vec3(0.0f));
        return double(e.x) * e.y * e.z;
    };
    return volume(glm::max(first.lo, second.lo), glm::min(first.hi, second.hi)) / volume(all.lo, all.hi);
}

bool isPermutation(std::vector<uint32_t> order, size_t n) {
    if (order.size() != n) return false;
    std::sort(order.begin(), order.end());
    for (size_t i = 0; i < n; ++i)
        if (order[i] != i) return false;
    return true;
}

template <typename F> std::string errorOf(F&& f) {
    try {
        f();
    } catch (const Exception& e) {
        return e.what();
    }
    return "(no error)";
}

TEST(TrianglePresort, OrderIsAPermutationOfAllTriangles) {
    for (uint32_t n : {1u, 2u, 3u, 7u, 1000u, 20000u}) {
        TriangleSoup s = makeClutteredScene(n, n);
        auto order = presortTriangles(s.positions, s.indices);
        EXPECT_TRUE(isPermutation(order, s.triangleCount())) << s.triangleCount() << " triangles";
    }
}

TEST(TrianglePresort, EmptyInputGivesAnEmptyOrder) {
    EXPECT_TRUE(presortTriangles({}, {}).empty());
    EXPECT_TRUE(presortTriangles({vec3(0.0f)}, {}).empty());
}

TEST(TrianglePresort, CoincidentTrianglesStillGiveAPermutation) {
    // All centroids equal: every split is degenerate, which must neither loop nor lose triangles.
    std::vector<vec3> positions{vec3(0, 0, 0), vec3(1, 0, 0), vec3(0, 1, 0)};
    std::vector<uint32_t> indices;
    for (int t = 0; t < 10000; ++t) indices.insert(indices.end(), {0u, 1u, 2u});
    EXPECT_TRUE(isPermutation(presortTriangles(positions, indices), 10000));
}

TEST(TrianglePresort, HalvesAreSpatiallySeparatedUnlikeARandomOrder) {
    TriangleSoup s = makeClutteredScene(20000, 7);
    auto order = presortTriangles(s.positions, s.indices);
    std::vector<uint32_t> shuffled(order.size());
    std::iota(shuffled.begin(), shuffled.end(), 0u);
    std::shuffle(shuffled.begin(), shuffled.end(), std::mt19937(3));
    double sortedOverlap = halvesOverlap(s, order), randomOverlap = halvesOverlap(s, shuffled);
    EXPECT_LT(sortedOverlap, 0.01) << "the first split is a median split of the centroids";
    EXPECT_GT(randomOverlap, 0.5) << "the metric must tell a random order apart";
}

TEST(TrianglePresort, MidpointBvhIsFarCheaperThanFromTheInputOrder) {
    TriangleSoup s = makeClutteredScene(20000, 8);
    auto order = presortTriangles(s.positions, s.indices);
    std::vector<uint32_t> identity(order.size());
    std::iota(identity.begin(), identity.end(), 0u);
    std::vector<uint32_t> shuffled = identity;
    std::shuffle(shuffled.begin(), shuffled.end(), std::mt19937(4));
    double sortedCost = midpointBvhCost(s, order), inputCost = midpointBvhCost(s, identity),
           randomCost = midpointBvhCost(s, shuffled);
    // Generation order is coherent only within an object; a random order not at all.
    EXPECT_LT(sortedCost * 5.0, inputCost) << sortedCost << " vs " << inputCost;
    EXPECT_LT(sortedCost * 20.0, randomCost) << sortedCost << " vs " << randomCost;
}

TEST(TrianglePresort, OrderDependsOnlyOnTheInput) {
    TriangleSoup s = makeClutteredScene(5000, 9);
    EXPECT_EQ(presortTriangles(s.positions, s.indices), presortTriangles(s.positions, s.indices));
}

TEST(TrianglePresort, ReorderTrianglesMovesWholeTrianglesToTheirNewIndex) {
    std::vector<uint32_t> indices{0, 1, 2, 3, 4, 5, 6, 7, 8};
    EXPECT_EQ(reorderTriangles(indices, {2, 0, 1}), (std::vector<uint32_t>{6, 7, 8, 0, 1, 2, 3, 4, 5}));
}

TEST(TrianglePresort, RejectsNonFiniteVertices) {
    std::vector<vec3> positions{vec3(0, 0, 0), vec3(1, 0, 0), vec3(0, 1, 0), vec3(std::nanf(""), 0, 0)};
    EXPECT_EQ(errorOf([&] { presortTriangles(positions, {0, 1, 2, 1, 2, 3}); }),
              "presortTriangles: triangle 1 has a non-finite vertex");
    positions[3] = vec3(0, std::numeric_limits<float>::infinity(), 0);
    EXPECT_EQ(errorOf([&] { presortTriangles(positions, {0, 1, 2, 1, 2, 3}); }),
              "presortTriangles: triangle 1 has a non-finite vertex");
    // An unreferenced bad vertex is harmless: only triangles' vertices are sorted on.
    EXPECT_EQ(presortTriangles(positions, {0, 1, 2}).size(), 1u);
}

TEST(TrianglePresort, RejectsOutOfRangeIndices) {
    std::vector<vec3> positions{vec3(0, 0, 0), vec3(1, 0, 0), vec3(0, 1, 0)};
    EXPECT_EQ(errorOf([&] { presortTriangles(positions, {0, 1, 2, 0, 1, 3}); }),
              "presortTriangles: index 3 of triangle 1 >= vertex count 3");
}

TEST(TrianglePresort, RejectsIndexCountsThatAreNotWholeTriangles) {
    EXPECT_EQ(errorOf([&] { presortTriangles({vec3(0.0f)}, {0, 0, 0, 0}); }),
              "presortTriangles: index count 4 is not a multiple of 3");
    EXPECT_EQ(errorOf([&] { reorderTriangles({0, 1, 2, 0, 1, 2}, {0}); }),
              "reorderTriangles: order has 1 triangles, indices 2");
}

} // namespace
} // namespace viscache::test
