#include "RenderPasses/ToneMapper/ToneMapper.h"
#include "Core/Log.h"
#include "RenderGraph/PluginRegistry.h"
#include "RenderGraph/RenderPassHelpers.h"
#include <cmath>

namespace viscache {
namespace {

const char* const kToneMapShader = "RenderPasses/ToneMapper/ToneMapper.comp";
const char* const kLuminanceShader = "RenderPasses/ToneMapper/Luminance.comp";
const char* const kReduceShader = "RenderPasses/ToneMapper/LuminanceReduce.comp";

// Property keys.
const char* const kExposure = "exposure";
const char* const kExposureCompensation = "exposureCompensation";
const char* const kAutoExposure = "autoExposure";
const char* const kOperator = "operator";
const char* const kClamp = "clamp";

// 2^64 is far beyond any useful exposure and keeps the float scale finite and normal both ways.
constexpr float kMaxExposureStops = 64.0f;

// Luminance.comp's workgroup size: one partial sum per 16x16 tile.
constexpr uint32_t kLuminanceTile = 16;

const ChannelDesc kSrc{"src", "gSrc", "Linear HDR color (any float format)", false, ResourceFormat::RGBA32Float};
const ChannelDesc kDst{"dst", "gDst", "Tone-mapped, sRGB-encoded color in [0,1] (when clamped)", false,
                   ResourceFormat::RGBA32Float};
const ChannelList kInputChannels = {kSrc};
const ChannelList kOutputChannels = {kDst};


} // namespace

const char* ToneMapper::toString(Operator op) {
    switch (op) {
    case Operator::Linear: return "Linear";
    case Operator::Aces: return "Aces";
    case Operator::Reinhard: return "Reinhard";
    }
    throwError(kType, ": unknown operator ", uint32_t(op));
}

ToneMapper::Operator ToneMapper::parseOperator(const std::string& name) {
    for (Operator op : {Operator::Linear, Operator::Aces, Operator::Reinhard})
        if (name == toString(op)) return op;
    throwError(kType, ": property '", kOperator, "' must be \"Linear\", \"Aces\" or \"Reinhard\", got \"", name, "\"");
}

std::shared_ptr<ToneMapper> ToneMapper::create(std::shared_ptr<Device> device, const Properties& props) {
    auto pass = std::shared_ptr<ToneMapper>(new ToneMapper(std::move(device), props));
    pass->setType(kType);
    return pass;
}

ToneMapper::ToneMapper(std::shared_ptr<Device> device, const Properties& props) : RenderPass(std::move(device)) {
    // Falcor calls the exposure offset exposureCompensation.
    if (props.has(kExposure) && props.has(kExposureCompensation))
        throwError(kType, ": properties '", kExposure, "' and '", kExposureCompensation, "' are one setting; give one");
    mExposure = props.get<float>(props.has(kExposureCompensation) ? kExposureCompensation : kExposure, 0.0f);
    if (!(std::abs(mExposure) <= kMaxExposureStops))
        throwError(kType, ": property '", kExposure, "' must be in [", -kMaxExposureStops, ", ", kMaxExposureStops,
                   "] EV, got ", mExposure);
    mAutoExposure = props.get<bool>(kAutoExposure, false);
    const std::string op = props.get<std::string>(kOperator, toString(Operator::Aces));
    if (op == "ReinhardModified" || op == "HejiHableAlu" || op == "HableUc2") {
        logWarning(kType, ": property '", kOperator, "' = \"", op, "\" is not modelled (Falcor's operator); Aces is used");
        mOperator = Operator::Aces;
    } else {
        mOperator = parseOperator(op);
    }
    mClamp = props.get<bool>(kClamp, true);
    props.noteUnmodelled(kType, "whiteBalance", false, "no white balance is applied");
    props.noteUnmodelled(kType, "whitePoint", 6500.0, "no white balance is applied");
    const char* const noCamera = "exposure is exposureCompensation (and autoExposure) only, no physical camera";
    props.noteUnmodelled(kType, "exposureValue", 0.0, noCamera);
    props.noteUnmodelled(kType, "filmSpeed", 100.0, noCamera);
    props.noteUnmodelled(kType, "fNumber", 1.0, noCamera);
    props.noteUnmodelled(kType, "shutter", 1.0, noCamera);
    props.noteUnmodelled(kType, "exposureMode", "AperturePriority", noCamera);
    props.noteUnmodelled(kType, "whiteMaxLuminance", 1.0, "only Falcor's ReinhardModified operator uses it");
    props.noteUnmodelled(kType, "whiteScale", 11.2, "only Falcor's Hable operators use it");
    props.noteUnmodelled(kType, "outputSize", "Default", "the output has the frame's size");
    props.noteUnmodelled(kType, "outputFormat", "Unknown", "the output is RGBA32Float");
    props.warnUnknownKeys(kType);
}

Properties ToneMapper::getProperties() const {
    Properties props;
    props.set(kExposure, mExposure);
    props.set(kAutoExposure, mAutoExposure);
    props.set(kOperator, std::string(toString(mOperator)));
    props.set(kClamp, mClamp);
    return props;
}

RenderPassReflection ToneMapper::reflect(const CompileData& compileData) {
    RenderPassReflection reflector;
    addRenderPassInputsAdoptingConnectedFormats(reflector, kInputChannels, compileData, kType);
    addRenderPassOutputs(reflector, kOutputChannels);
    return reflector;
}

void ToneMapper::preparePrograms(ResourceFormat inputFormat) {
    if (mToneMapPass && mProgramInputFormat == inputFormat) return;
    const char* format = floatImageFormat(inputFormat, kType, kSrc.name);
    // Operator and auto exposure are fixed for the pass's life (set at creation), so they are
    // compiled in: no per-pixel branch, and no exposure texture to bind when it is not used.
    mToneMapPass = ComputePass::create(mDevice, kToneMapShader,
                                       {{"INPUT_FORMAT", format},
                                        {"TONE_MAPPER_OPERATOR", std::to_string(uint32_t(mOperator))},
                                        {"AUTO_EXPOSURE", mAutoExposure ? "1" : "0"}});
    if (mAutoExposure) {
        mLuminancePass = ComputePass::create(mDevice, kLuminanceShader, {{"INPUT_FORMAT", format}});
        if (!mReducePass) mReducePass = ComputePass::create(mDevice, kReduceShader);
        if (!mExposureScale) mExposureScale = Texture::create(mDevice, 1, 1, ResourceFormat::R32Float);
    }
    mProgramInputFormat = inputFormat;
}

void ToneMapper::execute(RenderContext& ctx, const RenderData& renderData) {
    const std::string& passName = getName().empty() ? std::string(kType) : getName();
    const std::shared_ptr<Texture> src = renderData[kSrc.name];
    const std::shared_ptr<Texture> dst = renderData[kDst.name];
    if (!src || !dst) throwError(passName, ": channel '", src ? kDst.name : kSrc.name, "' is not bound");
    if (src->width() != dst->width() || src->height() != dst->height())
        throwError(passName, ": src is ", src->width(), "x", src->height(), " but dst is ", dst->width(), "x",
                   dst->height());
    if (dst->format() != kDst.format)
        throwError(passName, ": dst must be ", viscache::toString(kDst.format), ", got ",
                   viscache::toString(dst->format()));

    const uvec2 frameDim(dst->width(), dst->height());
    preparePrograms(src->format());

    if (mAutoExposure) {
        const uvec2 partialDim((frameDim.x + kLuminanceTile - 1) / kLuminanceTile,
                               (frameDim.y + kLuminanceTile - 1) / kLuminanceTile);
        if (!mPartials || mPartials->width() != partialDim.x || mPartials->height() != partialDim.y)
            mPartials = Texture::create(mDevice, partialDim.x, partialDim.y, ResourceFormat::RG32Float);

        ComputeVars& luminance = mLuminancePass->vars();
        luminance.setTexture(kSrc.shaderVariable, src);
        luminance.setTexture("gPartials", mPartials);
        luminance.set("gFrameDim", frameDim);
        mLuminancePass->execute(ctx, frameDim.x, frameDim.y);

        ComputeVars& reduce = mReducePass->vars();
        reduce.setTexture("gPartials", mPartials);
        reduce.setTexture("gExposure", mExposureScale);
        reduce.set("gPartialDim", partialDim);
        mReducePass->execute(ctx, 256); // one workgroup (LuminanceReduce.comp's local size)
    }

    ComputeVars& vars = mToneMapPass->vars();
    vars.setTexture(kSrc.shaderVariable, src);
    vars.setTexture(kDst.shaderVariable, dst);
    if (mAutoExposure) vars.setTexture("gExposure", mExposureScale);
    vars.set("gFrameDim", frameDim);
    vars.set("gExposureScale", std::exp2(mExposure));
    vars.set("gClamp", uint32_t(mClamp ? 1 : 0));
    mToneMapPass->execute(ctx, frameDim.x, frameDim.y);
}

} // namespace viscache

VISCACHE_REGISTER_PASS(viscache::ToneMapper)
