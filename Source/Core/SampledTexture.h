#pragma once
// A read-only, mip-mapped RGBA8 texture with its own sampler: what a material's texture is on
// the GPU. Shaders read these through an array of combined image samplers indexed per
// invocation (`sampler2D gSceneTextures[N]` with nonuniformEXT), which is why the device must
// have descriptor indexing (shaderSampledImageArrayNonUniformIndexing). Filtering and wrapping
// are the texture unit's.
#include "Core/Device.h"
#include <memory>
#include <vector>

namespace viscache {

enum class SamplerAddress { Repeat, ClampToEdge, MirroredRepeat };
/// RGBA8: 4 bytes per texel, r first; RGBA16: 8 bytes, each channel 16-bit little-endian.
enum class TexelFormat { RGBA8Unorm, RGBA16Unorm };
enum class SamplerMip { None, Nearest, Linear };

struct SamplerDesc {
    bool magLinear = true;
    bool minLinear = true;
    SamplerMip mip = SamplerMip::Linear;
    SamplerAddress addressU = SamplerAddress::Repeat;
    SamplerAddress addressV = SamplerAddress::Repeat;
};

class SampledTexture {
public:
    /// `levels` mip levels of `format` texels, level 0 first, each level width × height halved
    /// (rounded down, at least 1) from the one before, rows tightly packed.
    static std::shared_ptr<SampledTexture> create(std::shared_ptr<Device> device, uint32_t width, uint32_t height,
                                                  uint32_t levels, TexelFormat format, const SamplerDesc& sampler,
                                                  const void* texels, size_t byteCount);
    ~SampledTexture();
    SampledTexture(const SampledTexture&) = delete;
    SampledTexture& operator=(const SampledTexture&) = delete;

    VkImageView view() const { return mView; }
    VkSampler sampler() const { return mSampler; }
    uint32_t width() const { return mWidth; }
    uint32_t height() const { return mHeight; }
    uint32_t levels() const { return mLevels; }

    /// The texel count of `levels` levels starting at width × height.
    static size_t texelCount(uint32_t width, uint32_t height, uint32_t levels);

private:
    SampledTexture() = default;
    std::shared_ptr<Device> mDevice;
    VkImage mImage = VK_NULL_HANDLE;
    VkDeviceMemory mMemory = VK_NULL_HANDLE;
    VkImageView mView = VK_NULL_HANDLE;
    VkSampler mSampler = VK_NULL_HANDLE;
    uint32_t mWidth = 0, mHeight = 0, mLevels = 0;
};

} // namespace viscache
