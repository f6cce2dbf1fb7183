// What the GPU textures hold (Source/Scene/SceneTextures.h): data textures keep the file's bytes,
// colour textures hold the exact linear value of each sRGB byte in 16 bits (alpha exact), and
// mip levels are linear-light box averages, as many as halving takes to 1 × 1.
#include "Scene/SceneTextures.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

using namespace viscache;

namespace {

SceneData sceneWithImage(uint32_t width, uint32_t height, MipFilter mips) {
    SceneData data;
    Image image;
    image.width = width;
    image.height = height;
    for (uint32_t i = 0; i < width * height; ++i)
        for (uint8_t c : {uint8_t(i * 37), uint8_t(255 - i), uint8_t(i * 5), uint8_t(i * 11 + 3)}) image.rgba.push_back(c);
    data.images.push_back(image);
    TextureDesc desc;
    desc.sampler.mipFilter = mips;
    data.textures.push_back(desc);
    return data;
}

uint16_t channel16(const TextureLevels& t, size_t texel, int c) {
    uint16_t v;
    std::memcpy(&v, t.bytes.data() + texel * 8 + c * 2, 2);
    return v;
}

double srgbExact(uint8_t byte) {
    const double c = byte / 255.0;
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

} // namespace

TEST(SceneTextures, DataTexturesKeepTheFilesBytes) {
    const SceneData data = sceneWithImage(4, 2, MipFilter::None);
    SceneTextures textures;
    EXPECT_EQ(textures.request(data, 0, false), 0u);
    const TextureLevels& t = textures.textures()[0];
    EXPECT_FALSE(t.linearized);
    EXPECT_EQ(t.levels, 1u);
    EXPECT_EQ(t.bytes, data.images[0].rgba);
}

TEST(SceneTextures, ColourTexturesHoldExactLinearValuesIn16Bits) {
    const SceneData data = sceneWithImage(4, 2, MipFilter::None);
    SceneTextures textures;
    textures.request(data, 0, true);
    const TextureLevels& t = textures.textures()[0];
    ASSERT_TRUE(t.linearized);
    ASSERT_EQ(t.bytes.size(), 4u * 2 * 8);
    const std::vector<uint8_t>& rgba = data.images[0].rgba;
    for (size_t i = 0; i < 8; ++i) {
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(channel16(t, i, c) / 65535.0, srgbExact(rgba[i * 4 + c]), 8e-6);
        EXPECT_EQ(channel16(t, i, 3), uint16_t(rgba[i * 4 + 3]) * 257u) << "alpha a / 255 is exactly a · 257 / 65535";
    }
}

TEST(SceneTextures, BothReadingsOfOneTextureAreSeparateEntriesWithFullMipChains) {
    const SceneData data = sceneWithImage(4, 2, MipFilter::Linear);
    SceneTextures textures;
    EXPECT_EQ(textures.request(data, 0, true), 0u);
    EXPECT_EQ(textures.request(data, 0, false), 1u);
    EXPECT_EQ(textures.request(data, 0, true), 0u) << "a second request reuses the entry";
    ASSERT_EQ(textures.textures().size(), 2u);
    for (const TextureLevels& t : textures.textures()) {
        EXPECT_EQ(t.levels, 3u); // 4×2, 2×1, 1×1
        EXPECT_EQ(t.bytes.size(), (8u + 2u + 1u) * (t.linearized ? 8u : 4u));
    }
    EXPECT_EQ(textures.texelCount(), 22u);
    // The 1 × 1 level of the colour entry is the mean of all eight texels in linear light.
    const TextureLevels& colour = textures.textures()[0];
    double mean = 0.0;
    for (size_t i = 0; i < 8; ++i) mean += srgbExact(data.images[0].rgba[i * 4]) / 8.0;
    EXPECT_NEAR(channel16(colour, 10, 0) / 65535.0, mean, 1e-5);
}
