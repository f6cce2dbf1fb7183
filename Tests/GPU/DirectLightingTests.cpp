// GBufferRT + DirectLighting against closed-form direct lighting: one point light over a
// diffuse-ish plane is deterministic (one light, one sample) with either light sampler, so every
// lit pixel must equal f·cosθ·I/d² computed on the CPU, and pixels behind an occluder must be
// exactly black. With two point lights the estimate is random, its variance known in closed
// form, so both samplers are checked for unbiasedness against the sum of the closed forms.
#include "RenderGraph/RenderGraph.h"
#include "Scene/Scene.h"
#include "Support/BrdfOracle.h"
#include "Support/GpuTest.h"
#include "Support/TestScenes.h"
#include <cmath>
#include <nlohmann/json.hpp>

namespace viscache::test {
namespace {

class DirectLightingTest : public GpuTest {
protected:
    std::shared_ptr<Scene> makeScene(bool withOccluder, std::vector<PunctualLight> lights = {}) {
        SceneData data;
        data.sourcePath = "analytic-plane";
        Material ground;
        ground.baseColor = vec4(0.6f, 0.5f, 0.4f, 1);
        ground.metallic = 0.0f;
        ground.roughness = 0.8f;
        data.materials = {ground};
        data.meshes.push_back(quadMesh("ground", vec3(0), vec2(4), 0));
        data.instances.push_back({0, 0, mat4(1)});
        if (withOccluder) {
            // A 1x1 quad at height 1 above (1.5, 0, 0): the light at height 2 casts its shadow
            // onto the ground at twice the offset: x in [2, 4], z in [-1, 1].
            data.meshes.push_back(quadMesh("occluder", vec3(1.5f, 1.0f, 0), vec2(0.5f), 0));
            data.instances.push_back({1, 1, mat4(1)});
        }
        PunctualLight light;
        light.type = LightType::Point;
        light.position = vec3(0, 2, 0);
        light.intensity = 10.0f;
        data.lights = lights.empty() ? std::vector<PunctualLight>{light} : lights;
        Camera cam;
        cam.position = vec3(0, 6, 0.01f);
        cam.target = vec3(0);
        cam.up = vec3(0, 0, -1);
        cam.verticalFovRadians = 1.2f;
        data.cameras = {cam};
        return Scene::create(device, data);
    }

    struct Frame { std::vector<float> color, posW; double shadowRays; };

