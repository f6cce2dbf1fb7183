#include "CopyPass.h"

namespace viscache::test {

std::shared_ptr<RenderPass> CopyPass::create(std::shared_ptr<Device> device, const Properties& props) {
    props.warnUnknownKeys(kType);
    return std::shared_ptr<RenderPass>(new CopyPass(std::move(device)));
}

RenderPassReflection CopyPass::reflect(const CompileData& compileData) {
    RenderPassReflection reflection;
    reflection.addInput("src", "texture to copy");
    reflection.addOutput("dst", "copy of src");
    return reflection;
}

void CopyPass::execute(RenderContext& ctx, const RenderData& renderData) {
    ctx.copyTexture(*renderData["src"], *renderData["dst"]);
}

} // namespace viscache::test
