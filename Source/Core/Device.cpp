#include "Core/Device.h"
#include "Core/Log.h"
#include "Core/ShaderCompiler.h"
#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <set>
#include <sstream>

namespace viscache {

void checkVk(VkResult result, const char* what) {
    if (result != VK_SUCCESS) throwError("Vulkan call failed: ", what, " returned VkResult ", int(result));
}

namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

std::vector<std::string> splitList(const char* text) {
    std::vector<std::string> out;
    if (!text) return out;
    std::stringstream ss(text);
    std::string item;
    while (std::getline(ss, item, ',')) {
        item.erase(std::remove_if(item.begin(), item.end(), ::isspace), item.end());
        if (!item.empty()) out.push_back(item);
    }
    return out;
}

bool envFlag(const char* name) {
    const char* v = std::getenv(name);
    return v && *v && std::strcmp(v, "0") != 0;
}

bool hasLayer(const char* name) {
    uint32_t count = 0;
    vkEnumerateInstanceLayerProperties(&count, nullptr);
    std::vector<VkLayerProperties> layers(count);
    vkEnumerateInstanceLayerProperties(&count, layers.data());
    for (auto& l : layers)
        if (std::strcmp(l.layerName, name) == 0) return true;
    return false;
}

/// The device features VisCache relies on, queried as one pNext chain.
struct FeatureChain {
    VkPhysicalDeviceFeatures2 core{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    VkPhysicalDeviceVulkan12Features v12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    VkPhysicalDeviceVulkan13Features v13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    VkPhysicalDeviceAccelerationStructureFeaturesKHR accel{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ACCELERATION_STRUCTURE_FEATURES_KHR};
    VkPhysicalDeviceRayQueryFeaturesKHR rayQuery{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_QUERY_FEATURES_KHR};
    FeatureChain() { link(); }
    FeatureChain(const FeatureChain& o) : core(o.core), v12(o.v12), v13(o.v13), accel(o.accel), rayQuery(o.rayQuery) { link(); }
    FeatureChain& operator=(const FeatureChain& o) {
        core = o.core; v12 = o.v12; v13 = o.v13; accel = o.accel; rayQuery = o.rayQuery;
        link();
        return *this;
    }
    void link() {
        core.pNext = &v12;
        v12.pNext = &v13;
        v13.pNext = &accel;
        accel.pNext = &rayQuery;
        rayQuery.pNext = nullptr;
    }
};

struct Requirement {
    const char* name;
    bool (*present)(const FeatureChain&);
};

const Requirement kRequiredFeatures[] = {
    {"rayQuery", [](const FeatureChain& f) { return f.rayQuery.rayQuery == VK_TRUE; }},
    {"accelerationStructure", [](const FeatureChain& f) { return f.accel.accelerationStructure == VK_TRUE; }},
    {"bufferDeviceAddress", [](const FeatureChain& f) { return f.v12.bufferDeviceAddress == VK_TRUE; }},
    {"shaderInt64", [](const FeatureChain& f) { return f.core.features.shaderInt64 == VK_TRUE; }},
    {"shaderBufferInt64Atomics", [](const FeatureChain& f) { return f.v12.shaderBufferInt64Atomics == VK_TRUE; }},
    {"timelineSemaphore", [](const FeatureChain& f) { return f.v12.timelineSemaphore == VK_TRUE; }},
    {"synchronization2", [](const FeatureChain& f) { return f.v13.synchronization2 == VK_TRUE; }},
    // Descriptor indexing: materials' textures are one array of samplers indexed per invocation.
    {"shaderSampledImageArrayNonUniformIndexing",
     [](const FeatureChain& f) { return f.v12.shaderSampledImageArrayNonUniformIndexing == VK_TRUE; }},
};

const char* kRequiredExtensions[] = {
    VK_KHR_ACCELERATION_STRUCTURE_EXTENSION_NAME,
    VK_KHR_RAY_QUERY_EXTENSION_NAME,
    VK_KHR_DEFERRED_HOST_OPERATIONS_EXTENSION_NAME,
};

/// The names VISCACHE_DISABLE_FEATURES and DeviceDesc::disabledFeatures accept. A name outside
/// this list is an error: a misspelt one would silently disable nothing, and a test meant to
/// see a device refused would pass or fail for the wrong reason.
void checkDisableableNames(const std::vector<std::string>& names, const char* source) {
    std::string known;
    for (const auto& req : kRequiredFeatures) known += concat(known.empty() ? "" : ", ", req.name);
    for (const char* e : kRequiredExtensions) known += concat(", ", e);
    for (const std::string& name : names) {
        bool found = std::any_of(std::begin(kRequiredFeatures), std::end(kRequiredFeatures),
                                 [&](const Requirement& r) { return name == r.name; }) ||
                     std::any_of(std::begin(kRequiredExtensions), std::end(kRequiredExtensions),
                                 [&](const char* e) { return name == e; });
        if (!found) throwError(source, ": unknown feature '", name, "' (known: ", known, ")");
    }
}

/// VISCACHE_DISABLE_FEATURES and DeviceDesc::disabledFeatures together, each checked for names
/// that disable nothing (the description's list first, as its errors name it).
std::set<std::string> disabledFeatureNames(const DeviceDesc& desc) {
    const std::vector<std::string> disabledByEnvironment = splitList(std::getenv("VISCACHE_DISABLE_FEATURES"));
    checkDisableableNames(desc.disabledFeatures, "DeviceDesc::disabledFeatures");
    checkDisableableNames(disabledByEnvironment, "VISCACHE_DISABLE_FEATURES");
    std::set<std::string> disabled(desc.disabledFeatures.begin(), desc.disabledFeatures.end());
    disabled.insert(disabledByEnvironment.begin(), disabledByEnvironment.end());
    return disabled;
}

/// What `pd` lacks of VisCache's requirements (those in `disabled` count as lacking), in the
/// order the error report lists them; `features` receives what it offers.
std::vector<std::string> missingRequirements(VkPhysicalDevice pd, const VkPhysicalDeviceProperties& props,
                                             const std::set<std::string>& disabled, FeatureChain& features) {
    std::vector<std::string> missing;
    if (props.apiVersion < VK_API_VERSION_1_3) missing.push_back("Vulkan 1.3");
    uint32_t extCount = 0;
    vkEnumerateDeviceExtensionProperties(pd, nullptr, &extCount, nullptr);
    std::vector<VkExtensionProperties> exts(extCount);
    vkEnumerateDeviceExtensionProperties(pd, nullptr, &extCount, exts.data());
    for (const char* e : kRequiredExtensions) {
        bool found = std::any_of(exts.begin(), exts.end(), [&](auto& x) { return std::strcmp(x.extensionName, e) == 0; });
        if (!found || disabled.count(e)) missing.push_back(e);
    }
    // The 1.2/1.3 feature structs may only be chained on a 1.3 device; an older one leaves them
    // zero, so every feature counts as missing.
    if (props.apiVersion >= VK_API_VERSION_1_3) vkGetPhysicalDeviceFeatures2(pd, &features.core);
    for (const auto& req : kRequiredFeatures)
        if (!req.present(features) || disabled.count(req.name)) missing.push_back(req.name);
    return missing;
}

/// The first device that has everything, with what it offers in `offered`; otherwise throws,
/// reporting what each device lacks.
VkPhysicalDevice choosePhysicalDevice(VkInstance instance, const std::set<std::string>& disabled, FeatureChain& offered) {
    uint32_t count = 0;
    vkEnumeratePhysicalDevices(instance, &count, nullptr);
    std::vector<VkPhysicalDevice> devices(count);
    vkEnumeratePhysicalDevices(instance, &count, devices.data());
    std::ostringstream report;
    for (VkPhysicalDevice pd : devices) {
        VkPhysicalDeviceProperties props;
        vkGetPhysicalDeviceProperties(pd, &props);
        FeatureChain features;
        const std::vector<std::string> missing = missingRequirements(pd, props, disabled, features);
        if (missing.empty()) {
            offered = features;
            return pd;
        }
        report << "\n  " << props.deviceName << ": missing";
        for (auto& m : missing) report << " " << m;
    }
    if (devices.empty()) report << "\n  (no Vulkan devices found)";
    throwError("no Vulkan device supports what VisCache needs (ray queries, acceleration structures, "
               "buffer device address, 64-bit integers and buffer atomics, descriptor indexing of sampled images):", report.str());
}

/// A queue family that can compute and time its work (the GPU timers need timestamps).
uint32_t findComputeQueueFamily(VkPhysicalDevice pd, const char* deviceName) {
    uint32_t familyCount = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(pd, &familyCount, nullptr);
    std::vector<VkQueueFamilyProperties> families(familyCount);
    vkGetPhysicalDeviceQueueFamilyProperties(pd, &familyCount, families.data());
    for (uint32_t i = 0; i < familyCount; ++i)
        if ((families[i].queueFlags & VK_QUEUE_COMPUTE_BIT) && families[i].timestampValidBits > 0) return i;
    throwError(deviceName, ": no compute queue with timestamps");
}

/// Exactly what we use, plus what the device offers among the optional extras.
FeatureChain featuresToEnable(const FeatureChain& offered) {
    FeatureChain enable;
    enable.core.features.shaderInt64 = VK_TRUE;
    enable.core.features.shaderFloat64 = offered.core.features.shaderFloat64;
    enable.core.features.shaderStorageImageWriteWithoutFormat = offered.core.features.shaderStorageImageWriteWithoutFormat;
    enable.core.features.shaderStorageImageReadWithoutFormat = offered.core.features.shaderStorageImageReadWithoutFormat;
    enable.v12.bufferDeviceAddress = VK_TRUE;
    enable.v12.shaderBufferInt64Atomics = VK_TRUE;
    enable.v12.shaderSharedInt64Atomics = offered.v12.shaderSharedInt64Atomics;
    enable.v12.timelineSemaphore = VK_TRUE;
    enable.v12.shaderSampledImageArrayNonUniformIndexing = VK_TRUE;
    enable.v12.scalarBlockLayout = offered.v12.scalarBlockLayout;
    enable.v12.shaderFloat16 = offered.v12.shaderFloat16;
    enable.v12.storageBuffer8BitAccess = offered.v12.storageBuffer8BitAccess;
    enable.v12.hostQueryReset = offered.v12.hostQueryReset;
    enable.v13.synchronization2 = VK_TRUE;
    enable.v13.maintenance4 = offered.v13.maintenance4;
    enable.v13.subgroupSizeControl = offered.v13.subgroupSizeControl;
    enable.accel.accelerationStructure = VK_TRUE;
    enable.rayQuery.rayQuery = VK_TRUE;
    return enable;
}

std::string defaultCacheDir() {
    if (const char* v = std::getenv("VISCACHE_SHADER_CACHE_DIR")) return v;
    if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::string(x) + "/viscache/spirv";
    if (const char* h = std::getenv("HOME"); h && *h) return std::string(h) + "/.cache/viscache/spirv";
    return "";
}

} // namespace

std::shared_ptr<Device> Device::create(const DeviceDesc& desc) {
    std::shared_ptr<Device> device(new Device());
    device->init(desc);
    return device;
}

VKAPI_ATTR VkBool32 VKAPI_CALL Device::debugCallback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                     VkDebugUtilsMessageTypeFlagsEXT, const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                     void* user) {
    auto* self = static_cast<Device*>(user);
    if (severity < VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) return VK_FALSE;
    std::string message = data && data->pMessage ? data->pMessage : "(no message)";
    self->mValidationCount++;
    {
        std::lock_guard<std::mutex> lock(self->mValidationMutex);
        if (self->mValidationMessages.size() < 64) self->mValidationMessages.push_back(message);
    }
    logWarning("Vulkan validation: ", message);
    return VK_FALSE;
}

