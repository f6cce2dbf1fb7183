#pragma once
#include "RenderPasses/Common/PrimaryRayPass.h"
#include <memory>

namespace viscache {

/// Ray-traced visibility buffer (Falcor's VBufferRT): one primary ray per pixel, alpha test
/// included, recording only which triangle it hit and where. A lighting pass (ReSTIRDI,
/// RTXDIPass, DirectLighting) rebuilds the shading data from the scene, so one RGBA32Uint
/// image replaces the G-buffer's seven. The packing is our own (packVBuffer in
/// Shaders/Scene/PrimaryHit.glsl): instance + 1 (0: no hit), primitive, barycentrics as float
/// bits; Falcor's 64-bit layout varies with the scene and its version.
///
/// Outputs: vbuffer (RGBA32Uint), and optionally mvec (as GBufferRT's), viewW (unit vector
/// toward the camera, also where nothing was hit) and depth (along the camera's forward axis,
/// 0 where nothing was hit; Falcor writes NDC depth, which needs a near and far plane this
/// camera does not have).
///
/// Properties: those of PrimaryRayOptions (RenderPasses/Common/PrimaryRayPass.h), as GBufferRT.
class VBufferRT : public PrimaryRayPass {
public:
    static constexpr const char* kType = "VBufferRT";
    static constexpr const char* kDesc = "Ray-traced visibility buffer (instance, primitive, barycentrics; motion, view vector, depth)";

    static std::shared_ptr<VBufferRT> create(std::shared_ptr<Device> device, const Properties& props);
    void setProperties(const Properties& props) override { remakeFrom<VBufferRT>(props); }

private:
    VBufferRT(std::shared_ptr<Device> device, const Properties& props);
};

} // namespace viscache
