#include "Scene/Scene.h"
#include "Core/Error.h"
#include "Core/Log.h"
#include "Core/TrianglePresort.h"
#include "Scene/SceneImporter.h"
#include "Scene/SceneTextures.h"
#include "Scene/InstanceMask.glsl"
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>

namespace viscache {

namespace {

// Host mirrors of Shaders/Scene/SceneTypes.glsl (std430).
struct MeshGpu { uint32_t firstIndex, firstVertex, triangleCount, materialIndex; };
struct InstanceGpu { mat4 objectToWorld; mat4 normalToWorld; uint32_t meshIndex, materialIndex, pad0, pad1; };
struct TextureRefGpu { int32_t texture; uint32_t texCoord; float scale; uint32_t pad0; vec4 uvRow0, uvRow1; };
struct MaterialGpu {
    vec4 baseColor;
    vec4 emissive;
    float metallic, roughness, alphaCutoff;
    uint32_t alphaMode;
    TextureRefGpu baseColorTexture, metallicRoughnessTexture, emissiveTexture, normalTexture;
};
struct CameraGpu { vec4 positionW, forwardW, rightW, upW, nearFar; };
struct SceneConstantsGpu {
    CameraGpu camera;
    uint32_t lightCount, instanceCount, emissiveTriangleCount, punctualLightCount;
    float positionMagnitude, pad0, pad1, pad2;
};
static_assert(sizeof(MeshGpu) == 16);
static_assert(sizeof(InstanceGpu) == 144);
static_assert(sizeof(TextureRefGpu) == 48);
static_assert(sizeof(MaterialGpu) == 240);
static_assert(sizeof(SceneConstantsGpu) == 112);

double msSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

InstanceGpu packInstance(const MeshInstance& inst, const Mesh& mesh) {
    InstanceGpu g{};
    g.objectToWorld = inst.transform;
    // An animation may scale a node to zero (a common way to hide it): its instance then has
    // no surface to hit, and a zero normal matrix keeps the buffer free of infinities.
    const float determinant = glm::determinant(mat3(inst.transform));
    g.normalToWorld = std::abs(determinant) > 0.0f && std::isfinite(determinant) ? glm::transpose(glm::inverse(inst.transform))
                                                                                 : mat4(0.0f);
    g.meshIndex = inst.meshIndex;
    g.materialIndex = mesh.materialIndex;
    return g;
}

TextureRefGpu packTextureRef(const SceneData& data, const TextureSlot& slot, bool srgb, SceneTextures& textures) {
    TextureRefGpu g{};
    g.texture = slot.present() ? int32_t(textures.request(data, uint32_t(slot.texture), srgb)) : -1;
    g.texCoord = slot.texCoord;
    g.scale = slot.scale;
    // uvTransform's columns are (u, v, 1)'s coefficients; the shader dots rows.
    g.uvRow0 = vec4(slot.uvTransform[0][0], slot.uvTransform[1][0], slot.uvTransform[2][0], 0.0f);
    g.uvRow1 = vec4(slot.uvTransform[0][1], slot.uvTransform[1][1], slot.uvTransform[2][1], 0.0f);
    return g;
}

MaterialGpu packMaterial(const SceneData& data, const Material& m, SceneTextures& textures) {
    MaterialGpu g{};
    g.baseColor = m.baseColor;
    g.emissive = vec4(m.emissive, 0.0f);
    g.metallic = m.metallic;
    g.roughness = m.roughness;
    g.alphaCutoff = m.alphaCutoff;
    g.alphaMode = uint32_t(m.alphaMode);
    // Only what is read is uploaded: base colour carries alpha for the alpha test, an emissive
    // texture matters only where the factor emits.
    g.baseColorTexture = packTextureRef(data, m.baseColorTexture, true, textures);
    g.metallicRoughnessTexture = packTextureRef(data, m.metallicRoughnessTexture, false, textures);
    g.emissiveTexture = packTextureRef(data, m.emits() ? m.emissiveTexture : TextureSlot{}, true, textures);
    g.normalTexture = packTextureRef(data, m.normalTexture, false, textures);
    return g;
}

/// §3.10.1: a camera looks down its node's -Z with +Y up. A transform that collapses those
/// axes (an animated scale through zero) moves the camera but keeps its last orientation.
void placeCamera(Camera& camera, const mat4& world) {
    const vec3 forward = mat3(world) * vec3(0.0f, 0.0f, -1.0f);
    const vec3 up = mat3(world) * vec3(0.0f, 1.0f, 0.0f);
    const vec3 position = vec3(world[3]);
    vec3 direction = glm::normalize(camera.target - camera.position);
    if (glm::length(glm::cross(forward, up)) > 1e-12f * glm::length(forward) * glm::length(up) &&
        glm::length(forward) > 0.0f) {
        direction = glm::normalize(forward);
        camera.up = glm::normalize(up);
    }
    camera.position = position;
    camera.target = position + direction;
}

/// KHR_lights_punctual: a light sits at its node's origin and shines down the node's -Z.
void placeLight(PunctualLight& light, const mat4& world) {
    light.position = vec3(world[3]);
    const vec3 direction = mat3(world) * vec3(0.0f, 0.0f, -1.0f);
    if (glm::length(direction) > 0.0f && std::isfinite(glm::length(direction))) light.direction = glm::normalize(direction);
}



double boxSurfaceArea(vec3 lo, vec3 hi) {
    vec3 e = glm::max(hi - lo, vec3(0.0f));
    return 2.0 * (double(e.x) * e.y + double(e.y) * e.z + double(e.z) * e.x);
}

/// Calls visit(a, b, c) with every instance's triangles in world space.
template <typename Visit> void forEachWorldTriangle(const SceneData& data, Visit&& visit) {
    for (const MeshInstance& inst : data.instances) {
        if (inst.meshIndex >= data.meshes.size()) continue;
        const Mesh& mesh = data.meshes[inst.meshIndex];
        for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
            auto world = [&](size_t k) { return vec3(inst.transform * vec4(mesh.positions[mesh.indices[t + k]], 1.0f)); };
            visit(world(0), world(1), world(2));
        }
    }
}

} // namespace

