// The light samplers and the lights' powers, measured on the GPU. For each scene and each
// sampler (uniform and power; sampleLightIndex with two random numbers and with one), a compute
// shader (Shaders/Tests/LightSampling.comp) draws 2^20 light indices with Scene/LightSampling.glsl
// and, for each, estimates that light's flux by Monte Carlo — irradiance sampled with
// Scene/Lights.glsl's sampleLight at a uniform point of a sphere around the light, times the
// sphere's area. The host then checks:
//   - the pdf the shader returned is lightSelectionPdf(index) and the host's pdf;
//   - the selection frequencies match the pdfs (per light, and Pearson's chi-square overall);
//   - each light's mean flux estimate matches its analytic power (LightCollection::power);
//   - Φ̂(i)/pdf(i) averages to the total power.
// Per-light bounds are k standard errors with k >= 4, widened (Bonferroni) so that a correct
// implementation fails a scene's family of per-light checks with probability <= 1e-3; the
// chi-square bound is its 0.999 quantile; the total-power bound is 4 standard errors
// (false failure 6e-5). Seeds are fixed, so the outcome is reproducible.
#include "Scene/Scene.h"
#include "Support/GpuTest.h"

#include <cmath>
#include <filesystem>

namespace viscache::test {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr uint32_t kSamples = 1u << 20;

struct SampleRecord {
    uint32_t index;
    float pdf;
    float pdfLookup;
    float fluxEstimate;
};
static_assert(sizeof(SampleRecord) == 16);

/// Smallest k >= 4 (in steps of 0.25) with `tests` · P(|Z| > k) <= alpha.
double bonferroniSigmas(size_t tests, double alpha = 1e-3) {
    double k = 4.0;
    while (double(tests) * std::erfc(k / std::sqrt(2.0)) > alpha) k += 0.25;
    return k;
}

/// Wilson–Hilferty upper quantile of chi-square(dof) at normal quantile z.
double chiSquareQuantile(double dof, double z) {
    const double a = 2.0 / (9.0 * dof);
    return dof * std::pow(1.0 - a + z * std::sqrt(a), 3.0);
}

Mesh quadMesh(vec2 halfSize, uint32_t material) {
    Mesh m;
    m.name = "quad";
    m.positions = {vec3(-halfSize.x, 0, -halfSize.y), vec3(halfSize.x, 0, -halfSize.y), vec3(halfSize.x, 0, halfSize.y),
                   vec3(-halfSize.x, 0, halfSize.y)};
    m.normals.assign(4, vec3(0, 1, 0));
    m.indices = {0, 2, 1, 0, 3, 2};
    m.materialIndex = material;
    return m;
}

MeshInstance placedInstance(uint32_t mesh, const mat4& transform) {
    MeshInstance inst; // no node: a scene built in code does not animate
    inst.meshIndex = mesh;
    inst.transform = transform;
    return inst;
}

/// Every light type with powers spread over three decades, so power and uniform sampling differ
/// and the alias table has real aliases: 12 emissive quads of different sizes and emissions,
/// tilted; a point light, two spot lights (smooth and hard-edged cones), a black point light
/// (zero power: power sampling never draws it) and a directional light.
SceneData mixedLightsScene() {
    SceneData data;
    data.sourcePath = "mixed-lights";
    Material ground;
    ground.baseColor = vec4(0.5f, 0.5f, 0.5f, 1);
    data.materials.push_back(ground);
    data.meshes.push_back(quadMesh(vec2(10.0f), 0));
    data.instances.push_back(placedInstance(0, mat4(1)));
    for (int k = 0; k < 12; ++k) {
        Material emitter;
        emitter.emissive = vec3(0.5f + float(k % 4), 1.0f + 0.5f * float(k % 3), 0.25f) * std::pow(2.0f, float(k % 5));
        data.materials.push_back(emitter);
        data.meshes.push_back(quadMesh(vec2(0.1f + 0.15f * float(k), 0.2f + 0.05f * float(k % 3)), uint32_t(k + 1)));
        mat4 placed = glm::translate(mat4(1), vec3(float(k % 4) * 3.0f - 4.5f, 2.0f + float(k / 4), float(k / 4) * 2.0f - 2.0f)) *
                      glm::rotate(mat4(1), 0.3f * float(k), glm::normalize(vec3(1, 0.5f, 0.2f)));
        data.instances.push_back(placedInstance(uint32_t(k + 1), placed));
    }
    PunctualLight point;
    point.type = LightType::Point;
    point.position = vec3(0, 4, 0);
    point.color = vec3(1.0f, 0.9f, 0.8f);
    point.intensity = 20.0f;
    PunctualLight spot;
    spot.type = LightType::Spot;
    spot.position = vec3(3, 5, 1);
    spot.direction = glm::normalize(vec3(-0.3f, -1, 0));
    spot.intensity = 200.0f;
    spot.innerConeAngle = 0.25f;
    spot.outerConeAngle = 0.6f;
    PunctualLight hardSpot = spot;
    hardSpot.position = vec3(-3, 5, -1);
    hardSpot.intensity = 50.0f;
    hardSpot.innerConeAngle = hardSpot.outerConeAngle = 0.4f;
    PunctualLight black = point;
    black.intensity = 0.0f;
    PunctualLight sun;
    sun.type = LightType::Directional;
    sun.direction = glm::normalize(vec3(0.2f, -1, 0.1f));
    sun.intensity = 0.05f;
    data.lights = {point, spot, hardSpot, black, sun};
    return data;
}

class LightCollectionGpuTest : public GpuTest {
protected:
    std::vector<SampleRecord> draw(const Scene& scene, LightSamplerType type, bool oneNumber, uint32_t seed) {
        DefineList defines = scene.getDefines();
        defines["LIGHT_SAMPLER_POWER"] = type == LightSamplerType::Power ? "1" : "0";
        defines["ONE_RANDOM_NUMBER"] = oneNumber ? "1" : "0";
        auto program = ComputeProgram::create(device, {"Tests/LightSampling.comp", defines});
        ComputeVars vars(program);
        scene.bindShaderData(vars);
        auto out = Buffer::create(device, kSamples * sizeof(SampleRecord));
        vars.setBuffer("Samples", out);
        vars.set("gSampleCount", kSamples);
        vars.set("gSeed", seed);
        ctx->begin();
        ctx->dispatch(vars, uvec3(kSamples, 1, 1));
        ctx->submit();
        return out->read<SampleRecord>(kSamples);
    }

