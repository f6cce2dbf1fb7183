#pragma once
#include "Core/Device.h"
#include <cstring>
#include <memory>
#include <vector>

namespace viscache {

/// Where a buffer's memory lives. GpuOnly buffers are filled and read through staging copies;
/// Upload/Readback buffers are host visible and mapped for their whole life.
enum class MemoryUsage { GpuOnly, Upload, Readback };

/// A storage buffer with a device address (every buffer here may be an SSBO, a copy source and
/// destination, and an acceleration-structure build input).
class Buffer {
public:
    static std::shared_ptr<Buffer> create(std::shared_ptr<Device> device, VkDeviceSize size,
                                          MemoryUsage usage = MemoryUsage::GpuOnly,
                                          VkBufferUsageFlags extraUsage = 0, const void* initialData = nullptr);
    template <typename T>
    static std::shared_ptr<Buffer> createFrom(std::shared_ptr<Device> device, const std::vector<T>& data,
                                              VkBufferUsageFlags extraUsage = 0) {
        return create(std::move(device), std::max<VkDeviceSize>(sizeof(T), data.size() * sizeof(T)),
                      MemoryUsage::GpuOnly, extraUsage, data.empty() ? nullptr : data.data());
    }
    ~Buffer();
    Buffer(const Buffer&) = delete;
    Buffer& operator=(const Buffer&) = delete;

    VkBuffer vk() const { return mBuffer; }
    VkDeviceSize size() const { return mSize; }
    VkDeviceAddress deviceAddress() const { return mAddress; }
    bool isMapped() const { return mMapped != nullptr; }
    void* mappedData() const { return mMapped; }
    Device& device() const { return *mDevice; }

    /// Writes host data (waits for the copy when the buffer is not host visible).
    void setData(const void* data, VkDeviceSize size, VkDeviceSize offset = 0);
    /// Reads back device data (waits for the GPU).
    void getData(void* dst, VkDeviceSize size, VkDeviceSize offset = 0) const;
    template <typename T> std::vector<T> read(size_t count = 0, size_t firstElement = 0) const {
        if (count == 0) count = size_t(mSize / sizeof(T)) - firstElement;
        std::vector<T> out(count);
        if (count) getData(out.data(), count * sizeof(T), firstElement * sizeof(T));
        return out;
    }

private:
    Buffer() = default;
    std::shared_ptr<Device> mDevice;
    VkBuffer mBuffer = VK_NULL_HANDLE;
    VkDeviceMemory mMemory = VK_NULL_HANDLE;
    VkDeviceSize mSize = 0;
    VkDeviceAddress mAddress = 0;
    void* mMapped = nullptr;
};

} // namespace viscache
