#pragma once
// Embree 3 as the reference for binary visibility: a robust, high-quality BVH over the same
// world-space triangles the GPU acceleration structure is built from.
#include "Core/Math.h"
#include "Support/RandomScene.h"
#include <cstdint>
#include <vector>

struct RTCDeviceTy;
struct RTCSceneTy;

namespace viscache::test {

/// How occluded() hands rays to Embree: one at a time (rtcOccluded1) or in packets of 16
/// (rtcOccluded16, emulated on CPUs without 16-wide SIMD).
enum class EmbreeQueryMode { Single, Packet16 };

class EmbreeOracle {
public:
    /// `buildThreads` = 0 lets Embree use every core for the BVH build.
    EmbreeOracle(const std::vector<vec3>& positions, const std::vector<uint32_t>& indices, unsigned buildThreads = 0);
    explicit EmbreeOracle(const TriangleSoup& scene, unsigned buildThreads = 0)
        : EmbreeOracle(scene.positions, scene.indices, buildThreads) {}
    ~EmbreeOracle();
    EmbreeOracle(const EmbreeOracle&) = delete;
    EmbreeOracle& operator=(const EmbreeOracle&) = delete;

    /// 1 where something blocks the segment t in [0, tMax], else 0; rays are split into
    /// `threads` contiguous ranges traced on that many std::threads.
    std::vector<uint8_t> occluded(const std::vector<ShadowRay>& rays, EmbreeQueryMode mode = EmbreeQueryMode::Single,
                                  unsigned threads = 1) const;

private:
    void occludedRange(const std::vector<ShadowRay>& rays, size_t begin, size_t end, EmbreeQueryMode mode,
                       std::vector<uint8_t>& out) const;
    RTCDeviceTy* mDevice = nullptr;
    RTCSceneTy* mScene = nullptr;
};

} // namespace viscache::test
