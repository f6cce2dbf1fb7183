#include "Scene/Scene.h"
#include "Core/Error.h"
#include "Core/Log.h"
#include "Core/TrianglePresort.h"
#include "Scene/SceneImporter.h"
#include <chrono>
#include <cstring>

namespace viscache {

namespace {

// Host mirrors of Shaders/Scene/SceneTypes.glsl (std430).
struct MeshGpu { uint32_t firstIndex, firstVertex, triangleCount, materialIndex; };
struct InstanceGpu { mat4 objectToWorld; mat4 normalToWorld; uint32_t meshIndex, materialIndex, pad0, pad1; };
struct MaterialGpu { vec4 baseColor; vec4 emissive; float metallic, roughness, pad0, pad1; };
struct CameraGpu { vec4 positionW, forwardW, rightW, upW, nearFar; };
struct SceneConstantsGpu { CameraGpu camera; uint32_t lightCount, instanceCount, emissiveTriangleCount, punctualLightCount; };
static_assert(sizeof(MeshGpu) == 16);
static_assert(sizeof(InstanceGpu) == 144);
static_assert(sizeof(MaterialGpu) == 48);
static_assert(sizeof(SceneConstantsGpu) == 96);

double msSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

} // namespace

std::shared_ptr<Scene> Scene::load(std::shared_ptr<Device> device, const std::string& path) {
    auto start = std::chrono::steady_clock::now();
    SceneData data = importScene(path);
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
    scene->mCamera = scene->mData.cameras.front();
    auto start = std::chrono::steady_clock::now();
    scene->upload();
    if (scene->mLoadMs == 0) scene->mLoadMs = msSince(start);
    return scene;
}

void Scene::upload() {
    std::vector<vec4> positions, normals;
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
        }
        indices.insert(indices.end(), mesh.indices.begin(), mesh.indices.end());
        mTriangleCount += g.triangleCount;
    }
    if (positions.empty()) positions.emplace_back(0.0f); // keeps every buffer non-empty
    if (indices.empty()) indices.assign(3, 0u);
    if (meshes.empty()) meshes.push_back({});
    constexpr VkBufferUsageFlags kAsInput = VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_BUILD_INPUT_READ_ONLY_BIT_KHR;
    mVertexBuffer = Buffer::createFrom(mDevice, positions, kAsInput);
    mNormalBuffer = Buffer::createFrom(mDevice, normals);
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
        mBlas.push_back(BottomLevelAS::build(mDevice, desc));
    }
    mBlasBuildMs = msSince(blasStart);

    std::vector<InstanceGpu> instances;
    std::vector<AccelInstance> accelInstances;
    vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    for (size_t i = 0; i < mData.instances.size(); ++i) {
        const MeshInstance& inst = mData.instances[i];
        if (inst.meshIndex >= mData.meshes.size())
            throwError(mData.sourcePath, ": instance ", i, " references mesh ", inst.meshIndex, " of ", mData.meshes.size());
        const Mesh& mesh = mData.meshes[inst.meshIndex];
        InstanceGpu g{};
        g.objectToWorld = inst.transform;
        g.normalToWorld = glm::transpose(glm::inverse(inst.transform));
        g.meshIndex = inst.meshIndex;
        g.materialIndex = mesh.materialIndex;
        instances.push_back(g);
        for (const vec3& p : mesh.positions) {
            vec3 w = vec3(inst.transform * vec4(p, 1.0f));
            lo = glm::min(lo, w);
            hi = glm::max(hi, w);
        }
        if (mBlas[inst.meshIndex]) accelInstances.push_back({mBlas[inst.meshIndex], inst.transform, uint32_t(i), 0xff});
    }
    mSceneRadius = instances.empty() ? 1.0f : std::max(0.5f * glm::length(hi - lo), 1e-6f);
    if (instances.empty()) instances.push_back({});
    mInstanceBuffer = Buffer::createFrom(mDevice, instances);
    mTlas = TopLevelAS::build(mDevice, accelInstances);

    std::vector<MaterialGpu> materials;
    for (const Material& m : mData.materials)
        materials.push_back({m.baseColor, vec4(m.emissive, 0.0f), m.metallic, m.roughness, 0.0f, 0.0f});
    mMaterialBuffer = Buffer::createFrom(mDevice, materials);

    // One light array (punctual lights, then every emissive triangle in world space) with its
    // powers and sampling tables: the LightCollection owns both and their GPU buffers.
    mLights = LightCollection::create(mData);
    mLights->upload(mDevice);
    mLightCount = mLights->lightCount();
    mEmissiveTriangleCount = mLights->emissiveTriangleCount();
    const uint32_t punctualCount = mLights->punctualLightCount();

    mConstantsBuffer = Buffer::create(mDevice, sizeof(SceneConstantsGpu), MemoryUsage::Upload);
    updateCamera();
    logInfo("scene ", mData.sourcePath, ": ", mData.meshes.size(), " meshes, ", mData.instances.size(), " instances, ",
            mTriangleCount, " triangles, ", punctualCount, " punctual lights, ", mEmissiveTriangleCount, " emissive triangles");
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
    c.camera.nearFar = vec4(mCamera.nearZ, mCamera.farZ, 0.0f, 0.0f);
    c.lightCount = mLightCount;
    c.instanceCount = uint32_t(mData.instances.size());
    c.emissiveTriangleCount = mEmissiveTriangleCount;
    c.punctualLightCount = mLightCount - mEmissiveTriangleCount;
    mConstantsBuffer->setData(&c, sizeof(c));
}

SceneUpdateFlags Scene::update(double timeSeconds) {
    // Static content: nothing moves. (Node animation arrives with the animation importer.)
    return {};
}

void Scene::bindShaderData(ComputeVars& vars) const {
    const std::pair<const char*, std::shared_ptr<Buffer>> buffers[] = {
        {"SceneConstants", mConstantsBuffer}, {"SceneVertexPositions", mVertexBuffer}, {"SceneVertexNormals", mNormalBuffer},
        {"SceneIndices", mIndexBuffer},       {"SceneMeshes", mMeshBuffer},            {"SceneInstances", mInstanceBuffer},
        {"SceneMaterials", mMaterialBuffer},
    };
    for (const auto& [name, buffer] : buffers)
        if (vars.hasVariable(name)) vars.setBuffer(name, buffer);
    mLights->bindShaderData(vars); // SceneLights, SceneLightSampling
    if (vars.hasVariable("gScene")) vars.setAccelerationStructure("gScene", mTlas);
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
    };
}

} // namespace viscache
