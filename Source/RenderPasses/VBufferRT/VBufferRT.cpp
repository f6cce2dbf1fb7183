#include "RenderPasses/VBufferRT/VBufferRT.h"
#include "RenderGraph/PluginRegistry.h"

namespace viscache {

namespace {
const ChannelList kOutputChannels = {
    {"vbuffer", "gVBuffer", "Visibility buffer: instance + 1 (0: no hit), primitive, barycentrics (float bits)", false,
     ResourceFormat::RGBA32Uint},
    {"mvec", "gMotionVector", "Screen-space motion in pixels to the previous frame (previous position - current)", true,
     ResourceFormat::RG32Float},
    {"viewW", "gViewW", "Unit vector from the surface (or along the camera ray) toward the camera", true},
    {"depth", "gDepth", "Depth buffer (NDC: 0 at the near plane, 1 at the far plane and for background)", true,
     ResourceFormat::R32Float},
    {"mask", "gMask", "1 where a surface was hit, 0 for background (Falcor's mask)", true, ResourceFormat::R32Float},
};
const char* kShaderFile = "RenderPasses/VBufferRT/VBufferRT.comp";
} // namespace

std::shared_ptr<VBufferRT> VBufferRT::create(std::shared_ptr<Device> device, const Properties& props) {
    return std::shared_ptr<VBufferRT>(new VBufferRT(std::move(device), props));
}

VBufferRT::VBufferRT(std::shared_ptr<Device> device, const Properties& props)
    : PrimaryRayPass(std::move(device), props, kType, kShaderFile, kOutputChannels) {}

} // namespace viscache

VISCACHE_REGISTER_PASS(viscache::VBufferRT)
