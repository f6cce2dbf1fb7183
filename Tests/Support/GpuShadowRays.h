#pragma once
// Shadow rays traced with Vulkan ray queries (Shaders/Tests/ShadowRays.comp) over one BLAS built
// from a TriangleSoup, in presorted or in as-generated triangle order.
#include "Core/AccelerationStructure.h"
#include "Core/RenderContext.h"
#include "Support/RandomScene.h"
#include <memory>
#include <vector>

namespace viscache::test {

class GpuShadowRays {
public:
    /// `presort`: build the BLAS from presortTriangles' order (what lavapipe's midpoint-split
    /// builder needs); otherwise from the soup's own order.
    GpuShadowRays(std::shared_ptr<Device> device, const TriangleSoup& scene, bool presort);

    void setRays(const std::vector<ShadowRay>& rays);
    /// One dispatch over the rays last set; returns its wall-clock milliseconds (record,
    /// submit and wait: what a caller of a visibility pass waits for).
    double trace(RenderContext& ctx);
    /// 1 = occluded, per ray, from the last trace().
    std::vector<uint8_t> occluded() const;
    /// setRays + trace + occluded.
    std::vector<uint8_t> occluded(RenderContext& ctx, const std::vector<ShadowRay>& rays);

    /// order[bvhIndex] = soup triangle index (identity when not presorted).
    const std::vector<uint32_t>& order() const { return mOrder; }
    double blasBuildMs() const { return mBlas->buildMs(); }
    const std::shared_ptr<TopLevelAS>& tlas() const { return mTlas; }

private:
    std::shared_ptr<Device> mDevice;
    std::vector<uint32_t> mOrder;
    std::shared_ptr<BottomLevelAS> mBlas;
    std::shared_ptr<TopLevelAS> mTlas;
    std::shared_ptr<Buffer> mVertices, mIndices, mRays, mOccluded;
    std::shared_ptr<ComputeProgram> mProgram;
    std::unique_ptr<ComputeVars> mVars;
    uint32_t mRayCount = 0;
};

} // namespace viscache::test
