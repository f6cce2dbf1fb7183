#include "RenderPasses/DirectLighting/DirectLighting.h"
#include "RenderPasses/Common/ShadingInputs.h"
#include "RenderGraph/PluginRegistry.h"
#include "Scene/Scene.h"

namespace viscache {

namespace {
const ChannelList kOutputChannels = {
    {"color", "gColor", "Direct illumination (emission + reflected light)"},
    {"shadowRays", "gShadowRays", "Shadow rays traced per pixel this frame", true, ResourceFormat::R32Uint},
};
const char* kShaderFile = "RenderPasses/DirectLighting/DirectLighting.comp";
} // namespace

std::shared_ptr<DirectLighting> DirectLighting::create(std::shared_ptr<Device> device, const Properties& props) {
    return std::shared_ptr<DirectLighting>(new DirectLighting(std::move(device), props));
}

DirectLighting::DirectLighting(std::shared_ptr<Device> device, const Properties& props) : RenderPass(std::move(device)) {
    int64_t spp = props.get<int64_t>("samplesPerPixel", 1);
    if (spp < 1 || spp > 65536) throwError(kType, ": property 'samplesPerPixel' must be in [1, 65536], got ", spp);
    mSamplesPerPixel = uint32_t(spp);
    mSeed = props.get<uint32_t>("seed", 0);
    std::string sampler = props.get<std::string>("lightSampler", toString(LightSamplerType::Power));
    try {
        mLightSampler = parseLightSamplerType(sampler);
    } catch (const Exception& e) {
        throwError(kType, ": property 'lightSampler': ", e.what());
    }
    props.warnUnknownKeys(kType);
    mCounters = Buffer::create(mDevice, 16, MemoryUsage::Readback);
}

Properties DirectLighting::getProperties() const {
    Properties p;
    p.set("samplesPerPixel", mSamplesPerPixel);
    p.set("seed", mSeed);
    p.set("lightSampler", std::string(toString(mLightSampler)));
    return p;
}

RenderPassReflection DirectLighting::reflect(const CompileData& compileData) {
    RenderPassReflection r;
    addShadingInputs(r, compileData, kType);
    addRenderPassOutputs(r, kOutputChannels);
    return r;
}

void DirectLighting::setScene(RenderContext&, const std::shared_ptr<Scene>& scene) {
    mScene = scene;
    mPass = nullptr;
}

void DirectLighting::execute(RenderContext& ctx, const RenderData& renderData) {
    auto color = renderData["color"];
    if (!mScene) {
        ctx.clearTexture(*color, vec4(0.0f));
        return;
    }
    uvec2 dims = renderData.getDefaultTextureDims();
    // Specialize to the scene's light types and to which optional channels are connected.
    DefineList defines = mScene->getDefines();
    defines["LIGHT_SAMPLER_POWER"] = mLightSampler == LightSamplerType::Power ? "1" : "0";
    for (auto& [k, v] : getValidResourceDefines(shadingInputChannels(), renderData)) defines[k] = v;
    for (auto& [k, v] : getValidResourceDefines(kOutputChannels, renderData)) defines[k] = v;
    if (!mPass || defines != mPassDefines) {
        mPass = ComputePass::create(mDevice, kShaderFile, defines);
        mPassDefines = defines;
    }
    if (!mFallbackInput || mFallbackInput->width() != dims.x || mFallbackInput->height() != dims.y)
        mFallbackInput = Texture::create(mDevice, dims.x, dims.y, ResourceFormat::RGBA32Float);
    auto& vars = mPass->vars();
    mScene->bindShaderData(vars);
    bindChannels(vars, shadingInputChannels(), renderData, mFallbackInput);
    vars.setTexture("gColor", color);
    if (vars.hasVariable("gShadowRays")) vars.setTexture("gShadowRays", renderData["shadowRays"]);
    vars.setBuffer("DirectLightingCounters", mCounters);
    vars.set("gFrameDim", dims);
    vars.set("gFrameIndex", uint32_t(renderData.getFrameIndex()));
    vars.set("gSeed", mSeed);
    vars.set("gSamplesPerPixel", mSamplesPerPixel);
    ctx.clearBuffer(*mCounters, 0);
    mPass->execute(ctx, dims.x, dims.y);
    mExecuted = true;
}

void DirectLighting::endFrame(RenderContext&) {
    if (!mExecuted) return;
    mLastShadowRays = mCounters->read<uint64_t>(1)[0];
    mExecuted = false;
}

PassStatistics DirectLighting::getStatistics() const { return {{"shadowRays", double(mLastShadowRays)}}; }

} // namespace viscache

VISCACHE_REGISTER_PASS(viscache::DirectLighting)
