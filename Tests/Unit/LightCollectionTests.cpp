// Specification of the LightCollection and its alias table: which lights a scene has, what each
// one's power is (against closed forms and independent numerical integrals), and that both
// samplers draw exactly with the pdfs they report. Statistical checks use fixed seeds and state
// the probability with which a correct implementation would fail them.
#include "Scene/LightCollection.h"
#include "Core/Error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>

using namespace viscache;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// Upper quantile of the chi-square distribution with `dof` degrees of freedom at standard
/// normal quantile z (Wilson & Hilferty 1931; accurate to well under 1% for dof >= 30).
double chiSquareQuantile(double dof, double z) {
    const double a = 2.0 / (9.0 * dof);
    return dof * std::pow(1.0 - a + z * std::sqrt(a), 3.0);
}
constexpr double kZ999 = 3.0902; // one-sided 0.999 normal quantile: false-failure rate 1e-3

/// 24-bit uniform floats in [0, 1), as Shaders/Common/Random.glsl makes them.
struct Uniform24 {
    std::mt19937 rng;
    explicit Uniform24(uint32_t seed) : rng(seed) {}
    float operator()() { return float(rng() >> 8) * (1.0f / 16777216.0f); }
};

std::vector<double> randomWeights(size_t n, uint32_t seed, double zeroFraction) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> logWeight(-3.0, 3.0), unit(0.0, 1.0);
    std::vector<double> w(n);
    for (double& x : w) x = unit(rng) < zeroFraction ? 0.0 : std::pow(10.0, logWeight(rng));
    return w;
}

/// Pearson's statistic of `counts` against `pmf` over the bins with nonzero pmf; bins of zero
/// pmf must stay empty (returns infinity otherwise).
double chiSquare(const std::vector<uint64_t>& counts, const std::vector<double>& pmf, uint64_t draws, size_t& dof) {
    double x2 = 0.0;
    size_t bins = 0;
    for (size_t i = 0; i < counts.size(); ++i) {
        if (pmf[i] == 0.0) {
            if (counts[i] != 0) return INFINITY;
            continue;
        }
        const double expected = pmf[i] * double(draws);
        x2 += (double(counts[i]) - expected) * (double(counts[i]) - expected) / expected;
        ++bins;
    }
    dof = bins - 1;
    return x2;
}

Mesh quadMesh(float halfSize, uint32_t material) {
    Mesh m;
    m.name = "quad";
    m.positions = {vec3(-halfSize, 0, -halfSize), vec3(halfSize, 0, -halfSize), vec3(halfSize, 0, halfSize), vec3(-halfSize, 0, halfSize)};
    m.normals.assign(4, vec3(0, 1, 0));
    m.indices = {0, 2, 1, 0, 3, 2};
    m.materialIndex = material;
    return m;
}

/// Two materials (0: grey, 1: emitting `emission`), one unit quad mesh.
SceneData quadScene(vec3 emission) {
    SceneData data;
    data.sourcePath = "unit-quads";
    Material grey, light;
    light.emissive = emission;
    data.materials = {grey, light};
    data.meshes = {quadMesh(0.5f, 1), quadMesh(0.5f, 0)};
    return data;
}

PunctualLight pointLight(vec3 position, float intensity) {
    PunctualLight l;
    l.type = LightType::Point;
    l.position = position;
    l.intensity = intensity;
    return l;
}

PunctualLight spotLight(float inner, float outer, float intensity) {
    PunctualLight l;
    l.type = LightType::Spot;
    l.intensity = intensity;
    l.innerConeAngle = inner;
    l.outerConeAngle = outer;
    return l;
}

/// A collection with every kind of light and uneven powers.
std::shared_ptr<LightCollection> mixedCollection() {
    SceneData data = quadScene(vec3(4.0f, 2.0f, 1.0f));
    data.instances.push_back({0, 0, mat4(1)});
    data.instances.push_back({0, 1, glm::translate(mat4(1), vec3(3, 0, 0)) * glm::scale(mat4(1), vec3(2))});
    data.instances.push_back({1, 2, glm::translate(mat4(1), vec3(0, -1, 0))});
    data.lights.push_back(pointLight(vec3(0, 2, 0), 10.0f));
    data.lights.push_back(spotLight(0.2f, 0.5f, 30.0f));
    PunctualLight sun;
    sun.type = LightType::Directional;
    sun.intensity = 0.5f;
    data.lights.push_back(sun);
    return LightCollection::create(data);
}

