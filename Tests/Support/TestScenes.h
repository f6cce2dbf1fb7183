#pragma once
// Building blocks for scenes made in code by the GPU tests.
#include "Scene/SceneData.h"
#include <string>
#include <utility>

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

/// A parallelogram with corners origin, origin + u, origin + u + v, origin + v; its normal is
/// normalize(u × v) (the renderer's surfaces are two-sided, so the side only names the normal).
inline Mesh parallelogramMesh(const std::string& name, vec3 origin, vec3 u, vec3 v, uint32_t material) {
    Mesh m;
    m.name = name;
    m.positions = {origin, origin + u, origin + u + v, origin + v};
    m.normals.assign(4, glm::normalize(glm::cross(u, v)));
    m.indices = {0, 1, 2, 0, 2, 3};
    m.materialIndex = material;
    return m;
}

/// A closed axis-aligned box (12 triangles, flat normals pointing out) centred at `center`.
inline Mesh boxMesh(const std::string& name, vec3 center, vec3 half, uint32_t material) {
    Mesh box;
    box.name = name;
    box.materialIndex = material;
    for (int axis = 0; axis < 3; ++axis)
        for (float side : {-1.0f, 1.0f}) {
            vec3 n(0.0f), u(0.0f), v(0.0f);
            n[axis] = side;
            u[(axis + 1) % 3] = 2.0f * half[(axis + 1) % 3];
            v[(axis + 2) % 3] = 2.0f * half[(axis + 2) % 3];
            if (side < 0) std::swap(u, v); // keep u × v pointing out
            const vec3 origin = center + n * half - 0.5f * (u + v);
            Mesh face = parallelogramMesh(name, origin, u, v, material);
            const uint32_t base = uint32_t(box.positions.size());
            for (uint32_t i : face.indices) box.indices.push_back(base + i);
            box.positions.insert(box.positions.end(), face.positions.begin(), face.positions.end());
            box.normals.insert(box.normals.end(), face.normals.begin(), face.normals.end());
        }
    return box;
}

/// Adds `image` with `sampler` to `data` as a new texture; returns the texture's index (for a
/// TextureSlot).
inline int32_t addTexture(SceneData& data, Image image, const Sampler& sampler) {
    data.images.push_back(std::move(image));
    data.textures.push_back({uint32_t(data.images.size() - 1), sampler});
    return int32_t(data.textures.size() - 1);
}

/// An RGBA8 image whose texel (x, y) is texel(x, y) (row y = 0 first, as glTF stores images).
template <typename TexelFn> Image makeImage(uint32_t width, uint32_t height, TexelFn texel) {
    Image image;
    image.name = "test image";
    image.width = width;
    image.height = height;
    for (uint32_t y = 0; y < height; ++y)
        for (uint32_t x = 0; x < width; ++x) {
            const glm::u8vec4 c = texel(x, y);
            image.rgba.insert(image.rgba.end(), {c.r, c.g, c.b, c.a});
        }
    return image;
}

/// Texture coordinates for quadMesh's four corners: (u, v) = (x, z) mapped from the quad's
/// extent onto [uv0, uv1] (so v grows with z).
inline std::vector<vec2> quadTexCoords(vec2 uv0, vec2 uv1) {
    return {vec2(uv0.x, uv0.y), vec2(uv1.x, uv0.y), vec2(uv1.x, uv1.y), vec2(uv0.x, uv1.y)};
}

} // namespace viscache::test
