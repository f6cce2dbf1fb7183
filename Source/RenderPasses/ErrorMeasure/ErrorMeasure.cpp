#include "RenderPasses/ErrorMeasure/ErrorMeasure.h"
#include "Core/ImageIO.h"
#include "RenderGraph/PluginRegistry.h"
#include <cmath>
#include <limits>

namespace viscache {
namespace {

const char* const kMeasureShader = "RenderPasses/ErrorMeasure/ErrorMeasure.comp";
const char* const kReduceShader = "RenderPasses/ErrorMeasure/ErrorReduce.comp";

// Property keys.
const char* const kReferenceImagePath = "referenceImagePath";
const char* const kEpsilon = "epsilon";
const char* const kBiasSigma = "biasSigma";

// The inputs may have any float format (the shader is compiled for it); the listed format is
// what the graph allocates when it has to create an input itself.
const ChannelDesc kSource{"source", "gSource", "Image to measure (any float format)", false, ResourceFormat::RGBA32Float};
const ChannelDesc kReference{"reference", "gReference",
                             "Reference image (optional: else the EXR of referenceImagePath)", true,
                             ResourceFormat::RGBA32Float};
const ChannelList kOutputChannels = {
    {"error", "gError", "Per-pixel relative squared error (a-b)^2/(b^2+eps) per channel", true},
    {"bias", "gBias", "Per-pixel mean of the source over the accumulated frames minus the reference", true},
    {"biasStdErr", "gBiasStdErr", "Per-pixel standard error of that mean, sqrt(s^2/n)", true},
};

// ErrorMeasure.comp's workgroup is 16x16 and writes one partial per workgroup.
constexpr uint32_t kTile = 16;
constexpr uint32_t kReduceGroupSize = 256; // ErrorReduce.comp's local size

/// Mirrors ErrorPartial in ErrorMeasure.glsl (std430, 32 bytes).
struct MeasureResult {
    float squaredError;
    float relativeSquaredError;
    float absoluteError;
    float biasSum;
    uint32_t finitePixels;
    uint32_t nonFinitePixels;
    uint32_t biasFinitePixels;
    uint32_t biasWithinSigma;
};
static_assert(sizeof(MeasureResult) == 32, "must match ErrorPartial in ErrorMeasure.glsl");

float parsePositive(const Properties& props, const char* key, float defaultValue) {
    const double value = props.get<double>(key, defaultValue);
    if (!(value > 0.0) || !std::isfinite(value) || value > double(std::numeric_limits<float>::max()))
        throwError(ErrorMeasure::kType, ": property '", key, "' must be a finite number > 0, got ", value);
    return float(value);
}

ResourceFormat connectedFormat(const CompileData& compileData, const ChannelDesc& channel) {
    auto connected = compileData.connectedInputs.find(channel.name);
    if (connected == compileData.connectedInputs.end()) return channel.format;
    floatImageFormat(connected->second, ErrorMeasure::kType, channel.name); // throws on a non-float format
    return connected->second;
}

} // namespace

std::shared_ptr<ErrorMeasure> ErrorMeasure::create(std::shared_ptr<Device> device, const Properties& props) {
    auto pass = std::shared_ptr<ErrorMeasure>(new ErrorMeasure(std::move(device), props));
    pass->setType(kType);
    return pass;
}

ErrorMeasure::ErrorMeasure(std::shared_ptr<Device> device, const Properties& props) : RenderPass(std::move(device)) {
    mReferenceImagePath = props.get<std::string>(kReferenceImagePath, "");
    mEpsilon = parsePositive(props, kEpsilon, 1e-2f);
    mBiasSigma = parsePositive(props, kBiasSigma, 3.0f);
    props.warnUnknownKeys(kType);
    mResult = Buffer::create(mDevice, sizeof(MeasureResult), MemoryUsage::Readback);
    // Loaded now, so a wrong path fails where the graph is built, naming the file.
    if (!mReferenceImagePath.empty()) loadReferenceImage();
}

void ErrorMeasure::loadReferenceImage() {
    ImageRGBA image = readExr(mReferenceImagePath);
    mLoadedReference = Texture::create(mDevice, image.width, image.height, ResourceFormat::RGBA32Float);
    mLoadedReference->setData(image.pixels.data(), image.pixels.size() * sizeof(float));
}

Properties ErrorMeasure::getProperties() const {
    Properties props;
    props.set(kReferenceImagePath, mReferenceImagePath);
    props.set(kEpsilon, mEpsilon);
    props.set(kBiasSigma, mBiasSigma);
    return props;
}

RenderPassReflection ErrorMeasure::reflect(const CompileData& compileData) {
    RenderPassReflection reflector;
    // The shader is compiled for whatever float formats are connected, so the inputs declare
    // them (the graph requires the two ends of an edge to agree).
    for (const ChannelDesc* c : {&kSource, &kReference})
        reflector.addInput(c->name, c->description).setFormat(connectedFormat(compileData, *c)).setOptional(c->optional);
    addRenderPassOutputs(reflector, kOutputChannels);
    return reflector;
}

void ErrorMeasure::compile(RenderContext& ctx, const CompileData& compileData) {
    if (!compileData.connectedInputs.count(kReference.name) && !mLoadedReference)
        throwError(passName(), ": no reference: connect input '", kReference.name, "' or set property '",
                   kReferenceImagePath, "'");
}

void ErrorMeasure::setScene(RenderContext& ctx, const std::shared_ptr<Scene>& scene) { reset(); }

void ErrorMeasure::execute(RenderContext& ctx, const RenderData& renderData) {
    const std::shared_ptr<Texture> source = renderData[kSource.name];
    std::shared_ptr<Texture> reference = renderData[kReference.name];
    if (!reference) reference = mLoadedReference;
    if (!source) throwError(passName(), ": channel '", kSource.name, "' is not bound");
    if (!reference)
        throwError(passName(), ": no reference: connect input '", kReference.name, "' or set property '",
                   kReferenceImagePath, "'");
    const uvec2 frameDim(source->width(), source->height());
    if (reference->width() != frameDim.x || reference->height() != frameDim.y)
        throwError(passName(), ": source is ", frameDim.x, "x", frameDim.y, " but the reference ",
                   reference == mLoadedReference ? concat("'", mReferenceImagePath, "'") : std::string("input"), " is ",
                   reference->width(), "x", reference->height());
    for (const ChannelDesc& c : kOutputChannels) {
        auto out = renderData[c.name];
        if (out && (out->width() != frameDim.x || out->height() != frameDim.y || out->format() != c.format))
            throwError(passName(), ": output '", c.name, "' must be ", frameDim.x, "x", frameDim.y, " ",
                       toString(c.format), ", got ", out->width(), "x", out->height(), " ", toString(out->format()));
    }

    if (!mMomentMean || mMomentMean->width() != frameDim.x || mMomentMean->height() != frameDim.y) {
        mMomentMean = Texture::create(mDevice, frameDim.x, frameDim.y, ResourceFormat::RGBA32Float);
        mMomentM2 = Texture::create(mDevice, frameDim.x, frameDim.y, ResourceFormat::RGBA32Float);
        reset();
    }
    const uvec2 groups((frameDim.x + kTile - 1) / kTile, (frameDim.y + kTile - 1) / kTile);
    const uint32_t partialCount = groups.x * groups.y;
    if (!mPartials || mPartials->size() < VkDeviceSize(partialCount) * sizeof(MeasureResult))
        mPartials = Buffer::create(mDevice, VkDeviceSize(partialCount) * sizeof(MeasureResult));

    DefineList defines = getValidResourceDefines(kOutputChannels, renderData);
    defines["SOURCE_FORMAT"] = floatImageFormat(source->format(), passName(), kSource.name);
    defines["REFERENCE_FORMAT"] = floatImageFormat(reference->format(), passName(), kReference.name);
    if (!mMeasurePass || defines != mMeasureDefines) {
        mMeasurePass = ComputePass::create(mDevice, kMeasureShader, defines);
        mMeasureDefines = defines;
    }
    if (!mReducePass) mReducePass = ComputePass::create(mDevice, kReduceShader);

    ++mBiasFrames;
    ComputeVars& measure = mMeasurePass->vars();
    measure.setTexture(kSource.shaderVariable, source);
    measure.setTexture(kReference.shaderVariable, reference);
    measure.setTexture("gMomentMean", mMomentMean);
    measure.setTexture("gMomentM2", mMomentM2);
    for (const ChannelDesc& c : kOutputChannels)
        if (auto out = renderData[c.name]) measure.setTexture(c.shaderVariable, out);
    measure.setBuffer("ErrorPartials", mPartials);
    measure.set("gFrameDim", frameDim);
    measure.set("gEpsilon", mEpsilon);
    measure.set("gBiasSigma", mBiasSigma);
    measure.set("gBiasFrames", mBiasFrames);
    mMeasurePass->execute(ctx, frameDim.x, frameDim.y);

    ComputeVars& reduce = mReducePass->vars();
    reduce.setBuffer("ErrorPartials", mPartials);
    reduce.setBuffer("ErrorResult", mResult);
    reduce.set("gPartialCount", partialCount);
    mReducePass->execute(ctx, kReduceGroupSize); // one workgroup
    mExecuted = true;
}

void ErrorMeasure::endFrame(RenderContext& ctx) {
    if (!mExecuted) return;
    mExecuted = false;
    const MeasureResult r = mResult->read<MeasureResult>(1)[0];
    // Means over the finite pixels; with none, NaN says "no measurement" rather than a 0 that
    // would read as a perfect match.
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double finite = double(r.finitePixels);
    const double biasFinite = double(r.biasFinitePixels);
    mStatistics = {
        {"mse", finite > 0 ? r.squaredError / finite : nan},
        {"relMSE", finite > 0 ? r.relativeSquaredError / finite : nan},
        {"mae", finite > 0 ? r.absoluteError / finite : nan},
        {"nonFinite", double(r.nonFinitePixels)},
        {"biasFrames", double(mBiasFrames)},
        {"biasMean", biasFinite > 0 ? r.biasSum / biasFinite : nan},
        {"biasWithinSigma", biasFinite > 0 ? r.biasWithinSigma / biasFinite : nan},
    };
}

PassStatistics ErrorMeasure::getStatistics() const { return mStatistics; }

} // namespace viscache

VISCACHE_REGISTER_PASS(viscache::ErrorMeasure)
