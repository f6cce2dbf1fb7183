#pragma once
#include "RenderGraph/RenderPass.h"
#include <vector>

namespace viscache::test {

/// A pass whose channels come from its properties, so each graph test builds exactly the
/// topology it specifies. It clears its outputs to `clearValue`, appends its name to the
/// dictionary's "executionLog", counts frames since the last compile in the dictionary under
/// "<name>.frames", and reports how often each hook ran through getStatistics().
class ChannelPass : public RenderPass {
public:
    static constexpr const char* kType = "ChannelPass";
    static constexpr const char* kDescription = "Test pass with channels declared by its properties";

    static std::shared_ptr<RenderPass> create(std::shared_ptr<Device> device, const Properties& props);

    RenderPassReflection reflect(const CompileData& compileData) override;
    void compile(RenderContext& ctx, const CompileData& compileData) override;
    void execute(RenderContext& ctx, const RenderData& renderData) override;
    void setScene(RenderContext& ctx, const std::shared_ptr<Scene>& scene) override;
    void endFrame(RenderContext& ctx) override;
    Properties getProperties() const override;
    PassStatistics getStatistics() const override { return mStatistics; }

private:
    ChannelPass(std::shared_ptr<Device> device, const Properties& props);

    std::vector<std::string> mInputs, mOptionalInputs, mOutputs, mInputOutputs, mInternals;
    float mClearValue = 1.0f;
    ResourceFormat mFormat = ResourceFormat::RGBA32Float;
    int64_t mRequestRecompileAtFrame = -1;
    PassStatistics mStatistics;
};

} // namespace viscache::test
