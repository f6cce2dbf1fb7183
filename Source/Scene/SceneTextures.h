#pragma once
// The materials' textures as the GPU gets them (Source/Core/SampledTexture.h): every mip level
// of each texture, with the glTF sampler it is read through. Colour textures (base colour,
// emissive: sRGB in the file) are decoded to linear light here, exactly, and stored as 16-bit
// linear texels, so the texture unit filters in linear light without an sRGB format: lavapipe's
// sRGB decode approximates the transfer function (up to 1.2 % off for dark texels), and 16 bits
// keep every 8-bit sRGB value to within 8e-6 (docs/DESIGN.md, "Textures and alpha"). Data
// textures (metallic-roughness, normal) keep their 8-bit values.
#include "Scene/SceneData.h"
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

namespace viscache {

/// One texture's levels, level 0 first, each half the size of the one before (rounded down,
/// at least 1), rows tightly packed.
struct TextureLevels {
    uint32_t width = 0, height = 0, levels = 0;
    Sampler sampler;
    /// true: RGBA16 unorm texels holding linear light (a colour texture); false: RGBA8 as stored.
    bool linearized = false;
    std::vector<uint8_t> bytes;
};

/// sRGB's decoding (IEC 61966-2-1).
float srgbToLinear(float encoded);

/// The GPU textures a scene's materials need. A glTF texture read as colour (base colour,
/// emissive: sRGB) and as data (metallic-roughness, normal: linear) gets one entry per reading,
/// because its mip levels must be averaged in linear light for the one and in stored values for
/// the other.
class SceneTextures {
public:
    /// The entry for SceneData texture `texture` read as sRGB or not, built on first request.
    uint32_t request(const SceneData& data, uint32_t texture, bool srgb);

    const std::vector<TextureLevels>& textures() const { return mTextures; }
    /// Texels of every level of every entry.
    uint64_t texelCount() const { return mTexelCount; }

private:
    std::vector<TextureLevels> mTextures;
    std::map<std::pair<uint32_t, bool>, uint32_t> mIndex;
    uint64_t mTexelCount = 0;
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