double meanBoxCrossings(const SceneData& data) {
    vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    forEachWorldTriangle(data, [&](vec3 a, vec3 b, vec3 c) {
        lo = glm::min(lo, glm::min(a, glm::min(b, c)));
        hi = glm::max(hi, glm::max(a, glm::max(b, c)));
    });
    const double sceneArea = lo.x <= hi.x ? boxSurfaceArea(lo, hi) : 0.0;
    if (!(sceneArea > 0.0)) return 0.0;
    double sum = 0.0;
    forEachWorldTriangle(data, [&](vec3 a, vec3 b, vec3 c) {
        sum += boxSurfaceArea(glm::min(a, glm::min(b, c)), glm::max(a, glm::max(b, c)));
    });
    return sum / sceneArea;
}

std::shared_ptr<Scene> Scene::load(std::shared_ptr<Device> device, const std::string& path, const ImportOptions& options) {
    auto start = std::chrono::steady_clock::now();
    SceneData data = importScene(path, options);
    auto scene = create(std::move(device), std::move(data));
    scene->mLoadMs = msSince(start);
    return scene;
}

std::shared_ptr<Scene> Scene::create(std::shared_ptr<Device> device, SceneData data) {
    std::shared_ptr<Scene> scene(new Scene());
    scene->mDevice = std::move(device);
    scene->mData = std::move(data);
    if (scene->mData.materials.empty()) scene->mData.materials.push_back(Material{"default"});
    if (scene->mData.cameras.empty()) scene->mData.cameras.push_back(Camera{"default"});
    SceneData& d = scene->mData;
    if (d.activeCamera >= d.cameras.size())
        throwError(d.sourcePath, ": activeCamera ", d.activeCamera, "; expected a camera index < ", d.cameras.size());
    scene->mActiveCamera = d.activeCamera;
    scene->mCamera = d.cameras[d.activeCamera];
    if (!d.nodes.empty()) {
        const auto checkNode = [&](uint32_t node, const std::string& owner) {
            if (node != kNoNode && node >= d.nodes.size())
                throwError(d.sourcePath, ": ", owner, " belongs to node ", node, "; expected a node index < ", d.nodes.size());
        };
        for (size_t i = 0; i < d.instances.size(); ++i) checkNode(d.instances[i].nodeIndex, concat("instance ", i));
        for (size_t i = 0; i < d.lights.size(); ++i) checkNode(d.lights[i].nodeIndex, concat("light '", d.lights[i].name, "'"));
        for (size_t i = 0; i < d.cameras.size(); ++i) checkNode(d.cameras[i].nodeIndex, concat("camera '", d.cameras[i].name, "'"));
    } else if (!d.animations.empty()) {
        throwError(d.sourcePath, ": ", d.animations.size(), " animations but no nodes; expected the node hierarchy they animate");
    }
    scene->mAnimator = NodeAnimator(d.nodes, d.animations, d.sourcePath);
    if (scene->mAnimator.evaluate(0.0)) {
        // Start in the pose at t = 0, so the first frame needs no rebuild.
        std::vector<bool> movedInstances;
        scene->applyNodeTransforms(movedInstances);
    }
    auto start = std::chrono::steady_clock::now();
    scene->upload();
    if (scene->mLoadMs == 0) scene->mLoadMs = msSince(start);
    return scene;
}

