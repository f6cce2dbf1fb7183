// How render-pass types are found: registration rules, lazy loading by type name, and error
// messages that say what was searched and what went wrong (Falcor users' most common ask).
#include "GraphTest.h"
#include "Support/ScratchDirectory.h"
#include <filesystem>
#include <fstream>

namespace viscache::test {
namespace {

::testing::AssertionResult contains(const std::string& text, const std::string& part) {
    if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "'" << text << "' does not contain '" << part << "'";
}

PluginRegistry& registry() { return PluginRegistry::instance(); }

const PluginRegistry::PassInfo& infoOf(const std::string& type) {
    static std::vector<PluginRegistry::PassInfo> passes;
    passes = registry().registeredPasses();
    for (const auto& info : passes)
        if (info.type == type) return info;
    throw Exception("type '" + type + "' is not registered");
}

TEST_F(GraphTest, UnknownTypeNamesTheTypeAndEveryPathSearched) {
    ScopedEnvironment path("VISCACHE_PLUGIN_PATH", "/nonexistent/first:/nonexistent/second");
    const std::string message = errorOf([&] { graph->createPass("Mystery", "NoSuchPassType"); });
    EXPECT_TRUE(contains(message, "RenderGraph 'TestGraph'"));
    EXPECT_TRUE(contains(message, "'Mystery'"));
    EXPECT_TRUE(contains(message, "unknown render pass type 'NoSuchPassType'"));
    EXPECT_TRUE(contains(message, "no plugin library NoSuchPassType.so in /nonexistent/first, /nonexistent/second, "));
    EXPECT_TRUE(contains(message, testPluginDirectory()));
    EXPECT_TRUE(contains(message, PluginRegistry::frameworkPluginDirectory()));
}

TEST_F(GraphTest, SearchPathsAreTheEnvironmentThenAddedThenTheFrameworkDirectory) {
    ScopedEnvironment path("VISCACHE_PLUGIN_PATH", "/env/a::/env/b");
    const std::vector<std::string> paths = registry().searchPaths();
    ASSERT_GE(paths.size(), 4u);
    EXPECT_EQ(paths[0], "/env/a");
    EXPECT_EQ(paths[1], "/env/b"); // the empty entry between the colons is skipped
    EXPECT_NE(std::find(paths.begin(), paths.end(), testPluginDirectory()), paths.end());
    EXPECT_EQ(paths.back(), PluginRegistry::frameworkPluginDirectory());
}

TEST_F(GraphTest, FrameworkPluginDirectoryIsBesideTheFrameworkLibrary) {
    namespace fs = std::filesystem;
    EXPECT_EQ(fs::path(PluginRegistry::frameworkPluginDirectory()).lexically_normal(),
              fs::path(binaryPath("bin/plugins")).lexically_normal());
}

TEST_F(GraphTest, UnregisteredTypeIsLoadedFromTheLibraryOfThatName) {
    auto pass = graph->createPass("Lazy", "LazyPass");
    EXPECT_EQ(pass->getType(), "LazyPass");
    EXPECT_EQ(pass->getName(), "Lazy");
    EXPECT_EQ(infoOf("LazyPass").library, testPluginDirectory() + "/LazyPass.so");
}

TEST_F(GraphTest, OneLibraryMayRegisterSeveralTypes) {
    const std::string library = testPluginDirectory() + "/GraphTestPasses.so";
    EXPECT_EQ(infoOf("ChannelPass").library, library);
    EXPECT_EQ(infoOf("CopyPass").library, library);
    EXPECT_EQ(registry().loadPluginLibrary("GraphTestPasses"), library); // a second load is a no-op
}

TEST_F(GraphTest, RegisteringATypeTwiceThrows) {
    auto factory = [](std::shared_ptr<Device>, const Properties&) -> std::shared_ptr<RenderPass> { return nullptr; };
    if (!registry().isRegistered("RegisteredTwice")) registry().registerPass("RegisteredTwice", "", factory);
    EXPECT_TRUE(contains(errorOf([&] { registry().registerPass("RegisteredTwice", "", factory); }),
                         "render pass type 'RegisteredTwice' is already registered"));
}

TEST_F(GraphTest, RegisteringAPluginTypeAgainNamesTheLibraryThatOwnsIt) {
    auto factory = [](std::shared_ptr<Device>, const Properties&) -> std::shared_ptr<RenderPass> { return nullptr; };
    EXPECT_TRUE(contains(errorOf([&] { registry().registerPass("ChannelPass", "", factory); }), "GraphTestPasses.so"));
}

TEST_F(GraphTest, LibraryWithoutRegisterPluginIsAnErrorNamingIt) {
    const std::string message = errorOf([&] { graph->createPass("P", "MisspelledEntryPoint"); });
    EXPECT_TRUE(contains(message, testPluginDirectory() + "/MisspelledEntryPoint.so does not export registerPlugin"));
}

TEST_F(GraphTest, LibraryThatDoesNotRegisterItsTypeIsAnError) {
    const std::string message = errorOf([&] { graph->createPass("P", "MislabeledPass"); });
    EXPECT_TRUE(contains(message, "unknown render pass type 'MislabeledPass'"));
    EXPECT_TRUE(contains(message, "MislabeledPass.so does not register it (it registers 'RenamedPass')"));
}

TEST_F(GraphTest, LibraryThatFailsToLoadReportsTheLoaderError) {
    namespace fs = std::filesystem;
    const ScratchDirectory scratch;
    const fs::path& dir = scratch.path();
    std::ofstream(dir / "CorruptPass.so") << "this text is not an ELF shared object, so dlopen must refuse it\n";
    ScopedEnvironment path("VISCACHE_PLUGIN_PATH", dir.string());
    const std::string message = errorOf([&] { graph->createPass("P", "CorruptPass"); });
    EXPECT_TRUE(contains(message, "found but could not load: " + (dir / "CorruptPass.so").string()));
    EXPECT_TRUE(contains(message, "ELF")); // dlerror(): "invalid ELF header"
}

TEST_F(GraphTest, PluginTypeMustNotBeAPath) {
    EXPECT_TRUE(contains(errorOf([&] { graph->createPass("P", "../LazyPass"); }), "not paths"));
}

} // namespace
} // namespace viscache::test
