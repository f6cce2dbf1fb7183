#include "Core/AccelerationStructure.h"
#include "Core/Error.h"
#include <chrono>
#include <cstring>

namespace viscache {

namespace {

VkDeviceSize alignUp(VkDeviceSize v, VkDeviceSize a) { return (v + a - 1) / a * a; }

/// Builds one acceleration structure of `type` from `geometry`, creating its storage, and
/// returns the handle. The scratch buffer lives only for the build (we wait for it).
VkAccelerationStructureKHR buildAccel(Device& device, std::shared_ptr<Device> devicePtr, VkAccelerationStructureTypeKHR type,
                                      const VkAccelerationStructureGeometryKHR& geometry, uint32_t primitiveCount,
                                      std::shared_ptr<Buffer>& storage) {
    const auto& rt = device.rt();
    VkAccelerationStructureBuildGeometryInfoKHR info{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_BUILD_GEOMETRY_INFO_KHR};
    info.type = type;
    info.flags = VK_BUILD_ACCELERATION_STRUCTURE_PREFER_FAST_TRACE_BIT_KHR;
    info.mode = VK_BUILD_ACCELERATION_STRUCTURE_MODE_BUILD_KHR;
    info.geometryCount = 1;
    info.pGeometries = &geometry;
    VkAccelerationStructureBuildSizesInfoKHR sizes{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_BUILD_SIZES_INFO_KHR};
    rt.getBuildSizes(device.vk(), VK_ACCELERATION_STRUCTURE_BUILD_TYPE_DEVICE_KHR, &info, &primitiveCount, &sizes);

    storage = Buffer::create(devicePtr, std::max<VkDeviceSize>(sizes.accelerationStructureSize, 256), MemoryUsage::GpuOnly,
                             VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_STORAGE_BIT_KHR);
    VkAccelerationStructureCreateInfoKHR ci{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_CREATE_INFO_KHR};
    ci.buffer = storage->vk();
    ci.size = sizes.accelerationStructureSize;
    ci.type = type;
    VkAccelerationStructureKHR handle = VK_NULL_HANDLE;
    checkVk(rt.createAccelerationStructure(device.vk(), &ci, nullptr, &handle), "vkCreateAccelerationStructureKHR");

    VkPhysicalDeviceAccelerationStructurePropertiesKHR asProps{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ACCELERATION_STRUCTURE_PROPERTIES_KHR};
    VkPhysicalDeviceProperties2 props2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
    props2.pNext = &asProps;
    vkGetPhysicalDeviceProperties2(device.physicalDevice(), &props2);
    VkDeviceSize scratchAlign = std::max<VkDeviceSize>(asProps.minAccelerationStructureScratchOffsetAlignment, 1);
    auto scratch = Buffer::create(devicePtr, sizes.buildScratchSize + scratchAlign, MemoryUsage::GpuOnly);

    info.dstAccelerationStructure = handle;
    info.scratchData.deviceAddress = alignUp(scratch->deviceAddress(), scratchAlign);
    VkAccelerationStructureBuildRangeInfoKHR range{primitiveCount, 0, 0, 0};
    const VkAccelerationStructureBuildRangeInfoKHR* ranges = &range;
    device.submitAndWait([&](VkCommandBuffer cmd) {
        rt.cmdBuild(cmd, 1, &info, &ranges);
        VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
        mb.srcAccessMask = VK_ACCESS_ACCELERATION_STRUCTURE_WRITE_BIT_KHR;
        mb.dstAccessMask = VK_ACCESS_ACCELERATION_STRUCTURE_READ_BIT_KHR | VK_ACCESS_SHADER_READ_BIT;
        vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_ACCELERATION_STRUCTURE_BUILD_BIT_KHR,
                             VK_PIPELINE_STAGE_ACCELERATION_STRUCTURE_BUILD_BIT_KHR | VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0, 1, &mb,
                             0, nullptr, 0, nullptr);
    });
    return handle;
}

} // namespace

