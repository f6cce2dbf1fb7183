// ReSTIRDI: exact shadow-ray accounting per stage, unbiasedness of its RIS against
// DirectLighting, finite output in every mode, properties, and GBufferRT's motion vectors.
// Scenes are built here: a ground plane seen from straight above, lit by an emissive quad
// above the camera (so no pixel sees the light itself) and by punctual lights.
#include "Core/Log.h"
#include "RenderGraph/RenderGraph.h"
#include "RenderPasses/ReSTIRDI/ReSTIRDIOptions.h"
#include "Scene/Scene.h"
#include "Support/Convergence.h"
#include "Support/GpuTest.h"
#include "Support/TestScenes.h"
#include <cmath>
#include <iostream>

namespace viscache::test {
namespace {

struct SceneOptions {
    bool occluder = false;     ///< a quad at height 1 casting a shadow
    bool allLightTypes = false; ///< adds a spot and a directional light
    bool lightBlocker = false;  ///< a quad at height 6.5, above the camera, hiding the area light from the whole ground
};

/// Ground (8 m half-size, glossy dielectric) under an emissive quad at height 7 and a point light
/// at height 3; the camera at height 6 looks straight down, so every pixel sees the ground (or
/// the occluder) and every light is above every visible point.
SceneData makeSceneData(const SceneOptions& options) {
    SceneData data;
    data.sourcePath = "restir-test-plane";
    Material ground;
    ground.baseColor = vec4(0.6f, 0.5f, 0.4f, 1);
    ground.metallic = 0.2f;
    ground.roughness = 0.4f;
    Material emitter;
    emitter.baseColor = vec4(0, 0, 0, 1);
    emitter.metallic = 0.0f;
    emitter.emissive = vec3(4.0f, 3.5f, 3.0f);
    Material diffuse;
    diffuse.baseColor = vec4(0.3f, 0.6f, 0.3f, 1);
    diffuse.metallic = 0.0f;
    diffuse.roughness = 1.0f;
    data.materials = {ground, emitter, diffuse};
    data.meshes.push_back(quadMesh("ground", vec3(0), vec2(8), 0));
    data.meshes.push_back(quadMesh("area light", vec3(0.5f, 7.0f, 0), vec2(1.5f), 1));
    data.instances.push_back({0, 0, mat4(1)});
    data.instances.push_back({1, 1, mat4(1)});
    if (options.occluder) {
        data.meshes.push_back(quadMesh("occluder", vec3(0.8f, 1.0f, 0.3f), vec2(0.7f), 2));
        data.instances.push_back({2, 2, mat4(1)});
    }
    if (options.lightBlocker) {
        data.meshes.push_back(quadMesh("light blocker", vec3(0.0f, 6.5f, 0.0f), vec2(12.0f), 2));
        data.instances.push_back({uint32_t(data.meshes.size() - 1), 2, mat4(1)});
    }
    PunctualLight point;
    point.type = LightType::Point;
    point.position = vec3(-1.0f, 3.0f, 0.5f);
    point.intensity = 6.0f;
    data.lights = {point};
    if (options.allLightTypes) {
        PunctualLight spot;
        spot.type = LightType::Spot;
        spot.position = vec3(2.0f, 3.0f, -1.0f);
        spot.direction = glm::normalize(vec3(-0.3f, -1.0f, 0.2f));
        spot.intensity = 8.0f;
        spot.innerConeAngle = 0.3f;
        spot.outerConeAngle = 0.6f;
        PunctualLight sun;
        sun.type = LightType::Directional;
        sun.direction = glm::normalize(vec3(0.4f, -1.0f, 0.3f));
        sun.intensity = 0.5f;
        data.lights.push_back(spot);
        data.lights.push_back(sun);
    }
    Camera cam;
    cam.position = vec3(0, 6, 0.01f);
    cam.target = vec3(0);
    cam.up = vec3(0, 0, -1);
    cam.verticalFovRadians = 1.0f;
    data.cameras = {cam};
    return data;
}

const char* const kGBufferChannels[] = {"posW", "normW", "faceNormalW", "albedo", "viewW", "mtlParams", "emissive"};

struct Frame {
    std::vector<float> color;
    std::vector<float> shadowRays; ///< per pixel (R32Uint read as float)
    PassStatistics stats;
};

class ReSTIRDITest : public GpuTest {
protected:
    std::shared_ptr<RenderGraph> makeGraph(const Properties& props, const std::shared_ptr<Scene>& scene, uvec2 dims) {
        auto graph = RenderGraph::create(device, "ReSTIRDITest");
        graph->createPass("GBufferRT", "GBufferRT");
        graph->createPass("ReSTIRDI", "ReSTIRDI", props);
        for (const char* c : kGBufferChannels) graph->addEdge(std::string("GBufferRT.") + c, std::string("ReSTIRDI.") + c);
        graph->addEdge("GBufferRT.mvec", "ReSTIRDI.mvec");
        graph->markOutput("ReSTIRDI.color");
        graph->markOutput("ReSTIRDI.shadowRays");
        graph->onResize(dims);
        graph->setScene(*ctx, scene);
        return graph;
    }