    void checkScene(const Scene& scene) {
        const LightCollection& lights = *scene.lights();
        const uint32_t n = lights.lightCount();
        ASSERT_GT(n, 0u);
        const double k = bonferroniSigmas(n);
        uint32_t seed = 1;
        for (LightSamplerType type : {LightSamplerType::Uniform, LightSamplerType::Power}) {
            for (bool oneNumber : {false, true}) {
                SCOPED_TRACE(concat(scene.path(), ", ", toString(type), oneNumber ? ", one random number" : ", two random numbers"));
                std::vector<SampleRecord> samples = draw(scene, type, oneNumber, seed++);

                std::vector<uint64_t> counts(n, 0);
                std::vector<double> fluxSum(n, 0.0), fluxSumSq(n, 0.0);
                std::vector<bool> byConvention(n, false);
                double totalSum = 0.0, totalSumSq = 0.0;
                size_t pdfMismatches = 0;
                for (const SampleRecord& s : samples) {
                    ASSERT_LT(s.index, n);
                    const float hostPdf = lights.pdf(type, s.index);
                    if (s.pdf != s.pdfLookup || std::abs(s.pdf - hostPdf) > 1e-6f * hostPdf || !(s.pdf > 0.0f)) ++pdfMismatches;
                    ++counts[s.index];
                    // Directional lights have a power by convention only; count it as known.
                    byConvention[s.index] = s.fluxEstimate < 0.0f;
                    const double flux = byConvention[s.index] ? double(lights.power(s.index)) : double(s.fluxEstimate);
                    fluxSum[s.index] += flux;
                    fluxSumSq[s.index] += flux * flux;
                    const double weighted = flux / double(hostPdf);
                    totalSum += weighted;
                    totalSumSq += weighted * weighted;
                }
                EXPECT_EQ(pdfMismatches, 0u) << "samples whose pdf differs from lightSelectionPdf or the host's";

                // Selection frequencies.
                double x2 = 0.0;
                size_t bins = 0, frequencyFailures = 0;
                for (uint32_t i = 0; i < n; ++i) {
                    const double p = double(lights.pdf(type, i));
                    if (p == 0.0) {
                        EXPECT_EQ(counts[i], 0u) << "light " << i << " has pdf 0 but was drawn";
                        continue;
                    }
                    const double expected = p * kSamples;
                    const double se = std::sqrt(kSamples * p * (1.0 - p));
                    if (std::abs(double(counts[i]) - expected) > k * se) {
                        if (++frequencyFailures <= 5)
                            ADD_FAILURE() << "light " << i << ": drawn " << counts[i] << " times, expected " << expected
                                          << " ± " << k << "·" << se;
                    }
                    x2 += (double(counts[i]) - expected) * (double(counts[i]) - expected) / expected;
                    ++bins;
                }
                EXPECT_EQ(frequencyFailures, 0u);
                if (bins > 1) {
                    EXPECT_LT(x2, chiSquareQuantile(double(bins - 1), 3.0902)) << "chi-square over " << bins << " lights";
                }

                // Each light's flux, where it was drawn often enough for a standard error.
                size_t powerFailures = 0, checkedLights = 0;
                double worstSigmas = 0.0;
                for (uint32_t i = 0; i < n; ++i) {
                    if (counts[i] < 30 || byConvention[i]) continue;
                    const double m = double(counts[i]);
                    const double mean = fluxSum[i] / m;
                    const double var = std::max(fluxSumSq[i] / m - mean * mean, 0.0);
                    const double se = std::sqrt(var / (m - 1.0));
                    const double analytic = double(lights.power(i));
                    const double sigmas = se > 0.0 ? std::abs(mean - analytic) / se : 0.0;
                    worstSigmas = std::max(worstSigmas, sigmas);
                    ++checkedLights;
                    if (std::abs(mean - analytic) > k * se + 1e-6 * analytic && ++powerFailures <= 5)
                        ADD_FAILURE() << "light " << i << ": MC flux " << mean << " ± " << se << " (n = " << counts[i]
                                      << "), analytic " << analytic;
                }
                EXPECT_EQ(powerFailures, 0u);
                size_t positive = 0;
                for (uint32_t i = 0; i < n; ++i) positive += lights.power(i) > 0.0f ? 1 : 0;
                size_t directional = 0;
                for (uint32_t i = 0; i < n; ++i) directional += byConvention[i] ? 1 : 0;
                if (type == LightSamplerType::Uniform) {
                    EXPECT_EQ(checkedLights + directional, n) << "every light drawn >= 30 times";
                }

                const double mean = totalSum / kSamples;
                const double se = std::sqrt(std::max(totalSumSq / kSamples - mean * mean, 0.0) / (kSamples - 1.0));
                EXPECT_NEAR(mean, lights.totalPower(), 4.0 * se + 1e-6 * lights.totalPower()) << "E[Φ̂(i)/pdf(i)] vs Σ power";
                std::printf("[ %s, %s, %s ] lights %u (%zu of positive power), total power %.6g, MC %.6g ± %.3g; "
                            "chi-square %.1f (%zu dof); worst per-light flux deviation %.2f SE (bound %.2f)\n",
                            scene.path().c_str(), toString(type), oneNumber ? "1 number" : "2 numbers", n, positive,
                            lights.totalPower(), mean, se, x2, bins > 0 ? bins - 1 : 0, worstSigmas, k);
            }
        }
    }
};

TEST_F(LightCollectionGpuTest, MixedLightTypesPowersAndSelectionFrequenciesMatch) {
    auto scene = Scene::create(device, mixedLightsScene());
    ASSERT_EQ(scene->lights()->lightCount(), 5u + 24u);
    checkScene(*scene);
}

TEST_F(LightCollectionGpuTest, CornellLightsPowersAndSelectionFrequenciesMatch) {
    const std::string path = sourcePath("Scenes/CornellLights.gltf");
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is not there";
    auto scene = Scene::load(device, path);
    EXPECT_EQ(scene->lights()->emissiveTriangleCount(), 128u) << "64 ceiling tiles, two triangles each";
    checkScene(*scene);
}

TEST_F(LightCollectionGpuTest, CityPowersAndSelectionFrequenciesMatch) {
    const std::string path = sourcePath("Scenes/City.gltf");
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is not there";
    auto scene = Scene::load(device, path);
    EXPECT_GE(scene->lights()->emissiveTriangleCount(), 2000u) << ">= 1000 emissive quads";
    checkScene(*scene);
}

} // namespace
} // namespace viscache::test
