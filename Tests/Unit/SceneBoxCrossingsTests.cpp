// meanBoxCrossings (Scene.h): the mean number of triangle bounding boxes a random line through
// the scene's bounds crosses, Σ area(box_t) / area(box_scene). Closed forms: a triangle alone
// is crossed once; k triangles that each span the scene's box, k times; a flat grid of n²
// disjoint triangles once, however many (a line crosses a plane once); and the measure is
// free of scale and position, as a decision from the geometry must be.
#include "Scene/Scene.h"
#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

namespace viscache::test {
namespace {

/// One mesh, placed by each of `transforms`.
SceneData sceneOf(Mesh mesh, const std::vector<mat4>& transforms) {
    SceneData data;
    data.meshes.push_back(std::move(mesh));
    for (const mat4& t : transforms) {
        MeshInstance inst;
        inst.meshIndex = 0;
        inst.transform = t;
        data.instances.push_back(inst);
    }
    return data;
}

/// A triangle whose bounding box is the unit cube.
Mesh cubeSpanningTriangle() {
    Mesh m;
    m.positions = {vec3(0.0f, 0.0f, 0.0f), vec3(1.0f, 0.0f, 1.0f), vec3(0.0f, 1.0f, 1.0f)};
    m.indices = {0, 1, 2};
    return m;
}

/// n × n disjoint triangles in the unit square of the plane z = 0, each in its own cell.
Mesh flatGrid(uint32_t n) {
    Mesh m;
    const float cell = 1.0f / float(n);
    for (uint32_t y = 0; y < n; ++y)
        for (uint32_t x = 0; x < n; ++x) {
            uint32_t base = uint32_t(m.positions.size());
            vec3 o(float(x) * cell, float(y) * cell, 0.0f);
            m.positions.insert(m.positions.end(), {o, o + vec3(cell, 0.0f, 0.0f), o + vec3(0.0f, cell, 0.0f)});
            m.indices.insert(m.indices.end(), {base, base + 1, base + 2});
        }
    return m;
}

TEST(SceneBoxCrossingsTest, ATriangleAloneIsCrossedOnceAndTrianglesSpanningTheSceneEachOnce) {
    EXPECT_DOUBLE_EQ(meanBoxCrossings(sceneOf(cubeSpanningTriangle(), {mat4(1.0f)})), 1.0);
    EXPECT_DOUBLE_EQ(meanBoxCrossings(sceneOf(cubeSpanningTriangle(), {mat4(1.0f), mat4(1.0f), mat4(1.0f)})), 3.0)
        << "every instance counts";
}

TEST(SceneBoxCrossingsTest, AFlatGridIsCrossedOnceHoweverManyItsTriangles) {
    for (uint32_t n : {1u, 4u, 64u}) EXPECT_NEAR(meanBoxCrossings(sceneOf(flatGrid(n), {mat4(1.0f)})), 1.0, 1e-5) << n;
}

TEST(SceneBoxCrossingsTest, IsFreeOfScaleAndPosition) {
    const std::vector<mat4> stacked = {mat4(1.0f), glm::translate(mat4(1.0f), vec3(0.3f, 0.1f, 0.5f))};
    const double unit = meanBoxCrossings(sceneOf(cubeSpanningTriangle(), stacked));
    EXPECT_GT(unit, 1.0);
    for (float scale : {1e-3f, 1e3f})
        // Ten scene sizes away (float positions far from the origin lose the small boxes' extent:
        // at 10^4 sizes a 10^-3 scene's boxes are a few ulps wide).
        for (vec3 offset : {vec3(0.0f), scale * vec3(10.0f, -20.0f, 5.0f)}) {
            std::vector<mat4> moved;
            for (const mat4& t : stacked) moved.push_back(glm::translate(mat4(1.0f), offset) * glm::scale(mat4(1.0f), vec3(scale)) * t);
            EXPECT_NEAR(meanBoxCrossings(sceneOf(cubeSpanningTriangle(), moved)), unit, 1e-3 * unit) << scale;
        }
}

TEST(SceneBoxCrossingsTest, AnEmptySceneCrossesNothing) {
    EXPECT_EQ(meanBoxCrossings(SceneData{}), 0.0);
    EXPECT_EQ(meanBoxCrossings(sceneOf(Mesh{}, {mat4(1.0f)})), 0.0);
}

} // namespace
} // namespace viscache::test
