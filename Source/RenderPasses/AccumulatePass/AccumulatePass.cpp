#include "RenderPasses/AccumulatePass/AccumulatePass.h"
#include "Core/Log.h"
#include "RenderGraph/PluginRegistry.h"
#include "RenderGraph/RenderPassHelpers.h"
#include <algorithm>
#include <limits>

namespace viscache {
namespace {

const char* const kShaderFile = "RenderPasses/AccumulatePass/Accumulate.comp";

// Property keys.
const char* const kEnabled = "enabled";
const char* const kMaxFrameCount = "maxFrameCount";
const char* const kOverflowMode = "overflowMode";
const char* const kPrecisionMode = "precisionMode";
const char* const kOverflowNames[] = {"Stop", "Reset", "EMA"}; // AccumulatePass::Overflow order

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
    const std::string overflow = props.get<std::string>(kOverflowMode, kOverflowNames[0]);
    const auto known = std::find(std::begin(kOverflowNames), std::end(kOverflowNames), overflow);
    if (known == std::end(kOverflowNames))
        throwError(kType, ": property '", kOverflowMode, "' must be \"Stop\", \"Reset\" or \"EMA\", got \"", overflow, "\"");
    mOverflow = Overflow(known - std::begin(kOverflowNames));
    const std::string precision = props.get<std::string>(kPrecisionMode, "Single");
    if (precision != "Single" && precision != "SingleCompensated" && precision != "Double")
        throwError(kType, ": property '", kPrecisionMode, "' must be \"Single\", \"SingleCompensated\" or \"Double\", got \"",
                   precision, "\"");
    if (precision != "Single")
        logWarning(kType, ": property '", kPrecisionMode, "' = \"", precision, "\" is not modelled (Falcor's option); the mean "
                   "is updated incrementally in single precision, about 6e-5 relative after 10^6 frames");
    props.noteUnmodelled(kType, "autoReset", true, "the mean restarts when the scene is set or the frame size changes");
    props.noteUnmodelled(kType, "outputSize", "Default", "the output has the frame's size");
    props.noteUnmodelled(kType, "outputFormat", "Unknown", "the output is RGBA32Float");
    props.warnUnknownKeys(kType);
}

Properties AccumulatePass::getProperties() const {
    Properties props;
    props.set(kEnabled, mEnabled);
    props.set(kMaxFrameCount, mMaxFrameCount);
    props.set(kOverflowMode, std::string(kOverflowNames[uint32_t(mOverflow)]));
    props.set(kPrecisionMode, std::string("Single"));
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
        mode = Mode::Accumulate;
        if (mMaxFrameCount == 0 || mFrameCount < mMaxFrameCount) ++mFrameCount;
        else if (mOverflow == Overflow::Stop) mode = Mode::Hold;
        else if (mOverflow == Overflow::Reset) mFrameCount = 1; // the first sample replaces the mean
        // EMA: the count stays at maxFrameCount, so mean += (x − mean) / maxFrameCount.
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

VISCACHE_REGISTER_PASS(viscache::AccumulatePass)
