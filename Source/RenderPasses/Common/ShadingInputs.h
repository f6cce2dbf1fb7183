#pragma once
// The shading points of a lighting pass (Shaders/Scene/ShadingInputs.glsl): either GBufferRT's
// channels or VBufferRT's `vbuffer`, from which the shader rebuilds the same surface data.
#include "Core/Error.h"
#include "RenderGraph/RenderPassHelpers.h"
#include <string>

namespace viscache {

/// The G-buffer channels (required unless `vbuffer` is connected; mtlParams and emissive are
/// optional either way) and the V-buffer.
inline const ChannelList& shadingInputChannels() {
    static const ChannelList channels = {
        {"posW", "gPosW", "World-space position (w = 1 on surfaces); or connect vbuffer"},
        {"normW", "gNormW", "World-space shading normal; or connect vbuffer"},
        {"faceNormalW", "gFaceNormalW", "World-space geometric normal; or connect vbuffer"},
        {"albedo", "gAlbedo", "Base color; or connect vbuffer"},
        {"viewW", "gViewW", "Direction toward the camera; or connect vbuffer"},
        {"mtlParams", "gMtlParams", "Metallic, roughness (default: dielectric, roughness 1)", true},
        {"emissive", "gEmissive", "Emitted radiance, added to the result", true},
        {"vbuffer", "gVBuffer", "VBufferRT's visibility buffer, instead of the G-buffer channels", true, ResourceFormat::RGBA32Uint},
    };
    return channels;
}

/// Declares the shading inputs for the edges the graph has: with `vbuffer` connected every
/// G-buffer channel is optional, and connecting both kinds is refused (the pass would have two
/// answers to where its surfaces are).
inline void addShadingInputs(RenderPassReflection& reflector, const CompileData& compileData, const std::string& passName) {
    const bool vbuffer = compileData.connectedInputs.count("vbuffer") > 0;
    for (const auto& c : shadingInputChannels()) {
        if (vbuffer && c.name != "vbuffer" && compileData.connectedInputs.count(c.name))
            throwError(passName, ": input '", c.name, "' and input 'vbuffer' are both connected; connect either VBufferRT's vbuffer or GBufferRT's channels");
        reflector.addInput(c.name, c.description).setFormat(c.format).setOptional(c.optional || vbuffer);
    }
}

} // namespace viscache