// --- Alias table -----------------------------------------------------------------------------

TEST(AliasTable, ImpliedProbabilitiesEqualTheNormalizedWeightsToFloatPrecision) {
    for (size_t n : {1u, 2u, 7u, 64u, 1000u, 4096u}) {
        std::vector<double> w = randomWeights(n, uint32_t(n), 0.1);
        if (std::accumulate(w.begin(), w.end(), 0.0) == 0.0) w[0] = 1.0;
        AliasTable table(w);
        std::vector<double> implied = table.impliedPmf();
        // Column i contributes its own float probability, and each column aliased to i one
        // remainder 1 − prob: each of those carries at most 2^-24 of float rounding (half an
        // ulp below 1, plus what the double build left), scaled by 1/N.
        std::vector<uint32_t> aliasedTo(n, 0);
        for (size_t j = 0; j < n; ++j)
            if (table.aliases()[j] != j) ++aliasedTo[table.aliases()[j]];
        const double total = std::accumulate(w.begin(), w.end(), 0.0);
        for (size_t i = 0; i < n; ++i) {
            const double tolerance = double(1 + aliasedTo[i]) * std::ldexp(1.0, -24) / double(n) + 1e-15;
            EXPECT_NEAR(implied[i], w[i] / total, tolerance) << "n = " << n << ", outcome " << i;
            EXPECT_DOUBLE_EQ(table.pmf(i), w[i] / total);
        }
    }
}

TEST(AliasTable, ZeroWeightOutcomesAreNeverTheResultOfAColumn) {
    AliasTable table({0.0, 3.0, 0.0, 1.0, 0.0});
    std::vector<double> implied = table.impliedPmf();
    for (size_t i : {0u, 2u, 4u}) {
        EXPECT_EQ(implied[i], 0.0);
        EXPECT_EQ(table.probabilities()[i], 0.0f);
    }
    EXPECT_NEAR(implied[1], 0.75, 1e-7);
    EXPECT_NEAR(implied[3], 0.25, 1e-7);
}

TEST(AliasTable, RejectsNegativeNonFiniteAndAllZeroWeights) {
    EXPECT_THROW(AliasTable(std::vector<double>{}), Exception);
    EXPECT_THROW(AliasTable({1.0, -1.0}), Exception);
    EXPECT_THROW(AliasTable({1.0, NAN}), Exception);
    EXPECT_THROW(AliasTable({1.0, INFINITY}), Exception);
    EXPECT_THROW(AliasTable({0.0, 0.0}), Exception);
}

// 2^20 draws per table; the histogram's Pearson statistic must stay below the 0.999 quantile
// of chi-square(bins − 1): a correct sampler fails each check with probability 1e-3 (and with a
// fixed seed either always or never).
TEST(AliasTable, SamplingHistogramMatchesThePmfInAChiSquareTest) {
    constexpr uint64_t kDraws = 1u << 20;
    for (size_t n : {64u, 1024u}) {
        // Weights within two decades keep every expected count >= 5 (Pearson's rule of thumb).
        std::vector<double> w = randomWeights(n, 17u + uint32_t(n), 0.05);
        for (double& x : w)
            if (x != 0.0) x = 1.0 + std::fmod(x, 99.0);
        AliasTable table(w);
        const std::vector<double> pmf = table.impliedPmf();
        for (int oneNumber = 0; oneNumber < 2; ++oneNumber) {
            Uniform24 u(1234u + uint32_t(n) + uint32_t(oneNumber));
            std::vector<uint64_t> counts(n, 0);
            for (uint64_t d = 0; d < kDraws; ++d) {
                uint32_t i = oneNumber ? table.sample(u()) : table.sample(u(), u());
                ASSERT_LT(i, n);
                ++counts[i];
            }
            size_t dof = 0;
            const double x2 = chiSquare(counts, pmf, kDraws, dof);
            EXPECT_LT(x2, chiSquareQuantile(double(dof), kZ999))
                << "n = " << n << (oneNumber ? ", one random number" : ", two random numbers") << ", dof " << dof;
        }
    }
}

