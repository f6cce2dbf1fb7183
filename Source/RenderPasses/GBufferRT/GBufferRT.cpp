#include "RenderPasses/GBufferRT/GBufferRT.h"
#include "RenderGraph/PluginRegistry.h"

namespace viscache {

namespace {
const ChannelList kOutputChannels = {
    {"posW", "gPosW", "World-space position; w = 1 where a surface was hit, 0 for background"},
    {"normW", "gNormW", "World-space shading normal, facing the camera"},
    {"faceNormalW", "gFaceNormalW", "World-space geometric normal, facing the camera"},
    {"albedo", "gAlbedo", "Base color (rgb) and opacity"},
    {"viewW", "gViewW", "Unit vector from the surface toward the camera"},
    {"linearZ", "gLinearZ", "Depth along the camera's forward axis (1e8 for background) and its slope to the neighbours",
     false, ResourceFormat::RG32Float},
    {"mtlParams", "gMtlParams", "Metallic (x), roughness (y), material index (z)", true},
    {"emissive", "gEmissive", "Emitted radiance of the surface", true},
    {"mvec", "gMotionVector", "Screen-space motion in pixels to the previous frame (previous position - current)", true,
     ResourceFormat::RG32Float},
    // Falcor's GBufferRT channels, with its names, formats and meanings.
    {"texC", "gTexC", "Texture coordinate (TEXCOORD_0)", true, ResourceFormat::RG32Float},
    {"tangentW", "gTangentW", "Interpolated tangent in world space (xyz) and handedness sign (w); zero without one", true},
    {"depth", "gDepth", "Depth buffer (NDC: 0 at the near plane, 1 at the far plane and for background)", true,
     ResourceFormat::R32Float},
    {"mvecW", "gMotionVectorW", "Motion in world space to the previous frame (previous position - current)", true,
     ResourceFormat::RGBA16Float},
    {"guideNormalW", "gGuideNormalW", "Guide normal in world space (the shading normal)", true},
    {"diffuseOpacity", "gDiffOpacity", "Diffuse reflection albedo (rgb) and opacity (1)", true},
    {"specRough", "gSpecRough", "Specular reflectance at normal incidence (rgb) and roughness (a)", true},
    {"disocclusion", "gDisocclusion", "Previous frame's view depth of the surface point minus this frame's", true,
     ResourceFormat::R32Float},
    {"mask", "gMask", "1 where a surface was hit, 0 for background", true, ResourceFormat::R32Float},
    {"vbuffer", "gVBuffer", "VBufferRT's visibility buffer (our packing: instance + 1, primitive, barycentrics)", true,
     ResourceFormat::RGBA32Uint},
    {"texGrads", "gTexGrads", "Texture gradients (ddx, ddy): 0, as Falcor's default texLOD Mip0 writes", true,
     ResourceFormat::RGBA16Float},
    {"mtlData", "gMaterialData", "Material index, 0, 0 (no Falcor material header), Falcor's lobe-type bits", true,
     ResourceFormat::RGBA32Uint},
    {"normWRoughnessMaterialID", "gNormalWRoughnessMaterialID",
     "Guide normal on the octahedral map in [0, 1]^2, roughness, material ID 0 (as Falcor)", true,
     ResourceFormat::RGBA16Float},
};
const char* kShaderFile = "RenderPasses/GBufferRT/GBufferRT.comp";
} // namespace

std::shared_ptr<GBufferRT> GBufferRT::create(std::shared_ptr<Device> device, const Properties& props) {
    return std::shared_ptr<GBufferRT>(new GBufferRT(std::move(device), props));
}

GBufferRT::GBufferRT(std::shared_ptr<Device> device, const Properties& props)
    : PrimaryRayPass(std::move(device), props, kType, kShaderFile, kOutputChannels) {}

} // namespace viscache

VISCACHE_REGISTER_PASS(viscache::GBufferRT)
