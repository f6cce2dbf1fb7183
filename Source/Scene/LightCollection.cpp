#include "Scene/LightCollection.h"
#include "Core/ComputeProgram.h"
#include "Core/Error.h"
#include "Scene/SceneTextures.h"
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace viscache {

namespace {

constexpr double kPi = 3.14159265358979323846;
// The light types of Shaders/Scene/SceneTypes.glsl (kLightPoint ...), stored in p0.w as bits.
constexpr uint32_t kLightPoint = 0, kLightSpot = 1, kLightDirectional = 2, kLightTriangle = 3;

/// The header of the SceneLightSampling block (std430), followed by one entry per light.
struct LightSamplingHeader {
    uint32_t lightCount;
    float totalPower;
    uint32_t pad0, pad1;
};
static_assert(sizeof(LightSamplingHeader) == 16);

float typeBits(uint32_t type) {
    float f;
    std::memcpy(&f, &type, 4);
    return f;
}

bool emits(vec3 emission) { return emission.x > 0.0f || emission.y > 0.0f || emission.z > 0.0f; }

LightData packPunctualLight(const PunctualLight& l) {
    LightData g{};
    uint32_t type = l.type == LightType::Point ? kLightPoint : l.type == LightType::Spot ? kLightSpot : kLightDirectional;
    g.p0 = vec4(l.position, typeBits(type));
    g.p1 = vec4(glm::normalize(l.direction), l.range);
    g.p2 = vec4(0.0f, 0.0f, 0.0f, std::cos(l.outerConeAngle));
    g.radiance = vec4(l.color * l.intensity, std::cos(l.innerConeAngle));
    return g;
}

std::vector<mat4> placedTransforms(const SceneData& data) {
    std::vector<mat4> t;
    t.reserve(data.instances.size());
    for (const MeshInstance& inst : data.instances) t.push_back(inst.transform);
    return t;
}

/// emissiveTextureMean() of triangle `t` (its first index) of `mesh`. A triangle the grid found
/// black while a texel near it is not gets a thousandth of the factor: selection must keep a
/// non-zero probability wherever the shaders could find emission.
vec3 emissiveMeanOverTriangle(const SceneData& data, const Mesh& mesh, const Material& material, size_t t) {
    const std::vector<vec2>& set = mesh.texCoords[material.emissiveTexture.texCoord];
    vec2 uv[3];
    for (int k = 0; k < 3; ++k) uv[k] = mesh.indices[t + k] < set.size() ? set[mesh.indices[t + k]] : vec2(0.0f);
    bool anyNonZero = false;
    const vec3 mean = averageOverTriangle(data, material.emissiveTexture, uv, /*srgb*/ true, anyNonZero);
    if (emits(mean)) return mean;
    return anyNonZero ? vec3(1e-3f) : vec3(0.0f);
}

} // namespace

const char* toString(LightSamplerType type) { return type == LightSamplerType::Uniform ? "Uniform" : "Power"; }

LightSamplerType parseLightSamplerType(const std::string& name) {
    if (name == "Uniform") return LightSamplerType::Uniform;
    if (name == "Power") return LightSamplerType::Power;
    throwError("light sampler '", name, "' is not one of \"Uniform\", \"Power\"");
}

float luminance(vec3 rgb) { return glm::dot(rgb, vec3(0.2126f, 0.7152f, 0.0722f)); }

float trianglePower(vec3 p0, vec3 p1, vec3 p2, vec3 radiance) {
    // Exitance of a Lambertian emitter is π·L per face; both faces emit (Lights.glsl samples
    // emitters with |cos θ_light|, as pbrt-v4's DiffuseAreaLight with twoSided = true).
    double area = 0.5 * double(glm::length(glm::cross(p1 - p0, p2 - p0)));
    return float(2.0 * kPi * area * double(luminance(radiance)));
}

float punctualLightPower(const PunctualLight& light, float sceneRadius) {
    const double I = double(luminance(light.color * light.intensity));
    switch (light.type) {
    case LightType::Point:
        return float(4.0 * kPi * I);
    case LightType::Spot: {
        // Lights.glsl: I(θ) = I·t², t = clamp((cos θ − c_o) / max(c_i − c_o, 1e-4), 0, 1). The
        // flux is 2π·I·∫_{c_o}^{1} t(c)² dc: the ramp integrates to (c_e − c_o)³ / (3δ²) and the
        // plateau above c_e contributes 1 − c_e. Computed in double from the float cosines the
        // shader sees, so the MC check on the GPU measures the same profile.
        const double cosOuter = double(std::cos(light.outerConeAngle));
        const double cosInner = double(std::cos(light.innerConeAngle));
        const double delta = std::max(double(float(cosInner - cosOuter)), 1e-4);
        const double cosEnd = std::min(cosOuter + delta, 1.0);
        const double ramp = cosEnd > cosOuter ? std::pow(cosEnd - cosOuter, 3.0) / (3.0 * delta * delta) : 0.0;
        return float(2.0 * kPi * I * ((1.0 - cosEnd) + ramp));
    }
    case LightType::Directional:
        // A directional light's flux is unbounded (infinite extent); what matters for sampling
        // is how much of it reaches the scene: the irradiance through the scene's bounding disk.
        return float(kPi * double(sceneRadius) * double(sceneRadius) * I);
    }
    return 0.0f;
}

float sceneBoundingRadius(const SceneData& data, const std::vector<mat4>& instanceTransforms) {
    vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    bool any = false;
    for (size_t i = 0; i < data.instances.size() && i < instanceTransforms.size(); ++i) {
        const Mesh& mesh = data.meshes.at(data.instances[i].meshIndex);
        for (const vec3& p : mesh.positions) {
            vec3 w = vec3(instanceTransforms[i] * vec4(p, 1.0f));
            lo = glm::min(lo, w);
            hi = glm::max(hi, w);
            any = true;
        }
    }
    return any ? std::max(0.5f * glm::length(hi - lo), 1e-6f) : 1.0f;
}

std::shared_ptr<LightCollection> LightCollection::create(const SceneData& data) {
    std::shared_ptr<LightCollection> lights(new LightCollection());
    lights->build(data, placedTransforms(data), true);
    return lights;
}

void LightCollection::updateTransforms(const SceneData& data, const std::vector<mat4>& instanceTransforms) {
    if (instanceTransforms.size() != data.instances.size())
        throwError("LightCollection::updateTransforms: ", instanceTransforms.size(), " transforms for ",
                   data.instances.size(), " instances");
    build(data, instanceTransforms, false);
    if (!mDevice) return;
    // The first change of a frame keeps the frame's starting lights as the previous ones: the
    // current buffer becomes the previous one and the spare (same size: the light list does not
    // change) receives the new lights. Later changes in the same frame only overwrite.
    if (mPreviousIsCurrent) {
        if (!mPreviousLightBuffer) mPreviousLightBuffer = Buffer::create(mDevice, mLightBuffer->size());
        std::swap(mLightBuffer, mPreviousLightBuffer);
        mPreviousIsCurrent = false;
    }
    upload(mDevice);
}

void LightCollection::updateTransforms(const SceneData& data) { updateTransforms(data, placedTransforms(data)); }

void LightCollection::build(const SceneData& data, const std::vector<mat4>& instanceTransforms, bool firstBuild) {
    mSceneRadius = sceneBoundingRadius(data, instanceTransforms);
    std::vector<LightData> lights;
    std::vector<float> powers;
    for (const PunctualLight& l : data.lights) {
        lights.push_back(packPunctualLight(l));
        powers.push_back(punctualLightPower(l, mSceneRadius));
    }
    const uint32_t punctualCount = uint32_t(lights.size());
    std::vector<uvec2> sources;
    std::vector<vec3> means;
    bool textured = false;
    for (size_t i = 0; i < data.instances.size(); ++i) {
        const MeshInstance& inst = data.instances[i];
        if (inst.meshIndex >= data.meshes.size())
            throwError(data.sourcePath, ": instance ", i, " references mesh ", inst.meshIndex, " of ", data.meshes.size());
        const Mesh& mesh = data.meshes[inst.meshIndex];
        if (mesh.materialIndex >= data.materials.size())
            throwError(data.sourcePath, ": mesh '", mesh.name, "' uses material ", mesh.materialIndex, " of ", data.materials.size());
        const Material& material = data.materials[mesh.materialIndex];
        const vec3 emission = material.emissive;
        if (!emits(emission)) continue;
        const bool hasTexture = material.emissiveTexture.present();
        textured |= hasTexture;
        const mat4& toWorld = instanceTransforms[i];
        for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
            vec3 p[3];
            for (int k = 0; k < 3; ++k) p[k] = vec3(toWorld * vec4(mesh.positions[mesh.indices[t + k]], 1.0f));
            const size_t light = lights.size() - punctualCount;
            vec3 mean(1.0f);
            if (!firstBuild) mean = mTextureMeans[light];
            else if (hasTexture) mean = emissiveMeanOverTriangle(data, mesh, material, t);
            LightData g{};
            g.p0 = vec4(p[0], typeBits(kLightTriangle));
            // Where the shaders find the triangle's texture coordinates (Lights.glsl).
            g.p1 = vec4(p[1], typeBits(uint32_t(i)));
            g.p2 = vec4(p[2], typeBits(uint32_t(t / 3)));
            g.radiance = vec4(emission, hasTexture ? 1.0f : 0.0f);
            lights.push_back(g);
            powers.push_back(trianglePower(p[0], p[1], p[2], emission * mean));
            sources.emplace_back(uint32_t(i), uint32_t(t / 3));
            means.push_back(mean);
        }
    }
    if (!firstBuild && (lights.size() != mLights.size() || punctualCount != mPunctualCount))
        throwError(data.sourcePath, ": LightCollection::updateTransforms changed the light count from ", mLights.size(),
                   " to ", lights.size(), " (moving instances must not add or remove emitters)");
    mLights = std::move(lights);
    mTriangleSources = std::move(sources);
    mTextureMeans = std::move(means);
    mHasEmissiveTextures = textured;
    mPunctualCount = punctualCount;
    mEntries.assign(mLights.size(), LightSamplingEntry{});
    for (size_t i = 0; i < mLights.size(); ++i) mEntries[i].power = powers[i];
    buildSamplingTables();
}

