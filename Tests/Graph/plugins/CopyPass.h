#pragma once
#include "RenderGraph/RenderPass.h"

namespace viscache::test {

/// Copies its input to its output: proves that an edge hands the producer's texture to the
/// consumer (the copy reads exactly what the upstream pass wrote).
class CopyPass : public RenderPass {
public:
    static constexpr const char* kType = "CopyPass";
    static constexpr const char* kDescription = "Test pass copying src to dst";

    static std::shared_ptr<RenderPass> create(std::shared_ptr<Device> device, const Properties& props);

    RenderPassReflection reflect(const CompileData& compileData) override;
    void execute(RenderContext& ctx, const RenderData& renderData) override;

private:
    explicit CopyPass(std::shared_ptr<Device> device) : RenderPass(std::move(device)) {}
};

} // namespace viscache::test
