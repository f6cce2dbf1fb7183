#include "RenderPasses/AccumulatePass/AccumulatePass.h"
#include "RenderGraph/PluginRegistry.h"
#include "RenderGraph/RenderPassHelpers.h"
#include <limits>

namespace viscache {
namespace {

const char* const kShaderFile = "RenderPasses/AccumulatePass/Accumulate.comp";

// Property keys.
const char* const kEnabled = "enabled";
const char* const kMaxFrameCount = "maxFrameCount";

// The input may have any float format (the shader is compiled for it); the listed format is
// what the graph allocates when it has to create the input itself.
const ChannelDesc kInput{"input", "gInput", "Color to accumulate (any float format)", false, ResourceFormat::RGBA32Float};
const ChannelDesc kOutput{"output", "gOutput", "Mean of the input over the accumulated frames", false,
                      ResourceFormat::RGBA32Float};
const ChannelList kInputChannels = {kInput};
const ChannelList kOutputChannels = {kOutput};

// Must match MODE_* in Accumulate.comp.
enum class Mode : uint32_t { PassThrough = 0, Accumulate = 1, Hold = 2 };


uint32_t parseFrameCount(const Properties& props) {
    const int64_t value = props.get<int64_t>(kMaxFrameCount, 0);
    if (value < 0 || value > int64_t(std::numeric_limits<uint32_t>::max()))
        throwError(AccumulatePass::kType, ": property '", kMaxFrameCount, "' must be in [0, ",
                   std::numeric_limits<uint32_t>::max(), "] (0 = unlimited), got ", value);
    return uint32_t(value);
}

} // namespace

std::shared_ptr<AccumulatePass> AccumulatePass::create(std::shared_ptr<Device> device, const Properties& props) {
    auto pass = std::shared_ptr<AccumulatePass>(new AccumulatePass(std::move(device), props));
    pass->setType(kType);
    return pass;
}

AccumulatePass::AccumulatePass(std::shared_ptr<Device> device, const Properties& props) : RenderPass(std::move(device)) {
    mEnabled = props.get<bool>(kEnabled, true);
    mMaxFrameCount = parseFrameCount(props);
    props.warnUnknownKeys(kType);
}

Properties AccumulatePass::getProperties() const {
    Properties props;
    props.set(kEnabled, mEnabled);
    props.set(kMaxFrameCount, mMaxFrameCount);
    return props;
}

RenderPassReflection AccumulatePass::reflect(const CompileData& compileData) {
    RenderPassReflection reflector;
    addRenderPassInputsAdoptingConnectedFormats(reflector, kInputChannels, compileData, kType);
    addRenderPassOutputs(reflector, kOutputChannels);
    return reflector;
}

void AccumulatePass::setScene(RenderContext& ctx, const std::shared_ptr<Scene>& scene) { reset(); }

PassStatistics AccumulatePass::getStatistics() const { return {{"accumulatedFrames", double(mFrameCount)}}; }

void AccumulatePass::prepareProgram(ResourceFormat inputFormat) {
    if (mPass && mProgramInputFormat == inputFormat) return;
    mPass = ComputePass::create(mDevice, kShaderFile,
                                {{"INPUT_FORMAT", floatImageFormat(inputFormat, kType, kInput.name)}});
    mProgramInputFormat = inputFormat;
}

void AccumulatePass::execute(RenderContext& ctx, const RenderData& renderData) {
    const std::shared_ptr<Texture> input = renderData[kInput.name];
    const std::shared_ptr<Texture> output = renderData[kOutput.name];
    if (!input || !output)
        throwError(getName().empty() ? kType : getName(), ": channel '", input ? kOutput.name : kInput.name,
                   "' is not bound");
    if (input->width() != output->width() || input->height() != output->height())
        throwError(getName().empty() ? kType : getName(), ": input is ", input->width(), "x", input->height(),
                   " but output is ", output->width(), "x", output->height());
    if (output->format() != kOutput.format)
        throwError(getName().empty() ? kType : getName(), ": output must be ", toString(kOutput.format), ", got ",
                   toString(output->format()));

    const uvec2 frameDim(output->width(), output->height());
    if (!mMean || mMean->width() != frameDim.x || mMean->height() != frameDim.y) {
        mMean = Texture::create(mDevice, frameDim.x, frameDim.y, ResourceFormat::RGBA32Float);
        reset();
    }
    prepareProgram(input->format());

    Mode mode = Mode::PassThrough;
    if (mEnabled) {
        if (mMaxFrameCount != 0 && mFrameCount >= mMaxFrameCount) {
            mode = Mode::Hold;
        } else {
            mode = Mode::Accumulate;
            ++mFrameCount;
        }
    }

    ComputeVars& vars = mPass->vars();
    vars.setTexture(kInput.shaderVariable, input);
    vars.setTexture(kOutput.shaderVariable, output);
    vars.setTexture("gMean", mMean);
    vars.set("gFrameDim", frameDim);
    vars.set("gMode", uint32_t(mode));
    vars.set("gSampleCount", mFrameCount);
    mPass->execute(ctx, frameDim.x, frameDim.y);
}

} // namespace viscache

VISCACHE_PLUGIN_EXPORT void registerPlugin(viscache::PluginRegistry& registry) {
    registry.registerPass(viscache::AccumulatePass::kType, viscache::AccumulatePass::kDesc,
                          viscache::AccumulatePass::create);
}