    Frame renderFrame(RenderGraph& graph, bool readImages = true) {
        ctx->begin();
        graph.execute(*ctx);
        ctx->submit();
        graph.endFrame(*ctx);
        Frame f;
        f.stats = graph.getStatistics().at("ReSTIRDI");
        EXPECT_EQ(f.stats.at("nonFiniteValues"), 0.0) << "NaN or Inf values met and written as zero";
        if (readImages) {
            f.color = graph.getOutput("ReSTIRDI.color")->readRGBA();
            std::vector<float> rays = graph.getOutput("ReSTIRDI.shadowRays")->readRGBA();
            for (size_t i = 0; i < rays.size(); i += 4) f.shadowRays.push_back(rays[i]);
        }
        return f;
    }

    static double sum(const std::vector<float>& v) {
        double s = 0;
        for (float x : v) s += x;
        return s;
    }
    /// The sum of the red, green and blue channels of an RGBA image (alpha, 1 everywhere, left out).
    static double sumRgb(const std::vector<float>& rgba) {
        double total = 0;
        for (size_t i = 0; i < rgba.size(); ++i)
            if (i % 4 != 3) total += rgba[i];
        return total;
    }

    /// Per-stage counts of the last frame after `frames` frames of `props` on the unoccluded
    /// plane (every pixel covered, every light sample unoccluded with p̂ > 0).
    Frame renderUnoccluded(Properties props, uint32_t frames) {
        auto scene = Scene::create(device, makeSceneData({}));
        auto graph = makeGraph(props, scene, kDims);
        Frame f;
        for (uint32_t i = 0; i < frames; ++i) f = renderFrame(*graph);
        // The texture and the statistics count the same rays.
        EXPECT_EQ(sum(f.shadowRays), f.stats.at("shadowRays"));
        EXPECT_EQ(f.stats.at("shadowRays"), f.stats.at("shadowRays.candidates") + f.stats.at("shadowRays.temporal") +
                                                f.stats.at("shadowRays.spatial") + f.stats.at("shadowRays.final"));
        return f;
    }

    static Properties props(const Properties::json& j) { return Properties(j); }

