#include "RenderPasses/Common/PrimaryRayPass.h"
#include "Core/Error.h"
#include "Core/Log.h"
#include "Scene/Scene.h"

namespace viscache {

PrimaryRayOptions PrimaryRayOptions::fromProperties(const Properties& props, const std::string& passType) {
    PrimaryRayOptions o;
    const std::string pattern = props.get<std::string>("samplePattern", "Center");
    if (pattern == "Center") o.samplePattern = SamplePattern::Center;
    else if (pattern == "Uniform") o.samplePattern = SamplePattern::Uniform;
    else if (pattern == "DirectX" || pattern == "Halton" || pattern == "Stratified") {
        // Falcor's patterns are sequences of sub-pixel positions; any of them, accumulated,
        // converges to the pixel's box-filtered mean, as uniform positions do.
        logWarning(passType, ": samplePattern \"", pattern, "\" is not modelled; the rays go through uniform random points of the pixel (\"Uniform\") instead");
        o.samplePattern = SamplePattern::Uniform;
    } else
        throwError(passType, ": property 'samplePattern' must be \"Center\" or \"Uniform\" (or Falcor's \"DirectX\", \"Halton\", \"Stratified\"), got \"", pattern, "\"");
    o.seed = props.get<uint32_t>("seed", 0);
    props.noteUnmodelled(passType, "sampleCount", 16, "the jittered rays are independent uniform points, not a sequence of this length");
    props.noteUnmodelled(passType, "useAlphaTest", true, "alpha masks are always tested");
    props.noteUnmodelled(passType, "adjustShadingNormals", true, "shading normals are the interpolated (and normal-mapped) ones, never adjusted");
    props.noteUnmodelled(passType, "forceCullMode", false, "every surface is two-sided, nothing is culled");
    // Falcor's scripts name the cull mode as CullMode.CullBack; its dictionaries as "Back".
    const std::string cull = props.get<std::string>("cull", "Back");
    if (cull != "Back" && cull != "CullBack")
        logWarning(passType, ": property 'cull' = \"", cull, "\" is not modelled (Falcor's option); every surface is two-sided, nothing is culled");
    props.noteUnmodelled(passType, "texLOD", "Mip0", "texture levels come from ray cones");
    props.noteUnmodelled(passType, "useTraceRayInline", false, "rays are always traced with ray queries");
    o.useDof = props.get<bool>("useDOF", true);
    props.noteUnmodelled(passType, "outputSize", "Default", "the outputs have the frame's size");
    props.noteUnmodelled(passType, "fixedOutputSize", Properties::json::array({512, 512}), "the outputs have the frame's size");
    return o;
}

void PrimaryRayOptions::addToProperties(Properties& props) const {
    props.set("samplePattern", samplePattern == SamplePattern::Center ? "Center" : "Uniform");
    props.set("seed", seed);
    if (!useDof) props.set("useDOF", false); // Falcor's default (true) stays implicit
}

void PrimaryRayOptions::bind(ComputeVars& vars, uvec2 frameDim, uint64_t frameIndex) const {
    vars.set("gFrameDim", frameDim);
    vars.set("gFrameIndex", uint32_t(frameIndex));
    vars.set("gSeed", seed);
    vars.set("gJitter", uint32_t(samplePattern == SamplePattern::Uniform ? 1 : 0));
    vars.set("gUseDof", uint32_t(useDof ? 1 : 0));
}

PrimaryRayPass::PrimaryRayPass(std::shared_ptr<Device> device, const Properties& props, const char* type, const char* shaderFile,
                               const ChannelList& outputs)
    : RenderPass(std::move(device)), mShaderFile(shaderFile), mOutputs(&outputs) {
    mOptions = PrimaryRayOptions::fromProperties(props, type);
    props.warnUnknownKeys(type);
}

Properties PrimaryRayPass::getProperties() const {
    Properties p;
    mOptions.addToProperties(p);
    return p;
}

RenderPassReflection PrimaryRayPass::reflect(const CompileData&) {
    RenderPassReflection r;
    addRenderPassOutputs(r, *mOutputs);
    return r;
}

void PrimaryRayPass::setScene(RenderContext&, const std::shared_ptr<Scene>& scene) {
    mScene = scene;
    mPass = scene ? ComputePass::create(mDevice, mShaderFile, scene->getDefines()) : nullptr;
    mHistory = scene ? std::make_unique<SceneHistory>(mDevice, scene) : nullptr;
}

void PrimaryRayPass::execute(RenderContext& ctx, const RenderData& renderData) {
    if (!mScene) {
        clearRenderPassChannels(ctx, *mOutputs, renderData);
        return;
    }
    const uvec2 dims = renderData.getDefaultTextureDims();
    auto& vars = mPass->vars();
    mScene->bindShaderData(vars);
    mHistory->bind(ctx, vars);
    bindOutputsOrScratch(vars, *mOutputs, renderData, mScratch, mDevice);
    mOptions.bind(vars, dims, renderData.getFrameIndex());
    mPass->execute(ctx, dims.x, dims.y);
    mHistory->save(ctx);
}

} // namespace viscache
