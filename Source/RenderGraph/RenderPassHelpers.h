#pragma once
// Channel tables: a pass lists its inputs/outputs as data (Falcor's ChannelList), and
// reflect() turns the table into fields. Shaders learn which optional inputs are connected
// through is_valid_<shaderVariable> defines.
#include "RenderGraph/RenderPass.h"
#include <map>
#include <string>
#include <vector>

namespace viscache {

struct ChannelDesc {
    std::string name;            ///< field name in the graph, e.g. "posW"
    std::string shaderVariable;  ///< image variable in the shader, e.g. "gPosW"
    std::string description;
    bool optional = false;
    ResourceFormat format = ResourceFormat::RGBA32Float;
};
using ChannelList = std::vector<ChannelDesc>;

inline void addRenderPassInputs(RenderPassReflection& reflector, const ChannelList& channels) {
    for (const auto& c : channels) reflector.addInput(c.name, c.description).setFormat(c.format).setOptional(c.optional);
}

inline void addRenderPassOutputs(RenderPassReflection& reflector, const ChannelList& channels) {
    for (const auto& c : channels) reflector.addOutput(c.name, c.description).setFormat(c.format).setOptional(c.optional);
}

/// `is_valid_<shaderVariable>` = 1/0 for every channel, from what renderData holds.
inline DefineList getValidResourceDefines(const ChannelList& channels, const RenderData& renderData) {
    DefineList defines;
    for (const auto& c : channels) defines["is_valid_" + c.shaderVariable] = renderData[c.name] ? "1" : "0";
    return defines;
}

/// Binds every channel present in renderData to its shader variable (absent optional channels
/// are bound to `fallback` so the descriptor set stays complete).
inline void bindChannels(ComputeVars& vars, const ChannelList& channels, const RenderData& renderData,
                         const std::shared_ptr<Texture>& fallback) {
    for (const auto& c : channels) {
        if (!vars.hasVariable(c.shaderVariable)) continue;
        auto tex = renderData[c.name];
        vars.setTexture(c.shaderVariable, tex ? tex : fallback);
    }
}

/// Binds every channel to its shader variable, an unconnected one to a scratch image of its
/// format kept in `scratch` (for shaders that write every output whether connected or not: a
/// storage image's declared format must match the bound view's).
inline void bindOutputsOrScratch(ComputeVars& vars, const ChannelList& channels, const RenderData& renderData,
                                 std::map<ResourceFormat, std::shared_ptr<Texture>>& scratch, const std::shared_ptr<Device>& device) {
    const uvec2 dims = renderData.getDefaultTextureDims();
    for (const auto& c : channels) {
        auto tex = renderData[c.name];
        if (!tex) {
            auto& s = scratch[c.format];
            if (!s || s->width() != dims.x || s->height() != dims.y) s = Texture::create(device, dims.x, dims.y, c.format);
            tex = s;
        }
        vars.setTexture(c.shaderVariable, tex);
    }
}

/// Clears every connected channel to zero (Falcor's clearRenderPassChannels), integer formats
/// with an integer clear.
inline void clearRenderPassChannels(RenderContext& ctx, const ChannelList& channels, const RenderData& renderData) {
    for (const auto& c : channels) {
        auto tex = renderData[c.name];
        if (!tex) continue;
        if (isFloatFormat(tex->format())) ctx.clearTexture(*tex, vec4(0.0f));
        else ctx.clearTextureUint(*tex, uvec4(0));
    }
}

/// The GLSL format qualifier of a channel that must hold floats; throws naming the pass and the
/// channel for an integer format.
inline const char* floatImageFormat(ResourceFormat format, const std::string& passName, const std::string& channel) {
    if (!isFloatFormat(format)) throwError(passName, ": channel '", channel, "' must have a float format, got ", toString(format));
    return glslImageFormat(format);
}

/// Inputs whose format follows the connected output (passes compiled for any float format):
/// each declares the format of its incoming edge (the graph requires both ends of an edge to
/// agree) or its listed default when unconnected; an integer format throws naming the pass.
inline void addRenderPassInputsAdoptingConnectedFormats(RenderPassReflection& reflector, const ChannelList& channels,
                                                        const CompileData& compileData, const std::string& passName) {
    for (const auto& c : channels) {
        ResourceFormat format = c.format;
        auto connected = compileData.connectedInputs.find(c.name);
        if (connected != compileData.connectedInputs.end()) {
            floatImageFormat(connected->second, passName, c.name); // throws on a non-float format
            format = connected->second;
        }
        reflector.addInput(c.name, c.description).setFormat(format).setOptional(c.optional);
    }
}

} // namespace viscache