// --- Which lights, and their power -------------------------------------------------------------

TEST(LightCollection, PunctualLightsComeFirstThenEveryEmissiveTriangleOfEveryInstanceInWorldSpace) {
    SceneData data = quadScene(vec3(1.0f));
    const mat4 moved = glm::translate(mat4(1), vec3(5, 1, 0));
    data.instances.push_back({0, 0, mat4(1)});
    data.instances.push_back({1, 1, mat4(1)}); // not emissive
    data.instances.push_back({0, 2, moved});
    data.lights.push_back(pointLight(vec3(0, 3, 0), 1.0f));
    auto lights = LightCollection::create(data);
    ASSERT_EQ(lights->lightCount(), 5u);
    EXPECT_EQ(lights->punctualLightCount(), 1u);
    EXPECT_EQ(lights->emissiveTriangleCount(), 4u);
    EXPECT_EQ(lights->lights()[0].p0, vec4(0, 3, 0, lights->lights()[0].p0.w));
    EXPECT_EQ(lights->emissiveTriangleSource(2), uvec2(2, 0));
    // The third instance's first triangle, in world space.
    const Mesh& quad = data.meshes[0];
    const LightData& t = lights->lights()[1 + 2];
    EXPECT_EQ(vec3(t.p0), vec3(moved * vec4(quad.positions[quad.indices[0]], 1)));
    EXPECT_EQ(vec3(t.p1), vec3(moved * vec4(quad.positions[quad.indices[1]], 1)));
    EXPECT_EQ(vec3(t.p2), vec3(moved * vec4(quad.positions[quad.indices[2]], 1)));
    EXPECT_EQ(vec3(t.radiance), vec3(1.0f));
}

TEST(LightCollection, UnitTrianglePowerIsTwoPiAreaLuminanceBecauseBothFacesEmit) {
    EXPECT_NEAR(trianglePower(vec3(0), vec3(1, 0, 0), vec3(0, 1, 0), vec3(1.0f)), kPi, 1e-6);
    // Luminance of a coloured emitter: Rec.709 weights.
    const vec3 L(2.0f, 0.5f, 4.0f);
    EXPECT_NEAR(trianglePower(vec3(0), vec3(1, 0, 0), vec3(0, 1, 0), L), kPi * (0.2126 * 2 + 0.7152 * 0.5 + 0.0722 * 4), 1e-5);
    // A triangle scaled ×2 has four times the area, whichever way it faces.
    EXPECT_NEAR(trianglePower(vec3(0), vec3(0, 0, 2), vec3(0, 2, 0), vec3(1.0f)), 4.0 * kPi, 1e-5);
}

TEST(LightCollection, PointLightPowerIsFourPiIntensity) {
    EXPECT_NEAR(punctualLightPower(pointLight(vec3(0), 2.5f), 1.0f), 4.0 * kPi * 2.5, 1e-5);
    PunctualLight windowed = pointLight(vec3(0), 2.5f);
    windowed.range = 3.0f; // the range window is a falloff, not a change of what the light emits
    EXPECT_NEAR(punctualLightPower(windowed, 1.0f), 4.0 * kPi * 2.5, 1e-5);
}

/// 2π·I·∫ t(cos θ)² d cos θ of Lights.glsl's cone profile by the midpoint rule: an oracle that
/// shares no algebra with the closed form.
double spotPowerByQuadrature(float inner, float outer, float intensity) {
    const float cosOuter = std::cos(outer), cosInner = std::cos(inner);
    const float denom = std::max(cosInner - cosOuter, 1e-4f);
    constexpr int kSteps = 2000000;
    double sum = 0.0;
    for (int k = 0; k < kSteps; ++k) {
        const double c = -1.0 + 2.0 * (k + 0.5) / kSteps;
        const double t = std::clamp((c - double(cosOuter)) / double(denom), 0.0, 1.0);
        sum += t * t;
    }
    return 2.0 * kPi * intensity * sum * (2.0 / kSteps);
}