    Frame render(const std::shared_ptr<Scene>& scene, uvec2 dims, const std::string& lightSampler = "Power",
                 uint32_t samplesPerPixel = 1) {
        auto graph = RenderGraph::create(device, "DirectLightingTest");
        graph->createPass("GBufferRT", "GBufferRT");
        graph->createPass("DirectLighting", "DirectLighting",
                          Properties(nlohmann::json{{"lightSampler", lightSampler}, {"samplesPerPixel", samplesPerPixel}}));
        for (const char* c : {"posW", "normW", "faceNormalW", "albedo", "viewW", "mtlParams", "emissive"})
            graph->addEdge(std::string("GBufferRT.") + c, std::string("DirectLighting.") + c);
        graph->markOutput("DirectLighting.color");
        graph->markOutput("GBufferRT.posW");
        graph->onResize(dims);
        graph->setScene(*ctx, scene);
        ctx->begin();
        graph->execute(*ctx);
        ctx->submit();
        graph->endFrame(*ctx);
        return {graph->getOutput("DirectLighting.color")->readRGBA(), graph->getOutput("GBufferRT.posW")->readRGBA(),
                graph->getStatistics().at("DirectLighting").at("shadowRays")};
    }
};

TEST_F(DirectLightingTest, PointLightOverPlaneMatchesClosedForm) {
  auto scene = makeScene(false);
  for (const char* sampler : {"Uniform", "Power"}) {
    SCOPED_TRACE(sampler);
    const uvec2 dims(48, 48);
    Frame f = render(scene, dims, sampler);
    const vec3 lightPos(0, 2, 0), camPos(0, 6, 0.01f);
    size_t surfacePixels = 0;
    double maxRelError = 0;
    for (size_t i = 0; i < size_t(dims.x) * dims.y; ++i) {
        ASSERT_TRUE(std::isfinite(f.color[i * 4]) && std::isfinite(f.color[i * 4 + 1]) && std::isfinite(f.color[i * 4 + 2]));
        if (f.posW[i * 4 + 3] == 0.0f) {
            EXPECT_EQ(f.color[i * 4], 0.0f);
            continue;
        }
        ++surfacePixels;
        vec3 p(f.posW[i * 4], f.posW[i * 4 + 1], f.posW[i * 4 + 2]);
        vec3 toLight = lightPos - p;
        float d2 = glm::dot(toLight, toLight);
        vec3 L = toLight / std::sqrt(d2), V = glm::normalize(camPos - p);
        vec3 expected = gltfBrdfCosine(vec3(0.6f, 0.5f, 0.4f), 0.0f, 0.8f, vec3(0, 1, 0), V, L) * 10.0f / d2;
        for (int c = 0; c < 3; ++c) {
            double rel = std::abs(f.color[i * 4 + c] - expected[c]) / std::max(expected[c], 1e-6f);
            maxRelError = std::max(maxRelError, rel);
        }
    }
    EXPECT_GT(surfacePixels, dims.x * dims.y / 2);
    EXPECT_LT(maxRelError, 1e-3) << "largest relative error over " << surfacePixels << " surface pixels";
    // One light sample per surface pixel, each one shadow ray (the light is above every point).
    EXPECT_EQ(f.shadowRays, double(surfacePixels));
  }
}

TEST_F(DirectLightingTest, OccluderCastsAnExactlyBlackShadow) {
    auto scene = makeScene(true);
    const uvec2 dims(64, 64);
    Frame f = render(scene, dims);
    size_t inShadow = 0, lit = 0;
    for (size_t i = 0; i < size_t(dims.x) * dims.y; ++i) {
        vec3 p(f.posW[i * 4], f.posW[i * 4 + 1], f.posW[i * 4 + 2]);
        if (f.posW[i * 4 + 3] == 0.0f || p.y > 0.5f) continue; // background or the occluder itself
        // Well inside the shadow footprint x in [2,4], z in [-1,1] (a margin absorbs pixel size).
        if (p.x > 2.2f && p.x < 3.8f && std::abs(p.z) < 0.8f) {
            ++inShadow;
            EXPECT_EQ(f.color[i * 4 + 1], 0.0f) << "shadowed ground at (" << p.x << ", " << p.z << ")";
        } else if (p.x < 1.8f || std::abs(p.z) > 1.2f) {
            ++lit;
            EXPECT_GT(f.color[i * 4 + 1], 0.0f) << "lit ground at (" << p.x << ", " << p.z << ")";
        }
    }
    EXPECT_GT(inShadow, 20u);
    EXPECT_GT(lit, 500u);
}

// Two point lights, 10 and 1 W/sr: a pixel's estimate averages N draws of c_j / p_j (c_j the
// closed-form contribution of light j, p_j its selection pdf), so its mean is c_0 + c_1 and its
// variance (Σ c_j²/p_j − (Σ c_j)²) / N is known exactly. Per pixel the error must stay within
// k standard deviations (k Bonferroni-widened from 4 so the family fails with probability
// <= 1e-3), and the error summed over all pixels within 4 (false failure 6e-5).
TEST_F(DirectLightingTest, TwoPointLightsAreUnbiasedWithBothSamplers) {
    PunctualLight bright, dim;
    bright.type = dim.type = LightType::Point;
    bright.position = vec3(-1.0f, 2.0f, 0.0f);
    bright.intensity = 10.0f;
    dim.position = vec3(1.5f, 1.0f, 0.5f);
    dim.intensity = 1.0f;
    auto scene = makeScene(false, {bright, dim});
    const uvec2 dims(40, 40);
    const uint32_t spp = 16;
    const vec3 camPos(0, 6, 0.01f);
    double predictedVariance[2] = {0, 0};
    for (LightSamplerType type : {LightSamplerType::Uniform, LightSamplerType::Power}) {
        SCOPED_TRACE(toString(type));
        const float p[2] = {scene->lights()->pdf(type, 0), scene->lights()->pdf(type, 1)};
        if (type == LightSamplerType::Power) {
            EXPECT_NEAR(p[0], 10.0f / 11.0f, 1e-6f);
        }
        Frame f = render(scene, dims, toString(type), spp);
        double errorSum = 0.0, varianceSum = 0.0, squaredError = 0.0;
        size_t pixels = 0, outliers = 0;
        const double k = [&] {
            double s = 4.0;
            while (double(dims.x * dims.y) * std::erfc(s / std::sqrt(2.0)) > 1e-3) s += 0.25;
            return s;
        }();
        for (size_t i = 0; i < size_t(dims.x) * dims.y; ++i) {
            if (f.posW[i * 4 + 3] == 0.0f) continue;
            vec3 x(f.posW[i * 4], f.posW[i * 4 + 1], f.posW[i * 4 + 2]);
            const vec3 V = glm::normalize(camPos - x);
            double c[2];
            for (int j = 0; j < 2; ++j) {
                const PunctualLight& l = j == 0 ? bright : dim;
                const vec3 toLight = l.position - x;
                const float d2 = glm::dot(toLight, toLight);
                // Green channel: one scalar per pixel is enough.
                c[j] = double(gltfBrdfCosine(vec3(0.6f, 0.5f, 0.4f), 0.0f, 0.8f, vec3(0, 1, 0), V, toLight / std::sqrt(d2)).y) *
                       l.intensity / d2;
            }
            const double mean = c[0] + c[1];
            const double variance = (c[0] * c[0] / p[0] + c[1] * c[1] / p[1] - mean * mean) / spp;
            const double error = double(f.color[i * 4 + 1]) - mean;
            if (std::abs(error) > k * std::sqrt(variance) + 1e-5 * mean) ++outliers;
            errorSum += error;
            varianceSum += variance;
            squaredError += error * error;
            ++pixels;
        }
        ASSERT_GT(pixels, 800u);
        EXPECT_EQ(outliers, 0u) << "pixels beyond " << k << " standard deviations";
        EXPECT_LT(std::abs(errorSum), 4.0 * std::sqrt(varianceSum)) << "summed error over " << pixels << " pixels";
        predictedVariance[int(type)] = varianceSum;
        std::printf("[ %s ] %zu pixels: summed error %.4g (SD %.4g), mean squared error %.4g (predicted %.4g)\n",
                    toString(type), pixels, errorSum, std::sqrt(varianceSum), squaredError / pixels, varianceSum / pixels);
    }
    // What power sampling is for: with pdfs 10/11 and 1/11 the image's variance falls (here to
    // about 0.4 of uniform's; exact, from the closed forms and the collection's pdfs).
    EXPECT_LT(predictedVariance[int(LightSamplerType::Power)], 0.5 * predictedVariance[int(LightSamplerType::Uniform)]);
}

TEST_F(DirectLightingTest, UnknownLightSamplerNamesTheProperty) {
    auto graph = RenderGraph::create(device, "DirectLightingTest");
    try {
        graph->createPass("DirectLighting", "DirectLighting", Properties(nlohmann::json{{"lightSampler", "Importance"}}));
        FAIL() << "expected an error";
    } catch (const Exception& e) {
        EXPECT_NE(std::string(e.what()).find("'lightSampler'"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("Importance"), std::string::npos) << e.what();
    }
    auto pass = graph->createPass("Default", "DirectLighting");
    EXPECT_EQ(pass->getProperties().get<std::string>("lightSampler", ""), "Power");
}

} // namespace
} // namespace viscache::test