std::shared_ptr<BottomLevelAS> BottomLevelAS::build(std::shared_ptr<Device> device, const TriangleGeometryDesc& g) {
    if (!g.vertexBuffer || !g.indexBuffer) throwError("BottomLevelAS::build: vertex and index buffers are required");
    if (g.triangleCount == 0) throwError("BottomLevelAS::build: a mesh needs at least one triangle");
    if ((VkDeviceSize(g.firstIndex) + VkDeviceSize(g.triangleCount) * 3) * 4 > g.indexBuffer->size())
        throwError("BottomLevelAS::build: ", g.triangleCount, " triangles from index ", g.firstIndex, " exceed the index buffer");
    if (VkDeviceSize(g.firstVertex + g.vertexCount) * 16 > g.vertexBuffer->size())
        throwError("BottomLevelAS::build: vertices exceed the vertex buffer");
    auto start = std::chrono::steady_clock::now();
    std::shared_ptr<BottomLevelAS> blas(new BottomLevelAS());
    blas->mDevice = device;

    VkAccelerationStructureGeometryKHR geometry{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_KHR};
    geometry.geometryType = VK_GEOMETRY_TYPE_TRIANGLES_KHR;
    geometry.flags = g.opaque ? VK_GEOMETRY_OPAQUE_BIT_KHR : 0;
    auto& tri = geometry.geometry.triangles;
    tri.sType = VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_TRIANGLES_DATA_KHR;
    tri.vertexFormat = VK_FORMAT_R32G32B32_SFLOAT;
    tri.vertexStride = 16;
    // Offsets are folded into the addresses so one shared buffer can feed many BLASes.
    tri.vertexData.deviceAddress = g.vertexBuffer->deviceAddress() + VkDeviceSize(g.firstVertex) * 16;
    tri.maxVertex = g.vertexCount ? g.vertexCount - 1 : 0;
    tri.indexType = VK_INDEX_TYPE_UINT32;
    tri.indexData.deviceAddress = g.indexBuffer->deviceAddress() + VkDeviceSize(g.firstIndex) * 4;
    blas->mHandle = buildAccel(*device, device, VK_ACCELERATION_STRUCTURE_TYPE_BOTTOM_LEVEL_KHR, geometry, g.triangleCount, blas->mStorage);

    VkAccelerationStructureDeviceAddressInfoKHR ai{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_DEVICE_ADDRESS_INFO_KHR};
    ai.accelerationStructure = blas->mHandle;
    blas->mAddress = device->rt().getDeviceAddress(device->vk(), &ai);
    blas->mBuildMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return blas;
}

BottomLevelAS::~BottomLevelAS() {
    if (mHandle) mDevice->rt().destroyAccelerationStructure(mDevice->vk(), mHandle, nullptr);
}

std::shared_ptr<TopLevelAS> TopLevelAS::build(std::shared_ptr<Device> device, const std::vector<AccelInstance>& instances) {
    std::shared_ptr<TopLevelAS> tlas(new TopLevelAS());
    tlas->mDevice = std::move(device);
    tlas->rebuild(instances);
    return tlas;
}

void TopLevelAS::destroyHandle() {
    if (mHandle) mDevice->rt().destroyAccelerationStructure(mDevice->vk(), mHandle, nullptr);
    mHandle = VK_NULL_HANDLE;
}

void TopLevelAS::rebuild(const std::vector<AccelInstance>& instances) {
    std::vector<VkAccelerationStructureInstanceKHR> vkInstances;
    vkInstances.reserve(instances.size());
    for (const auto& inst : instances) {
        if (!inst.blas) throwError("TopLevelAS: instance without a BLAS");
        if (inst.customIndex >= (1u << 24)) throwError("TopLevelAS: custom index ", inst.customIndex, " exceeds 24 bits");
        VkAccelerationStructureInstanceKHR v{};
        // VkTransformMatrixKHR is row-major 3x4; glm is column-major.
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 4; ++c) v.transform.matrix[r][c] = inst.transform[c][r];
        v.instanceCustomIndex = inst.customIndex;
        v.mask = inst.mask;
        v.instanceShaderBindingTableRecordOffset = 0;
        v.flags = 0;
        v.accelerationStructureReference = inst.blas->deviceAddress();
        vkInstances.push_back(v);
    }
    // A TLAS with zero instances is legal; keep one byte of instance data so the buffer exists.
    VkDeviceSize bytes = std::max<VkDeviceSize>(vkInstances.size() * sizeof(VkAccelerationStructureInstanceKHR), 64);
    if (!mInstanceBuffer || mInstanceBuffer->size() < bytes)
        mInstanceBuffer = Buffer::create(mDevice, bytes, MemoryUsage::GpuOnly, VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_BUILD_INPUT_READ_ONLY_BIT_KHR);
    if (!vkInstances.empty()) mInstanceBuffer->setData(vkInstances.data(), vkInstances.size() * sizeof(vkInstances[0]));

    VkAccelerationStructureGeometryKHR geometry{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_KHR};
    geometry.geometryType = VK_GEOMETRY_TYPE_INSTANCES_KHR;
    geometry.geometry.instances.sType = VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_INSTANCES_DATA_KHR;
    geometry.geometry.instances.arrayOfPointers = VK_FALSE;
    geometry.geometry.instances.data.deviceAddress = mInstanceBuffer->deviceAddress();
    mDevice->waitIdle(); // the old TLAS may still be referenced by in-flight work
    destroyHandle();
    mHandle = buildAccel(*mDevice, mDevice, VK_ACCELERATION_STRUCTURE_TYPE_TOP_LEVEL_KHR, geometry, uint32_t(vkInstances.size()), mStorage);
    mInstances = instances;
}

TopLevelAS::~TopLevelAS() { destroyHandle(); }

} // namespace viscache