TEST(LightCollection, SpotLightPowerIntegratesTheSmoothConeOfTheShader) {
    struct Cone { float inner, outer; };
    for (Cone cone : {Cone{0.0f, 0.7853982f}, Cone{0.3f, 0.6f}, Cone{0.5f, 0.5f}, Cone{0.0f, 1.5707964f}, Cone{1.0f, 1.2f}}) {
        const double expected = spotPowerByQuadrature(cone.inner, cone.outer, 3.0f);
        EXPECT_NEAR(punctualLightPower(spotLight(cone.inner, cone.outer, 3.0f), 1.0f), expected, 1e-4 * expected)
            << "inner " << cone.inner << ", outer " << cone.outer;
    }
    // A hard-edged cone is a cap of solid angle 2π(1 − cos θ).
    EXPECT_NEAR(punctualLightPower(spotLight(0.5f, 0.5f, 1.0f), 1.0f), 2.0 * kPi * (1.0 - std::cos(0.5)), 1e-3);
}

TEST(LightCollection, DirectionalPowerIsIrradianceThroughTheScenesBoundingDisk) {
    SceneData data = quadScene(vec3(0.0f));
    data.instances.push_back({1, 0, glm::scale(mat4(1), vec3(4))}); // a 4×4 quad: radius 2√2
    PunctualLight sun;
    sun.type = LightType::Directional;
    sun.color = vec3(1.0f, 0.5f, 0.25f);
    sun.intensity = 2.0f;
    data.lights.push_back(sun);
    auto lights = LightCollection::create(data);
    const double radius = 2.0 * std::sqrt(2.0);
    EXPECT_NEAR(lights->sceneRadius(), radius, 1e-5);
    const double E = 2.0 * (0.2126 * 1.0 + 0.7152 * 0.5 + 0.0722 * 0.25);
    EXPECT_NEAR(lights->power(0), E * kPi * radius * radius, 1e-4);
}

// --- The samplers ------------------------------------------------------------------------------

TEST(LightCollection, PdfsOfBothSamplersSumToOne) {
    auto lights = mixedCollection();
    ASSERT_EQ(lights->lightCount(), 3u + 2u * 2u);
    for (LightSamplerType type : {LightSamplerType::Uniform, LightSamplerType::Power}) {
        double sum = 0.0;
        for (uint32_t i = 0; i < lights->lightCount(); ++i) sum += lights->pdf(type, i);
        EXPECT_NEAR(sum, 1.0, 1e-6) << toString(type);
        EXPECT_EQ(lights->pdf(type, lights->lightCount()), 0.0f) << "out of range";
    }
}

TEST(LightCollection, UniformPdfIsOneOverTheLightCount) {
    auto lights = mixedCollection();
    for (uint32_t i = 0; i < lights->lightCount(); ++i)
        EXPECT_EQ(lights->pdf(LightSamplerType::Uniform, i), 1.0f / float(lights->lightCount()));
}

TEST(LightCollection, PowerPdfIsPowerOverTotalPowerAndTheTableRealizesIt) {
    auto lights = mixedCollection();
    double total = 0.0;
    for (uint32_t i = 0; i < lights->lightCount(); ++i) total += lights->power(i);
    EXPECT_NEAR(lights->totalPower(), total, 1e-9 * total);
    std::vector<double> implied = lights->aliasTable().impliedPmf();
    for (uint32_t i = 0; i < lights->lightCount(); ++i) {
        const double expected = double(lights->power(i)) / total;
        EXPECT_NEAR(lights->pdf(LightSamplerType::Power, i), expected, 1e-6 * expected);
        EXPECT_NEAR(implied[i], expected, 1e-6);
        // The shader reads the same numbers.
        const LightSamplingEntry& e = lights->samplingEntries()[i];
        EXPECT_EQ(e.powerPdf, lights->pdf(LightSamplerType::Power, i));
        EXPECT_EQ(e.aliasProbability, lights->aliasTable().probabilities()[i]);
        EXPECT_EQ(e.alias, lights->aliasTable().aliases()[i]);
    }
}