std::vector<std::string> Device::validationMessages() const {
    std::lock_guard<std::mutex> lock(mValidationMutex);
    return mValidationMessages;
}

void Device::clearValidationMessages() {
    std::lock_guard<std::mutex> lock(mValidationMutex);
    mValidationMessages.clear();
    mValidationCount = 0;
}

// Vulkan's order: the instance, a physical device chosen from it, the logical device and its
// queue, then what hangs off the device (entry points, command pool, shader compiler).
void Device::init(const DeviceDesc& desc) {
    mValidationEnabled = desc.enableValidation || envFlag("VISCACHE_VALIDATION");
    if (mValidationEnabled && !hasLayer(kValidationLayer))
        throwError("validation was requested but ", kValidationLayer,
                   " is not installed (Debian package vulkan-validationlayers)");
    createInstance();
    FeatureChain offered;
    mPhysicalDevice = choosePhysicalDevice(mInstance, disabledFeatureNames(desc), offered);
    queryPhysicalDeviceProperties();
    mQueueFamily = findComputeQueueFamily(mPhysicalDevice, mProperties.deviceName);
    const FeatureChain enable = featuresToEnable(offered);
    createLogicalDevice(enable.core);
    loadRayTracingFunctions();
    createCommandPool();
    createShaderCompiler(desc);
    logInfo("Vulkan device: ", mProperties.deviceName, " (subgroup size ", mSubgroupSize,
            mValidationEnabled ? ", validation on)" : ")");
}

