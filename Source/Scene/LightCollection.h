#pragma once
// Every light of a scene in one array — punctual lights first, then each emissive triangle of
// each instance in world space — with the power of each and the tables that sample them
// (Falcor's LightCollection + pbrt-v4's UniformLightSampler / PowerLightSampler, reduced to
// what the shaders model). Shaders read it through Shaders/Scene/LightSampling.glsl.
#include "Core/Buffer.h"
#include "Scene/AliasTable.h"
#include "Scene/SceneData.h"
#include <memory>
#include <vector>

namespace viscache {

class ComputeVars;

/// std430 mirror of LightData in Shaders/Scene/SceneTypes.glsl (the light array, SceneLights).
struct LightData {
    vec4 p0, p1, p2, radiance;
};
static_assert(sizeof(LightData) == 64);

/// std430 mirror of LightSamplingEntry in Shaders/Scene/LightSampling.glsl: per light its power,
/// its power-sampling pdf, and its alias-table column.
struct LightSamplingEntry {
    float power;            ///< scalar flux (luminance of the RGB flux), see LightCollection
    float powerPdf;         ///< power / Σ power: the pdf the power sampler selects it with
    float aliasProbability; ///< column keeps this light when the coin is below this
    uint32_t alias;         ///< otherwise it selects this light
};
static_assert(sizeof(LightSamplingEntry) == 16);

/// How a light is chosen for next-event estimation.
enum class LightSamplerType : uint32_t {
    Uniform = 0, ///< pdf = 1/N
    Power = 1,   ///< pdf = power / Σ power (alias table)
};
const char* toString(LightSamplerType type);
/// "Uniform" | "Power"; throws naming the value otherwise.
LightSamplerType parseLightSamplerType(const std::string& name);

/// Luminance of linear Rec.709 RGB (the same weights as Shaders/Common/Math.glsl).
float luminance(vec3 rgb);

/// Scalar power of each light, in the renderer's units (glTF intensities used as W/sr and W/m²,
/// emission as radiance; docs/DESIGN.md, "Scenes and shading"), as luminance of the RGB flux:
///   emissive triangle  2π·A·L  — it emits from both faces (Lights.glsl uses |cos θ_light|);
///   point              4π·I    — the glTF range window is a falloff, not a loss of flux;
///   spot               2π·I·∫ t(cos θ)² d cos θ, with t the clamped linear ramp of Lights.glsl
///                      (closed form: 2π·I·[(1 − c_e) + (c_e − c_o)³ / (3δ²)], δ = max(c_i − c_o,
///                      1e-4), c_e = min(c_o + δ, 1));
///   directional        E·π·R², R = the scene's bounding-sphere radius: the flux the light sends
///                      through the disk the scene occupies, a bounded share that grows with E.
float trianglePower(vec3 p0, vec3 p1, vec3 p2, vec3 radiance);
float punctualLightPower(const PunctualLight& light, float sceneRadius);

/// Radius of the bounding sphere (half the world AABB diagonal) of all instances placed with
/// `instanceTransforms`, as Scene::sceneRadius(); 1 for an empty scene.
float sceneBoundingRadius(const SceneData& data, const std::vector<mat4>& instanceTransforms);

class LightCollection {
public:
    /// Builds from the scene's lights and materials with the instances where they are placed in
    /// `data` (no GPU work: CPU tests use this directly).
    static std::shared_ptr<LightCollection> create(const SceneData& data);

    /// Instances moved: rewrites the world-space triangles, their powers, the directional
    /// lights' power (the scene radius may change), punctual lights from `data.lights`, the
    /// sampling tables, and the GPU buffers if uploaded. The set of lights stays the same.
    void updateTransforms(const SceneData& data, const std::vector<mat4>& instanceTransforms);
    /// The same, with the instances where `data` places them now.
    void updateTransforms(const SceneData& data);

