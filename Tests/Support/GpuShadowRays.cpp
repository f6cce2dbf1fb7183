#include "Support/GpuShadowRays.h"
#include "Core/TrianglePresort.h"
#include <chrono>
#include <numeric>

namespace viscache::test {

GpuShadowRays::GpuShadowRays(std::shared_ptr<Device> device, const TriangleSoup& scene, bool presort)
    : mDevice(std::move(device)) {
    std::vector<uint32_t> indices = scene.indices;
    if (presort) {
        mOrder = presortTriangles(scene.positions, scene.indices);
        indices = reorderTriangles(scene.indices, mOrder);
    } else {
        mOrder.resize(scene.triangleCount());
        std::iota(mOrder.begin(), mOrder.end(), 0u);
    }
    mVertices = Buffer::createFrom(mDevice, toVec4(scene.positions), VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_BUILD_INPUT_READ_ONLY_BIT_KHR);
    mIndices = Buffer::createFrom(mDevice, indices, VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_BUILD_INPUT_READ_ONLY_BIT_KHR);
    TriangleGeometryDesc geometry;
    geometry.vertexBuffer = mVertices;
    geometry.vertexCount = uint32_t(scene.positions.size());
    geometry.indexBuffer = mIndices;
    geometry.triangleCount = uint32_t(scene.triangleCount());
    mBlas = BottomLevelAS::build(mDevice, geometry);
    mTlas = TopLevelAS::build(mDevice, {AccelInstance{mBlas, mat4(1.0f), 0}});
    mProgram = ComputeProgram::create(mDevice, {"Tests/ShadowRays.comp", {}});
    mVars = std::make_unique<ComputeVars>(mProgram);
    mVars->setAccelerationStructure("gScene", mTlas);
}

void GpuShadowRays::setRays(const std::vector<ShadowRay>& rays) {
    mRayCount = uint32_t(rays.size());
    mRays = Buffer::createFrom(mDevice, packShadowRays(rays));
    mOccluded = Buffer::create(mDevice, std::max<VkDeviceSize>(4, VkDeviceSize(mRayCount) * 4));
    mVars->setBuffer("Rays", mRays);
    mVars->setBuffer("Occluded", mOccluded);
    mVars->set("gRayCount", mRayCount);
}

double GpuShadowRays::trace(RenderContext& ctx) {
    auto start = std::chrono::steady_clock::now();
    ctx.begin();
    ctx.dispatch(*mVars, uvec3(mRayCount, 1, 1));
    ctx.submit();
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

std::vector<uint8_t> GpuShadowRays::occluded() const {
    if (mRayCount == 0) return {};
    std::vector<uint32_t> words = mOccluded->read<uint32_t>(mRayCount);
    return std::vector<uint8_t>(words.begin(), words.end());
}

std::vector<uint8_t> GpuShadowRays::occluded(RenderContext& ctx, const std::vector<ShadowRay>& rays) {
    setRays(rays);
    trace(ctx);
    return occluded();
}

} // namespace viscache::test
