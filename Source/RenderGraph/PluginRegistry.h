#pragma once
#include "RenderGraph/RenderPass.h"
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace viscache {

/// Registry of render-pass types (Falcor's PluginManager). A type that is not registered yet is
/// loaded on demand from the shared library "<Type>.so" in the plugin search path, which must
/// export `extern "C" void registerPlugin(viscache::PluginRegistry&)`. The process-wide
/// instance() is the project's only global mutable state.
class PluginRegistry {
public:
    using Factory = std::function<std::shared_ptr<RenderPass>(std::shared_ptr<Device>, const Properties&)>;
    struct PassInfo { std::string type; std::string description; Factory factory; std::string library; };

    static PluginRegistry& instance();

    /// Throws if `type` is already registered.
    void registerPass(const std::string& type, const std::string& description, Factory factory);
    bool isRegistered(const std::string& type) const;
    /// Loads the type's plugin if needed, then creates the pass; an unknown type throws naming
    /// every path searched.
    std::shared_ptr<RenderPass> createPass(const std::string& type, std::shared_ptr<Device> device,
                                           const Properties& props);
    /// Ensures `type` is registered, loading "<type>.so" if necessary.
    void loadPluginFor(const std::string& type);
    /// Loads "<libraryName>.so" from the search paths and runs its registerPlugin (a library
    /// may register several types); returns the library's path. Loading a library twice is a
    /// no-op.
    std::string loadPluginLibrary(const std::string& libraryName);
    std::vector<PassInfo> registeredPasses() const;
    /// Every pass type that createPass() can make: those registered and those whose plugin
    /// library ("<Type>.so") lies in a search path, sorted.
    std::vector<std::string> availablePassTypes() const;

    /// Directories searched for plugin libraries, in order: VISCACHE_PLUGIN_PATH entries
    /// (colon separated), then those given to addSearchPath(), then plugins/ next to the
    /// framework library.
    std::vector<std::string> searchPaths() const;
    void addSearchPath(const std::string& dir);
    /// The plugins/ directory beside libVisCacheFramework.so (Falcor's layout).
    static std::string frameworkPluginDirectory();

private:
    PluginRegistry() = default;
    /// Runs the registerPlugin entry point of a freshly opened library; throws naming it.
    void registerFromLibrary(void* handle, const std::string& libraryName, const std::string& path);

    // Recursive: a library's registerPlugin() calls registerPass() while the load holds the lock.
    mutable std::recursive_mutex mMutex;
    std::map<std::string, PassInfo> mPasses;
    std::vector<std::string> mExtraSearchPaths;
    std::string mLoadingLibrary;
    std::map<std::string, std::string> mLoadedLibraries; ///< library name -> path
    std::vector<void*> mHandles;
};

} // namespace viscache

/// Declares the plugin entry point of a pass library.
#define VISCACHE_PLUGIN_EXPORT extern "C" __attribute__((visibility("default")))

/// The whole entry point of a plugin library that holds one pass type, `PassClass` (with kType,
/// kDesc and create(device, props)): write `VISCACHE_REGISTER_PASS(viscache::MyPass)` once, after
/// the class's namespace, in the pass's .cpp.
#define VISCACHE_REGISTER_PASS(PassClass)                                                                          \
    VISCACHE_PLUGIN_EXPORT void registerPlugin(viscache::PluginRegistry& registry) {                               \
        registry.registerPass(PassClass::kType, PassClass::kDesc,                                                  \
                              [](std::shared_ptr<viscache::Device> d, const viscache::Properties& p) {            \
                                  return PassClass::create(std::move(d), p);                                      \
                              });                                                                                  \
    }
