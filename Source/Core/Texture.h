#pragma once
#include "Core/Device.h"
#include <memory>
#include <string>
#include <vector>

namespace viscache {

/// The formats render-pass channels use (storage-image formats every Vulkan 1.3 device has).
enum class ResourceFormat { RGBA32Float, RGBA16Float, RG32Float, R32Float, R32Uint, RGBA32Uint, RGBA8Unorm };

VkFormat toVkFormat(ResourceFormat format);
uint32_t bytesPerPixel(ResourceFormat format);
uint32_t channelCount(ResourceFormat format);
const char* toString(ResourceFormat format);
/// The GLSL storage-image format qualifier for `format` ("rgba32f", "r32ui", ...); Vulkan requires
/// a shader's declared format to match the bound view's.
const char* glslImageFormat(ResourceFormat format);
bool isFloatFormat(ResourceFormat format);
/// Parses the name toString() gives; throws naming the text on anything else.
ResourceFormat parseResourceFormat(const std::string& name);

/// An image layout transition (or, with from == to, a plain image barrier) recorded into `cmd`.
struct ImageTransition {
    VkImageLayout from, to;
    VkAccessFlags srcAccess, dstAccess;
    VkPipelineStageFlags srcStage, dstStage;
};
void recordImageBarrier(VkCommandBuffer cmd, VkImage image, const VkImageSubresourceRange& range, const ImageTransition& t);

/// A 2-D storage image, always in VK_IMAGE_LAYOUT_GENERAL (compute-only renderer).
class Texture {
public:
    static std::shared_ptr<Texture> create(std::shared_ptr<Device> device, uint32_t width, uint32_t height,
                                           ResourceFormat format);
    ~Texture();
    Texture(const Texture&) = delete;
    Texture& operator=(const Texture&) = delete;

    uint32_t width() const { return mWidth; }
    uint32_t height() const { return mHeight; }
    ResourceFormat format() const { return mFormat; }
    VkImage vk() const { return mImage; }
    VkImageView view() const { return mView; }

    /// Raw texel bytes, row-major, tightly packed (waits for the GPU).
    std::vector<uint8_t> readBytes() const;
    /// Texels converted to float RGBA (missing channels 0, alpha 1); integers cast to float.
    std::vector<float> readRGBA() const;
    void setData(const void* texels, size_t byteCount);

private:
    Texture() = default;
    std::shared_ptr<Device> mDevice;
    VkImage mImage = VK_NULL_HANDLE;
    VkDeviceMemory mMemory = VK_NULL_HANDLE;
    VkImageView mView = VK_NULL_HANDLE;
    uint32_t mWidth = 0, mHeight = 0;
    ResourceFormat mFormat = ResourceFormat::RGBA32Float;
};

} // namespace viscache
