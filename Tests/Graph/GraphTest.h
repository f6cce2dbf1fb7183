#pragma once
// Shared by the graph tests: a validated lavapipe device (GpuTest) plus the test pass library
// (ChannelPass, CopyPass) loaded from the build tree, and functions that build graphs tersely.
#include "RenderGraph/RenderGraph.h"
#include "Support/GpuTest.h"
#include <cstdlib>
#include <optional>

namespace viscache::test {

/// Where Tests/Graph/plugins/CMakeLists.txt puts the test plugin libraries.
inline std::string testPluginDirectory() { return binaryPath("Tests/plugins"); }

class GraphTest : public GpuTest {
protected:
    void SetUp() override {
        GpuTest::SetUp();
        PluginRegistry::instance().addSearchPath(testPluginDirectory());
        PluginRegistry::instance().loadPluginLibrary("GraphTestPasses");
        graph = RenderGraph::create(device, "TestGraph");
        graph->onResize({8, 4});
    }

    /// Adds a ChannelPass named `name`; `properties` is JSON, e.g. R"({"outputs": ["out"]})".
    std::shared_ptr<RenderPass> channelPass(const std::string& name, const std::string& properties) {
        return graph->createPass(name, "ChannelPass", Properties(Properties::json::parse(properties)));
    }

    /// One frame as the runner does it: record, submit (waits), then let passes read back.
    void renderFrame() {
        ctx->begin();
        graph->execute(*ctx);
        ctx->submit();
        graph->endFrame(*ctx);
    }

    double statistic(const std::string& passName, const std::string& counter) {
        return graph->getPass(passName)->getStatistics().at(counter);
    }

    std::shared_ptr<RenderGraph> graph;
};

/// Sets an environment variable for one scope, restoring what was there before.
class ScopedEnvironment {
public:
    ScopedEnvironment(const char* name, const std::string& value) : mName(name) {
        if (const char* old = std::getenv(name)) mOld = old;
        setenv(name, value.c_str(), 1);
    }
    ~ScopedEnvironment() {
        if (mOld) setenv(mName, mOld->c_str(), 1);
        else unsetenv(mName);
    }

private:
    const char* mName;
    std::optional<std::string> mOld;
};

/// The message of the viscache::Exception that `action` throws; fails the test if it throws none.
template <typename Action> std::string errorOf(Action&& action) {
    try {
        action();
    } catch (const Exception& e) {
        return e.what();
    }
    ADD_FAILURE() << "expected a viscache::Exception, none was thrown";
    return {};
}

} // namespace viscache::test
