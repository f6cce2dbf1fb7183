// Models a pass renamed in code but not in its build target: MislabeledPass.so registers the
// type "RenamedPass". Asking for "MislabeledPass" must fail saying what the library registers.
#include "RenderGraph/PluginRegistry.h"

namespace viscache::test {

class RenamedPass : public RenderPass {
public:
    static std::shared_ptr<RenderPass> create(std::shared_ptr<Device> device, const Properties&) {
        return std::shared_ptr<RenderPass>(new RenamedPass(std::move(device)));
    }
    RenderPassReflection reflect(const CompileData&) override {
        RenderPassReflection reflection;
        reflection.addOutput("out", "cleared to 0");
        return reflection;
    }
    void execute(RenderContext& ctx, const RenderData& renderData) override {
        ctx.clearTexture(*renderData["out"], vec4(0.0f));
    }

private:
    explicit RenamedPass(std::shared_ptr<Device> device) : RenderPass(std::move(device)) {}
};

} // namespace viscache::test

VISCACHE_PLUGIN_EXPORT void registerPlugin(viscache::PluginRegistry& registry) {
    registry.registerPass("RenamedPass", "Registered by MislabeledPass.so", viscache::test::RenamedPass::create);
}