void LightCollection::buildSamplingTables() {
    const size_t n = mEntries.size();
    mTotalPower = 0.0;
    mAliasTable = AliasTable();
    if (n == 0) return;
    std::vector<double> weights(n);
    for (size_t i = 0; i < n; ++i) {
        const float p = mEntries[i].power;
        if (!std::isfinite(p) || p < 0.0f)
            throwError("LightCollection: light ", i, " has power ", p, " (a negative or non-finite emission)");
        weights[i] = double(p);
        mTotalPower += weights[i];
    }
    // Only if every light is black: sample uniformly, so the power sampler still has a pdf that
    // matches what it draws (no light contributes anyway).
    if (!(mTotalPower > 0.0)) std::fill(weights.begin(), weights.end(), 1.0);
    mAliasTable = AliasTable(weights);
    for (size_t i = 0; i < n; ++i) {
        mEntries[i].powerPdf = float(mAliasTable.pmf(i));
        mEntries[i].aliasProbability = mAliasTable.probabilities()[i];
        mEntries[i].alias = mAliasTable.aliases()[i];
    }
}

float LightCollection::pdf(LightSamplerType type, uint32_t index) const {
    if (index >= lightCount()) return 0.0f;
    return type == LightSamplerType::Uniform ? 1.0f / float(lightCount()) : mEntries[index].powerPdf;
}