void Scene::upload() {
    uploadMeshes();
    // One light array (punctual lights, then every emissive triangle in world space) with its
    // powers and sampling tables: the LightCollection owns both and their GPU buffers. Built
    // before the TLAS, whose instance masks mark the emissive instances.
    mLights = LightCollection::create(mData);
    mEmitterInstance.assign(mData.instances.size(), false);
    for (uint32_t k = 0; k < mLights->emissiveTriangleCount(); ++k) {
        const uint32_t instance = mLights->emissiveTriangleSource(k).x;
        if (instance < mEmitterInstance.size()) mEmitterInstance[instance] = true;
    }
    uploadInstances();
    SceneTextures textures;
    std::vector<MaterialGpu> materials;
    for (const Material& m : mData.materials) materials.push_back(packMaterial(mData, m, textures));
    mMaterialBuffer = Buffer::createFrom(mDevice, materials);
    uploadTextures(textures);

    mLights->upload(mDevice);
    mLightCount = mLights->lightCount();
    mEmissiveTriangleCount = mLights->emissiveTriangleCount();
    const uint32_t punctualCount = mLights->punctualLightCount();

    mConstantsBuffer = Buffer::create(mDevice, sizeof(SceneConstantsGpu), MemoryUsage::Upload);
    updateCamera();
    logInfo("scene ", mData.sourcePath, ": ", mData.meshes.size(), " meshes, ", mData.instances.size(), " instances, ",
            mTriangleCount, " triangles, ", punctualCount, " punctual lights, ", mEmissiveTriangleCount, " emissive triangles");
}

