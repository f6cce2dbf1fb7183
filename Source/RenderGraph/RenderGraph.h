#pragma once
#include "RenderGraph/PluginRegistry.h"
#include "RenderGraph/RenderPass.h"
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace viscache {

/// Falcor's TextureChannelFlags: which channels of a marked output a capture writes. Captures
/// take one channel (Red, Green, Blue, Alpha), RGB or RGBA, as Falcor's frame capture does.
enum class TextureChannelFlags : uint32_t { None = 0, Red = 1, Green = 2, Blue = 4, Alpha = 8, RGB = 7, RGBA = 15 };

/// A graph of render passes (Falcor's RenderGraph). Data edges "A.out" -> "B.in" connect
/// channels; execution edges "A" -> "B" only order passes. Compilation keeps the passes that
/// feed a marked output (or are joined to those by execution edges), orders them
/// topologically, allocates one texture per output field, and calls reflect/compile.
class RenderGraph {
public:
    static std::shared_ptr<RenderGraph> create(std::shared_ptr<Device> device, const std::string& name = "RenderGraph");
    ~RenderGraph();
    RenderGraph(const RenderGraph&) = delete;
    RenderGraph& operator=(const RenderGraph&) = delete;

    const std::string& getName() const { return mName; }

    /// Creates a pass through the PluginRegistry. Throws on a duplicate name or unknown type.
    std::shared_ptr<RenderPass> createPass(const std::string& passName, const std::string& passType,
                                           const Properties& props = {});
    /// Adds a pass made by PluginRegistry::createPass (Falcor's createPass + addPass). Throws on
    /// a duplicate or malformed name, a pass of another device, and a pass already in a graph.
    void addPass(const std::shared_ptr<RenderPass>& pass, const std::string& passName);
    void removePass(const std::string& passName);
    /// Falcor's updatePass: replaces the pass with a new one of its type made from `props`,
    /// keeping its name, edges and marked outputs. Throws, leaving the graph as it was, when
    /// the new pass cannot be made or no longer has a field an edge uses.
    void updatePass(const std::string& passName, const Properties& props);
    std::shared_ptr<RenderPass> getPass(const std::string& passName) const;
    std::vector<std::string> getPassNames() const;

    /// "A.out" -> "B.in" (data) or "A" -> "B" (execution). Throws on unknown passes/fields, on a
    /// second edge into one input, and on an edge that would close a cycle.
    void addEdge(const std::string& src, const std::string& dst);
    void removeEdge(const std::string& src, const std::string& dst);

    /// Marks "Pass.field" as an output; marking it again with another mask adds the mask (Falcor:
    /// one output, captured once per mask). Throws on an unknown field or a mask other than one
    /// channel, RGB or RGBA.
    void markOutput(const std::string& name, TextureChannelFlags mask = TextureChannelFlags::RGB);
    /// Unmarks the output with all its masks.
    void unmarkOutput(const std::string& name);
    std::vector<std::string> getOutputs() const;
    /// The masks a marked output was marked with, in the order they were first given.
    std::vector<TextureChannelFlags> getOutputMasks(const std::string& name) const;
    /// Every output field of the passes the last compile kept, marked or not (what Falcor's
    /// captureAllOutputs writes); empty before the first compile.
    std::vector<std::string> getAvailableOutputs() const;

    void setScene(RenderContext& ctx, const std::shared_ptr<Scene>& scene);
    std::shared_ptr<Scene> getScene() const { return mScene; }
    /// Changes the frame size; the next execute recompiles.
    void onResize(uvec2 frameDims);
    uvec2 getFrameDims() const { return mFrameDims; }

    /// Validates and compiles; throws with a message naming the pass/field at fault
    /// (missing required input, no output marked, ...).
    void compile(RenderContext& ctx);
    /// Compiles if needed, then records every pass in order (timed per pass as "<passName>").
    void execute(RenderContext& ctx);
    /// After the frame's submission completed: lets passes read back statistics.
    void endFrame(RenderContext& ctx);

    /// The texture behind a marked output "Pass.field" (valid after execute). Any output field
    /// of a pass that was kept can be read this way, which helps when debugging a graph.
    std::shared_ptr<Texture> getOutput(const std::string& name) const;
    const std::vector<std::string>& getExecutionOrder() const { return mExecutionOrder; }
    Dictionary& getDictionary() { return mDictionary; }
    uint64_t getFrameIndex() const { return mFrameIndex; }
    /// The statistics of every kept pass that reports any, by pass name.
    std::map<std::string, PassStatistics> getStatistics() const;

private:
    RenderGraph(std::shared_ptr<Device> device, std::string name) : mDevice(std::move(device)), mName(std::move(name)) {}
    struct DataEdge { std::string srcPass, srcField, dstPass, dstField; };
    struct PassEntry { std::shared_ptr<RenderPass> pass; RenderPassReflection reflection; };

    /// Prefixes every error with the graph's name, so a script with several graphs says which.
    template <typename... Args> [[noreturn]] void fail(const Args&... args) const;
    PassEntry& findPass(const std::string& passName, const char* what);
    const PassEntry& findPass(const std::string& passName, const char* what) const;
    /// Splits "Pass.field" (field empty for a bare "Pass"); throws naming `text` if malformed.
    std::pair<std::string, std::string> splitName(const std::string& text, bool requireField) const;
    /// Reflects `passName` as an edge or output is added (Falcor: with the frame size only).
    const RenderPassReflection& reflectForEditing(const std::string& passName);
    /// Stores and returns the pass's reflect(data); throws naming the pass if reflect does.
    const RenderPassReflection& reflectPass(const std::string& passName, const CompileData& data);
    /// Hands mScene to one pass; throws naming the pass if it rejects the scene.
    void setPassScene(RenderContext& ctx, const std::string& passName);

    // The steps of compile(), in the order it takes them.
    void giveSceneToAwaitingPasses(RenderContext& ctx);
    /// The passes the marked outputs depend on: the ones that are kept.
    std::set<std::string> passesFeedingOutputs() const;
    /// `kept` ordered so that every pass comes after its predecessors.
    std::vector<std::string> sortTopologically(const std::set<std::string>& kept) const;
    /// Reflects every pass of `order` with its connections; returns what each was told.
    std::map<std::string, CompileData> reflectWithConnections(const std::vector<std::string>& order);
    /// The frame size and the formats of the outputs connected to the pass's inputs.
    CompileData connectionsInto(const std::string& passName) const;
    /// Every edge into the pass still ends at an input of its format; every required input has one.
    void checkConnectionsInto(const std::string& passName) const;
    void checkMarkedOutputs() const;
    /// Fills mResources and mPassResources for the passes of `order`.
    void allocateResources(const std::vector<std::string>& order);
    std::shared_ptr<Texture> createTexture(const std::string& resourceName, const RenderPassReflection::Field& field) const;
    void compilePasses(RenderContext& ctx, const std::vector<std::string>& order,
                       const std::map<std::string, CompileData>& compileData);
    /// The passes a pass depends on (data and execution edges combined).
    std::vector<std::string> predecessors(const std::string& passName) const;
    /// A path of edges from `from` to `to` (both included), empty if there is none.
    std::vector<std::string> findPath(const std::string& from, const std::string& to) const;
    void throwIfCycle(const std::string& srcPass, const std::string& dstPass, const std::string& edgeText) const;
    const DataEdge* findIncomingEdge(const std::string& dstPass, const std::string& dstField) const;
    void invalidate();
    bool needsCompile();

    std::shared_ptr<Device> mDevice;
    std::string mName;
    std::map<std::string, PassEntry> mPasses;
    std::vector<std::string> mPassOrderOfCreation;
    std::vector<DataEdge> mDataEdges;
    std::set<std::pair<std::string, std::string>> mExecutionEdges;
    std::vector<std::string> mOutputs;
    std::map<std::string, std::vector<TextureChannelFlags>> mOutputMasks; ///< per marked output
    std::shared_ptr<Scene> mScene;
    /// Passes added after setScene(): they receive the scene at the next compile, which is the
    /// first point where a RenderContext is at hand.
    std::set<std::string> mPassesAwaitingScene;
    uvec2 mFrameDims{0, 0};
    bool mCompiled = false;
    std::vector<std::string> mExecutionOrder;
    std::map<std::string, std::shared_ptr<Texture>> mResources; ///< "Pass.field" -> texture
    /// Per pass: field name -> texture, the RenderData handed to execute().
    std::map<std::string, std::map<std::string, std::shared_ptr<Texture>>> mPassResources;
    Dictionary mDictionary;
    uint64_t mFrameIndex = 0;
};

} // namespace viscache
