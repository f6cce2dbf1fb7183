#pragma once
#include "RenderGraph/RenderPass.h"
#include <memory>
#include <string>

namespace viscache {

/// Tone mapping for display (Falcor's ToneMapper): exposure, a tone-mapping operator, an
/// optional clamp, and sRGB encoding. The output is display-referred and sRGB-encoded, ready
/// to be written to an 8-bit PNG without further conversion.
///
/// Non-finite input pixels are written as opaque black; negative values count as 0; alpha is 1
/// (see ToneMapper.comp for the reasons).
///
/// Properties:
///   exposure      number, EV stops in [-64, 64], default 0: the input is scaled by 2^exposure.
///                 Falcor's name, exposureCompensation, is accepted for it.
///   autoExposure  bool, default false: additionally scale so the frame's log-average
///                 luminance (finite pixels only) maps to 0.18 (Reinhard et al. 2002); computed
///                 on the GPU each frame, so it follows the image without a read-back.
///   operator      "Linear" | "Aces" (Narkowicz 2015 fit) | "Reinhard" (on luminance),
///                 default "Aces".
///   clamp         bool, default true: clamp the operator's output to [0,1] before encoding.
/// Falcor's other options are accepted, and warned about when a script sets them to other than
/// Falcor's defaults: the operators ReinhardModified, HejiHableAlu and HableUc2 (Aces is used),
/// whiteBalance and whitePoint (no white balance), exposureValue, filmSpeed, fNumber, shutter
/// and exposureMode (no physical camera exposure), whiteMaxLuminance and whiteScale (no
/// operator of ours uses them), outputSize and outputFormat.
class ToneMapper : public RenderPass {
public:
    static constexpr const char* kType = "ToneMapper";
    static constexpr const char* kDesc = "Exposure, tone-mapping operator and sRGB encoding for display";

    enum class Operator : uint32_t { Linear = 0, Aces = 1, Reinhard = 2 }; // values match ToneMapper.comp

    static std::shared_ptr<ToneMapper> create(std::shared_ptr<Device> device, const Properties& props);
    void setProperties(const Properties& props) override { remakeFrom<ToneMapper>(props); }

    RenderPassReflection reflect(const CompileData& compileData) override;
    void execute(RenderContext& ctx, const RenderData& renderData) override;
    Properties getProperties() const override;

    // Inline: callable by code that got the pass from the plugin registry (which cannot link
    // against the plugin library).
    float getExposure() const { return mExposure; }
    bool getAutoExposure() const { return mAutoExposure; }
    Operator getOperator() const { return mOperator; }
    bool getClamp() const { return mClamp; }

    static const char* toString(Operator op);
    /// Throws naming the text and the valid names.
    static Operator parseOperator(const std::string& name);

private:
    ToneMapper(std::shared_ptr<Device> device, const Properties& props);
    void preparePrograms(ResourceFormat inputFormat);

    float mExposure = 0.0f;
    bool mAutoExposure = false;
    Operator mOperator = Operator::Aces;
    bool mClamp = true;

    std::shared_ptr<ComputePass> mToneMapPass;
    std::shared_ptr<ComputePass> mLuminancePass;
    std::shared_ptr<ComputePass> mReducePass;
    ResourceFormat mProgramInputFormat = ResourceFormat::RGBA32Float;
    /// Auto exposure: per-workgroup (sum of log luminance, pixel count), and the resulting scale.
    std::shared_ptr<Texture> mPartials;
    std::shared_ptr<Texture> mExposureScale;
};

} // namespace viscache