    static constexpr uvec2 kDims{32, 32};
    static constexpr double kPixels = double(kDims.x) * kDims.y;
};

// ---- Exact ray counts -------------------------------------------------------------------------

TEST_F(ReSTIRDITest, NoResamplingTracesOneFinalRayPerPixel) {
    Frame f = renderUnoccluded(props({{"mode", "NoResampling"}, {"candidateVisibility", false}}), 2);
    EXPECT_EQ(f.stats.at("shadowRays"), kPixels);
    EXPECT_EQ(f.stats.at("shadowRays.final"), kPixels);
    for (float r : f.shadowRays) ASSERT_EQ(r, 1.0f);
}

TEST_F(ReSTIRDITest, CandidateVisibilityAddsOneRayPerPixel) {
    Frame f = renderUnoccluded(props({{"mode", "NoResampling"}, {"candidateVisibility", true}, {"sameFrameSkip", false}}), 1);
    EXPECT_EQ(f.stats.at("shadowRays.candidates"), kPixels);
    EXPECT_EQ(f.stats.at("shadowRays.final"), kPixels);
    EXPECT_EQ(f.stats.at("shadowRays"), 2 * kPixels);
    EXPECT_EQ(f.stats.at("sameFrameSkips"), 0.0);
}

// Without resampling every final sample is the pixel's own candidate, which its candidate test
// has just traced: the same-frame skip answers every final evaluation and traces none. With reuse
// only the pixels that kept their own candidate skip: a sample from the history (which outweighs
// the new candidate about 20 : 1 on this still plane) or from a neighbour was tested elsewhere.
TEST_F(ReSTIRDITest, SameFrameSkipAnswersOnlyWhereThePixelKeptItsOwnCandidate) {
    Frame f = renderUnoccluded(props({{"mode", "NoResampling"}, {"candidateVisibility", true}}), 1);
    EXPECT_EQ(f.stats.at("shadowRays.candidates"), kPixels);
    EXPECT_EQ(f.stats.at("shadowRays.final"), 0.0);
    EXPECT_EQ(f.stats.at("sameFrameSkips"), kPixels);
    Frame untested = renderUnoccluded(props({{"mode", "NoResampling"}, {"candidateVisibility", false}}), 1);
    EXPECT_EQ(untested.stats.at("shadowRays.final"), kPixels) << "no candidate test, nothing to skip";
    EXPECT_EQ(untested.stats.at("sameFrameSkips"), 0.0);
    for (const char* mode : {"Temporal", "Spatial"}) {
        Frame reused = renderUnoccluded(props({{"mode", mode}, {"candidateVisibility", true}, {"spatialSamples", 4},
                                               {"spatialRadius", 4.0}}), 6);
        EXPECT_EQ(reused.stats.at("shadowRays.final") + reused.stats.at("sameFrameSkips"), kPixels) << mode;
        EXPECT_GT(reused.stats.at("sameFrameSkips"), 0.0) << mode;
        EXPECT_LT(reused.stats.at("sameFrameSkips"), 0.5 * kPixels) << mode;
    }
}

TEST_F(ReSTIRDITest, BrdfCandidateTracesOneRayPerPixelAndNoShadowRay) {
    Frame with = renderUnoccluded(props({{"mode", "NoResampling"}, {"candidateVisibility", false}, {"initialBrdfSamples", 1}}), 1);
    Frame without = renderUnoccluded(props({{"mode", "NoResampling"}, {"candidateVisibility", false}, {"initialBrdfSamples", 0}}), 1);
    // A cosine or GGX direction over a plane lit from above: every sampled direction that
    // leaves the surface is one closest-hit ray; GGX reflections below the surface trace none.
    EXPECT_GT(with.stats.at("brdfRays"), 0.9 * kPixels);
    EXPECT_LE(with.stats.at("brdfRays"), kPixels);
    EXPECT_EQ(without.stats.at("brdfRays"), 0.0);
    EXPECT_EQ(with.stats.at("shadowRays"), kPixels);
}

// Without the candidate test no visibility may enter a BRDF candidate's technique (a reservoir
// occluded where it was drawn is reused where it is visible), so its ray sees only the emitters
// (kInstanceMaskEmitter) and reaches every point of the area light, occluded or not, as the light
// candidates' MIS weights assume. Here a blocker hides the area light from the whole ground, and
// visibility "None" (V = 1) makes the image the unshadowed estimate, which the BRDF candidates
// must leave unchanged: 256 independent NoResampling frames with and without them agree within
// 4.5 standard errors of the image mean (1 SE 0.05 %; measured +0.03 %). With the ray seeing the
// blocker (the scene's mask, 0xff) the BRDF technique finds nothing, the light candidates keep only
// their MIS share, and the image mean measured 0.61 % low (12 SE; the point light, which the
// blocker does not hide, is most of the image): the test fails.
TEST_F(ReSTIRDITest, BrdfCandidatesWithoutTheCandidateTestSeeTheEmittersBehindOccluders) {
    auto scene = Scene::create(device, makeSceneData({false, false, true}));
    Moments moments[2];
    for (uint32_t brdf : {0u, 1u}) {
        auto graph = makeGraph(props({{"mode", "NoResampling"}, {"candidateVisibility", false}, {"visibility", "None"},
                                      {"initialBrdfSamples", brdf}, {"seed", 5 + brdf}}),
                               scene, kDims);
        for (int frame = 0; frame < 256; ++frame) {
            Frame f = renderFrame(*graph);
            moments[brdf].add(f.color);
            if (brdf == 1u && frame == 0) EXPECT_GT(f.stats.at("brdfRays"), 0.5 * kPixels) << "the BRDF candidates trace";
        }
    }
    const Agreement a = compare(moments[1], moments[0]);
    std::cout << "with BRDF candidates against without: " << a << "\n";
    EXPECT_LE(std::abs(a.relativeBias), kAgreementSigmas * a.relativeSE) << a;
}

TEST_F(ReSTIRDITest, BasicBiasCorrectionTracesNoReuseRays) {
    Frame f = renderUnoccluded(
        props({{"mode", "Spatiotemporal"}, {"biasCorrection", "Basic"}, {"candidateVisibility", true}, {"spatialSamples", 3}}), 3);
    EXPECT_EQ(f.stats.at("shadowRays.temporal"), 0.0);
    EXPECT_EQ(f.stats.at("shadowRays.spatial"), 0.0);
    EXPECT_EQ(f.stats.at("shadowRays.candidates"), kPixels);
    EXPECT_EQ(f.stats.at("shadowRays.final") + f.stats.at("sameFrameSkips"), kPixels);
}

TEST_F(ReSTIRDITest, RayTracedTemporalAddsOneRayPerPixelOnceHistoryExists) {
    Properties p = props({{"mode", "Temporal"}, {"biasCorrection", "RayTraced"}, {"candidateVisibility", false}});
    Frame first = renderUnoccluded(p, 1);
    EXPECT_EQ(first.stats.at("shadowRays.temporal"), 0.0) << "the first frame has no history to reuse";
    // Static camera: every pixel reprojects onto itself and reuses one history reservoir.
    Frame later = renderUnoccluded(p, 3);
    EXPECT_EQ(later.stats.at("shadowRays.temporal"), kPixels);
    EXPECT_EQ(later.stats.at("shadowRays"), 2 * kPixels);
}

TEST_F(ReSTIRDITest, RayTracedSpatialAddsOneRayPerNeighbourPerPixel) {
    // A radius of 4 px on a 32 px frame: a neighbour (or its mirror) is always inside, and the
    // flat ground seen from above passes the depth and normal tests everywhere.
    for (uint32_t samples : {1u, 4u}) {
        Frame f = renderUnoccluded(props({{"mode", "Spatial"},
                                          {"biasCorrection", "RayTraced"},
                                          {"candidateVisibility", true},
                                          {"spatialSamples", samples},
                                          {"spatialRadius", 4.0}}),
                                   2);
        EXPECT_EQ(f.stats.at("shadowRays.candidates"), kPixels);
        EXPECT_EQ(f.stats.at("shadowRays.spatial"), samples * kPixels) << samples << " spatial samples";
        EXPECT_EQ(f.stats.at("shadowRays.temporal"), 0.0);
        EXPECT_EQ(f.stats.at("shadowRays.final") + f.stats.at("sameFrameSkips"), kPixels);
    }
}

TEST_F(ReSTIRDITest, RayTracedSpatiotemporalCountsEveryStage) {
    Frame f = renderUnoccluded(props({{"mode", "Spatiotemporal"},
                                      {"biasCorrection", "RayTraced"},
                                      {"candidateVisibility", true},
                                      {"spatialSamples", 2},
                                      {"spatialRadius", 4.0}}),
                               3);
    EXPECT_EQ(f.stats.at("shadowRays.candidates"), kPixels);
    EXPECT_EQ(f.stats.at("shadowRays.temporal"), kPixels);
    EXPECT_EQ(f.stats.at("shadowRays.spatial"), 2 * kPixels);
    EXPECT_EQ(f.stats.at("shadowRays.final") + f.stats.at("sameFrameSkips"), kPixels);
}

// Visibility "Reuse" (RTXDI's final-visibility reuse): a final visibility stored in the reservoir
// answers while it is 1..finalVisibilityMaxAge frames old (temporal reuse ages it) and spatial
// reuse has moved it less than finalVisibilityMaxDistance pixels; otherwise the ray is traced and
// stored with age 0. On the unoccluded plane every pixel evaluates one final sample per frame.
TEST_F(ReSTIRDITest, ReuseAnswersFromAStoredVisibilityOnlyWhileItIsRecentAndNear) {
    auto reused = [&](const char* mode, Properties::json extra) {
        Properties::json j = {{"mode", mode}, {"candidateVisibility", false}, {"visibility", "Reuse"}, {"spatialRadius", 4.0}};
        if (extra.is_object()) j.update(extra);
        Frame f = renderUnoccluded(props(j), 8);
        EXPECT_EQ(f.stats.at("shadowRays.final") + f.stats.at("reusedVisibility"), kPixels) << mode << " " << extra.dump();
        return f.stats.at("reusedVisibility");
    };
    EXPECT_EQ(renderUnoccluded(props({{"mode", "Temporal"}, {"candidateVisibility", false}, {"visibility", "Reuse"}}), 1)
                  .stats.at("shadowRays.final"),
              kPixels)
        << "the first frame has nothing stored";
    // A still camera keeps the history's sample in most pixels: traced once, then reused for up to
    // maxAge frames.
    const double ageFour = reused("Temporal", {});
    const double ageOne = reused("Temporal", {{"finalVisibilityMaxAge", 1}});
    EXPECT_GT(ageFour, 0.5 * kPixels);
    EXPECT_LT(ageOne, ageFour);
    EXPECT_GT(ageOne, 0.0);
    EXPECT_EQ(reused("Temporal", {{"finalVisibilityMaxDistance", 0.0}}), 0.0) << "no distance is below 0";
    EXPECT_EQ(reused("Spatial", {}), 0.0) << "without temporal reuse no stored visibility ages past 0";
    // A sample taken from a neighbour has moved at least a pixel: below that only samples that
    // stayed put are reused.
    const double near = reused("Spatiotemporal", {{"finalVisibilityMaxDistance", 0.5}});
    EXPECT_GT(near, 0.0);
    EXPECT_LT(near, reused("Spatiotemporal", {}));
}

// The skip is exact: the final ray it saves is the candidate test's own ray, so the image is the
// same bit for bit, frame after frame, with the skipped rays counted. An occluded scene with all
// light types, a moving camera, every stage and ray-traced bias correction: samples arrive from
// the history and from neighbours (never skipped) as well as from the pixel itself.
TEST_F(ReSTIRDITest, SameFrameSkipLeavesTheImageBitForBitAndSavesOnlyRepeatedRays) {
    auto scene = Scene::create(device, makeSceneData({true, true}));
    Properties::json base = {{"mode", "Spatiotemporal"}, {"biasCorrection", "RayTraced"}, {"candidateVisibility", true},
                             {"spatialSamples", 2}, {"spatialRadius", 4.0}, {"seed", 5}};
    Properties::json noSkip = base;
    noSkip["sameFrameSkip"] = false;
    auto skipping = makeGraph(props(base), scene, kDims);
    auto tracing = makeGraph(props(noSkip), scene, kDims);
    double skipped = 0;
    for (int frame = 0; frame < 6; ++frame) {
        Frame a = renderFrame(*skipping), b = renderFrame(*tracing);
        ASSERT_EQ(a.color, b.color) << "frame " << frame;
        EXPECT_EQ(a.stats.at("shadowRays.final") + a.stats.at("sameFrameSkips"), b.stats.at("shadowRays.final")) << "frame " << frame;
        EXPECT_EQ(a.stats.at("shadowRays.candidates"), b.stats.at("shadowRays.candidates"));
        EXPECT_EQ(b.stats.at("sameFrameSkips"), 0.0);
        skipped += a.stats.at("sameFrameSkips");
        if (frame > 0) {
            EXPECT_LT(a.stats.at("sameFrameSkips"), 0.9 * kPixels) << "history and neighbours are never skipped";
        }
        // The camera moves, so last frame's test at the reprojected pixel was from another point:
        // a history that kept its "tested here" mark would skip rays that are occluded now.
        scene->camera().position += vec3(0.12f, 0.0f, 0.08f);
        scene->camera().target += vec3(0.12f, 0.0f, 0.08f);
        scene->updateCamera();
    }
    EXPECT_GT(skipped, 0.0);
}

// ---- Unbiasedness of the RIS estimator --------------------------------------------------------

/// Per-pixel, per-channel mean and variance of the mean over frames.
struct PixelStatistics {
    std::vector<double> mean, varianceOfMean;
};

PixelStatistics accumulate(const std::vector<std::vector<float>>& frames) {
    const size_t n = frames.front().size();
    const double k = double(frames.size());
    PixelStatistics s{std::vector<double>(n, 0.0), std::vector<double>(n, 0.0)};
    for (const auto& f : frames)
        for (size_t i = 0; i < n; ++i) s.mean[i] += f[i] / k;
    for (const auto& f : frames)
        for (size_t i = 0; i < n; ++i) s.varianceOfMean[i] += (f[i] - s.mean[i]) * (f[i] - s.mean[i]) / (k - 1) / k;
    return s;
}

TEST_F(ReSTIRDITest, NoResamplingRisIsUnbiasedAgainstDirectLighting) {
    // Occluded, glossy, four light types: light candidates, the BRDF candidate and their MIS
    // weights all matter. Each frame of either estimator is independent, so the per-pixel
    // standard error follows from the spread over frames.
    auto scene = Scene::create(device, makeSceneData({true, true}));
    constexpr uint32_t kRisFrames = 96, kReferenceFrames = 24;
    std::vector<std::vector<float>> ris, reference;
    for (const char* sampler : {"Power", "Uniform"}) {
        SCOPED_TRACE(sampler);
        ris.clear();
        reference.clear();
        auto graph = makeGraph(props({{"mode", "NoResampling"}, {"lightSampler", sampler}, {"candidateVisibility", true}}), scene, kDims);
        for (uint32_t i = 0; i < kRisFrames; ++i) ris.push_back(renderFrame(*graph).color);

        auto direct = RenderGraph::create(device, "Reference");
        direct->createPass("GBufferRT", "GBufferRT");
        direct->createPass("DirectLighting", "DirectLighting", props({{"samplesPerPixel", 64}}));
        for (const char* c : kGBufferChannels) direct->addEdge(std::string("GBufferRT.") + c, std::string("DirectLighting.") + c);
        direct->markOutput("DirectLighting.color");
        direct->onResize(kDims);
        direct->setScene(*ctx, scene);
        for (uint32_t i = 0; i < kReferenceFrames; ++i) {
            ctx->begin();
            direct->execute(*ctx);
            ctx->submit();
            direct->endFrame(*ctx);
            reference.push_back(direct->getOutput("DirectLighting.color")->readRGBA());
        }
        PixelStatistics a = accumulate(ris), b = accumulate(reference);
        size_t failures = 0;
        double meanA = 0, meanB = 0;
        for (size_t p = 0; p < a.mean.size() / 4; ++p) {
            bool ok = true;
            for (int c = 0; c < 3; ++c) {
                size_t i = p * 4 + c;
                double standardError = std::sqrt(a.varianceOfMean[i] + b.varianceOfMean[i]);
                double difference = std::abs(a.mean[i] - b.mean[i]);
                // 5 standard errors (plus float round-off where both are exact, e.g. full shadow).
                if (difference > 5.0 * standardError + 1e-5 * std::max(a.mean[i], b.mean[i]) + 1e-7) ok = false;
                meanA += a.mean[i];
                meanB += b.mean[i];
            }
            if (!ok) ++failures;
        }
        EXPECT_LE(failures, size_t(0.01 * kPixels)) << failures << " of " << kPixels << " pixels outside 5 standard errors";
        // The image means agree far more tightly than any one pixel.
        EXPECT_NEAR(meanA / meanB, 1.0, 0.01) << "image mean " << meanA << " vs reference " << meanB;
    }
}

// ---- Finite output ------------------------------------------------------------------------------

TEST_F(ReSTIRDITest, EveryModeAndBiasCorrectionWritesFiniteColor) {
    // Finite, and not finite by being black: every combination lights the scene, and meets no
    // NaN or Inf on the way (renderFrame asserts nonFiniteValues 0, which the written image,
    // sanitized by the shaders, cannot show).
    auto scene = Scene::create(device, makeSceneData({true, true}));
    for (const char* mode : {"NoResampling", "Temporal", "Spatial", "Spatiotemporal"}) {
        for (const char* bias : {"Off", "Basic", "Pairwise", "RayTraced"}) {
            SCOPED_TRACE(std::string(mode) + " / " + bias);
            auto graph = makeGraph(props({{"mode", mode}, {"biasCorrection", bias}, {"spatialSamples", 2}}), scene, uvec2(24, 20));
            double total = 0;
            for (int frame = 0; frame < 3; ++frame) {
                Frame f = renderFrame(*graph);
                for (float v : f.color) ASSERT_TRUE(std::isfinite(v));
                total = sumRgb(f.color);
            }
            EXPECT_GT(total, 0.0);
        }
    }
}

TEST_F(ReSTIRDITest, ReuseConvergesToTheReferenceImageMean) {
    // Temporal and spatial reuse with ray-traced MIS weights estimate the same integral as
    // DirectLighting. Reuse correlates consecutive frames, so the samples are independent runs
    // (setting the scene again discards every reservoir and the history; 4 frames each, the
    // last kept), against independent 64-spp DirectLighting frames: the image means (luminance
    // of RGB) must agree within 4.5 standard errors of their difference. One SE is 0.08-0.31 %
    // here, so a bias of (4.5 + 1.3) SE, 0.5-1.8 %, is detected with 90 % power; Basic in the
    // place of RayTraced measured -0.64 +- 0.17 % (Spatial) and -1.40 +- 0.29 % (Spatiotemporal,
    // 4.8 SE: the test fails).
    auto scene = Scene::create(device, makeSceneData({true, false}));
    const Moments reference = directLightingReference(device, *ctx, scene, kDims, 16);
    for (const char* mode : {"Temporal", "Spatial", "Spatiotemporal"}) {
        SCOPED_TRACE(mode);
        auto graph = makeGraph(props({{"mode", mode}, {"biasCorrection", "RayTraced"}}), scene, kDims);
        Moments estimate;
        for (int run = 0; run < 64; ++run) {
            graph->setScene(*ctx, scene);
            Frame f;
            for (int frame = 0; frame < 4; ++frame) f = renderFrame(*graph);
            estimate.add(f.color);
        }
        const Agreement a = compare(estimate, reference);
        std::cout << mode << ": " << a << "\n";
        EXPECT_LE(std::abs(a.relativeBias), kAgreementSigmas * a.relativeSE) << a;
    }
}

// ---- Properties -------------------------------------------------------------------------------

TEST_F(ReSTIRDITest, PropertiesRoundTrip) {
    Properties in = props({{"mode", "Spatial"},
                           {"lightSampler", "Uniform"},
                           {"initialLightSamples", 16},
                           {"initialBrdfSamples", 0},
                           {"candidateVisibility", false},
                           {"cachedCandidateVisibility", false},
                           {"sameFrameSkip", false},
                           {"biasCorrection", "RayTraced"},
                           {"maxHistoryLength", 10.0},
                           {"spatialSamples", 3},
                           {"spatialIterations", 4},
                           {"spatialRadius", 12.0},
                           {"depthThreshold", 0.05},
                           {"normalThreshold", 0.9},
                           {"seed", 7},
                           {"visibility", "None"},
                           {"finalVisibilityMaxAge", 2},
                           {"finalVisibilityMaxDistance", 8.0},
                           {"discardInvisibleSamples", true},
                           {"cacheSelection", true}});
    auto graph = RenderGraph::create(device, "Props");
    // Every property given comes back as given, from the pass and from a pass made of its
    // properties; options not given (there may be more than this list) come back at their defaults.
    auto pass = graph->createPass("ReSTIRDI", "ReSTIRDI", in);
    auto again = graph->createPass("Again", "ReSTIRDI", pass->getProperties());
    for (const auto& made : {pass, again})
        for (auto it = in.toJson().begin(); it != in.toJson().end(); ++it) EXPECT_EQ(made->getProperties().toJson().at(it.key()), it.value()) << it.key();
    EXPECT_EQ(again->getProperties().toJson(), pass->getProperties().toJson());
    // Defaults come back as exactly the options of the table (docs/USAGE.md's rows: ReSTIRDIOptionsTests), in its order.
    auto defaults = graph->createPass("Defaults", "ReSTIRDI", Properties());
    const Properties::json defaultJson = defaults->getProperties().toJson();
    std::vector<std::string> keys;
    for (auto it = defaultJson.begin(); it != defaultJson.end(); ++it) keys.push_back(it.key());
    EXPECT_EQ(keys, reSTIRDIOptionTable().names());
    EXPECT_EQ(defaultJson["mode"], "Spatiotemporal");
    EXPECT_EQ(defaultJson["biasCorrection"], "Basic");
    EXPECT_EQ(defaultJson["initialLightSamples"], 8);
    EXPECT_EQ(defaultJson["maxHistoryLength"], 20.0);
    EXPECT_EQ(defaultJson["spatialRadius"], 30.0);
    EXPECT_EQ(defaultJson["depthThreshold"], 0.1);
    EXPECT_EQ(defaultJson["normalThreshold"], 0.5);
}

TEST_F(ReSTIRDITest, UnknownPropertyIsWarnedByName) {
    auto graph = RenderGraph::create(device, "Props");
    ::testing::internal::CaptureStderr();
    graph->createPass("ReSTIRDI", "ReSTIRDI", props({{"spatialRadiu", 10.0}, {"mode", "Temporal"}}));
    const std::string logged = ::testing::internal::GetCapturedStderr();
    EXPECT_NE(logged.find("ReSTIRDI: unknown property 'spatialRadiu'"), std::string::npos) << logged;
    EXPECT_EQ(logged.find("'mode'"), std::string::npos) << logged;
}

TEST_F(ReSTIRDITest, InvalidPropertyValuesAreRejectedByName) {
    auto graph = RenderGraph::create(device, "Props");
    for (auto j : {Properties::json{{"mode", "Sideways"}}, Properties::json{{"biasCorrection", "Talbot"}},
                   Properties::json{{"initialLightSamples", 0}}, Properties::json{{"initialBrdfSamples", 2}},
                   Properties::json{{"spatialSamples", 33}}, Properties::json{{"lightSampler", "Random"}},
                   Properties::json{{"visibility", "Sometimes"}}, Properties::json{{"visibility", "NEE"}},
                   Properties::json{{"finalVisibilityMaxAge", 0}},
                   Properties::json{{"finalVisibilityMaxAge", 256}}, Properties::json{{"finalVisibilityMaxDistance", -1.0}},
                   // the gated candidate test needs the cache's final estimate
                   Properties::json{{"cachedCandidateVisibility", true}, {"visibility", "Full"}}}) {
        const std::string key = j.begin().key();
        try {
            graph->createPass("Bad", "ReSTIRDI", Properties(j));
            ADD_FAILURE() << "accepted " << j.dump();
        } catch (const std::exception& e) {
            EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
        }
    }
}

// ---- GBufferRT motion vectors -------------------------------------------------------------------

class ReSTIRDIMotionVectorTest : public GpuTest {};

TEST_F(ReSTIRDIMotionVectorTest, StaticCameraGivesZeroAndAMovedCameraTheReprojection) {
    auto scene = Scene::create(device, makeSceneData({true, false}));
    const uvec2 dims(40, 30);
    auto graph = RenderGraph::create(device, "Motion");
    graph->createPass("GBufferRT", "GBufferRT");
    graph->markOutput("GBufferRT.mvec");
    graph->markOutput("GBufferRT.posW");
    graph->onResize(dims);
    graph->setScene(*ctx, scene);
    auto render = [&] {
        ctx->begin();
        graph->execute(*ctx);
        ctx->submit();
        graph->endFrame(*ctx);
    };
    render();
    render();
    std::vector<float> still = graph->getOutput("GBufferRT.mvec")->readRGBA();
    for (size_t i = 0; i < still.size(); i += 4) {
        ASSERT_EQ(still[i], 0.0f) << "static camera";
        ASSERT_EQ(still[i + 1], 0.0f) << "static camera";
    }

    const Camera before = scene->camera();
    scene->camera().position += vec3(0.3f, -0.2f, 0.1f);
    scene->camera().target += vec3(0.1f, 0.0f, -0.2f);
    scene->updateCamera();
    render();
    std::vector<float> mvec = graph->getOutput("GBufferRT.mvec")->readRGBA();
    std::vector<float> posW = graph->getOutput("GBufferRT.posW")->readRGBA();
    // Independent projection into the previous camera (same conventions as Scene::updateCamera).
    vec3 forward = glm::normalize(before.target - before.position);
    vec3 right = glm::normalize(glm::cross(forward, before.up));
    vec3 up = glm::cross(right, forward);
    float tanHalf = std::tan(0.5f * before.verticalFovRadians), aspect = float(dims.x) / dims.y;
    size_t checked = 0;
    double maxError = 0;
    for (uint32_t y = 0; y < dims.y; ++y)
        for (uint32_t x = 0; x < dims.x; ++x) {
            size_t i = (size_t(y) * dims.x + x) * 4;
            if (posW[i + 3] == 0.0f) continue;
            vec3 d = vec3(posW[i], posW[i + 1], posW[i + 2]) - before.position;
            float z = glm::dot(d, forward);
            vec2 ndc(glm::dot(d, right) / (z * tanHalf * aspect), -glm::dot(d, up) / (z * tanHalf));
            vec2 prev = (ndc * 0.5f + 0.5f) * vec2(dims);
            vec2 expected = prev - (vec2(x, y) + 0.5f);
            maxError = std::max(maxError, double(glm::length(vec2(mvec[i], mvec[i + 1]) - expected)));
            ++checked;
        }
    EXPECT_GT(checked, size_t(dims.x * dims.y / 2));
    EXPECT_LT(maxError, 1e-2) << "pixels";
}

} // namespace
} // namespace viscache::test
