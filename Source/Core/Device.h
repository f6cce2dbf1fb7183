#pragma once
#include "Core/Error.h"
#include "Core/Math.h"
#include <vulkan/vulkan.h>
#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace viscache {

class ShaderCompiler;

/// How to create a Device.
struct DeviceDesc {
    /// Loads VK_LAYER_KHRONOS_validation and counts every message it reports (tests assert 0).
    /// The environment variable VISCACHE_VALIDATION=1 turns it on as well.
    bool enableValidation = false;
    /// Features to treat as absent, e.g. {"rayQuery"}: lets tests and users check the
    /// "device lacks a feature" path on a device that has it. VISCACHE_DISABLE_FEATURES
    /// (comma separated) adds to this list. Names: the required features and extensions that
    /// Device.cpp lists (rayQuery, VK_KHR_ray_query, ...); any other name is an error.
    std::vector<std::string> disabledFeatures;
    /// Root that `#include` and program file names resolve against. Empty: VISCACHE_SHADER_DIR,
    /// else the source tree's Shaders/.
    std::string shaderDir;
    /// Where compiled SPIR-V is cached. Empty: VISCACHE_SHADER_CACHE_DIR, else
    /// $XDG_CACHE_HOME/viscache/spirv or ~/.cache/viscache/spirv. "none" disables the cache.
    std::string shaderCacheDir;
};

/// Entry points of the ray-tracing extensions (not exported by the loader, so fetched once per device).
struct RayTracingFunctions {
    PFN_vkCreateAccelerationStructureKHR createAccelerationStructure = nullptr;
    PFN_vkDestroyAccelerationStructureKHR destroyAccelerationStructure = nullptr;
    PFN_vkGetAccelerationStructureBuildSizesKHR getBuildSizes = nullptr;
    PFN_vkCmdBuildAccelerationStructuresKHR cmdBuild = nullptr;
    PFN_vkGetAccelerationStructureDeviceAddressKHR getDeviceAddress = nullptr;
};

/// The Vulkan instance, the chosen physical device, one compute queue and the shader compiler.
/// Only a device with everything VisCache needs is accepted (ray queries, acceleration
/// structures, buffer device address, 64-bit integers and 64-bit buffer atomics); otherwise
/// create() throws naming the missing features of every device it saw.
class Device : public std::enable_shared_from_this<Device> {
public:
    static std::shared_ptr<Device> create(const DeviceDesc& desc = {});
    ~Device();
    Device(const Device&) = delete;
    Device& operator=(const Device&) = delete;

    VkInstance instance() const { return mInstance; }
    VkPhysicalDevice physicalDevice() const { return mPhysicalDevice; }
    VkDevice vk() const { return mDevice; }
    VkQueue queue() const { return mQueue; }
    uint32_t queueFamilyIndex() const { return mQueueFamily; }
    const VkPhysicalDeviceProperties& properties() const { return mProperties; }
    std::string name() const { return mProperties.deviceName; }
    uint32_t subgroupSize() const { return mSubgroupSize; }
    /// Nanoseconds per timestamp tick.
    double timestampPeriodNs() const { return mProperties.limits.timestampPeriod; }
    /// Total size of device-local heaps in bytes (what a table must fit into).
    uint64_t deviceLocalMemoryBytes() const { return mDeviceLocalBytes; }
    const RayTracingFunctions& rt() const { return mRt; }
    ShaderCompiler& shaderCompiler() { return *mShaderCompiler; }
    const std::string& shaderDir() const { return mShaderDir; }

    bool validationEnabled() const { return mValidationEnabled; }
    /// Validation-layer messages (warnings and errors) seen since creation or the last clear.
    uint64_t validationMessageCount() const { return mValidationCount.load(); }
    std::vector<std::string> validationMessages() const;
    void clearValidationMessages();

    /// Records commands into a one-time command buffer, submits them and waits for completion.
    void submitAndWait(const std::function<void(VkCommandBuffer)>& record);
    /// Submits a recorded command buffer (serialized with every other submission).
    void submitCommandBuffer(VkCommandBuffer cmd, VkFence fence);
    void waitIdle();
    VkCommandPool commandPool() const { return mCommandPool; }

    /// A memory type index with all of `required` (and `preferred` if any type has it).
    uint32_t findMemoryType(uint32_t typeBits, VkMemoryPropertyFlags required,
                            VkMemoryPropertyFlags preferred = 0) const;

private:
    Device() = default;
    void init(const DeviceDesc& desc);
    // The steps of init() that set members, in its order (the others are Device.cpp's own).
    /// The instance, with the validation layer and its messenger when validation is on.
    void createInstance();
    /// What the validation messenger reports (warnings and errors) and to whom (this device).
    VkDebugUtilsMessengerCreateInfoEXT debugMessengerInfo();
    /// Properties, memory heaps and subgroup size of the chosen physical device.
    void queryPhysicalDeviceProperties();
    /// The device (with `features`, a pNext chain, enabled) and its one queue.
    void createLogicalDevice(const VkPhysicalDeviceFeatures2& features);
    void loadRayTracingFunctions();
    void createCommandPool();
    void createShaderCompiler(const DeviceDesc& desc);
    static VKAPI_ATTR VkBool32 VKAPI_CALL debugCallback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
        VkDebugUtilsMessageTypeFlagsEXT types, const VkDebugUtilsMessengerCallbackDataEXT* data, void* user);

    VkInstance mInstance = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT mMessenger = VK_NULL_HANDLE;
    VkPhysicalDevice mPhysicalDevice = VK_NULL_HANDLE;
    VkDevice mDevice = VK_NULL_HANDLE;
    VkQueue mQueue = VK_NULL_HANDLE;
    uint32_t mQueueFamily = 0;
    VkCommandPool mCommandPool = VK_NULL_HANDLE;
    VkPhysicalDeviceProperties mProperties{};
    VkPhysicalDeviceMemoryProperties mMemoryProperties{};
    uint64_t mDeviceLocalBytes = 0;
    uint32_t mSubgroupSize = 0;
    RayTracingFunctions mRt;
    std::unique_ptr<ShaderCompiler> mShaderCompiler;
    std::string mShaderDir;
    bool mValidationEnabled = false;
    std::atomic<uint64_t> mValidationCount{0};
    mutable std::mutex mValidationMutex;
    std::vector<std::string> mValidationMessages;
    std::mutex mQueueMutex;
};

/// Throws a viscache::Exception naming `what` if `result` is not VK_SUCCESS.
void checkVk(VkResult result, const char* what);

} // namespace viscache
