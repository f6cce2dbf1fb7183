// Models the commonest plugin build mistake: the entry point exists but under another name
// ("registerPlugins"), so the registry must refuse the library and name the symbol it wanted.
#include "RenderGraph/PluginRegistry.h"

VISCACHE_PLUGIN_EXPORT void registerPlugins(viscache::PluginRegistry& registry) {
    throw viscache::Exception("registerPlugins must never be called: the registry looks for registerPlugin");
}
