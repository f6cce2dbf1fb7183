#pragma once
// Building blocks for scenes made in code by the GPU tests.
#include "Scene/SceneData.h"
#include <string>

namespace viscache::test {

/// A horizontal quad (normal +y) centred at `center`, half extents `halfSize` in x and z.
inline Mesh quadMesh(const std::string& name, vec3 center, vec2 halfSize, uint32_t material) {
    Mesh m;
    m.name = name;
    m.positions = {center + vec3(-halfSize.x, 0, -halfSize.y), center + vec3(halfSize.x, 0, -halfSize.y),
                   center + vec3(halfSize.x, 0, halfSize.y), center + vec3(-halfSize.x, 0, halfSize.y)};
    m.normals.assign(4, vec3(0, 1, 0));
    m.indices = {0, 2, 1, 0, 3, 2};
    m.materialIndex = material;
    return m;
}

} // namespace viscache::test
