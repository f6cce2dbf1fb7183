#include "RenderPasses/GBufferRT/GBufferRT.h"
#include "RenderGraph/PluginRegistry.h"
#include "Scene/Scene.h"

namespace viscache {

namespace {
const ChannelList kOutputChannels = {
    {"posW", "gPosW", "World-space position; w = 1 where a surface was hit, 0 for background"},
    {"normW", "gNormW", "World-space shading normal, facing the camera"},
    {"faceNormalW", "gFaceNormalW", "World-space geometric normal, facing the camera"},
    {"albedo", "gAlbedo", "Base color (rgb) and opacity"},
    {"viewW", "gViewW", "Unit vector from the surface toward the camera"},
    {"linearZ", "gLinearZ", "Depth along the camera's forward axis (0 for background)", false, ResourceFormat::R32Float},
    {"mtlParams", "gMtlParams", "Metallic (x), roughness (y), material index (z)", true},
    {"emissive", "gEmissive", "Emitted radiance of the surface", true},
    {"mvec", "gMotionVector", "Screen-space motion in pixels to the previous frame (previous position - current)", true,
     ResourceFormat::RG32Float},
};
const char* kShaderFile = "RenderPasses/GBufferRT/GBufferRT.comp";
const char* kSaveHistoryFile = "RenderPasses/GBufferRT/SaveHistory.comp";
// GBufferHistory (GBufferHistory.glsl): CameraData (80 bytes) + 4 uints, then one mat4 per instance.
constexpr uint32_t kHistoryHeaderBytes = 96;
} // namespace

std::shared_ptr<GBufferRT> GBufferRT::create(std::shared_ptr<Device> device, const Properties& props) {
    return std::shared_ptr<GBufferRT>(new GBufferRT(std::move(device), props));
}

GBufferRT::GBufferRT(std::shared_ptr<Device> device, const Properties& props) : RenderPass(std::move(device)) {
    std::string pattern = props.get<std::string>("samplePattern", "Center");
    if (pattern == "Center") mSamplePattern = SamplePattern::Center;
    else if (pattern == "Uniform") mSamplePattern = SamplePattern::Uniform;
    else throwError(kType, ": property 'samplePattern' must be \"Center\" or \"Uniform\", got \"", pattern, "\"");
    mSeed = props.get<uint32_t>("seed", 0);
    props.warnUnknownKeys(kType);
}

Properties GBufferRT::getProperties() const {
    Properties p;
    p.set("samplePattern", mSamplePattern == SamplePattern::Center ? "Center" : "Uniform");
    p.set("seed", mSeed);
    return p;
}

RenderPassReflection GBufferRT::reflect(const CompileData&) {
    RenderPassReflection r;
    addRenderPassOutputs(r, kOutputChannels);
    return r;
}

void GBufferRT::setScene(RenderContext&, const std::shared_ptr<Scene>& scene) {
    mScene = scene;
    mPass = scene ? ComputePass::create(mDevice, kShaderFile, scene->getDefines()) : nullptr;
    mSaveHistoryPass = scene ? ComputePass::create(mDevice, kSaveHistoryFile, scene->getDefines()) : nullptr;
    mHistoryInstanceCapacity = scene ? std::max<uint32_t>(1, uint32_t(scene->data().instances.size())) : 0;
    mHistory = scene ? Buffer::create(mDevice, kHistoryHeaderBytes + 64ull * mHistoryInstanceCapacity) : nullptr;
    mHistoryValid = false;
}

void GBufferRT::saveHistory(RenderContext& ctx) {
    auto& vars = mSaveHistoryPass->vars();
    mScene->bindShaderData(vars);
    vars.setBuffer("GBufferHistory", mHistory);
    vars.set("gInstanceCapacity", mHistoryInstanceCapacity);
    mSaveHistoryPass->execute(ctx, mHistoryInstanceCapacity);
}

void GBufferRT::execute(RenderContext& ctx, const RenderData& renderData) {
    if (!mScene) {
        for (const auto& c : kOutputChannels)
            if (auto tex = renderData[c.name]) ctx.clearTexture(*tex, vec4(0.0f));
        return;
    }
    uvec2 dims = renderData.getDefaultTextureDims();
    // The first frame has no previous one: it is its own history, so its motion is zero.
    if (!mHistoryValid) saveHistory(ctx);
    auto& vars = mPass->vars();
    mScene->bindShaderData(vars);
    vars.setBuffer("GBufferHistory", mHistory);
    // The shader writes every channel; unconnected optional outputs go to a scratch image of
    // their format (a storage image's declared format must match the bound view's).
    for (const auto& c : kOutputChannels) {
        auto tex = renderData[c.name];
        if (!tex) {
            auto& scratch = mScratch[c.format];
            if (!scratch || scratch->width() != dims.x || scratch->height() != dims.y)
                scratch = Texture::create(mDevice, dims.x, dims.y, c.format);
            tex = scratch;
        }
        vars.setTexture(c.shaderVariable, tex);
    }
    vars.set("gFrameDim", dims);
    vars.set("gFrameIndex", uint32_t(renderData.getFrameIndex()));
    vars.set("gSeed", mSeed);
    vars.set("gJitter", uint32_t(mSamplePattern == SamplePattern::Uniform ? 1 : 0));
    mPass->execute(ctx, dims.x, dims.y);
    saveHistory(ctx);
    mHistoryValid = true;
}

} // namespace viscache

VISCACHE_PLUGIN_EXPORT void registerPlugin(viscache::PluginRegistry& registry) {
    registry.registerPass(viscache::GBufferRT::kType, viscache::GBufferRT::kDesc,
                          [](std::shared_ptr<viscache::Device> d, const viscache::Properties& p) { return viscache::GBufferRT::create(d, p); });
}
