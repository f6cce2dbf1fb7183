#pragma once
#include "Core/Math.h"
#include <cstdint>
#include <vector>

namespace viscache {

/// A spatial order of triangles for BVH builders that split the primitive array at its index
/// midpoint without sorting (lavapipe 25): recursive median split of the triangle centroids
/// along the longest axis of their bounds, so every index-midpoint split is a spatial split.
/// Returns `order` with order[newIndex] = originalTriangleIndex (the primitive-index remap).
std::vector<uint32_t> presortTriangles(const std::vector<vec3>& positions, const std::vector<uint32_t>& indices);

/// Applies an order from presortTriangles to a triangle index list (3 indices per triangle).
std::vector<uint32_t> reorderTriangles(const std::vector<uint32_t>& indices, const std::vector<uint32_t>& order);

} // namespace viscache
