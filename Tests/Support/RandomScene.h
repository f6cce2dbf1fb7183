#pragma once
// Deterministic cluttered triangle scenes and shadow-ray segments over them: the common input of
// the ray-query oracle tests (lavapipe against Embree) and of the ray-query benchmark.
#include "Core/Math.h"
#include <cstdint>
#include <vector>

namespace viscache::test {

/// A closed box of the scene: rays must not start inside one (real shadow rays never do, and
/// every such ray would be trivially occluded).
struct SolidBox {
    mat4 worldToLocal{1.0f};
    vec3 halfSize{0.0f};
    vec3 center{0.0f};   ///< world space; with radius, a cheap bounding sphere
    float radius = 0;
    bool contains(vec3 p) const;
};

/// An indexed triangle list in world space (one mesh, identity transform).
struct TriangleSoup {
    std::vector<vec3> positions;
    std::vector<uint32_t> indices;   ///< 3 per triangle
    std::vector<SolidBox> solids;    ///< the boxes among the triangles
    float extent = 0;                ///< the scene spans [0, extent] in x and z
    size_t triangleCount() const { return indices.size() / 3; }
};

/// A shadow-ray segment origin + t·direction, t in [0, tMax]; direction has unit length, so
/// tMax is the segment length in world units.
struct ShadowRay {
    vec3 origin;
    vec3 direction;
    float tMax = 0;
};

/// A ground grid plus rotated boxes standing on it, thin tilted slabs floating above it and
/// loose random triangles, until at least `minTriangles` triangles exist. The ground's side
/// grows with sqrt(minTriangles), so the clutter density (and with it the fraction of
/// occluded rays from makeShadowRays) stays about the same at every size. Same seed, same scene.
TriangleSoup makeClutteredScene(uint32_t minTriangles, uint32_t seed);

/// `count` segments, half leaving a random triangle to the side its normal faces (boxes face
/// outward), from a point lifted by a shadow-ray bias of 1e-4·extent as a renderer's shadow
/// rays are, and half starting in free space; no ray starts inside a solid; lengths are uniform in [0.002, 0.09]·extent, which occludes about half of them.
std::vector<ShadowRay> makeShadowRays(const TriangleSoup& scene, size_t count, uint32_t seed);

/// The GPU layout of Shaders/Tests/ShadowRays.comp: two vec4 per ray, (origin, tMax) and
/// (direction, 0).
std::vector<vec4> packShadowRays(const std::vector<ShadowRay>& rays);

/// Positions widened to vec4 (w = 1): the vertex layout BottomLevelAS expects (stride 16).
std::vector<vec4> toVec4(const std::vector<vec3>& positions);

} // namespace viscache::test