VkDebugUtilsMessengerCreateInfoEXT Device::debugMessengerInfo() {
    VkDebugUtilsMessengerCreateInfoEXT messengerInfo{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    messengerInfo.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    // Validation and general messages only: performance hints (e.g. transfers in
    // VK_IMAGE_LAYOUT_GENERAL, which this compute-only renderer uses on purpose) are advice,
    // not errors in the use of the API.
    messengerInfo.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT;
    messengerInfo.pfnUserCallback = &Device::debugCallback;
    messengerInfo.pUserData = this;
    return messengerInfo;
}

void Device::createInstance() {
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "VisCache";
    app.apiVersion = VK_API_VERSION_1_3;
    std::vector<const char*> layers, extensions;
    if (mValidationEnabled) {
        layers.push_back(kValidationLayer);
        extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    }
    const VkDebugUtilsMessengerCreateInfoEXT messengerInfo = debugMessengerInfo();

    VkInstanceCreateInfo ici{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    ici.pApplicationInfo = &app;
    ici.enabledLayerCount = uint32_t(layers.size());
    ici.ppEnabledLayerNames = layers.data();
    ici.enabledExtensionCount = uint32_t(extensions.size());
    ici.ppEnabledExtensionNames = extensions.data();
    // Chaining the messenger info also reports problems during vkCreateInstance itself.
    if (mValidationEnabled) ici.pNext = &messengerInfo;
    VkResult r = vkCreateInstance(&ici, nullptr, &mInstance);
    if (r != VK_SUCCESS)
        throwError("cannot create a Vulkan 1.3 instance (VkResult ", int(r),
                   "): is a Vulkan driver installed? (lavapipe: Debian package mesa-vulkan-drivers >= 25)");
    if (mValidationEnabled) {
        auto createMessenger = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(mInstance, "vkCreateDebugUtilsMessengerEXT"));
        checkVk(createMessenger(mInstance, &messengerInfo, nullptr, &mMessenger), "vkCreateDebugUtilsMessengerEXT");
    }
}

void Device::queryPhysicalDeviceProperties() {
    vkGetPhysicalDeviceProperties(mPhysicalDevice, &mProperties);
    vkGetPhysicalDeviceMemoryProperties(mPhysicalDevice, &mMemoryProperties);
    for (uint32_t i = 0; i < mMemoryProperties.memoryHeapCount; ++i)
        if (mMemoryProperties.memoryHeaps[i].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT) mDeviceLocalBytes += mMemoryProperties.memoryHeaps[i].size;
    VkPhysicalDeviceSubgroupProperties subgroup{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES};
    VkPhysicalDeviceProperties2 props2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
    props2.pNext = &subgroup;
    vkGetPhysicalDeviceProperties2(mPhysicalDevice, &props2);
    mSubgroupSize = subgroup.subgroupSize;
}

void Device::createLogicalDevice(const VkPhysicalDeviceFeatures2& features) {
    float priority = 1.0f;
    VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    qci.queueFamilyIndex = mQueueFamily;
    qci.queueCount = 1;
    qci.pQueuePriorities = &priority;
    VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    dci.pNext = &features;
    dci.queueCreateInfoCount = 1;
    dci.pQueueCreateInfos = &qci;
    dci.enabledExtensionCount = uint32_t(std::size(kRequiredExtensions));
    dci.ppEnabledExtensionNames = kRequiredExtensions;
    checkVk(vkCreateDevice(mPhysicalDevice, &dci, nullptr, &mDevice), "vkCreateDevice");
    vkGetDeviceQueue(mDevice, mQueueFamily, 0, &mQueue);
}

void Device::loadRayTracingFunctions() {
    auto load = [&](const char* name) {
        PFN_vkVoidFunction f = vkGetDeviceProcAddr(mDevice, name);
        if (!f) throwError(mProperties.deviceName, ": missing entry point ", name);
        return f;
    };
    mRt.createAccelerationStructure = reinterpret_cast<PFN_vkCreateAccelerationStructureKHR>(load("vkCreateAccelerationStructureKHR"));
    mRt.destroyAccelerationStructure = reinterpret_cast<PFN_vkDestroyAccelerationStructureKHR>(load("vkDestroyAccelerationStructureKHR"));
    mRt.getBuildSizes = reinterpret_cast<PFN_vkGetAccelerationStructureBuildSizesKHR>(load("vkGetAccelerationStructureBuildSizesKHR"));
    mRt.cmdBuild = reinterpret_cast<PFN_vkCmdBuildAccelerationStructuresKHR>(load("vkCmdBuildAccelerationStructuresKHR"));
    mRt.getDeviceAddress = reinterpret_cast<PFN_vkGetAccelerationStructureDeviceAddressKHR>(load("vkGetAccelerationStructureDeviceAddressKHR"));
}

void Device::createCommandPool() {
    VkCommandPoolCreateInfo pci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pci.queueFamilyIndex = mQueueFamily;
    checkVk(vkCreateCommandPool(mDevice, &pci, nullptr, &mCommandPool), "vkCreateCommandPool");
}

void Device::createShaderCompiler(const DeviceDesc& desc) {
    mShaderDir = desc.shaderDir;
    if (mShaderDir.empty()) {
        const char* env = std::getenv("VISCACHE_SHADER_DIR");
        mShaderDir = env && *env ? env : VISCACHE_SOURCE_SHADER_DIR;
    }
    std::string cacheDir = desc.shaderCacheDir.empty() ? defaultCacheDir() : desc.shaderCacheDir;
    if (cacheDir == "none") cacheDir.clear();
    mShaderCompiler = std::make_unique<ShaderCompiler>(mShaderDir, cacheDir);
}

Device::~Device() {
    if (mDevice) {
        vkDeviceWaitIdle(mDevice);
        if (mCommandPool) vkDestroyCommandPool(mDevice, mCommandPool, nullptr);
        vkDestroyDevice(mDevice, nullptr);
    }
    if (mMessenger) {
        auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(mInstance, "vkDestroyDebugUtilsMessengerEXT"));
        if (destroy) destroy(mInstance, mMessenger, nullptr);
    }
    if (mInstance) vkDestroyInstance(mInstance, nullptr);
}

