#include "Support/EmbreeOracle.h"
#include "Core/Error.h"
#include <embree3/rtcore.h>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <thread>

namespace viscache::test {

namespace {

void checkDevice(RTCDevice device, const char* what) {
    RTCError error = rtcGetDeviceError(device);
    if (error != RTC_ERROR_NONE) throwError("Embree: ", what, " failed with error ", int(error));
}

} // namespace

EmbreeOracle::EmbreeOracle(const std::vector<vec3>& positions, const std::vector<uint32_t>& indices, unsigned buildThreads) {
    if (indices.empty() || indices.size() % 3 != 0) throwError("EmbreeOracle: index count ", indices.size(), " is not a positive multiple of 3");
    for (uint32_t i : indices)
        if (i >= positions.size()) throwError("EmbreeOracle: index ", i, " >= vertex count ", positions.size());
    std::string config = buildThreads ? "threads=" + std::to_string(buildThreads) : std::string();
    mDevice = rtcNewDevice(config.empty() ? nullptr : config.c_str());
    if (!mDevice) throwError("Embree: rtcNewDevice failed with error ", int(rtcGetDeviceError(nullptr)));

    RTCGeometry geometry = rtcNewGeometry(mDevice, RTC_GEOMETRY_TYPE_TRIANGLE);
    // Embree pads buffers it allocates itself, so its SIMD loads may read past the last vertex.
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                                 3 * sizeof(float), positions.size()));
    auto* tris = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                3 * sizeof(uint32_t), indices.size() / 3));
    checkDevice(mDevice, "rtcSetNewGeometryBuffer");
    for (size_t i = 0; i < positions.size(); ++i) std::memcpy(vertices + 3 * i, &positions[i].x, 3 * sizeof(float));
    std::memcpy(tris, indices.data(), indices.size() * sizeof(uint32_t));
    rtcSetGeometryBuildQuality(geometry, RTC_BUILD_QUALITY_HIGH);
    rtcCommitGeometry(geometry);

    mScene = rtcNewScene(mDevice);
    // ROBUST: watertight triangle tests and conservative traversal, so a ray through a shared
    // edge cannot slip between two triangles — the oracle must not have cracks of its own.
    rtcSetSceneFlags(mScene, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(mScene, RTC_BUILD_QUALITY_HIGH);
    rtcAttachGeometry(mScene, geometry);
    rtcReleaseGeometry(geometry);
    rtcCommitScene(mScene);
    checkDevice(mDevice, "rtcCommitScene");
}

EmbreeOracle::~EmbreeOracle() {
    if (mScene) rtcReleaseScene(mScene);
    if (mDevice) rtcReleaseDevice(mDevice);
}

void EmbreeOracle::occludedRange(const std::vector<ShadowRay>& rays, size_t begin, size_t end, EmbreeQueryMode mode,
                                 std::vector<uint8_t>& out) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    // Embree marks an occluded ray by setting tfar to -inf.
    if (mode == EmbreeQueryMode::Single) {
        for (size_t i = begin; i < end; ++i) {
            RTCRay ray{};
            ray.org_x = rays[i].origin.x; ray.org_y = rays[i].origin.y; ray.org_z = rays[i].origin.z;
            ray.dir_x = rays[i].direction.x; ray.dir_y = rays[i].direction.y; ray.dir_z = rays[i].direction.z;
            ray.tnear = 0.0f;
            ray.tfar = rays[i].tMax;
            ray.mask = 0xffffffffu;
            rtcOccluded1(mScene, &context, &ray);
            out[i] = ray.tfar < 0.0f ? 1 : 0;
        }
        return;
    }
    for (size_t first = begin; first < end; first += 16) {
        RTCRay16 packet{};
        alignas(64) int valid[16];
        size_t n = std::min<size_t>(16, end - first);
        for (size_t k = 0; k < 16; ++k) {
            valid[k] = k < n ? -1 : 0;
            if (k >= n) continue;
            const ShadowRay& r = rays[first + k];
            packet.org_x[k] = r.origin.x; packet.org_y[k] = r.origin.y; packet.org_z[k] = r.origin.z;
            packet.dir_x[k] = r.direction.x; packet.dir_y[k] = r.direction.y; packet.dir_z[k] = r.direction.z;
            packet.tnear[k] = 0.0f;
            packet.tfar[k] = r.tMax;
            packet.mask[k] = 0xffffffffu;
        }
        rtcOccluded16(valid, mScene, &context, &packet);
        for (size_t k = 0; k < n; ++k) out[first + k] = packet.tfar[k] < 0.0f ? 1 : 0;
    }
}

std::vector<uint8_t> EmbreeOracle::occluded(const std::vector<ShadowRay>& rays, EmbreeQueryMode mode, unsigned threads) const {
    std::vector<uint8_t> out(rays.size(), 0);
    threads = std::max(1u, threads);
    if (threads == 1 || rays.size() < 1024) {
        occludedRange(rays, 0, rays.size(), mode, out);
        return out;
    }
    // Ranges are multiples of 16 so no packet straddles two threads; each thread writes only
    // its own bytes of `out`.
    size_t chunk = (rays.size() / threads + 15) / 16 * 16;
    std::vector<std::thread> workers;
    for (unsigned t = 0; t < threads; ++t) {
        size_t b = std::min(rays.size(), t * chunk), e = t + 1 == threads ? rays.size() : std::min(rays.size(), (t + 1) * chunk);
        workers.emplace_back([&, b, e] { occludedRange(rays, b, e, mode, out); });
    }
    for (auto& w : workers) w.join();
    checkDevice(mDevice, "rtcOccluded");
    return out;
}

} // namespace viscache::test
