#include "RenderGraph/PluginRegistry.h"
#include "Core/Log.h"
#include <dlfcn.h>
#include <cstdlib>
#include <filesystem>
#include <set>

namespace viscache {
namespace {

using RegisterPluginFunction = void (*)(PluginRegistry&);

// dladdr() needs an address inside this library to tell where the library itself lives.
void frameworkAnchor() {}

std::string joinComma(const std::vector<std::string>& items) {
    std::string joined;
    for (const std::string& item : items) joined += (joined.empty() ? "" : ", ") + item;
    return joined;
}

} // namespace

PluginRegistry& PluginRegistry::instance() {
    static PluginRegistry registry;
    return registry;
}

void PluginRegistry::registerPass(const std::string& type, const std::string& description, Factory factory) {
    std::lock_guard<std::recursive_mutex> lock(mMutex);
    if (type.empty()) throwError("cannot register a render pass type with an empty name");
    if (!factory) throwError("render pass type '", type, "' registered without a factory");
    auto existing = mPasses.find(type);
    if (existing != mPasses.end()) {
        // Two libraries defining one type would make createPass() depend on load order.
        const std::string& by = existing->second.library;
        throwError("render pass type '", type, "' is already registered",
                   by.empty() ? std::string() : concat(" (by ", by, ")"),
                   mLoadingLibrary.empty() ? std::string() : concat("; registered again by ", mLoadingLibrary));
    }
    mPasses[type] = PassInfo{type, description, std::move(factory), mLoadingLibrary};
}

bool PluginRegistry::isRegistered(const std::string& type) const {
    std::lock_guard<std::recursive_mutex> lock(mMutex);
    return mPasses.count(type) != 0;
}

std::shared_ptr<RenderPass> PluginRegistry::createPass(const std::string& type, std::shared_ptr<Device> device,
                                                       const Properties& props) {
    Factory factory;
    {
        std::lock_guard<std::recursive_mutex> lock(mMutex);
        loadPluginFor(type);
        factory = mPasses.at(type).factory;
    }
    std::shared_ptr<RenderPass> pass = factory(std::move(device), props);
    if (!pass) throwError("the factory of render pass type '", type, "' returned no pass");
    pass->setType(type);
    return pass;
}

void PluginRegistry::loadPluginFor(const std::string& type) {
    std::lock_guard<std::recursive_mutex> lock(mMutex);
    if (mPasses.count(type)) return;
    // The type doubles as a file name; a path in it would escape the search directories.
    if (type.empty() || type.find('/') != std::string::npos)
        throwError("invalid render pass type '", type, "': types are plugin library names, not paths");
    std::string path;
    try {
        path = loadPluginLibrary(type);
    } catch (const Exception& e) {
        // A Falcor script may name a Falcor pass this renderer does not have (PathTracer,
        // GBufferRaster, DLSS, ...): say which types there are.
        std::vector<std::string> available;
        for (const std::string& name : availablePassTypes()) available.push_back("'" + name + "'");
        throwError("unknown render pass type '", type, "'; the pass types are ", joinComma(available), " (", e.what(), ")");
    }
    if (!mPasses.count(type)) {
        std::vector<std::string> types;
        for (const auto& [name, info] : mPasses)
            if (info.library == path) types.push_back("'" + name + "'");
        throwError("unknown render pass type '", type, "': plugin library ", path, " does not register it",
                   types.empty() ? std::string(" (it registers no type)") : " (it registers " + joinComma(types) + ")");
    }
}

std::string PluginRegistry::loadPluginLibrary(const std::string& libraryName) {
    std::lock_guard<std::recursive_mutex> lock(mMutex);
    auto loaded = mLoadedLibraries.find(libraryName);
    if (loaded != mLoadedLibraries.end()) return loaded->second;

    const std::string fileName = libraryName + ".so";
    const std::vector<std::string> paths = searchPaths();
    std::vector<std::string> loadFailures;
    for (const std::string& dir : paths) {
        const std::string candidate = (std::filesystem::path(dir) / fileName).string();
        std::error_code ec;
        if (!std::filesystem::is_regular_file(candidate, ec)) continue;
        // RTLD_NOW: an unresolved symbol fails here, with dlerror() naming it, not mid-frame.
        void* handle = dlopen(candidate.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!handle) {
            const char* error = dlerror();
            loadFailures.push_back(concat(candidate, " (", error ? error : "unknown dlopen error", ")"));
            continue;
        }
        if (!loadFailures.empty())
            logWarning("plugin ", fileName, ": skipped ", joinComma(loadFailures), ", loaded ", candidate);
        registerFromLibrary(handle, libraryName, candidate);
        return candidate;
    }
    std::string message = concat("no plugin library ", fileName, " in ",
                                 paths.empty() ? std::string("(no directories)") : joinComma(paths),
                                 " (searched VISCACHE_PLUGIN_PATH, addSearchPath() directories and the "
                                 "framework's plugins/ directory)");
    if (!loadFailures.empty()) message += "; found but could not load: " + joinComma(loadFailures);
    throw Exception(message);
}

void PluginRegistry::registerFromLibrary(void* handle, const std::string& libraryName, const std::string& path) {
    dlerror(); // clear a stale error so the one read below belongs to this dlsym
    auto entry = reinterpret_cast<RegisterPluginFunction>(dlsym(handle, "registerPlugin"));
    if (!entry) {
        // Copied before dlclose(): glibc frees the dlerror() string at the next dl* call.
        const char* dlError = dlerror();
        const std::string error = dlError ? concat(": ", dlError) : std::string();
        dlclose(handle);
        throwError("plugin library ", path, " does not export registerPlugin (declare it as "
                   "VISCACHE_PLUGIN_EXPORT void registerPlugin(viscache::PluginRegistry&))", error);
    }
    // From here on the library stays loaded for the life of the process: the factories it
    // registers, and the passes they create, run its code. It counts as loaded even if its
    // registerPlugin throws half way, so a retry cannot double-register the types it did add.
    mHandles.push_back(handle);
    mLoadedLibraries[libraryName] = path;
    mLoadingLibrary = path;
    try {
        entry(*this);
    } catch (const std::exception& e) {
        mLoadingLibrary.clear();
        throwError("plugin library ", path, ": registerPlugin failed: ", e.what());
    }
    mLoadingLibrary.clear();
}

std::vector<PluginRegistry::PassInfo> PluginRegistry::registeredPasses() const {
    std::lock_guard<std::recursive_mutex> lock(mMutex);
    std::vector<PassInfo> passes;
    for (const auto& [type, info] : mPasses) passes.push_back(info);
    return passes;
}

std::vector<std::string> PluginRegistry::availablePassTypes() const {
    std::lock_guard<std::recursive_mutex> lock(mMutex);
    std::set<std::string> types;
    for (const auto& [name, info] : mPasses) types.insert(name);
    for (const std::string& dir : searchPaths()) {
        std::error_code ec;
        for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
            if (it->path().extension() == ".so" && it->is_regular_file(ec)) types.insert(it->path().stem().string());
    }
    return {types.begin(), types.end()};
}

std::vector<std::string> PluginRegistry::searchPaths() const {
    std::lock_guard<std::recursive_mutex> lock(mMutex);
    std::vector<std::string> paths;
    auto addUnique = [&](const std::string& dir) {
        if (dir.empty()) return;
        for (const std::string& p : paths)
            if (p == dir) return;
        paths.push_back(dir);
    };
    // Read on every call, not cached: a script or test may set the variable after start-up.
    if (const char* env = std::getenv("VISCACHE_PLUGIN_PATH")) {
        std::string list = env;
        size_t start = 0;
        while (start <= list.size()) {
            size_t end = list.find(':', start);
            if (end == std::string::npos) end = list.size();
            addUnique(list.substr(start, end - start));
            start = end + 1;
        }
    }
    for (const std::string& dir : mExtraSearchPaths) addUnique(dir);
    addUnique(frameworkPluginDirectory());
    return paths;
}

void PluginRegistry::addSearchPath(const std::string& dir) {
    std::lock_guard<std::recursive_mutex> lock(mMutex);
    if (dir.empty()) throwError("addSearchPath: the directory must not be empty");
    for (const std::string& existing : mExtraSearchPaths)
        if (existing == dir) return;
    mExtraSearchPaths.push_back(dir);
}

std::string PluginRegistry::frameworkPluginDirectory() {
    Dl_info info{};
    if (!dladdr(reinterpret_cast<void*>(&frameworkAnchor), &info) || !info.dli_fname) return {};
    std::error_code ec;
    std::filesystem::path library = std::filesystem::absolute(info.dli_fname, ec);
    if (ec) library = info.dli_fname;
    return (library.parent_path() / "plugins").lexically_normal().string();
}

} // namespace viscache
