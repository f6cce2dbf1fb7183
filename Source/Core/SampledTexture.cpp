#include "Core/SampledTexture.h"
#include "Core/Buffer.h"
#include "Core/Error.h"
#include "Core/Texture.h"
#include <algorithm>

namespace viscache {
namespace {

VkSamplerAddressMode toVk(SamplerAddress mode) {
    switch (mode) {
    case SamplerAddress::ClampToEdge: return VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    case SamplerAddress::MirroredRepeat: return VK_SAMPLER_ADDRESS_MODE_MIRRORED_REPEAT;
    default: return VK_SAMPLER_ADDRESS_MODE_REPEAT;
    }
}

/// The sampler of a texture with `levels` mip levels, as glTF's sampler describes it.
VkSampler createSampler(VkDevice vk, const SamplerDesc& desc, uint32_t levels) {
    VkSamplerCreateInfo sci{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    sci.magFilter = desc.magLinear ? VK_FILTER_LINEAR : VK_FILTER_NEAREST;
    sci.minFilter = desc.minLinear ? VK_FILTER_LINEAR : VK_FILTER_NEAREST;
    sci.mipmapMode = desc.mip == SamplerMip::Linear ? VK_SAMPLER_MIPMAP_MODE_LINEAR : VK_SAMPLER_MIPMAP_MODE_NEAREST;
    sci.addressModeU = toVk(desc.addressU);
    sci.addressModeV = toVk(desc.addressV);
    sci.addressModeW = VK_SAMPLER_ADDRESS_MODE_REPEAT;
    sci.minLod = 0.0f;
    // No mip filter (glTF's NEAREST / LINEAR minification): level 0 only. maxLod 0.25, not 0,
    // as the Vulkan specification advises for this case: λ is clamped to maxLod before the
    // magnify-or-minify choice, so 0 would magnify everywhere.
    sci.maxLod = desc.mip == SamplerMip::None ? 0.25f : float(levels - 1);
    VkSampler sampler = VK_NULL_HANDLE;
    checkVk(vkCreateSampler(vk, &sci, nullptr, &sampler), "vkCreateSampler");
    return sampler;
}

} // namespace

size_t SampledTexture::texelCount(uint32_t width, uint32_t height, uint32_t levels) {
    size_t count = 0;
    for (uint32_t l = 0; l < levels; ++l) {
        count += size_t(width) * height;
        width = std::max(width >> 1, 1u);
        height = std::max(height >> 1, 1u);
    }
    return count;
}

std::shared_ptr<SampledTexture> SampledTexture::create(std::shared_ptr<Device> device, uint32_t width, uint32_t height,
                                                       uint32_t levels, TexelFormat format, const SamplerDesc& desc,
                                                       const void* texels, size_t byteCount) {
    if (width == 0 || height == 0 || levels == 0) throwError("SampledTexture: size ", width, "x", height, " with ", levels, " levels");
    const uint32_t limit = device->properties().limits.maxImageDimension2D;
    if (width > limit || height > limit)
        throwError("SampledTexture: ", width, "x", height, " texels; the device allows at most ", limit, " per side (maxImageDimension2D)");
    const size_t texelBytes = format == TexelFormat::RGBA16Unorm ? 8 : 4;
    if (byteCount != texelCount(width, height, levels) * texelBytes)
        throwError("SampledTexture: ", byteCount, " bytes given for ", width, "x", height, " with ", levels, " levels, which hold ",
                   texelCount(width, height, levels) * texelBytes);
    std::shared_ptr<SampledTexture> t(new SampledTexture());
    t->mDevice = device;
    t->mWidth = width;
    t->mHeight = height;
    t->mLevels = levels;
    VkDevice vk = device->vk();

    VkImageCreateInfo ici{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    ici.imageType = VK_IMAGE_TYPE_2D;
    ici.format = format == TexelFormat::RGBA16Unorm ? VK_FORMAT_R16G16B16A16_UNORM : VK_FORMAT_R8G8B8A8_UNORM;
    ici.extent = {width, height, 1};
    ici.mipLevels = levels;
    ici.arrayLayers = 1;
    ici.samples = VK_SAMPLE_COUNT_1_BIT;
    ici.tiling = VK_IMAGE_TILING_OPTIMAL;
    ici.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    ici.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    checkVk(vkCreateImage(vk, &ici, nullptr, &t->mImage), "vkCreateImage");
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(vk, t->mImage, &req);
    VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    ai.allocationSize = req.size;
    ai.memoryTypeIndex = device->findMemoryType(req.memoryTypeBits, 0, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    VkResult r = vkAllocateMemory(vk, &ai, nullptr, &t->mMemory);
    if (r != VK_SUCCESS) throwError("cannot allocate a ", width, "x", height, " texture with ", levels, " levels (VkResult ", int(r), ")");
    checkVk(vkBindImageMemory(vk, t->mImage, t->mMemory, 0), "vkBindImageMemory");

    VkImageViewCreateInfo vci{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vci.image = t->mImage;
    vci.viewType = VK_IMAGE_VIEW_TYPE_2D;
    vci.format = ici.format;
    vci.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, levels, 0, 1};
    checkVk(vkCreateImageView(vk, &vci, nullptr, &t->mView), "vkCreateImageView");

    t->mSampler = createSampler(vk, desc, levels);

    auto staging = Buffer::create(device, byteCount, MemoryUsage::Upload, 0, texels);
    device->submitAndWait([&](VkCommandBuffer cmd) {
        recordImageBarrier(cmd, t->mImage, vci.subresourceRange,
                           {VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 0, VK_ACCESS_TRANSFER_WRITE_BIT,
                            VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT});
        std::vector<VkBufferImageCopy> regions(levels);
        VkDeviceSize offset = 0;
        uint32_t w = width, h = height;
        for (uint32_t l = 0; l < levels; ++l) {
            regions[l].bufferOffset = offset;
            regions[l].imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, l, 0, 1};
            regions[l].imageExtent = {w, h, 1};
            offset += VkDeviceSize(w) * h * texelBytes;
            w = std::max(w >> 1, 1u);
            h = std::max(h >> 1, 1u);
        }
        vkCmdCopyBufferToImage(cmd, staging->vk(), t->mImage, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, levels, regions.data());
        recordImageBarrier(cmd, t->mImage, vci.subresourceRange,
                           {VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                            VK_ACCESS_TRANSFER_WRITE_BIT, VK_ACCESS_SHADER_READ_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                            VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT});
    });
    return t;
}

SampledTexture::~SampledTexture() {
    if (!mDevice) return;
    VkDevice vk = mDevice->vk();
    if (mSampler) vkDestroySampler(vk, mSampler, nullptr);
    if (mView) vkDestroyImageView(vk, mView, nullptr);
    if (mImage) vkDestroyImage(vk, mImage, nullptr);
    if (mMemory) vkFreeMemory(vk, mMemory, nullptr);
}

} // namespace viscache
