#pragma once
#include "RenderGraph/RenderPassHelpers.h"
#include <map>
#include <memory>

namespace viscache {

/// Ray-traced G-buffer (Falcor's GBufferRT): one primary ray per pixel with a ray query in a
/// compute shader, writing the surface the pixel sees. The optional `mvec` output is the
/// screen-space motion (pixels, previous-frame position - current sample position) from the
/// camera and instance transforms of the previous frame, which the pass keeps on the GPU.
///
/// Properties:
///   samplePattern  "Center" (default: deterministic, every frame the same) or "Uniform"
///                  (a random sub-pixel offset per frame, for anti-aliasing under accumulation).
///   seed           integer, default 0: separates independent runs when samplePattern is Uniform.
class GBufferRT : public RenderPass {
public:
    static constexpr const char* kType = "GBufferRT";
    static constexpr const char* kDesc = "Ray-traced G-buffer (position, normals, material, view vector, depth)";

    static std::shared_ptr<GBufferRT> create(std::shared_ptr<Device> device, const Properties& props);

    RenderPassReflection reflect(const CompileData& compileData) override;
    void execute(RenderContext& ctx, const RenderData& renderData) override;
    void setScene(RenderContext& ctx, const std::shared_ptr<Scene>& scene) override;
    Properties getProperties() const override;

private:
    GBufferRT(std::shared_ptr<Device> device, const Properties& props);
    /// Records this frame's camera and instance transforms as the next frame's "previous".
    void saveHistory(RenderContext& ctx);
    enum class SamplePattern { Center, Uniform };
    SamplePattern mSamplePattern = SamplePattern::Center;
    uint32_t mSeed = 0;
    std::shared_ptr<Scene> mScene;
    std::shared_ptr<ComputePass> mPass;
    std::shared_ptr<ComputePass> mSaveHistoryPass;
    std::shared_ptr<Buffer> mHistory;  ///< GBufferHistory: last frame's camera and transforms
    uint32_t mHistoryInstanceCapacity = 0;
    bool mHistoryValid = false;
    std::map<ResourceFormat, std::shared_ptr<Texture>> mScratch; ///< targets of unconnected optional outputs
};

} // namespace viscache
