// Entry point of the test pass library: one library registering several types, which the
// registry must accept (Falcor's PluginManager allows it too).
#include "ChannelPass.h"
#include "CopyPass.h"
#include "RenderGraph/PluginRegistry.h"

using namespace viscache;

VISCACHE_PLUGIN_EXPORT void registerPlugin(PluginRegistry& registry) {
    registry.registerPass(test::ChannelPass::kType, test::ChannelPass::kDescription, test::ChannelPass::create);
    registry.registerPass(test::CopyPass::kType, test::CopyPass::kDescription, test::CopyPass::create);
}
