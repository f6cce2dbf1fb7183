#pragma once
#include "RenderGraph/Dictionary.h"
#include "RenderGraph/Properties.h"
#include "RenderGraph/RenderPassReflection.h"
#include "Core/RenderContext.h"
#include <map>
#include <memory>
#include <string>

namespace viscache {

class Scene;

/// What reflect() and compile() are told about the graph around the pass.
struct CompileData {
    uvec2 defaultTextureDims{0, 0};
    /// For each input field name that has an edge: the format of the connected output.
    std::map<std::string, ResourceFormat> connectedInputs;
};

/// The resources of one execution (Falcor's RenderData): textures by field name, the graph's
/// shared dictionary, and the frame's size and index.
class RenderData {
public:
    RenderData(std::map<std::string, std::shared_ptr<Texture>> resources, Dictionary& dictionary, uvec2 frameDims,
               uint64_t frameIndex)
        : mResources(std::move(resources)), mDictionary(dictionary), mFrameDims(frameDims), mFrameIndex(frameIndex) {}
    /// The texture of a field, or nullptr if an optional input is not connected.
    std::shared_ptr<Texture> operator[](const std::string& name) const {
        auto it = mResources.find(name);
        return it == mResources.end() ? nullptr : it->second;
    }
    Dictionary& getDictionary() const { return mDictionary; }
    uvec2 getDefaultTextureDims() const { return mFrameDims; }
    uint64_t getFrameIndex() const { return mFrameIndex; }

private:
    std::map<std::string, std::shared_ptr<Texture>> mResources;
    Dictionary& mDictionary;
    uvec2 mFrameDims;
    uint64_t mFrameIndex;
};

/// Counters a pass reports to the runner after each frame (e.g. "shadowRays").
using PassStatistics = std::map<std::string, double>;

/// A render pass (Falcor's RenderPass). Created only through the plugin registry from
/// (device, Properties); reflect() declares channels, compile() prepares for a given set of
/// connections (and may throw), execute() records the frame's work.
class RenderPass {
public:
    virtual ~RenderPass() = default;
    const std::string& getType() const { return mType; }
    const std::string& getName() const { return mName; }
    void setName(const std::string& name) { mName = name; }
    void setType(const std::string& type) { mType = type; }
    const std::shared_ptr<Device>& getDevice() const { return mDevice; }
    /// The graph the pass belongs to (empty while it belongs to none): a pass is in one graph
    /// at a time, since the graph names it and owns its channels.
    const std::string& getOwnerGraph() const { return mOwnerGraph; }
    void setOwnerGraph(const std::string& graph) { mOwnerGraph = graph; }

    virtual RenderPassReflection reflect(const CompileData& compileData) = 0;
    virtual void compile(RenderContext& ctx, const CompileData& compileData) {}
    virtual void execute(RenderContext& ctx, const RenderData& renderData) = 0;
    virtual void setScene(RenderContext& ctx, const std::shared_ptr<Scene>& scene) {}
    virtual Properties getProperties() const { return {}; }
    /// Called after the frame was submitted and completed (read-backs are safe here).
    virtual void endFrame(RenderContext& ctx) {}
    virtual PassStatistics getStatistics() const { return {}; }

    /// Changes the properties in place (Python's `pass.properties = {...}`): the pass becomes
    /// what its type makes from `props`, keeping its name and graph, and the graph gives it the
    /// scene again and recompiles before the next frame. Invalid properties throw and change
    /// nothing. A pass type that does not support it throws saying so.
    virtual void setProperties(const Properties& props);
    /// Asks the graph to reflect and compile again before the next execute (I/O changed).
    void requestRecompile() { mRecompileRequested = true; }
    bool consumeRecompileRequest() { bool r = mRecompileRequested; mRecompileRequested = false; return r; }
    /// Asks the graph to call setScene() again before the next execute (the pass was remade).
    bool consumeSceneRequest() { bool r = mSceneRequested; mSceneRequested = false; return r; }

protected:
    explicit RenderPass(std::shared_ptr<Device> device) : mDevice(std::move(device)) {}
    /// setProperties() for a pass type `Pass` with a create(device, props): the fresh pass is
    /// made first (so invalid properties leave this one as it was), then moved into this one.
    template <typename Pass> void remakeFrom(const Properties& props) {
        std::shared_ptr<Pass> fresh = Pass::create(mDevice, props);
        const std::string type = mType, name = mName, owner = mOwnerGraph;
        static_cast<Pass&>(*this) = std::move(*fresh);
        mType = type;
        mName = name;
        mOwnerGraph = owner;
        mSceneRequested = true;
        mRecompileRequested = true;
    }
    std::shared_ptr<Device> mDevice;

private:
    std::string mType;
    std::string mName;
    std::string mOwnerGraph;
    bool mRecompileRequested = false;
    bool mSceneRequested = false;
};

} // namespace viscache
