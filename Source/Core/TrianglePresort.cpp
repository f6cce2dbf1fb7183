#include "Core/TrianglePresort.h"
#include "Core/Error.h"
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace viscache {

namespace {


/// Median split of order[begin, end) along the longest axis of the centroid bounds, recursing
/// until ranges are small. An iterative stack keeps deep (degenerate) inputs off the call stack.
void medianSplit(const std::vector<vec3>& centroids, std::vector<uint32_t>& order) {
    struct Range { size_t begin, end; };
    std::vector<Range> stack{{0, order.size()}};
    constexpr size_t kLeafSize = 2;
    while (!stack.empty()) {
        Range r = stack.back();
        stack.pop_back();
        if (r.end - r.begin <= kLeafSize) continue;
        vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
        for (size_t i = r.begin; i < r.end; ++i) {
            lo = glm::min(lo, centroids[order[i]]);
            hi = glm::max(hi, centroids[order[i]]);
        }
        vec3 extent = hi - lo;
        int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : (extent.y >= extent.z ? 1 : 2);
        // The device splits at the index midpoint, so the median must sit exactly there.
        size_t mid = r.begin + (r.end - r.begin) / 2;
        std::nth_element(order.begin() + r.begin, order.begin() + mid, order.begin() + r.end,
                         [&](uint32_t a, uint32_t b) { return centroids[a][axis] < centroids[b][axis]; });
        stack.push_back({r.begin, mid});
        stack.push_back({mid, r.end});
    }
}

} // namespace

std::vector<uint32_t> presortTriangles(const std::vector<vec3>& positions, const std::vector<uint32_t>& indices) {
    if (indices.size() % 3 != 0) throwError("presortTriangles: index count ", indices.size(), " is not a multiple of 3");
    size_t triangleCount = indices.size() / 3;
    std::vector<vec3> centroids(triangleCount);
    for (size_t t = 0; t < triangleCount; ++t) {
        vec3 sum(0.0f);
        for (int k = 0; k < 3; ++k) {
            uint32_t i = indices[t * 3 + k];
            if (i >= positions.size()) throwError("presortTriangles: index ", i, " of triangle ", t, " >= vertex count ", positions.size());
            sum += positions[i];
        }
        centroids[t] = sum / 3.0f;
        // A NaN would break nth_element's strict weak ordering (undefined behaviour).
        if (!std::isfinite(centroids[t].x) || !std::isfinite(centroids[t].y) || !std::isfinite(centroids[t].z)) throwError("presortTriangles: triangle ", t, " has a non-finite vertex");
    }
    std::vector<uint32_t> order(triangleCount);
    std::iota(order.begin(), order.end(), 0u);
    medianSplit(centroids, order);
    return order;
}

std::vector<uint32_t> reorderTriangles(const std::vector<uint32_t>& indices, const std::vector<uint32_t>& order) {
    if (order.size() * 3 != indices.size()) throwError("reorderTriangles: order has ", order.size(), " triangles, indices ", indices.size() / 3);
    std::vector<uint32_t> out(indices.size());
    for (size_t t = 0; t < order.size(); ++t)
        for (int k = 0; k < 3; ++k) out[t * 3 + k] = indices[size_t(order[t]) * 3 + k];
    return out;
}

} // namespace viscache