    uint32_t lightCount() const { return uint32_t(mLights.size()); }
    uint32_t punctualLightCount() const { return mPunctualCount; }
    uint32_t emissiveTriangleCount() const { return lightCount() - mPunctualCount; }
    const std::vector<LightData>& lights() const { return mLights; }
    const std::vector<LightSamplingEntry>& samplingEntries() const { return mEntries; }
    const AliasTable& aliasTable() const { return mAliasTable; }
    float power(uint32_t index) const { return mEntries[index].power; }
    double totalPower() const { return mTotalPower; }
    float sceneRadius() const { return mSceneRadius; }
    /// For light `lightCount() - emissiveTriangleCount() + k`: which instance and which triangle
    /// (in the mesh's current index order) it came from.
    uvec2 emissiveTriangleSource(uint32_t k) const { return mTriangleSources[k]; }
    /// Whether some emitting material has an emissive texture (SCENE_HAS_EMISSIVE_TEXTURES).
    bool hasEmissiveTextures() const { return mHasEmissiveTextures; }
    /// For emissive triangle k: the mean of its emissive texture over it (averageOverTriangle),
    /// by which its power, and so its selection probability, is scaled; 1 without a texture.
    /// The shaders still shade every sampled point with the texel there, so the estimate stays
    /// unbiased; a triangle whose texels are all black has power 0 and is never selected.
    vec3 emissiveTextureMean(uint32_t k) const { return mTextureMeans[k]; }

    /// The probability that `type` selects light `index`; equals what sample() and the shaders'
    /// lightSelectionPdf() use. A light of zero power has power pdf 0: it cannot contribute.
    float pdf(LightSamplerType type, uint32_t index) const;
    /// Host mirror of sampleLightIndex(vec2 u, out float pdf) in LightSampling.glsl.
    uint32_t sample(LightSamplerType type, vec2 u, float& pdf) const;

    /// Creates (first call) or refreshes the GPU buffers SceneLights and SceneLightSampling.
    void upload(std::shared_ptr<Device> device);
    /// Binds those of the blocks the program uses (upload() first): SceneLights,
    /// SceneLightSampling and ScenePrevLights (previousLightBuffer()).
    void bindShaderData(ComputeVars& vars) const;
    std::shared_ptr<Buffer> lightBuffer() const { return mLightBuffer; }
    /// The light array as it was before the latest updateTransforms() since beginFrame(): what
    /// the previous frame's shaders saw. It is lightBuffer() itself when nothing changed.
    std::shared_ptr<Buffer> previousLightBuffer() const { return mPreviousIsCurrent ? mLightBuffer : mPreviousLightBuffer; }
    /// A new frame starts: the lights it begins with are the previous frame's. (Scene::update()
    /// calls it before moving anything.)
    void beginFrame() { mPreviousIsCurrent = true; }
    std::shared_ptr<Buffer> samplingBuffer() const { return mSamplingBuffer; }

private:
    LightCollection() = default;
    void build(const SceneData& data, const std::vector<mat4>& instanceTransforms, bool firstBuild);
    void buildSamplingTables();
    std::vector<uint8_t> samplingBufferBytes() const;

    std::vector<LightData> mLights;
    std::vector<LightSamplingEntry> mEntries;
    std::vector<uvec2> mTriangleSources; ///< (instance, triangle) per emissive triangle
    /// Per emissive triangle, emissiveTextureMean(); computed at the first build (a mesh's
    /// texture coordinates do not move with its instance).
    std::vector<vec3> mTextureMeans;
    bool mHasEmissiveTextures = false;
    AliasTable mAliasTable;
    uint32_t mPunctualCount = 0;
    double mTotalPower = 0.0;
    float mSceneRadius = 1.0f;
    std::shared_ptr<Device> mDevice;
    std::shared_ptr<Buffer> mLightBuffer;
    std::shared_ptr<Buffer> mSamplingBuffer;
    /// The other of two light buffers: after a change within a frame it holds the light array
    /// the frame began with (the buffers swap instead of copying).
    std::shared_ptr<Buffer> mPreviousLightBuffer;
    bool mPreviousIsCurrent = true;
};

} // namespace viscache
