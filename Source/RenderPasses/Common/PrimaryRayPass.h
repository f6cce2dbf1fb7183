#pragma once
#include "Core/ComputeProgram.h"
#include "RenderGraph/Properties.h"
#include "RenderGraph/RenderPassHelpers.h"
#include "Scene/SceneHistory.h"
#include <map>
#include <memory>
#include <string>

namespace viscache {

/// How GBufferRT and VBufferRT shoot their camera rays (Shaders/Scene/PrimaryRay.glsl), read
/// from the pass properties both share with Falcor's G-buffer passes:
///   samplePattern  "Center" (default: every frame the same ray through the pixel centre) or
///                  "Uniform" (a random point of the pixel, new each frame, for anti-aliasing
///                  under accumulation). Falcor's "DirectX", "Halton" and "Stratified" jitter
///                  too: they are warned about and run as "Uniform".
///   seed           integer, default 0: separates independent runs when the rays jitter.
///   useDOF         Falcor's, default true: rays leave from the camera's lens where it has an
///                  aperture (Scene::setLens); false keeps the pinhole.
/// Falcor's other G-buffer options (sampleCount, useAlphaTest, adjustShadingNormals, cull,
/// forceCullMode, texLOD, useTraceRayInline, outputSize, fixedOutputSize) are read and warned
/// about where a script sets them to something other than Falcor's default.
struct PrimaryRayOptions {
    enum class SamplePattern { Center, Uniform };
    SamplePattern samplePattern = SamplePattern::Center;
    uint32_t seed = 0;
    bool useDof = true;

    static PrimaryRayOptions fromProperties(const Properties& props, const std::string& passType);
    void addToProperties(Properties& props) const;
    /// Sets the PrimaryRayParams block.
    void bind(ComputeVars& vars, uvec2 frameDim, uint64_t frameIndex) const;
};

/// A pass that shoots one camera ray per pixel and writes what it finds (GBufferRT, VBufferRT):
/// the options above, the shader `shaderFile` (which includes Scene/PrimaryRay.glsl and
/// Scene/SceneHistory.glsl and writes every channel of `outputs`), and the motion history.
class PrimaryRayPass : public RenderPass {
public:
    RenderPassReflection reflect(const CompileData& compileData) override;
    void execute(RenderContext& ctx, const RenderData& renderData) override;
    void setScene(RenderContext& ctx, const std::shared_ptr<Scene>& scene) override;
    Properties getProperties() const override;

protected:
    PrimaryRayPass(std::shared_ptr<Device> device, const Properties& props, const char* type, const char* shaderFile,
                   const ChannelList& outputs);

private:
    PrimaryRayOptions mOptions;
    const char* mShaderFile;
    const ChannelList* mOutputs;
    std::shared_ptr<Scene> mScene;
    std::shared_ptr<ComputePass> mPass;
    std::unique_ptr<SceneHistory> mHistory; ///< last frame's camera and transforms, for mvec
    std::map<ResourceFormat, std::shared_ptr<Texture>> mScratch; ///< targets of unconnected optional outputs
};

} // namespace viscache