void Scene::uploadMeshes() {
    std::vector<vec4> positions, normals, texCoords, tangents;
    std::vector<uint32_t> indices;
    std::vector<MeshGpu> meshes;
    for (size_t m = 0; m < mData.meshes.size(); ++m) {
        Mesh& mesh = mData.meshes[m];
        if (mesh.materialIndex >= mData.materials.size())
            throwError(mData.sourcePath, ": mesh '", mesh.name, "' uses material ", mesh.materialIndex, " of ", mData.materials.size());
        // lavapipe builds its BVH from the triangle order it is given: presort spatially and keep
        // the presorted order as THE order (primitive IDs from ray queries index it directly).
        std::vector<uint32_t> order = presortTriangles(mesh.positions, mesh.indices);
        mesh.indices = reorderTriangles(mesh.indices, order);
        MeshGpu g;
        g.firstIndex = uint32_t(indices.size());
        g.firstVertex = uint32_t(positions.size());
        g.triangleCount = uint32_t(mesh.indices.size() / 3);
        g.materialIndex = mesh.materialIndex;
        meshes.push_back(g);
        for (size_t v = 0; v < mesh.positions.size(); ++v) {
            positions.emplace_back(mesh.positions[v], 1.0f);
            normals.emplace_back(v < mesh.normals.size() ? mesh.normals[v] : vec3(0, 0, 1), 0.0f);
            const vec2 uv0 = v < mesh.texCoords[0].size() ? mesh.texCoords[0][v] : vec2(0.0f);
            const vec2 uv1 = v < mesh.texCoords[1].size() ? mesh.texCoords[1][v] : vec2(0.0f);
            texCoords.emplace_back(uv0, uv1);
            tangents.push_back(v < mesh.tangents.size() ? mesh.tangents[v] : vec4(0.0f));
        }
        indices.insert(indices.end(), mesh.indices.begin(), mesh.indices.end());
        mTriangleCount += g.triangleCount;
    }
    if (positions.empty()) { // keeps every buffer non-empty
        positions.emplace_back(0.0f);
        normals.emplace_back(0.0f);
        texCoords.emplace_back(0.0f);
        tangents.emplace_back(0.0f);
    }
    if (indices.empty()) indices.assign(3, 0u);
    if (meshes.empty()) meshes.push_back({});
    constexpr VkBufferUsageFlags kAsInput = VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_BUILD_INPUT_READ_ONLY_BIT_KHR;
    mVertexBuffer = Buffer::createFrom(mDevice, positions, kAsInput);
    mNormalBuffer = Buffer::createFrom(mDevice, normals);
    mTexCoordBuffer = Buffer::createFrom(mDevice, texCoords);
    mTangentBuffer = Buffer::createFrom(mDevice, tangents);
    mIndexBuffer = Buffer::createFrom(mDevice, indices, kAsInput);
    mMeshBuffer = Buffer::createFrom(mDevice, meshes);

    auto blasStart = std::chrono::steady_clock::now();
    mBlas.clear();
    for (size_t m = 0; m < mData.meshes.size(); ++m) {
        const MeshGpu& g = meshes[m];
        if (g.triangleCount == 0) { mBlas.push_back(nullptr); continue; }
        TriangleGeometryDesc desc;
        desc.vertexBuffer = mVertexBuffer;
        desc.firstVertex = g.firstVertex;
        desc.vertexCount = uint32_t(mData.meshes[m].positions.size());
        desc.indexBuffer = mIndexBuffer;
        desc.firstIndex = g.firstIndex;
        desc.triangleCount = g.triangleCount;
        // Alpha-tested triangles must reach the shaders' candidate loop; the rest stay opaque.
        desc.opaque = !mData.materials[g.materialIndex].isAlphaTested();
        mHasAlphaTest |= !desc.opaque;
        mBlas.push_back(BottomLevelAS::build(mDevice, desc));
    }
    mBlasBuildMs = msSince(blasStart);
}

