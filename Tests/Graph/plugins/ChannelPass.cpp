#include "ChannelPass.h"

namespace viscache::test {

std::shared_ptr<RenderPass> ChannelPass::create(std::shared_ptr<Device> device, const Properties& props) {
    return std::shared_ptr<RenderPass>(new ChannelPass(std::move(device), props));
}

ChannelPass::ChannelPass(std::shared_ptr<Device> device, const Properties& props) : RenderPass(std::move(device)) {
    using Names = std::vector<std::string>;
    mInputs = props.get<Names>("inputs", {});
    mOptionalInputs = props.get<Names>("optionalInputs", {});
    mOutputs = props.get<Names>("outputs", {});
    mInputOutputs = props.get<Names>("inputOutputs", {});
    mInternals = props.get<Names>("internals", {});
    mClearValue = props.get<float>("clearValue", mClearValue);
    mFormat = parseResourceFormat(props.get<std::string>("format", toString(mFormat)));
    mRequestRecompileAtFrame = props.get<int64_t>("requestRecompileAtFrame", mRequestRecompileAtFrame);
    props.warnUnknownKeys(kType);
    for (const char* counter : {"compiles", "executions", "endFrames", "sceneChanges", "boundOptionalInputs"})
        mStatistics[counter] = 0;
}

RenderPassReflection ChannelPass::reflect(const CompileData& compileData) {
    RenderPassReflection reflection;
    for (const auto& name : mInputs) reflection.addInput(name, "required input").setFormat(mFormat);
    for (const auto& name : mOptionalInputs) reflection.addInput(name, "optional input").setFormat(mFormat).setOptional();
    for (const auto& name : mOutputs) reflection.addOutput(name, "cleared output").setFormat(mFormat);
    for (const auto& name : mInputOutputs) reflection.addInputOutput(name, "cleared in place").setFormat(mFormat);
    for (const auto& name : mInternals) reflection.addInternal(name, "scratch").setFormat(mFormat);
    return reflection;
}

void ChannelPass::compile(RenderContext& ctx, const CompileData& compileData) { mStatistics["compiles"] += 1; }

void ChannelPass::execute(RenderContext& ctx, const RenderData& renderData) {
    mStatistics["executions"] += 1;
    double boundOptional = 0;
    for (const auto& name : mOptionalInputs)
        if (renderData[name]) boundOptional += 1;
    mStatistics["boundOptionalInputs"] = boundOptional;

    std::vector<std::string> written = mOutputs;
    written.insert(written.end(), mInputOutputs.begin(), mInputOutputs.end());
    written.insert(written.end(), mInternals.begin(), mInternals.end());
    for (const auto& name : written) {
        auto texture = renderData[name];
        if (!texture) throwError(getName(), ": no texture bound to '", name, "'");
        if (texture->format() == ResourceFormat::R32Uint)
            ctx.clearTextureUint(*texture, uvec4(static_cast<uint32_t>(mClearValue)));
        else
            ctx.clearTexture(*texture, vec4(mClearValue));
    }

    Dictionary& dictionary = renderData.getDictionary();
    auto log = dictionary.getOr<std::vector<std::string>>("executionLog", {});
    log.push_back(getName());
    dictionary.set("executionLog", log);
    const std::string framesKey = getName() + ".frames";
    dictionary.set<int>(framesKey, dictionary.getOr<int>(framesKey, 0) + 1);

    if (mRequestRecompileAtFrame >= 0 && renderData.getFrameIndex() == static_cast<uint64_t>(mRequestRecompileAtFrame))
        requestRecompile();
}

void ChannelPass::setScene(RenderContext& ctx, const std::shared_ptr<Scene>& scene) { mStatistics["sceneChanges"] += 1; }

void ChannelPass::endFrame(RenderContext& ctx) { mStatistics["endFrames"] += 1; }

Properties ChannelPass::getProperties() const {
    Properties props;
    props.set("inputs", mInputs);
    props.set("optionalInputs", mOptionalInputs);
    props.set("outputs", mOutputs);
    props.set("inputOutputs", mInputOutputs);
    props.set("internals", mInternals);
    props.set("clearValue", mClearValue);
    props.set("format", std::string(toString(mFormat)));
    props.set("requestRecompileAtFrame", mRequestRecompileAtFrame);
    return props;
}

} // namespace viscache::test