uint32_t LightCollection::sample(LightSamplerType type, vec2 u, float& pdfOut) const {
    const uint32_t n = lightCount();
    if (n == 0) {
        pdfOut = 0.0f;
        return 0;
    }
    uint32_t index = std::min(uint32_t(u.x * float(n)), n - 1u);
    if (type == LightSamplerType::Power) index = mAliasTable.sample(u.x, u.y);
    pdfOut = pdf(type, index);
    return index;
}

std::vector<uint8_t> LightCollection::samplingBufferBytes() const {
    LightSamplingHeader header{lightCount(), float(mTotalPower), 0u, 0u};
    std::vector<uint8_t> bytes(sizeof(header) + std::max<size_t>(mEntries.size(), 1) * sizeof(LightSamplingEntry), 0);
    std::memcpy(bytes.data(), &header, sizeof(header));
    if (!mEntries.empty()) std::memcpy(bytes.data() + sizeof(header), mEntries.data(), mEntries.size() * sizeof(LightSamplingEntry));
    return bytes;
}

void LightCollection::upload(std::shared_ptr<Device> device) {
    std::vector<LightData> lights = mLights;
    if (lights.empty()) lights.push_back({}); // keeps the buffer non-empty
    std::vector<uint8_t> sampling = samplingBufferBytes();
    const VkDeviceSize lightBytes = lights.size() * sizeof(LightData);
    if (mLightBuffer && mDevice == device && mLightBuffer->size() == lightBytes && mSamplingBuffer->size() == sampling.size()) {
        mLightBuffer->setData(lights.data(), lightBytes);
        mSamplingBuffer->setData(sampling.data(), sampling.size());
        return;
    }
    mDevice = std::move(device);
    mLightBuffer = Buffer::createFrom(mDevice, lights);
    mSamplingBuffer = Buffer::createFrom(mDevice, sampling);
}

void LightCollection::bindShaderData(ComputeVars& vars) const {
    if (!mLightBuffer) throwError("LightCollection::bindShaderData: upload() was not called");
    if (vars.hasVariable("SceneLights")) vars.setBuffer("SceneLights", mLightBuffer);
    if (vars.hasVariable("SceneLightSampling")) vars.setBuffer("SceneLightSampling", mSamplingBuffer);
    if (vars.hasVariable("ScenePrevLights")) vars.setBuffer("ScenePrevLights", previousLightBuffer());
}

} // namespace viscache
