#include "Support/RandomScene.h"
#include <algorithm>
#include <cmath>
#include <random>

namespace viscache::test {

namespace {

// std::uniform_real_distribution's output is implementation-defined, so scenes would differ
// between standard libraries; mapping the engine's 32 bits ourselves keeps them identical.
struct Random {
    explicit Random(uint32_t seed) : engine(seed) {}
    float uniform() { return float(engine() >> 8) * (1.0f / 16777216.0f); }
    float uniform(float lo, float hi) { return lo + (hi - lo) * uniform(); }
    uint32_t index(uint32_t n) { return uint32_t(uint64_t(engine()) * n >> 32); }
    vec3 unitVector() {
        float z = uniform(-1.0f, 1.0f);
        float phi = uniform(0.0f, 6.2831853f);
        float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
        return vec3(r * std::cos(phi), r * std::sin(phi), z);
    }
    std::mt19937 engine;
};

void addTriangle(TriangleSoup& s, vec3 a, vec3 b, vec3 c) {
    uint32_t base = uint32_t(s.positions.size());
    s.positions.insert(s.positions.end(), {a, b, c});
    s.indices.insert(s.indices.end(), {base, base + 1, base + 2});
}

/// A box of half-sizes `half` placed by `toWorld`: 8 shared vertices, 12 triangles, so its
/// edges are shared between triangles exactly as in real meshes (watertightness matters there).
void addBox(TriangleSoup& s, const mat4& toWorld, vec3 half) {
    s.solids.push_back({glm::inverse(toWorld), half, vec3(toWorld[3]), glm::length(half)});
    uint32_t base = uint32_t(s.positions.size());
    for (int i = 0; i < 8; ++i) {
        vec3 corner((i & 1) ? half.x : -half.x, (i & 2) ? half.y : -half.y, (i & 4) ? half.z : -half.z);
        s.positions.push_back(vec3(toWorld * vec4(corner, 1.0f)));
    }
    // Counter-clockwise seen from outside: the geometric normal faces out of the box.
    static const uint32_t kFaces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                                           {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    for (const auto& f : kFaces) s.indices.insert(s.indices.end(), {base + f[0], base + f[1], base + f[2]});
}

} // namespace

bool SolidBox::contains(vec3 p) const {
    vec3 local = vec3(worldToLocal * vec4(p, 1.0f));
    return std::abs(local.x) <= halfSize.x && std::abs(local.y) <= halfSize.y && std::abs(local.z) <= halfSize.z;
}

TriangleSoup makeClutteredScene(uint32_t minTriangles, uint32_t seed) {
    Random rng(seed);
    TriangleSoup s;
    s.extent = 100.0f * std::sqrt(float(std::max(minTriangles, 1u)) / 50000.0f);
    const float e = s.extent;

    // Ground: a grid with about 1/16 of the triangles, its vertices shared like a real terrain's.
    uint32_t grid = std::max(4u, uint32_t(std::sqrt(float(minTriangles) / 32.0f)));
    for (uint32_t j = 0; j <= grid; ++j)
        for (uint32_t i = 0; i <= grid; ++i) s.positions.push_back(vec3(e * i / grid, 0.0f, e * j / grid));
    for (uint32_t j = 0; j < grid; ++j)
        for (uint32_t i = 0; i < grid; ++i) {
            uint32_t v = j * (grid + 1) + i;
            s.indices.insert(s.indices.end(), {v, v + grid + 1, v + 1, v + 1, v + grid + 1, v + grid + 2});
        }

    while (s.triangleCount() < minTriangles) {
        float kind = rng.uniform();
        vec3 at(rng.uniform(0.0f, e), 0.0f, rng.uniform(0.0f, e));
        if (kind < 0.45f) {
            // A building-like box standing on the ground, rotated about the vertical.
            vec3 half(rng.uniform(0.25f, 2.0f), rng.uniform(0.25f, 4.0f), rng.uniform(0.25f, 2.0f));
            mat4 m = glm::translate(mat4(1.0f), vec3(at.x, half.y, at.z));
            m = glm::rotate(m, rng.uniform(0.0f, 6.2831853f), vec3(0, 1, 0));
            addBox(s, m, half);
        } else if (kind < 0.65f) {
            // A thin slab tilted about a random axis: near-parallel grazing rays and thin walls.
            vec3 half(rng.uniform(1.0f, 4.0f), rng.uniform(0.005f, 0.025f), rng.uniform(1.0f, 4.0f));
            mat4 m = glm::translate(mat4(1.0f), vec3(at.x, rng.uniform(1.0f, 10.0f), at.z));
            m = glm::rotate(m, rng.uniform(0.0f, 3.1415926f), rng.unitVector());
            addBox(s, m, half);
        } else {
            // A loose triangle of random shape (slivers included), unshared vertices.
            vec3 c(at.x, rng.uniform(0.2f, 10.0f), at.z);
            addTriangle(s, c + rng.unitVector() * rng.uniform(0.1f, 1.5f), c + rng.unitVector() * rng.uniform(0.1f, 1.5f),
                        c + rng.unitVector() * rng.uniform(0.1f, 1.5f));
        }
    }
    return s;
}

std::vector<ShadowRay> makeShadowRays(const TriangleSoup& scene, size_t count, uint32_t seed) {
    Random rng(seed);
    const float e = scene.extent;
    const float bias = 1e-4f * e;
    // A grid over x,z listing the solids whose bounding sphere reaches into each cell, so the
    // inside test looks at a handful of boxes instead of thousands.
    const int cells = std::max(1, int(e / 4.0f));
    const float cellSize = e / float(cells);
    std::vector<std::vector<uint32_t>> grid(size_t(cells) * cells);
    auto cellOf = [&](float x) { return std::clamp(int(std::floor(x / cellSize)), 0, cells - 1); };
    for (uint32_t i = 0; i < scene.solids.size(); ++i) {
        const SolidBox& b = scene.solids[i];
        for (int z = cellOf(b.center.z - b.radius); z <= cellOf(b.center.z + b.radius); ++z)
            for (int x = cellOf(b.center.x - b.radius); x <= cellOf(b.center.x + b.radius); ++x) grid[size_t(z) * cells + x].push_back(i);
    }
    auto insideSolid = [&](vec3 p) {
        for (uint32_t i : grid[size_t(cellOf(p.z)) * cells + cellOf(p.x)]) {
            const SolidBox& b = scene.solids[i];
            if (glm::dot(p - b.center, p - b.center) <= b.radius * b.radius && b.contains(p)) return true;
        }
        return false;
    };
    std::vector<ShadowRay> rays;
    rays.reserve(count);
    while (rays.size() < count) {
        vec3 dir = rng.unitVector();
        float length = rng.uniform(0.002f, 0.09f) * e;
        vec3 origin;
        if (rays.size() % 2 == 0) {
            uint32_t t = rng.index(uint32_t(scene.triangleCount()));
            vec3 a = scene.positions[scene.indices[3 * t]], b = scene.positions[scene.indices[3 * t + 1]],
                 c = scene.positions[scene.indices[3 * t + 2]];
            vec3 n = glm::cross(b - a, c - a);
            float area2 = glm::length(n);
            if (!(area2 > 1e-6f)) continue; // degenerate: no side to leave from
            n /= area2;
            // Toward a light on the side the surface faces, as a shadow ray is.
            if (glm::dot(n, dir) < 0.0f) dir = -dir;
            if (glm::dot(n, dir) < 0.05f) continue; // too grazing for a bias to lift it off its own triangle
            float u = rng.uniform(), v = rng.uniform();
            if (u + v > 1.0f) { u = 1.0f - u; v = 1.0f - v; }
            origin = a + u * (b - a) + v * (c - a) + bias * n;
        } else {
            origin = vec3(rng.uniform(0.0f, e), rng.uniform(0.05f, 12.0f), rng.uniform(0.0f, e));
        }
        if (insideSolid(origin)) continue;
        rays.push_back({origin, dir, length});
    }
    return rays;
}

std::vector<vec4> packShadowRays(const std::vector<ShadowRay>& rays) {
    std::vector<vec4> out;
    out.reserve(rays.size() * 2);
    for (const auto& r : rays) {
        out.push_back(vec4(r.origin, r.tMax));
        out.push_back(vec4(r.direction, 0.0f));
    }
    return out;
}

std::vector<vec4> toVec4(const std::vector<vec3>& positions) {
    std::vector<vec4> out;
    out.reserve(positions.size());
    for (const auto& p : positions) out.push_back(vec4(p, 1.0f));
    return out;
}

} // namespace viscache::test