void Scene::uploadInstances() {
    std::vector<InstanceGpu> instances;
    vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    for (size_t i = 0; i < mData.instances.size(); ++i) {
        const MeshInstance& inst = mData.instances[i];
        if (inst.meshIndex >= mData.meshes.size())
            throwError(mData.sourcePath, ": instance ", i, " references mesh ", inst.meshIndex, " of ", mData.meshes.size());
        const Mesh& mesh = mData.meshes[inst.meshIndex];
        instances.push_back(packInstance(inst, mesh));
        for (const vec3& p : mesh.positions) {
            vec3 w = vec3(inst.transform * vec4(p, 1.0f));
            lo = glm::min(lo, w);
            hi = glm::max(hi, w);
        }
    }
    mSceneRadius = instances.empty() ? 1.0f : std::max(0.5f * glm::length(hi - lo), 1e-6f);
    if (!instances.empty() && lo.x <= hi.x) {
        mBoundsMin = lo;
        mBoundsMax = hi;
        const vec3 m = glm::max(glm::abs(lo), glm::abs(hi));
        // Geometry that is all at the origin has no extent to be relative to: the smallest
        // normal float keeps the offsets non-zero.
        mPositionMagnitude = std::max(std::max(m.x, std::max(m.y, m.z)), std::numeric_limits<float>::min());
    }
    mBoxCrossings = meanBoxCrossings(mData);
    if (instances.empty()) instances.push_back({});
    mInstanceBuffer = Buffer::createFrom(mDevice, instances);
    mTlas = TopLevelAS::build(mDevice, accelInstances());
}

void Scene::updateCamera() {
    SceneConstantsGpu c{};
    vec3 forward = mCamera.target - mCamera.position;
    if (glm::length(forward) <= 0.0f) forward = vec3(0, 0, -1);
    forward = glm::normalize(forward);
    vec3 right = glm::cross(forward, mCamera.up);
    if (glm::length(right) <= 1e-6f) right = glm::cross(forward, std::abs(forward.y) < 0.9f ? vec3(0, 1, 0) : vec3(1, 0, 0));
    right = glm::normalize(right);
    vec3 up = glm::cross(right, forward);
    c.camera.positionW = vec4(mCamera.position, std::tan(0.5f * mCamera.verticalFovRadians));
    c.camera.forwardW = vec4(forward, 0.0f);
    c.camera.rightW = vec4(right, 0.0f);
    c.camera.upW = vec4(up, 0.0f);
    c.camera.nearFar = vec4(mCamera.nearZ, mCamera.farZ, mFocalDistance, mApertureRadius);
    c.lightCount = mLightCount;
    c.instanceCount = uint32_t(mData.instances.size());
    c.emissiveTriangleCount = mEmissiveTriangleCount;
    c.punctualLightCount = mLightCount - mEmissiveTriangleCount;
    c.positionMagnitude = mPositionMagnitude;
    mConstantsBuffer->setData(&c, sizeof(c));
}

void Scene::setLens(float focalDistance, float apertureRadius) {
    mFocalDistance = focalDistance;
    mApertureRadius = apertureRadius;
    updateCamera();
}

void Scene::setCamera(const std::string& name) {
    mActiveCamera = findCamera(mData, name);
    mCamera = mData.cameras[mActiveCamera];
    updateCamera();
    mCameraSwitched = true;
}

SceneUpdateFlags Scene::update(double timeSeconds) {
    // A new frame: until something moves below, the previous frame's scene is the current one.
    mPreviousTlasIsCurrent = true;
    mLights->beginFrame();
    mLastUpdateFlags = advanceTo(timeSeconds);
    return mLastUpdateFlags;
}

SceneUpdateFlags Scene::advanceTo(double timeSeconds) {
    SceneUpdateFlags flags;
    flags.cameraMoved = mCameraSwitched;
    mCameraSwitched = false;
    if (!mAnimator.isAnimated() || !mAnimator.evaluate(timeSeconds)) return flags;

    std::vector<bool> movedInstances;
    const SceneUpdateFlags moved = applyNodeTransforms(movedInstances);
    if (moved.geometryMoved) {
        updateInstances();
        // Instances move, their meshes do not: the BLASes stay and only the TLAS is rebuilt,
        // into the spare, so that the pose before the move stays traceable as the previous one.
        if (!mSpareTlas) mSpareTlas = TopLevelAS::build(mDevice, accelInstances());
        else mSpareTlas->rebuild(accelInstances());
        std::swap(mTlas, mSpareTlas);
        mPreviousTlasIsCurrent = false;
        updateEmissiveTriangles(movedInstances);
    }
    bool punctualMoved = false;
    for (const PunctualLight& light : mData.lights) punctualMoved |= mAnimator.moved(light.nodeIndex);
    // When geometry moved, updateEmissiveTriangles() has refreshed the whole light list already.
    if (punctualMoved && !moved.geometryMoved) updatePunctualLights();
    if (moved.cameraMoved) updateCamera();
    flags.geometryMoved = moved.geometryMoved;
    flags.lightsChanged = moved.lightsChanged;
    flags.cameraMoved |= moved.cameraMoved;
    return flags;
}

