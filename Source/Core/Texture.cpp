#include "Core/Texture.h"
#include "Core/Buffer.h"
#include "Core/Error.h"
#include <cstring>

namespace viscache {

namespace {
struct FormatInfo {
    ResourceFormat format;
    const char* name;
    const char* glsl;
    VkFormat vk;
    uint32_t bytes;
    uint32_t channels;
};
constexpr FormatInfo kFormats[] = {
    {ResourceFormat::RGBA32Float, "RGBA32Float", "rgba32f", VK_FORMAT_R32G32B32A32_SFLOAT, 16, 4},
    {ResourceFormat::RGBA16Float, "RGBA16Float", "rgba16f", VK_FORMAT_R16G16B16A16_SFLOAT, 8, 4},
    {ResourceFormat::RG32Float, "RG32Float", "rg32f", VK_FORMAT_R32G32_SFLOAT, 8, 2},
    {ResourceFormat::R32Float, "R32Float", "r32f", VK_FORMAT_R32_SFLOAT, 4, 1},
    {ResourceFormat::R32Uint, "R32Uint", "r32ui", VK_FORMAT_R32_UINT, 4, 1},
    {ResourceFormat::RGBA32Uint, "RGBA32Uint", "rgba32ui", VK_FORMAT_R32G32B32A32_UINT, 16, 4},
    {ResourceFormat::RGBA8Unorm, "RGBA8Unorm", "rgba8", VK_FORMAT_R8G8B8A8_UNORM, 4, 4},
};
const FormatInfo& info(ResourceFormat f) {
    for (auto& i : kFormats)
        if (i.format == f) return i;
    throwError("unknown ResourceFormat ", int(f));
}

float halfToFloat(uint16_t h) {
    uint32_t sign = (h >> 15) & 1, exponent = (h >> 10) & 0x1f, mantissa = h & 0x3ff;
    uint32_t bits;
    if (exponent == 0) {
        if (mantissa == 0) bits = sign << 31;
        else { // subnormal: normalize
            int e = -1;
            do { ++e; mantissa <<= 1; } while ((mantissa & 0x400) == 0);
            bits = (sign << 31) | uint32_t(127 - 15 - e) << 23 | (mantissa & 0x3ff) << 13;
        }
    } else if (exponent == 31) bits = (sign << 31) | 0x7f800000u | (mantissa << 13);
    else bits = (sign << 31) | (exponent + 112) << 23 | (mantissa << 13);
    float f;
    std::memcpy(&f, &bits, 4);
    return f;
}
} // namespace

VkFormat toVkFormat(ResourceFormat format) { return info(format).vk; }
uint32_t bytesPerPixel(ResourceFormat format) { return info(format).bytes; }
uint32_t channelCount(ResourceFormat format) { return info(format).channels; }
const char* toString(ResourceFormat format) { return info(format).name; }
const char* glslImageFormat(ResourceFormat format) { return info(format).glsl; }
bool isFloatFormat(ResourceFormat format) { return format != ResourceFormat::R32Uint && format != ResourceFormat::RGBA32Uint; }
ResourceFormat parseResourceFormat(const std::string& name) {
    for (auto& i : kFormats)
        if (name == i.name) return i.format;
    throwError("unknown resource format '", name, "' (expected RGBA32Float, RGBA16Float, RG32Float, R32Float, R32Uint, RGBA32Uint or RGBA8Unorm)");
}

void recordImageBarrier(VkCommandBuffer cmd, VkImage image, const VkImageSubresourceRange& range, const ImageTransition& t) {
    VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
    b.srcAccessMask = t.srcAccess;
    b.dstAccessMask = t.dstAccess;
    b.oldLayout = t.from;
    b.newLayout = t.to;
    b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.image = image;
    b.subresourceRange = range;
    vkCmdPipelineBarrier(cmd, t.srcStage, t.dstStage, 0, 0, nullptr, 0, nullptr, 1, &b);
}

std::shared_ptr<Texture> Texture::create(std::shared_ptr<Device> device, uint32_t width, uint32_t height, ResourceFormat format) {
    if (width == 0 || height == 0) throwError("Texture::create: size ", width, "x", height, " must be non-zero");
    std::shared_ptr<Texture> tex(new Texture());
    tex->mDevice = device;
    tex->mWidth = width;
    tex->mHeight = height;
    tex->mFormat = format;
    VkImageCreateInfo ici{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    ici.imageType = VK_IMAGE_TYPE_2D;
    ici.format = toVkFormat(format);
    ici.extent = {width, height, 1};
    ici.mipLevels = 1;
    ici.arrayLayers = 1;
    ici.samples = VK_SAMPLE_COUNT_1_BIT;
    ici.tiling = VK_IMAGE_TILING_OPTIMAL;
    ici.usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    ici.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    checkVk(vkCreateImage(device->vk(), &ici, nullptr, &tex->mImage), "vkCreateImage");
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(device->vk(), tex->mImage, &req);
    VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    ai.allocationSize = req.size;
    ai.memoryTypeIndex = device->findMemoryType(req.memoryTypeBits, 0, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    VkResult r = vkAllocateMemory(device->vk(), &ai, nullptr, &tex->mMemory);
    if (r != VK_SUCCESS) throwError("cannot allocate a ", width, "x", height, " ", toString(format), " texture (VkResult ", int(r), ")");
    checkVk(vkBindImageMemory(device->vk(), tex->mImage, tex->mMemory, 0), "vkBindImageMemory");
    VkImageViewCreateInfo vci{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vci.image = tex->mImage;
    vci.viewType = VK_IMAGE_VIEW_TYPE_2D;
    vci.format = ici.format;
    vci.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    checkVk(vkCreateImageView(device->vk(), &vci, nullptr, &tex->mView), "vkCreateImageView");

    // Compute-only renderer: every image lives in GENERAL, cleared to zero at birth.
    device->submitAndWait([&](VkCommandBuffer cmd) {
        recordImageBarrier(cmd, tex->mImage, vci.subresourceRange,
                           {VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL, 0, VK_ACCESS_TRANSFER_WRITE_BIT,
                            VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT});
        VkClearColorValue zero{};
        vkCmdClearColorImage(cmd, tex->mImage, VK_IMAGE_LAYOUT_GENERAL, &zero, 1, &vci.subresourceRange);
        recordImageBarrier(cmd, tex->mImage, vci.subresourceRange,
                           {VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_GENERAL, VK_ACCESS_TRANSFER_WRITE_BIT,
                            VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_READ_BIT,
                            VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT});
    });
    return tex;
}

Texture::~Texture() {
    if (!mDevice) return;
    vkDestroyImageView(mDevice->vk(), mView, nullptr);
    vkDestroyImage(mDevice->vk(), mImage, nullptr);
    vkFreeMemory(mDevice->vk(), mMemory, nullptr);
}

std::vector<uint8_t> Texture::readBytes() const {
    VkDeviceSize size = VkDeviceSize(mWidth) * mHeight * bytesPerPixel(mFormat);
    auto staging = Buffer::create(mDevice, size, MemoryUsage::Readback);
    mDevice->submitAndWait([&](VkCommandBuffer cmd) {
        VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
        mb.srcAccessMask = VK_ACCESS_MEMORY_WRITE_BIT;
        mb.dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
        vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 1, &mb, 0, nullptr, 0, nullptr);
        VkBufferImageCopy region{};
        region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.imageExtent = {mWidth, mHeight, 1};
        vkCmdCopyImageToBuffer(cmd, mImage, VK_IMAGE_LAYOUT_GENERAL, staging->vk(), 1, &region);
    });
    std::vector<uint8_t> out(size);
    std::memcpy(out.data(), staging->mappedData(), size);
    return out;
}

std::vector<float> Texture::readRGBA() const {
    std::vector<uint8_t> bytes = readBytes();
    size_t n = size_t(mWidth) * mHeight;
    std::vector<float> out(n * 4, 0.0f);
    uint32_t channels = channelCount(mFormat);
    for (size_t i = 0; i < n; ++i) {
        float* o = &out[i * 4];
        o[3] = 1.0f;
        for (uint32_t c = 0; c < channels; ++c) {
            switch (mFormat) {
            case ResourceFormat::RGBA32Float:
            case ResourceFormat::RG32Float:
            case ResourceFormat::R32Float: std::memcpy(&o[c], &bytes[(i * channels + c) * 4], 4); break;
            case ResourceFormat::R32Uint:
            case ResourceFormat::RGBA32Uint: { // the integer's value (exact below 2^24)
                uint32_t u;
                std::memcpy(&u, &bytes[(i * channels + c) * 4], 4);
                o[c] = float(u);
                break;
            }
            case ResourceFormat::RGBA16Float: {
                uint16_t h;
                std::memcpy(&h, &bytes[(i * 4 + c) * 2], 2);
                o[c] = halfToFloat(h);
                break;
            }
            case ResourceFormat::RGBA8Unorm: o[c] = bytes[i * 4 + c] / 255.0f; break;
            }
        }
    }
    return out;
}

void Texture::setData(const void* texels, size_t byteCount) {
    VkDeviceSize size = VkDeviceSize(mWidth) * mHeight * bytesPerPixel(mFormat);
    if (byteCount != size) throwError("Texture::setData: got ", byteCount, " bytes, a ", mWidth, "x", mHeight, " ", toString(mFormat), " texture holds ", size);
    auto staging = Buffer::create(mDevice, size, MemoryUsage::Upload, 0, texels);
    mDevice->submitAndWait([&](VkCommandBuffer cmd) {
        VkBufferImageCopy region{};
        region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.imageExtent = {mWidth, mHeight, 1};
        vkCmdCopyBufferToImage(cmd, staging->vk(), mImage, VK_IMAGE_LAYOUT_GENERAL, 1, &region);
        VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
        mb.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
        mb.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT;
        vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, 0, 1, &mb, 0, nullptr, 0, nullptr);
    });
}

} // namespace viscache