void Device::submitAndWait(const std::function<void(VkCommandBuffer)>& record) {
    VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    ai.commandPool = mCommandPool;
    ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ai.commandBufferCount = 1;
    VkCommandBuffer cmd;
    std::lock_guard<std::mutex> lock(mQueueMutex);
    checkVk(vkAllocateCommandBuffers(mDevice, &ai, &cmd), "vkAllocateCommandBuffers");
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    vkBeginCommandBuffer(cmd, &bi);
    try {
        record(cmd);
    } catch (...) {
        vkEndCommandBuffer(cmd);
        vkFreeCommandBuffers(mDevice, mCommandPool, 1, &cmd);
        throw;
    }
    checkVk(vkEndCommandBuffer(cmd), "vkEndCommandBuffer");
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    si.commandBufferCount = 1;
    si.pCommandBuffers = &cmd;
    checkVk(vkQueueSubmit(mQueue, 1, &si, VK_NULL_HANDLE), "vkQueueSubmit");
    checkVk(vkQueueWaitIdle(mQueue), "vkQueueWaitIdle");
    vkFreeCommandBuffers(mDevice, mCommandPool, 1, &cmd);
}

void Device::submitCommandBuffer(VkCommandBuffer cmd, VkFence fence) {
    std::lock_guard<std::mutex> lock(mQueueMutex);
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    si.commandBufferCount = 1;
    si.pCommandBuffers = &cmd;
    checkVk(vkQueueSubmit(mQueue, 1, &si, fence), "vkQueueSubmit");
}

void Device::waitIdle() {
    std::lock_guard<std::mutex> lock(mQueueMutex);
    vkDeviceWaitIdle(mDevice);
}

uint32_t Device::findMemoryType(uint32_t typeBits, VkMemoryPropertyFlags required, VkMemoryPropertyFlags preferred) const {
    for (int pass = 0; pass < 2; ++pass) {
        VkMemoryPropertyFlags want = pass == 0 ? (required | preferred) : required;
        for (uint32_t i = 0; i < mMemoryProperties.memoryTypeCount; ++i)
            if ((typeBits & (1u << i)) && (mMemoryProperties.memoryTypes[i].propertyFlags & want) == want) return i;
    }
    throwError(mProperties.deviceName, ": no memory type with property flags 0x", std::hex, required);
}

} // namespace viscache
