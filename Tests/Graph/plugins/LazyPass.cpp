// A plugin named after its only type, so createPass("LazyPass") finds it without any explicit
// load: the path every real pass takes.
#include "RenderGraph/PluginRegistry.h"

namespace viscache::test {

class LazyPass : public RenderPass {
public:
    static std::shared_ptr<RenderPass> create(std::shared_ptr<Device> device, const Properties& props) {
        props.warnUnknownKeys("LazyPass");
        return std::shared_ptr<RenderPass>(new LazyPass(std::move(device)));
    }
    RenderPassReflection reflect(const CompileData&) override {
        RenderPassReflection reflection;
        reflection.addOutput("out", "cleared to 1");
        return reflection;
    }
    void execute(RenderContext& ctx, const RenderData& renderData) override {
        ctx.clearTexture(*renderData["out"], vec4(1.0f));
    }

private:
    explicit LazyPass(std::shared_ptr<Device> device) : RenderPass(std::move(device)) {}
};

} // namespace viscache::test

VISCACHE_PLUGIN_EXPORT void registerPlugin(viscache::PluginRegistry& registry) {
    registry.registerPass("LazyPass", "Test pass loaded on first use", viscache::test::LazyPass::create);
}
