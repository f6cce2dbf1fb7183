#include "Scene/SceneHistory.h"
#include "Scene/Scene.h"

namespace viscache {

namespace {
const char* kSaveShaderFile = "Scene/SaveSceneHistory.comp";
// SceneHistory (SceneHistory.glsl): CameraData (80 bytes) + 4 uints, then one mat4 per instance.
constexpr uint32_t kHeaderBytes = 96;
} // namespace

SceneHistory::SceneHistory(std::shared_ptr<Device> device, const std::shared_ptr<Scene>& scene) : mScene(scene) {
    mSavePass = ComputePass::create(device, kSaveShaderFile, scene->getDefines());
    mInstanceCapacity = std::max<uint32_t>(1, uint32_t(scene->data().instances.size()));
    mBuffer = Buffer::create(device, kHeaderBytes + 64ull * mInstanceCapacity);
}

void SceneHistory::bind(RenderContext& ctx, ComputeVars& vars) {
    if (!mValid) save(ctx);
    vars.setBuffer("SceneHistory", mBuffer);
}

void SceneHistory::save(RenderContext& ctx) {
    auto& vars = mSavePass->vars();
    mScene->bindShaderData(vars);
    vars.setBuffer("SceneHistory", mBuffer);
    vars.set("gInstanceCapacity", mInstanceCapacity);
    mSavePass->execute(ctx, mInstanceCapacity);
    mValid = true;
}

} // namespace viscache
