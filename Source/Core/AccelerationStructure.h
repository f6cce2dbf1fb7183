#pragma once
#include "Core/Buffer.h"
#include <memory>
#include <vector>

namespace viscache {

/// Where a BLAS's triangles live on the GPU: positions as vec4 (stride 16, w ignored) and
/// 32-bit indices, both possibly shared with other meshes (offsets select this mesh).
struct TriangleGeometryDesc {
    std::shared_ptr<Buffer> vertexBuffer;
    uint32_t firstVertex = 0;     ///< added to every index
    uint32_t vertexCount = 0;
    std::shared_ptr<Buffer> indexBuffer;
    uint32_t firstIndex = 0;      ///< in indices (a multiple of 3)
    uint32_t triangleCount = 0;
    bool opaque = true;
};

/// A bottom-level acceleration structure over one triangle mesh. The device builds its BVH
/// from the triangles in the order they are given — on lavapipe that order IS the BVH quality
/// (see presortTriangles in TrianglePresort.h, which callers apply to the index data first).
class BottomLevelAS {
public:
    static std::shared_ptr<BottomLevelAS> build(std::shared_ptr<Device> device, const TriangleGeometryDesc& geometry);
    ~BottomLevelAS();
    VkAccelerationStructureKHR vk() const { return mHandle; }
    VkDeviceAddress deviceAddress() const { return mAddress; }
    uint64_t sizeBytes() const { return mStorage ? mStorage->size() : 0; }
    double buildMs() const { return mBuildMs; }

private:
    BottomLevelAS() = default;
    std::shared_ptr<Device> mDevice;
    std::shared_ptr<Buffer> mStorage;
    VkAccelerationStructureKHR mHandle = VK_NULL_HANDLE;
    VkDeviceAddress mAddress = 0;
    double mBuildMs = 0;
};

struct AccelInstance {
    std::shared_ptr<BottomLevelAS> blas;
    mat4 transform{1.0f};          ///< object to world
    uint32_t customIndex = 0;      ///< 24 bits: rayQueryGet...InstanceCustomIndexEXT
    uint8_t mask = 0xff;
};

/// A top-level acceleration structure. rebuild() replaces the instances (animated scenes
/// rebuild per frame: 1–16 instances take well under a millisecond).
class TopLevelAS {
public:
    static std::shared_ptr<TopLevelAS> build(std::shared_ptr<Device> device, const std::vector<AccelInstance>& instances);
    ~TopLevelAS();
    void rebuild(const std::vector<AccelInstance>& instances);
    VkAccelerationStructureKHR vk() const { return mHandle; }
    size_t instanceCount() const { return mInstances.size(); }

private:
    TopLevelAS() = default;
    void destroyHandle();
    std::shared_ptr<Device> mDevice;
    std::shared_ptr<Buffer> mStorage;
    std::shared_ptr<Buffer> mInstanceBuffer;
    VkAccelerationStructureKHR mHandle = VK_NULL_HANDLE;
    std::vector<AccelInstance> mInstances; // keeps the BLASes alive
};

} // namespace viscache