SceneUpdateFlags Scene::applyNodeTransforms(std::vector<bool>& movedInstances) {
    SceneUpdateFlags flags;
    movedInstances.assign(mData.instances.size(), false);
    for (size_t i = 0; i < mData.instances.size(); ++i) {
        MeshInstance& inst = mData.instances[i];
        if (!mAnimator.moved(inst.nodeIndex)) continue;
        inst.transform = mAnimator.worldTransform(inst.nodeIndex);
        movedInstances[i] = true;
        flags.geometryMoved = true;
        if (inst.meshIndex < mData.meshes.size() && mData.meshes[inst.meshIndex].materialIndex < mData.materials.size() &&
            mData.materials[mData.meshes[inst.meshIndex].materialIndex].emits())
            flags.lightsChanged = true;
    }
    for (PunctualLight& light : mData.lights) {
        if (!mAnimator.moved(light.nodeIndex)) continue;
        placeLight(light, mAnimator.worldTransform(light.nodeIndex));
        flags.lightsChanged = true;
    }
    for (size_t c = 0; c < mData.cameras.size(); ++c) {
        Camera& camera = mData.cameras[c];
        if (!mAnimator.moved(camera.nodeIndex)) continue;
        placeCamera(camera, mAnimator.worldTransform(camera.nodeIndex));
        if (c != mActiveCamera) continue;
        // The active camera follows its node; its lens (field of view, near, far) stays as set.
        mCamera.position = camera.position;
        mCamera.target = camera.target;
        mCamera.up = camera.up;
        flags.cameraMoved = true;
    }
    return flags;
}

std::vector<AccelInstance> Scene::accelInstances() const {
    std::vector<AccelInstance> result;
    for (size_t i = 0; i < mData.instances.size(); ++i) {
        const MeshInstance& inst = mData.instances[i];
        // customIndex = instance index: shaders look the instance up in SceneInstances by it.
        const uint8_t mask = uint8_t(shader::kInstanceMaskGeometry | (mEmitterInstance[i] ? shader::kInstanceMaskEmitter : 0u));
        if (mBlas[inst.meshIndex]) result.push_back({mBlas[inst.meshIndex], inst.transform, uint32_t(i), mask});
    }
    return result;
}

void Scene::updateInstances() {
    std::vector<InstanceGpu> instances;
    instances.reserve(mData.instances.size());
    for (const MeshInstance& inst : mData.instances) instances.push_back(packInstance(inst, mData.meshes[inst.meshIndex]));
    if (!instances.empty()) mInstanceBuffer->setData(instances.data(), instances.size() * sizeof(InstanceGpu));
}

void Scene::updatePunctualLights() {
    // The LightCollection re-reads the lights' placement from mData and refreshes the light
    // array, the powers, the sampling tables and their GPU buffers.
    mLights->updateTransforms(mData);
}

void Scene::updateEmissiveTriangles(const std::vector<bool>&) {
    // World-space triangles, their powers (an animated scale changes the area), the directional
    // lights' share (the scene radius changes) and the alias table all follow the instances.
    mLights->updateTransforms(mData);
}

