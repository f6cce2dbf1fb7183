#include "Core/Buffer.h"
#include "Core/Error.h"

namespace viscache {

std::shared_ptr<Buffer> Buffer::create(std::shared_ptr<Device> device, VkDeviceSize size, MemoryUsage usage,
                                       VkBufferUsageFlags extraUsage, const void* initialData) {
    if (size == 0) throwError("Buffer::create: size must be > 0");
    std::shared_ptr<Buffer> buffer(new Buffer());
    buffer->mDevice = device;
    buffer->mSize = size;
    VkBufferCreateInfo bci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    bci.size = size;
    bci.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT |
                VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT | VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT |
                VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT | extraUsage;
    bci.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    VkResult created = vkCreateBuffer(device->vk(), &bci, nullptr, &buffer->mBuffer);
    if (created != VK_SUCCESS)
        throwError("cannot allocate a buffer of ", size, " bytes on ", device->name(), " (vkCreateBuffer: VkResult ", int(created),
                   "; device-local memory: ", device->deviceLocalMemoryBytes(), " bytes)");

    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(device->vk(), buffer->mBuffer, &req);
    VkMemoryPropertyFlags required = 0, preferred = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
    if (usage != MemoryUsage::GpuOnly) {
        required = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
        preferred = usage == MemoryUsage::Readback ? VK_MEMORY_PROPERTY_HOST_CACHED_BIT : 0;
    }
    VkMemoryAllocateFlagsInfo flags{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_FLAGS_INFO};
    flags.flags = VK_MEMORY_ALLOCATE_DEVICE_ADDRESS_BIT;
    VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    ai.pNext = &flags;
    ai.allocationSize = req.size;
    ai.memoryTypeIndex = device->findMemoryType(req.memoryTypeBits, required, preferred);
    VkResult r = vkAllocateMemory(device->vk(), &ai, nullptr, &buffer->mMemory);
    if (r != VK_SUCCESS)
        throwError("cannot allocate a buffer of ", size, " bytes on ", device->name(), " (VkResult ", int(r),
                   "; device-local memory: ", device->deviceLocalMemoryBytes(), " bytes)");
    checkVk(vkBindBufferMemory(device->vk(), buffer->mBuffer, buffer->mMemory, 0), "vkBindBufferMemory");

    VkBufferDeviceAddressInfo dai{VK_STRUCTURE_TYPE_BUFFER_DEVICE_ADDRESS_INFO};
    dai.buffer = buffer->mBuffer;
    buffer->mAddress = vkGetBufferDeviceAddress(device->vk(), &dai);

    // Map every host-visible buffer for its whole life (unified-memory devices like lavapipe
    // then never need staging copies).
    VkMemoryPropertyFlags typeFlags = 0;
    {
        VkPhysicalDeviceMemoryProperties mp;
        vkGetPhysicalDeviceMemoryProperties(device->physicalDevice(), &mp);
        typeFlags = mp.memoryTypes[ai.memoryTypeIndex].propertyFlags;
    }
    if ((typeFlags & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT) && (typeFlags & VK_MEMORY_PROPERTY_HOST_COHERENT_BIT))
        checkVk(vkMapMemory(device->vk(), buffer->mMemory, 0, VK_WHOLE_SIZE, 0, &buffer->mMapped), "vkMapMemory");

    if (initialData) buffer->setData(initialData, size);
    return buffer;
}

Buffer::~Buffer() {
    if (!mDevice) return;
    if (mMapped) vkUnmapMemory(mDevice->vk(), mMemory);
    vkDestroyBuffer(mDevice->vk(), mBuffer, nullptr);
    vkFreeMemory(mDevice->vk(), mMemory, nullptr);
}

void Buffer::setData(const void* data, VkDeviceSize size, VkDeviceSize offset) {
    if (offset + size > mSize) throwError("Buffer::setData: ", size, " bytes at offset ", offset, " exceed the buffer's ", mSize);
    if (size == 0) return;
    if (mMapped) {
        std::memcpy(static_cast<uint8_t*>(mMapped) + offset, data, size);
        return;
    }
    auto staging = Buffer::create(mDevice, size, MemoryUsage::Upload, 0, data);
    mDevice->submitAndWait([&](VkCommandBuffer cmd) {
        VkBufferCopy region{0, offset, size};
        vkCmdCopyBuffer(cmd, staging->vk(), mBuffer, 1, &region);
    });
}

void Buffer::getData(void* dst, VkDeviceSize size, VkDeviceSize offset) const {
    if (offset + size > mSize) throwError("Buffer::getData: ", size, " bytes at offset ", offset, " exceed the buffer's ", mSize);
    if (size == 0) return;
    if (mMapped) {
        mDevice->waitIdle();
        std::memcpy(dst, static_cast<const uint8_t*>(mMapped) + offset, size);
        return;
    }
    auto staging = Buffer::create(mDevice, size, MemoryUsage::Readback);
    mDevice->submitAndWait([&](VkCommandBuffer cmd) {
        VkBufferCopy region{offset, 0, size};
        vkCmdCopyBuffer(cmd, mBuffer, staging->vk(), 1, &region);
    });
    std::memcpy(dst, staging->mappedData(), size);
}

} // namespace viscache