TEST(LightCollection, SampleReturnsThePdfOfTheIndexItDrew) {
    auto lights = mixedCollection();
    Uniform24 u(99);
    for (LightSamplerType type : {LightSamplerType::Uniform, LightSamplerType::Power}) {
        for (int k = 0; k < 10000; ++k) {
            float pdf = -1.0f;
            uint32_t i = lights->sample(type, vec2(u(), u()), pdf);
            ASSERT_LT(i, lights->lightCount());
            ASSERT_EQ(pdf, lights->pdf(type, i));
            ASSERT_GT(pdf, 0.0f);
        }
    }
}

TEST(LightCollection, BlackLightsAreNeverDrawnByPowerAndAnAllBlackSceneFallsBackToUniform) {
    SceneData data = quadScene(vec3(1.0f));
    data.instances.push_back({0, 0, mat4(1)});
    data.lights.push_back(pointLight(vec3(0), 0.0f));
    auto lights = LightCollection::create(data);
    EXPECT_EQ(lights->pdf(LightSamplerType::Power, 0), 0.0f);
    EXPECT_NEAR(lights->pdf(LightSamplerType::Power, 1), 0.5f, 1e-7);

    SceneData black;
    black.materials = {Material{}};
    black.lights = {pointLight(vec3(0), 0.0f), pointLight(vec3(1), 0.0f)};
    auto none = LightCollection::create(black);
    EXPECT_EQ(none->totalPower(), 0.0);
    EXPECT_EQ(none->pdf(LightSamplerType::Power, 0), 0.5f);
    EXPECT_EQ(none->pdf(LightSamplerType::Power, 1), 0.5f);
}

TEST(LightCollection, NoLightsIsAnEmptyCollection) {
    SceneData data = quadScene(vec3(0.0f));
    data.instances.push_back({1, 0, mat4(1)});
    auto lights = LightCollection::create(data);
    EXPECT_EQ(lights->lightCount(), 0u);
    float pdf = 1.0f;
    EXPECT_EQ(lights->sample(LightSamplerType::Power, vec2(0.5f), pdf), 0u);
    EXPECT_EQ(pdf, 0.0f);
}

TEST(LightCollection, UpdateTransformsMovesTrianglesAndRescalesTheirPower) {
    SceneData data = quadScene(vec3(1.0f));
    data.instances.push_back({0, 0, mat4(1)});
    data.instances.push_back({0, 1, glm::translate(mat4(1), vec3(2, 0, 0))});
    auto lights = LightCollection::create(data);
    const float before = lights->power(2);
    EXPECT_NEAR(lights->pdf(LightSamplerType::Power, 2), 0.25f, 1e-7);
    const mat4 grown = glm::translate(mat4(1), vec3(0, 5, 0)) * glm::scale(mat4(1), vec3(3));
    lights->updateTransforms(data, {mat4(1), grown});
    EXPECT_NEAR(lights->power(2), 9.0f * before, 1e-5f * 9.0f * before);
    EXPECT_NEAR(lights->pdf(LightSamplerType::Power, 2), 9.0f / 20.0f, 1e-6);
    const Mesh& quad = data.meshes[0];
    EXPECT_EQ(vec3(lights->lights()[2].p0), vec3(grown * vec4(quad.positions[quad.indices[0]], 1)));
    EXPECT_THROW(lights->updateTransforms(data, {mat4(1)}), Exception) << "one transform per instance";
}

TEST(LightCollection, ParsesSamplerNamesAndRejectsOthers) {
    EXPECT_EQ(parseLightSamplerType("Uniform"), LightSamplerType::Uniform);
    EXPECT_EQ(parseLightSamplerType("Power"), LightSamplerType::Power);
    EXPECT_THROW(parseLightSamplerType("power"), Exception);
}

} // namespace