void Scene::uploadTextures(const SceneTextures& textures) {
    mTextureCount = uint32_t(textures.textures().size());
    mTexelCount = textures.texelCount();
    const VkPhysicalDeviceLimits& limits = mDevice->properties().limits;
    const uint32_t allowed = std::min({limits.maxPerStageDescriptorSamplers, limits.maxPerStageDescriptorSampledImages,
                                       limits.maxDescriptorSetSamplers, limits.maxDescriptorSetSampledImages});
    if (mTextureCount > allowed)
        throwError(mData.sourcePath, ": the materials use ", mTextureCount, " textures (one per texture and colour space); the device "
                   "binds at most ", allowed, " to a shader (maxPerStageDescriptorSampledImages and related limits)");
    const auto address = [](TextureWrap wrap) {
        return wrap == TextureWrap::ClampToEdge ? SamplerAddress::ClampToEdge
               : wrap == TextureWrap::MirroredRepeat ? SamplerAddress::MirroredRepeat : SamplerAddress::Repeat;
    };
    mSampledTextures.clear();
    for (const TextureLevels& t : textures.textures()) {
        SamplerDesc sampler;
        sampler.magLinear = t.sampler.magFilter == TextureFilter::Linear;
        sampler.minLinear = t.sampler.minFilter == TextureFilter::Linear;
        sampler.mip = t.sampler.mipFilter == MipFilter::Linear ? SamplerMip::Linear
                      : t.sampler.mipFilter == MipFilter::Nearest ? SamplerMip::Nearest : SamplerMip::None;
        sampler.addressU = address(t.sampler.wrapS);
        sampler.addressV = address(t.sampler.wrapT);
        mSampledTextures.push_back(SampledTexture::create(mDevice, t.width, t.height, t.levels,
                                                          t.linearized ? TexelFormat::RGBA16Unorm : TexelFormat::RGBA8Unorm,
                                                          sampler, t.bytes.data(), t.bytes.size()));
    }
}

void Scene::bindShaderData(ComputeVars& vars) const {
    const std::pair<const char*, std::shared_ptr<Buffer>> buffers[] = {
        {"SceneConstants", mConstantsBuffer}, {"SceneVertexPositions", mVertexBuffer}, {"SceneVertexNormals", mNormalBuffer},
        {"SceneIndices", mIndexBuffer},       {"SceneMeshes", mMeshBuffer},            {"SceneInstances", mInstanceBuffer},
        {"SceneMaterials", mMaterialBuffer},  {"SceneVertexTexCoords", mTexCoordBuffer}, {"SceneVertexTangents", mTangentBuffer},
    };
    for (const auto& [name, buffer] : buffers)
        if (vars.hasVariable(name)) vars.setBuffer(name, buffer);
    if (vars.hasVariable("gSceneTextures")) vars.setSampledTextures("gSceneTextures", mSampledTextures);
    mLights->bindShaderData(vars); // SceneLights, SceneLightSampling
    if (vars.hasVariable("gScene")) vars.setAccelerationStructure("gScene", mTlas);
    if (vars.hasVariable("gScenePrev")) vars.setAccelerationStructure("gScenePrev", previousTlas());
}

DefineList Scene::getDefines() const {
    bool point = false, spot = false, directional = false;
    for (const auto& l : mData.lights) {
        point |= l.type == LightType::Point;
        spot |= l.type == LightType::Spot;
        directional |= l.type == LightType::Directional;
    }
    return {
        {"SCENE_HAS_POINT_LIGHTS", point ? "1" : "0"},
        {"SCENE_HAS_SPOT_LIGHTS", spot ? "1" : "0"},
        {"SCENE_HAS_DIRECTIONAL_LIGHTS", directional ? "1" : "0"},
        {"SCENE_HAS_EMISSIVE_TRIANGLES", mEmissiveTriangleCount > 0 ? "1" : "0"},
        {"SCENE_HAS_ALPHA_TEST", mHasAlphaTest ? "1" : "0"},
        {"SCENE_HAS_EMISSIVE_TEXTURES", mLights->hasEmissiveTextures() ? "1" : "0"},
        {"SCENE_TEXTURE_COUNT", std::to_string(mTextureCount)},
    };
}

} // namespace viscache
