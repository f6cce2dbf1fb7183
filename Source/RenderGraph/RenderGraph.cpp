#include "RenderGraph/RenderGraph.h"
#include "Core/Log.h"
#include <algorithm>
#include <deque>

namespace viscache {
namespace {

const char* kindName(RenderPassReflection::Kind kind) {
    switch (kind) {
    case RenderPassReflection::Kind::Input: return "input";
    case RenderPassReflection::Kind::Output: return "output";
    case RenderPassReflection::Kind::InputOutput: return "input/output";
    case RenderPassReflection::Kind::Internal: return "internal";
    }
    return "field";
}

/// "(its fields: color (output), depth (input))": lets an error about a typo show the choices.
std::string describeFields(const RenderPassReflection& reflection) {
    std::string list;
    for (const auto& field : reflection.fields())
        list += concat(list.empty() ? "" : ", ", field.name, " (", kindName(field.kind), ")");
    return list.empty() ? std::string("(it declares no fields)") : "(its fields: " + list + ")";
}

/// Falcor's frame capture writes one channel, RGB or RGBA; it skips other masks, which here are
/// refused where they are given instead.
bool isCapturableMask(TextureChannelFlags mask) {
    switch (mask) {
    case TextureChannelFlags::Red:
    case TextureChannelFlags::Green:
    case TextureChannelFlags::Blue:
    case TextureChannelFlags::Alpha:
    case TextureChannelFlags::RGB:
    case TextureChannelFlags::RGBA: return true;
    default: return false;
    }
}

std::string joinArrow(const std::vector<std::string>& passes) {
    std::string joined;
    for (const std::string& pass : passes) joined += (joined.empty() ? "" : " -> ") + pass;
    return joined;
}

} // namespace

template <typename... Args> void RenderGraph::fail(const Args&... args) const {
    throwError("RenderGraph '", mName, "': ", args...);
}

std::shared_ptr<RenderGraph> RenderGraph::create(std::shared_ptr<Device> device, const std::string& name) {
    if (!device) throwError("RenderGraph '", name, "': a device is required");
    return std::shared_ptr<RenderGraph>(new RenderGraph(std::move(device), name));
}

// ---- Editing ---------------------------------------------------------------------------------

std::shared_ptr<RenderPass> RenderGraph::createPass(const std::string& passName, const std::string& passType,
                                                    const Properties& props) {
    // Checked before the pass is constructed: a duplicate name should not cost a plugin load.
    if (mPasses.count(passName)) fail("a pass named '", passName, "' already exists");
    std::shared_ptr<RenderPass> pass;
    try {
        pass = PluginRegistry::instance().createPass(passType, mDevice, props);
    } catch (const std::exception& e) {
        fail("cannot create pass '", passName, "' of type '", passType, "': ", e.what());
    }
    addPass(pass, passName);
    return pass;
}

RenderGraph::~RenderGraph() {
    // Passes that outlive the graph (a script still holds them) may join another one.
    for (auto& [name, entry] : mPasses) entry.pass->setOwnerGraph({});
}

void RenderGraph::addPass(const std::shared_ptr<RenderPass>& pass, const std::string& passName) {
    if (!pass) fail("addPass('", passName, "'): the pass is null");
    if (!pass->getOwnerGraph().empty())
        fail("addPass('", passName, "'): the pass of type '", pass->getType(), "' is already in graph '",
             pass->getOwnerGraph(), "' as '", pass->getName(), "'; create another pass with createPass()");
    if (pass->getDevice() != mDevice)
        fail("addPass('", passName, "'): the pass was created on another device than the graph's");
    // Pass names are the left half of "Pass.field" and the GPU timer names.
    if (passName.empty() || passName.find('.') != std::string::npos)
        fail("invalid pass name '", passName, "': it must be non-empty and contain no '.'");
    if (mPasses.count(passName)) fail("a pass named '", passName, "' already exists");
    pass->setName(passName);
    pass->setOwnerGraph(mName);
    mPasses[passName] = PassEntry{pass, {}};
    mPassOrderOfCreation.push_back(passName);
    if (mScene) mPassesAwaitingScene.insert(passName);
    invalidate();
}

void RenderGraph::removePass(const std::string& passName) {
    findPass(passName, "removePass");
    mDataEdges.erase(std::remove_if(mDataEdges.begin(), mDataEdges.end(),
                                    [&](const DataEdge& e) { return e.srcPass == passName || e.dstPass == passName; }),
                     mDataEdges.end());
    for (auto it = mExecutionEdges.begin(); it != mExecutionEdges.end();)
        it = (it->first == passName || it->second == passName) ? mExecutionEdges.erase(it) : std::next(it);
    mOutputs.erase(std::remove_if(mOutputs.begin(), mOutputs.end(),
                                  [&](const std::string& o) { return splitName(o, true).first == passName; }),
                   mOutputs.end());
    mPassOrderOfCreation.erase(std::find(mPassOrderOfCreation.begin(), mPassOrderOfCreation.end(), passName));
    mPassesAwaitingScene.erase(passName);
    mPasses.at(passName).pass->setOwnerGraph({});
    mPasses.erase(passName);
    invalidate();
}

void RenderGraph::updatePass(const std::string& passName, const Properties& props) {
    PassEntry& entry = findPass(passName, "updatePass");
    const std::string type = entry.pass->getType();
    std::shared_ptr<RenderPass> pass;
    try {
        pass = PluginRegistry::instance().createPass(type, mDevice, props);
    } catch (const std::exception& e) {
        fail("cannot update pass '", passName, "' of type '", type, "': ", e.what());
    }
    pass->setName(passName);
    PassEntry previous = entry;
    entry = PassEntry{pass, {}};
    // The edges were checked against the old pass's channels; the new properties may remove one.
    try {
        const RenderPassReflection& reflection = reflectForEditing(passName);
        for (const DataEdge& e : mDataEdges) {
            const bool out = e.srcPass == passName, in = e.dstPass == passName;
            if ((out && !reflection.findField(e.srcField)) || (in && !reflection.findField(e.dstField)))
                fail("updatePass('", passName, "'): the new properties remove field '", out ? e.srcField : e.dstField,
                     "', which edge '", e.srcPass, ".", e.srcField, "' -> '", e.dstPass, ".", e.dstField, "' uses");
        }
        for (const std::string& output : mOutputs) {
            const auto [outputPass, field] = splitName(output, true);
            if (outputPass == passName && !reflection.findField(field))
                fail("updatePass('", passName, "'): the new properties remove field '", field, "', a marked output");
        }
    } catch (...) {
        entry = previous;
        throw;
    }
    previous.pass->setOwnerGraph({});
    pass->setOwnerGraph(mName);
    if (mScene) mPassesAwaitingScene.insert(passName);
    invalidate();
}

std::shared_ptr<RenderPass> RenderGraph::getPass(const std::string& passName) const {
    return findPass(passName, "getPass").pass;
}

std::vector<std::string> RenderGraph::getPassNames() const { return mPassOrderOfCreation; }

void RenderGraph::addEdge(const std::string& src, const std::string& dst) {
    const auto [srcPass, srcField] = splitName(src, false);
    const auto [dstPass, dstField] = splitName(dst, false);
    const std::string edgeText = concat("edge '", src, "' -> '", dst, "'");
    if (srcField.empty() != dstField.empty())
        fail(edgeText, ": a data edge joins two fields (\"A.out\" -> \"B.in\"), an execution edge two passes "
                       "(\"A\" -> \"B\")");
    findPass(srcPass, edgeText.c_str());
    findPass(dstPass, edgeText.c_str());

    if (srcField.empty()) {
        if (mExecutionEdges.count({srcPass, dstPass})) fail(edgeText, ": this execution edge already exists");
        throwIfCycle(srcPass, dstPass, edgeText);
        mExecutionEdges.insert({srcPass, dstPass});
        invalidate();
        return;
    }

    // Falcor validates field names against reflect() when the edge is added, so a typo fails at
    // the line of the script that made it rather than at the first frame.
    {
        const RenderPassReflection& reflection = reflectForEditing(srcPass);
        const auto* field = reflection.findField(srcField);
        if (!field) fail(edgeText, ": pass '", srcPass, "' has no field '", srcField, "' ", describeFields(reflection));
        if (!field->isOutput())
            fail(edgeText, ": '", src, "' is an ", kindName(field->kind), " field; a data edge starts at an output");
    }
    {
        const RenderPassReflection& reflection = reflectForEditing(dstPass);
        const auto* field = reflection.findField(dstField);
        if (!field) fail(edgeText, ": pass '", dstPass, "' has no field '", dstField, "' ", describeFields(reflection));
        if (!field->isInput())
            fail(edgeText, ": '", dst, "' is an ", kindName(field->kind), " field; a data edge ends at an input");
    }
    if (const DataEdge* existing = findIncomingEdge(dstPass, dstField))
        fail(edgeText, ": input '", dst, "' already has an edge from '", existing->srcPass, ".", existing->srcField,
             "'");
    throwIfCycle(srcPass, dstPass, edgeText);
    mDataEdges.push_back(DataEdge{srcPass, srcField, dstPass, dstField});
    invalidate();
}

void RenderGraph::removeEdge(const std::string& src, const std::string& dst) {
    // Named copies rather than structured bindings: C++17 lambdas cannot capture the latter.
    const auto srcParts = splitName(src, false), dstParts = splitName(dst, false);
    const std::string &srcPass = srcParts.first, &srcField = srcParts.second;
    const std::string &dstPass = dstParts.first, &dstField = dstParts.second;
    if (srcField.empty() && dstField.empty()) {
        if (!mExecutionEdges.erase({srcPass, dstPass})) fail("removeEdge: no execution edge '", src, "' -> '", dst, "'");
        invalidate();
        return;
    }
    auto it = std::find_if(mDataEdges.begin(), mDataEdges.end(), [&](const DataEdge& e) {
        return e.srcPass == srcPass && e.srcField == srcField && e.dstPass == dstPass && e.dstField == dstField;
    });
    if (it == mDataEdges.end()) fail("removeEdge: no data edge '", src, "' -> '", dst, "'");
    mDataEdges.erase(it);
    invalidate();
}

void RenderGraph::markOutput(const std::string& name, TextureChannelFlags mask) {
    const auto [passName, fieldName] = splitName(name, true);
    const std::string context = concat("markOutput('", name, "')");
    if (!isCapturableMask(mask))
        fail(context, ": mask ", uint32_t(mask), " is not one a capture writes; expected TextureChannelFlags Red, Green, "
             "Blue, Alpha, RGB or RGBA");
    findPass(passName, context.c_str());
    const RenderPassReflection& reflection = reflectForEditing(passName);
    const auto* field = reflection.findField(fieldName);
    if (!field) fail(context, ": pass '", passName, "' has no field '", fieldName, "' ", describeFields(reflection));
    if (!field->isOutput()) fail(context, ": '", name, "' is an ", kindName(field->kind), " field, not an output");
    if (std::find(mOutputs.begin(), mOutputs.end(), name) != mOutputs.end()) {
        // Another mask of a marked output: the texture is the same, nothing to recompile.
        std::vector<TextureChannelFlags>& masks = mOutputMasks[name];
        if (std::find(masks.begin(), masks.end(), mask) == masks.end()) masks.push_back(mask);
        return;
    }
    mOutputs.push_back(name);
    mOutputMasks[name] = {mask}; // an earlier marking of the same name (since unmarked) is forgotten
    invalidate();
}

void RenderGraph::unmarkOutput(const std::string& name) {
    auto it = std::find(mOutputs.begin(), mOutputs.end(), name);
    if (it == mOutputs.end()) fail("unmarkOutput('", name, "'): it is not a marked output");
    mOutputs.erase(it);
    mOutputMasks.erase(name);
    invalidate();
}

std::vector<std::string> RenderGraph::getOutputs() const { return mOutputs; }

std::vector<TextureChannelFlags> RenderGraph::getOutputMasks(const std::string& name) const {
    auto it = mOutputMasks.find(name);
    if (it == mOutputMasks.end() || std::find(mOutputs.begin(), mOutputs.end(), name) == mOutputs.end())
        fail("getOutputMasks('", name, "'): it is not a marked output");
    return it->second;
}

std::vector<std::string> RenderGraph::getAvailableOutputs() const {
    std::vector<std::string> names;
    for (const auto& [name, texture] : mResources) names.push_back(name);
    return names;
}

void RenderGraph::setScene(RenderContext& ctx, const std::shared_ptr<Scene>& scene) {
    mScene = scene;
    mPassesAwaitingScene.clear();
    for (const std::string& passName : mPassOrderOfCreation) setPassScene(ctx, passName);
    invalidate();
}

void RenderGraph::onResize(uvec2 frameDims) {
    mFrameDims = frameDims;
    invalidate();
}

// ---- Compilation -----------------------------------------------------------------------------

void RenderGraph::compile(RenderContext& ctx) {
    // A failed compile leaves nothing half-built behind: the next execute tries again from scratch.
    mCompiled = false;
    mExecutionOrder.clear();
    mResources.clear();
    mPassResources.clear();

    if (mOutputs.empty()) fail("no output is marked; call markOutput(\"Pass.field\") for what the graph produces");
    giveSceneToAwaitingPasses(ctx);
    std::vector<std::string> order = sortTopologically(passesFeedingOutputs());
    std::map<std::string, CompileData> compileData = reflectWithConnections(order);
    checkMarkedOutputs();
    allocateResources(order);
    compilePasses(ctx, order, compileData);

    mExecutionOrder = std::move(order);
    mCompiled = true;
}

void RenderGraph::setPassScene(RenderContext& ctx, const std::string& passName) {
    try {
        mPasses.at(passName).pass->setScene(ctx, mScene);
    } catch (const std::exception& e) {
        fail("pass '", passName, "' rejected the scene: ", e.what());
    }
}

void RenderGraph::giveSceneToAwaitingPasses(RenderContext& ctx) {
    for (const std::string& passName : mPassOrderOfCreation)
        if (mPassesAwaitingScene.count(passName)) setPassScene(ctx, passName);
    mPassesAwaitingScene.clear();
}

std::set<std::string> RenderGraph::passesFeedingOutputs() const {
    // Walks data and execution edges backwards from the marked outputs; the rest is culled
    // (Falcor runs only passes that contribute to an output).
    std::set<std::string> kept;
    std::deque<std::string> pending;
    for (const std::string& output : mOutputs) pending.push_back(splitName(output, true).first);
    while (!pending.empty()) {
        std::string passName = pending.front();
        pending.pop_front();
        if (!kept.insert(passName).second) continue;
        for (const std::string& pred : predecessors(passName)) pending.push_back(pred);
    }
    return kept;
}

std::vector<std::string> RenderGraph::sortTopologically(const std::set<std::string>& kept) const {
    // Kahn's algorithm, always taking the earliest-created ready pass: ties resolve the same
    // way every run, so frame timings and logs are comparable between runs.
    std::vector<std::string> order;
    std::set<std::string> placed;
    while (order.size() < kept.size()) {
        bool progressed = false;
        for (const std::string& passName : mPassOrderOfCreation) {
            if (!kept.count(passName) || placed.count(passName)) continue;
            const std::vector<std::string> preds = predecessors(passName);
            if (std::all_of(preds.begin(), preds.end(), [&](const std::string& p) { return placed.count(p) != 0; })) {
                order.push_back(passName);
                placed.insert(passName);
                progressed = true;
                break;
            }
        }
        // addEdge rejects cycles, so this only fires if that invariant were ever broken.
        if (!progressed) fail("the kept passes contain a cycle; no topological order exists");
    }
    return order;
}

std::map<std::string, CompileData> RenderGraph::reflectWithConnections(const std::vector<std::string>& order) {
    // Re-reflect in order, now telling each pass the formats connected to its inputs (Falcor's
    // second reflect with connection info), then check every connection against the result.
    // The order puts every source before the passes it feeds, so its reflection is this one's.
    std::map<std::string, CompileData> compileData;
    for (const std::string& passName : order) {
        CompileData data = connectionsInto(passName);
        reflectPass(passName, data);
        checkConnectionsInto(passName);
        compileData[passName] = std::move(data);
    }
    return compileData;
}

CompileData RenderGraph::connectionsInto(const std::string& passName) const {
    CompileData data;
    data.defaultTextureDims = mFrameDims;
    for (const DataEdge& edge : mDataEdges) {
        if (edge.dstPass != passName) continue;
        const auto* srcField = mPasses.at(edge.srcPass).reflection.findField(edge.srcField);
        if (!srcField || !srcField->isOutput())
            fail("edge '", edge.srcPass, ".", edge.srcField, "' -> '", edge.dstPass, ".", edge.dstField, "': pass '",
                 edge.srcPass, "' no longer declares the output '", edge.srcField, "'");
        data.connectedInputs[edge.dstField] = srcField->format;
    }
    return data;
}

void RenderGraph::checkConnectionsInto(const std::string& passName) const {
    const RenderPassReflection& reflection = mPasses.at(passName).reflection;
    for (const DataEdge& edge : mDataEdges) {
        if (edge.dstPass != passName) continue;
        const auto* dstField = reflection.findField(edge.dstField);
        const std::string edgeText =
            concat("edge '", edge.srcPass, ".", edge.srcField, "' -> '", passName, ".", edge.dstField, "'");
        if (!dstField || !dstField->isInput())
            fail(edgeText, ": pass '", passName, "' no longer declares the input '", edge.dstField, "'");
        const auto* srcField = mPasses.at(edge.srcPass).reflection.findField(edge.srcField);
        // Every channel is a storage image whose shader format must match the texture's.
        if (srcField->format != dstField->format)
            fail(edgeText, ": the output is ", toString(srcField->format), " but the input expects ",
                 toString(dstField->format));
    }
    for (const auto& field : reflection.fields())
        if (field.isInput() && !field.optional && !findIncomingEdge(passName, field.name))
            fail("input '", passName, ".", field.name, "' is not connected (it is not optional; add an edge into it)");
}

void RenderGraph::checkMarkedOutputs() const {
    for (const std::string& output : mOutputs) {
        const auto [passName, fieldName] = splitName(output, true);
        const auto* field = mPasses.at(passName).reflection.findField(fieldName);
        if (!field || !field->isOutput()) fail("marked output '", output, "' is no longer an output of its pass");
    }
}

void RenderGraph::allocateResources(const std::vector<std::string>& order) {
    // One texture per output and internal field; an input/output field passes on the texture it
    // received, so in-place passes chain without copies.
    for (const std::string& passName : order) {
        auto& bindings = mPassResources[passName];
        for (const auto& field : mPasses.at(passName).reflection.fields()) {
            const std::string resourceName = passName + "." + field.name;
            std::shared_ptr<Texture> texture;
            if (field.isInput()) {
                if (const DataEdge* edge = findIncomingEdge(passName, field.name))
                    texture = mResources.at(edge->srcPass + "." + edge->srcField);
            }
            if (!texture && field.kind != RenderPassReflection::Kind::Input) texture = createTexture(resourceName, field);
            if (!texture) continue; // an optional input left unconnected: renderData[name] is null
            bindings[field.name] = texture;
            if (field.isOutput()) mResources[resourceName] = texture;
        }
    }
}

std::shared_ptr<Texture> RenderGraph::createTexture(const std::string& resourceName,
                                                    const RenderPassReflection::Field& field) const {
    const uint32_t width = field.width ? field.width : mFrameDims.x;
    const uint32_t height = field.height ? field.height : mFrameDims.y;
    if (width == 0 || height == 0)
        fail("'", resourceName, "' takes the frame size, which is ", mFrameDims.x, "x", mFrameDims.y,
             "; call onResize() before compiling");
    try {
        return Texture::create(mDevice, width, height, field.format);
    } catch (const std::exception& e) {
        fail("allocating '", resourceName, "' (", width, "x", height, " ", toString(field.format), "): ", e.what());
    }
}

void RenderGraph::compilePasses(RenderContext& ctx, const std::vector<std::string>& order,
                                const std::map<std::string, CompileData>& compileData) {
    // Falcor semantics: the dictionary lives as long as one compilation.
    mDictionary.clear();
    for (const std::string& passName : order) {
        try {
            mPasses.at(passName).pass->compile(ctx, compileData.at(passName));
        } catch (const std::exception& e) {
            mResources.clear();
            mPassResources.clear();
            fail("pass '", passName, "' failed to compile: ", e.what());
        }
    }
    // Requests raised while compiling are already served by this compilation.
    for (auto& [name, entry] : mPasses) entry.pass->consumeRecompileRequest();
}

bool RenderGraph::needsCompile() {
    bool needed = !mCompiled;
    // Every request is consumed, not just the first, so none carries over to the next frame.
    for (auto& [name, entry] : mPasses) {
        if (entry.pass->consumeRecompileRequest()) needed = true;
        // A pass remade in place (setProperties) has no scene until it is given one again.
        if (entry.pass->consumeSceneRequest()) {
            if (mScene) mPassesAwaitingScene.insert(name);
            needed = true;
        }
    }
    return needed;
}

// ---- Execution -------------------------------------------------------------------------------

void RenderGraph::execute(RenderContext& ctx) {
    if (!ctx.isRecording()) fail("execute() records into the current frame; call ctx.begin() first");
    if (needsCompile()) compile(ctx);
    for (const std::string& passName : mExecutionOrder) {
        RenderData renderData(mPassResources[passName], mDictionary, mFrameDims, mFrameIndex);
        ctx.beginTimer(passName);
        try {
            mPasses.at(passName).pass->execute(ctx, renderData);
        } catch (const std::exception& e) {
            ctx.endTimer(passName);
            fail("pass '", passName, "' failed to execute: ", e.what());
        }
        ctx.endTimer(passName);
    }
    ++mFrameIndex;
}

void RenderGraph::endFrame(RenderContext& ctx) {
    for (const std::string& passName : mExecutionOrder) {
        try {
            mPasses.at(passName).pass->endFrame(ctx);
        } catch (const std::exception& e) {
            fail("pass '", passName, "' failed in endFrame: ", e.what());
        }
    }
}

std::shared_ptr<Texture> RenderGraph::getOutput(const std::string& name) const {
    const auto [passName, fieldName] = splitName(name, true);
    const std::string context = concat("getOutput('", name, "')");
    findPass(passName, context.c_str());
    if (!mCompiled) fail(context, ": the graph is not compiled; call execute() or compile() first");
    auto it = mResources.find(name);
    if (it == mResources.end())
        fail(context, ": no such output in the compiled graph (is '", passName, "' culled, or '", fieldName,
             "' not an output?)");
    return it->second;
}

std::map<std::string, PassStatistics> RenderGraph::getStatistics() const {
    std::map<std::string, PassStatistics> statistics;
    for (const std::string& passName : mExecutionOrder) {
        PassStatistics passStatistics = mPasses.at(passName).pass->getStatistics();
        if (!passStatistics.empty()) statistics[passName] = std::move(passStatistics);
    }
    return statistics;
}

// ---- Internals -------------------------------------------------------------------------------

RenderGraph::PassEntry& RenderGraph::findPass(const std::string& passName, const char* what) {
    auto it = mPasses.find(passName);
    if (it == mPasses.end()) fail(what, ": no pass named '", passName, "'");
    return it->second;
}

const RenderGraph::PassEntry& RenderGraph::findPass(const std::string& passName, const char* what) const {
    auto it = mPasses.find(passName);
    if (it == mPasses.end()) fail(what, ": no pass named '", passName, "'");
    return it->second;
}

std::pair<std::string, std::string> RenderGraph::splitName(const std::string& text, bool requireField) const {
    const size_t dot = text.find('.');
    if (dot == std::string::npos) {
        if (requireField) fail("'", text, "' must name a field as \"Pass.field\"");
        if (text.empty()) fail("an empty pass name");
        return {text, ""};
    }
    std::string passName = text.substr(0, dot), fieldName = text.substr(dot + 1);
    if (passName.empty() || fieldName.empty() || fieldName.find('.') != std::string::npos)
        fail("'", text, "' is not of the form \"Pass.field\"");
    return {passName, fieldName};
}

const RenderPassReflection& RenderGraph::reflectForEditing(const std::string& passName) {
    CompileData data;
    data.defaultTextureDims = mFrameDims;
    return reflectPass(passName, data);
}

const RenderPassReflection& RenderGraph::reflectPass(const std::string& passName, const CompileData& data) {
    PassEntry& entry = mPasses.at(passName);
    try {
        entry.reflection = entry.pass->reflect(data);
    } catch (const std::exception& e) {
        fail("pass '", passName, "': reflect failed: ", e.what());
    }
    return entry.reflection;
}

std::vector<std::string> RenderGraph::predecessors(const std::string& passName) const {
    std::vector<std::string> preds;
    auto add = [&](const std::string& p) {
        if (std::find(preds.begin(), preds.end(), p) == preds.end()) preds.push_back(p);
    };
    for (const DataEdge& edge : mDataEdges)
        if (edge.dstPass == passName) add(edge.srcPass);
    for (const auto& [from, to] : mExecutionEdges)
        if (to == passName) add(from);
    return preds;
}

std::vector<std::string> RenderGraph::findPath(const std::string& from, const std::string& to) const {
    // Depth-first over successors with an explicit stack of paths; graphs are a handful of
    // passes, so clarity beats asymptotics here.
    std::set<std::string> visited;
    std::vector<std::vector<std::string>> stack{{from}};
    while (!stack.empty()) {
        std::vector<std::string> path = std::move(stack.back());
        stack.pop_back();
        const std::string& last = path.back();
        if (last == to) return path;
        if (!visited.insert(last).second) continue;
        std::vector<std::string> successors;
        for (const DataEdge& edge : mDataEdges)
            if (edge.srcPass == last) successors.push_back(edge.dstPass);
        for (const auto& [src, dst] : mExecutionEdges)
            if (src == last) successors.push_back(dst);
        for (const std::string& next : successors) {
            std::vector<std::string> extended = path;
            extended.push_back(next);
            stack.push_back(std::move(extended));
        }
    }
    return {};
}

void RenderGraph::throwIfCycle(const std::string& srcPass, const std::string& dstPass,
                               const std::string& edgeText) const {
    // The new edge src -> dst closes a cycle exactly when dst already reaches src.
    std::vector<std::string> path = findPath(dstPass, srcPass);
    if (path.empty()) return;
    path.insert(path.begin(), srcPass);
    fail(edgeText, " would create a cycle: ", joinArrow(path));
}

const RenderGraph::DataEdge* RenderGraph::findIncomingEdge(const std::string& dstPass,
                                                           const std::string& dstField) const {
    for (const DataEdge& edge : mDataEdges)
        if (edge.dstPass == dstPass && edge.dstField == dstField) return &edge;
    return nullptr;
}

void RenderGraph::invalidate() { mCompiled = false; }

} // namespace viscache
