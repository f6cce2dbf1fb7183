#pragma once
// Textures as the shaders read them: every mip level of every texture in one buffer of RGBA8
// texels, with a small descriptor per texture (Shaders/Scene/Textures.glsl samples them).
// One storage buffer instead of an array of sampled images needs no descriptor indexing and no
// sampler objects, and filtering is the same code on every device; on lavapipe, whose texture
// units are software too, it costs nothing a sampler would save (docs/DESIGN.md, "Textures and
// alpha").
#include "Scene/SceneData.h"
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

namespace viscache {

/// Host mirror of TextureData in Shaders/Scene/SceneTypes.glsl (std430).
struct TextureGpu {
    uint32_t firstTexel = 0;  ///< level 0; level k follows level k-1
    uint32_t width = 0, height = 0, levels = 0;
    uint32_t wrapS = 0, wrapT = 0;
    uint32_t filters = 0;     ///< bit 0: magnify linear; bit 1: minify linear; bits 2-3: MipFilter
    uint32_t srgb = 0;        ///< 1: rgb is sRGB-encoded (decoded per texel, before filtering)
};
static_assert(sizeof(TextureGpu) == 32);

/// sRGB transfer functions (IEC 61966-2-1).
float srgbToLinear(float encoded);
float linearToSrgb(float linear);

/// The GPU textures a scene's materials need. A glTF texture read as colour (base colour,
/// emissive: sRGB) and as data (metallic-roughness, normal: linear) gets one entry per reading,
/// because its mip levels must be averaged in linear light for the one and in stored values for
/// the other.
class SceneTextures {
public:
    /// The entry for SceneData texture `texture` read as sRGB or not, built on first request.
    uint32_t request(const SceneData& data, uint32_t texture, bool srgb);

    const std::vector<uint32_t>& texels() const { return mTexels; }
    const std::vector<TextureGpu>& textures() const { return mTextures; }

private:
    std::vector<uint32_t> mTexels;   ///< RGBA8, r in the low byte (GLSL unpackUnorm4x8)
    std::vector<TextureGpu> mTextures;
    std::map<std::pair<uint32_t, bool>, uint32_t> mIndex;
};

/// The wrap of texel coordinate `i` into [0, n) for `mode` (§3.8.3, as Vulkan's address modes).
int wrapTexel(int i, int n, TextureWrap mode);

/// The mean of `slot`'s level-0 texels (nearest, wrapped, sRGB decoded when `srgb`) over the
/// triangle with texture coordinates uv[0..2] (before the slot's uvTransform), measured by a
/// stratified grid of points fine enough to land at least twice in every texel the triangle
/// covers, and at least 32 × 32 (at most `maxSamples` points). `anyNonZero` tells whether any texel in the
/// triangle's texel bounding box, widened by one texel, is non-zero: a triangle the grid found
/// black may still emit from a sliver, and light selection must not give it probability zero.
vec3 averageOverTriangle(const SceneData& data, const TextureSlot& slot, const vec2 uv[3], bool srgb, bool& anyNonZero,
                         uint32_t maxSamples = 1u << 16);

} // namespace viscache
