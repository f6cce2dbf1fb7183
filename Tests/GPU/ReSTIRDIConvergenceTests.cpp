// ReSTIR DI against a DirectLighting reference on the suite's many-light scenes: statistical
// tests of unbiasedness that can fail (NoResampling RIS and Spatiotemporal with ray-traced bias
// correction, and Pairwise where every light is visible; under motion, also with emitters whose
// animated scale changes their area), the measured (not asserted) bias of
// the Off, Basic and Pairwise corrections, and finite output on every suite scene.
//
// Statistics (Support/Convergence.h, shared with the VisCache pipeline tests): per-pixel
// luminance against a DirectLighting reference, a pixel agrees within 4.5 standard errors of
// the difference (both sides' errors included), at least 99% of the pixels must agree and the
// image means must agree within 4.5 SE. The checks have power: with visibility "None" and no
// candidate visibility (a biased estimator) CornellLights' NoResampling has 110 of 1024 pixels
// outside and the image means of both scenes are 13-15 standard errors off (+1.6% and +20%).
// Pillars' per-pixel spread is large at 32x32, so there the image-mean check is the sharper one,
// and its image mean is noisy too: against a 16-frame reference (1 SE 0.90 % by itself) 1 SE is
// 1.0-1.5 %. Its configuration cases (below) compare runs of 24 frames, each run's sample the
// mean of its last 12, with one 1024-frame reference (0.13 %) that all Pillars cases share
// (sharedDirectLightingReference): 1 SE 0.26-0.38 %, so a 1.5-2.2 % bias is detected with 90 %
// power, and Basic's -1.9 % is seen. The unbiasedness tests above keep their own 16-frame
// reference: against the long one their per-pixel check misfires, the few-sample standard
// errors of Pillars' heavy-tailed pixels no longer padded by the reference's (NoResampling,
// unbiased, had 4 of 1024 pixels outside 4.5 SE; Spatial x5 11, failing the 99 % bound).
#include "RenderGraph/RenderGraph.h"
#include "Scene/Scene.h"
#include "Support/Convergence.h"
#include "Support/GpuTest.h"
#include "Support/TestScenes.h"
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <stdexcept>

namespace viscache::test {
namespace {

constexpr uvec2 kDims{32, 32};

class ReSTIRDIConvergenceTest : public GpuTest {
protected:
    using json = Properties::json;

    std::shared_ptr<Scene> load(const std::string& name) { return Scene::load(device, sourcePath("Scenes/" + name + ".gltf")); }

    /// GBufferRT -> [VisCache (`cacheProps`) ->] passType.
    std::shared_ptr<RenderGraph> makeGraph(const std::string& passType, const json& props, const std::shared_ptr<Scene>& scene,
                                           const json* cacheProps = nullptr) {
        auto g = RenderGraph::create(device, "ReSTIRDIConvergence");
        g->createPass("GBufferRT", "GBufferRT");
        if (cacheProps) g->createPass("VisCache", "VisCache", Properties(*cacheProps));
        g->createPass(passType, passType, Properties(props));
        connectGBuffer(*g, passType, passType == "ReSTIRDI");
        if (cacheProps) g->addEdge("VisCache", passType);
        g->markOutput(passType + ".color");
        g->onResize(kDims);
        g->setScene(*ctx, scene);
        return g;
    }

    void render(RenderGraph& g) { renderFrame(*ctx, g); }

    /// 16 independent frames of 64-spp next-event estimation.
    Moments reference(const std::shared_ptr<Scene>& scene) { return directLightingReference(device, *ctx, scene, kDims); }

    /// The long reference of a static suite scene: kLongReferenceFrames frames of 64 spp (Pillars:
    /// 1 SE of the image mean 0.13 %, against 0.90 % for 16 frames), rendered once for all the
    /// tests that use it (Support/Convergence.h, sharedDirectLightingReference).
    static constexpr uint32_t kLongReferenceFrames = 1024;
    Moments sharedReference(const std::string& sceneName) {
        return sharedDirectLightingReference(device, *ctx, sourcePath("Scenes/" + sceneName + ".gltf"), kDims, kLongReferenceFrames);
    }

    /// NoResampling: every frame is independent (no state carries over), so frames are samples.
    Moments independentFrames(const std::shared_ptr<Scene>& scene, const json& props, uint32_t frames) {
        auto g = makeGraph("ReSTIRDI", props, scene);
        Moments m;
        for (uint32_t i = 0; i < frames; ++i) {
            render(*g);
            m.add(g->getOutput("ReSTIRDI.color")->readRGBA());
        }
        return m;
    }

    /// Reuse correlates consecutive frames, so the samples are independent runs instead: before
    /// each run the scene is set again, which discards every reservoir and the history
    /// (ReSTIRDI::setScene restarts it; the first frame of a run reuses nothing temporally),
    /// then `framesPerRun` frames are rendered and only the last is kept. The graph's frame
    /// index keeps counting across runs and keys every random number, so no two runs share
    /// random numbers: the runs are independent and identically distributed.
    Moments independentRuns(const std::shared_ptr<Scene>& scene, const json& props, uint32_t runs, uint32_t framesPerRun) {
        return independentRunsInMotion(scene, props, runs, std::vector<double>(framesPerRun, -1.0));
    }

    /// Independent runs that may move the scene: frame f of each run renders at scene time
    /// times[f] (Scene::update once per frame, as the runner does; a negative time leaves the
    /// scene alone), keeping the last frame, so the scene ends at the last time, where the
    /// reference must be taken. With `cacheProps` a VisCache pass runs before ReSTIRDI; setting
    /// the scene clears its table too, so every run starts from an empty cache. With
    /// `averagedFrames` > 1 a run's sample is the mean of its last `averagedFrames` frames, which
    /// must not move the scene (they share one reference): still one sample per run, so the runs
    /// stay independent, each frame's expectation is the reference's where the estimator is
    /// unbiased, and so is their mean's.
    Moments independentRunsInMotion(const std::shared_ptr<Scene>& scene, const json& props, uint32_t runs,
                                    const std::vector<double>& times, const json* cacheProps = nullptr,
                                    uint32_t averagedFrames = 1) {
        if (averagedFrames < 1 || averagedFrames > times.size() ||
            std::any_of(times.end() - averagedFrames + 1, times.end(), [](double t) { return t >= 0.0; }))
            throw std::invalid_argument("averaged frames must be 1 to the run's length and leave the scene still");
        auto g = makeGraph("ReSTIRDI", props, scene, cacheProps);
        Moments m;
        for (uint32_t r = 0; r < runs; ++r) {
            g->setScene(*ctx, scene);
            std::vector<double> sum;
            for (size_t f = 0; f < times.size(); ++f) {
                if (times[f] >= 0.0) scene->update(times[f]);
                render(*g);
                if (f + averagedFrames < times.size()) continue;
                const std::vector<float> rgba = g->getOutput("ReSTIRDI.color")->readRGBA();
                sum.resize(rgba.size(), 0.0);
                for (size_t i = 0; i < rgba.size(); ++i) sum[i] += rgba[i];
            }
            std::vector<float> mean(sum.size());
            for (size_t i = 0; i < sum.size(); ++i) mean[i] = float(sum[i] / averagedFrames);
            m.add(mean);
        }
        return m;
    }

    static double secondsSince(std::chrono::steady_clock::time_point t0) {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }

    /// The unbiasedness check shared by the scenes: `estimate` against the reference.
    void expectUnbiased(const std::string& sceneName, const std::string& label, const Moments& estimate, const Moments& ref) {
        test::expectUnbiased(sceneName + " " + label, estimate, ref);
    }

    // 128 independent frames of NoResampling; 64 independent runs of 4 frames of reuse.
    static constexpr uint32_t kRisFrames = 128, kRuns = 64, kFramesPerRun = 4;

public:
    // The pipelines' properties, public so that test cases can be instantiated with them.
    static json noResampling() { return json{{"mode", "NoResampling"}, {"seed", 7}}; }
    /// BRDF candidates on (initialBrdfSamples 1), so their MIS weights with the light candidates
    /// are under test too (docs/USAGE.md, "ReSTIRDI": BRDF candidates and visibility).
    static json spatiotemporal(const char* biasCorrection) {
        return json{{"mode", "Spatiotemporal"}, {"biasCorrection", biasCorrection}, {"initialBrdfSamples", 1}, {"seed", 9}};
    }
};

// ---- Unbiasedness -------------------------------------------------------------------------------

/// A pipeline on a static scene against its 16-frame reference, pixel by pixel and in the image
/// mean: NoResampling's frames are independent samples; a reusing pipeline's samples are
/// independent runs of kFramesPerRun frames.
struct StaticCase {
    const char* name; ///< the pipeline, as the test's name shows it
    const char* scene;
    Properties::json props;
    bool reuses; ///< samples are runs (reuse carries state across frames), else single frames
};

class ReSTIRDIStaticConvergenceTest : public ReSTIRDIConvergenceTest, public testing::WithParamInterface<StaticCase> {};

TEST_P(ReSTIRDIStaticConvergenceTest, MatchesTheReference) {
    const StaticCase& c = GetParam();
    auto t0 = std::chrono::steady_clock::now();
    auto scene = load(c.scene);
    Moments ref = reference(scene);
    const std::string label = std::string(c.name) + (c.reuses ? " (64 runs x 4 frames)" : " (128 frames)");
    expectUnbiased(c.scene, label,
                   c.reuses ? independentRuns(scene, c.props, kRuns, kFramesPerRun) : independentFrames(scene, c.props, kRisFrames), ref);
    std::cout << "  " << secondsSince(t0) << " s\n";
}

INSTANTIATE_TEST_SUITE_P(
    Pipelines, ReSTIRDIStaticConvergenceTest,
    testing::Values(StaticCase{"NoResamplingRis", "CornellLights", ReSTIRDIConvergenceTest::noResampling(), false},
                    StaticCase{"NoResamplingRis", "Pillars", ReSTIRDIConvergenceTest::noResampling(), false},
                    StaticCase{"SpatiotemporalRayTraced", "CornellLights", ReSTIRDIConvergenceTest::spatiotemporal("RayTraced"), true},
                    StaticCase{"SpatiotemporalRayTraced", "Pillars", ReSTIRDIConvergenceTest::spatiotemporal("RayTraced"), true},
                    // RTXDI's spatial-only mode resamples several times a frame (spatialIterations;
                    // RTXDIPass's default is 5): each pass reuses the last one's reservoirs with
                    // neighbours of its own, and with ray-traced MIS the chain stays unbiased.
                    StaticCase{"SpatialFiveIterationsRayTraced", "Pillars",
                               Properties::json{{"mode", "Spatial"}, {"spatialIterations", 5}, {"biasCorrection", "RayTraced"}, {"seed", 11}}, true}),
    [](const testing::TestParamInfo<StaticCase>& info) { return std::string(info.param.name) + "_" + info.param.scene; });

/// A scene where every light sees every shading point: a glossy ground under six emissive quads
/// of different sizes and colours, all at one height (a shadow ray to one ends before the plane
/// of the others), and four point lights below that plane. Visibility is 1 everywhere (the test
/// checks it: with it, visibility "None" renders the very pixels "Full" does), so the pairwise
/// MIS weights (unshadowed targets) are the exact targets' and Pairwise must be unbiased here:
/// what remains to test is that its weights sum to 1 over the inputs at every sample.
std::shared_ptr<Scene> unoccludedManyLightScene(const std::shared_ptr<Device>& device) {
    SceneData data;
    data.sourcePath = "unoccluded-many-lights";
    Material ground;
    ground.baseColor = vec4(0.6f, 0.55f, 0.5f, 1);
    ground.metallic = 0.3f;
    ground.roughness = 0.35f;
    data.materials = {ground};
    data.meshes.push_back(quadMesh("ground", vec3(0), vec2(4), 0));
    data.instances.push_back({0, kNoNode, mat4(1)});
    for (uint32_t k = 0; k < 6; ++k) {
        Material glow;
        glow.baseColor = vec4(0, 0, 0, 1);
        glow.emissive = vec3(2.0f + float(k), 6.0f - float(k), 1.0f + 0.5f * float(k % 3));
        data.materials.push_back(glow);
        const vec3 center(-2.5f + float(k), 2.0f, k % 2 ? 1.2f : -1.2f);
        data.meshes.push_back(quadMesh("lamp" + std::to_string(k), center, vec2(0.1f + 0.08f * float(k)), k + 1));
        data.instances.push_back({k + 1, kNoNode, mat4(1)});
    }
    for (uint32_t k = 0; k < 4; ++k) {
        PunctualLight light;
        light.type = LightType::Point;
        // Below the lamps' plane (y = 2), so no lamp can stand between a point light and the ground.
        light.position = vec3(k % 2 ? 2.5f : -2.5f, 1.0f + 0.25f * float(k), k < 2 ? 2.5f : -2.5f);
        light.intensity = 1.0f + 2.0f * float(k);
        light.color = vec3(1.0f, 0.9f - 0.1f * float(k), 0.7f + 0.1f * float(k));
        data.lights.push_back(light);
    }
    Camera cam;
    cam.position = vec3(0, 5, 4);
    cam.target = vec3(0);
    cam.verticalFovRadians = 1.0f;
    data.cameras = {cam};
    return Scene::create(device, data);
}

// Pairwise where it must be unbiased (every light visible everywhere). The check has power
// against weights that do not sum to 1: with p̂_c(y_c) standing in for p̂_i(y_c) in the spatial
// canonical weight it measured -6.72% +- 0.20% and 16 pixels outside 4.5 SE (with the point lights
// below the lamps; -6.30% +- 0.19% when one lamp still shadowed a light), and without the
// canonical input's defensive share M_c / M_sum -40.8%; both fail (docs/DESIGN-NOTES.md,
// "Pairwise MIS").
TEST_F(ReSTIRDIConvergenceTest, SpatiotemporalPairwiseMatchesTheReferenceWhereEveryLightIsVisible) {
    auto t0 = std::chrono::steady_clock::now();
    auto scene = unoccludedManyLightScene(device);
    {
        // The premise: no light is occluded from any shading point. Without the candidate test
        // every selected sample reaches the final ray, which then always returns V = 1, so
        // visibility "None" (no final ray) gives the same bytes as "Full"; an occluded sample
        // anywhere in these 4 frames of 1024 pixels would tell them apart.
        json full = spatiotemporal("Pairwise"), none;
        full["candidateVisibility"] = false;
        none = full;
        none["visibility"] = "None";
        auto a = makeGraph("ReSTIRDI", full, scene), b = makeGraph("ReSTIRDI", none, scene);
        for (int frame = 0; frame < 4; ++frame) {
            render(*a), render(*b);
            ASSERT_EQ(a->getOutput("ReSTIRDI.color")->readRGBA(), b->getOutput("ReSTIRDI.color")->readRGBA())
                << "frame " << frame << ": some light is occluded somewhere, so Pairwise need not be unbiased here";
        }
    }
    Moments ref = reference(scene);
    json props = spatiotemporal("Pairwise");
    props["spatialSamples"] = 3; // three pairwise partners per pixel, not one
    expectUnbiased("UnoccludedManyLights", "Spatiotemporal Pairwise (64 runs x 4 frames)",
                   independentRuns(scene, props, kRuns, kFramesPerRun), ref);
    std::cout << "  " << secondsSince(t0) << " s\n";
}

// Under motion: Orbit's plate turns, its block jumps (at t = 1 s, inside the run) and its camera
// flies, 0.1 s per frame (the plate moves 0.4 of its 1.4 width a frame). The history's MIS weight
// must use the previous frame's target (its occluders, for the ray, and its lights). The test
// has the power to see the difference: with this frame's acceleration structure and lights bound
// as the previous frame's, it measured the image mean -2.00% +- 0.14% (14 standard errors) and
// 12 pixels outside 4.5 SE, and failed; as shipped +0.02% +- 0.22%, every pixel inside
// (docs/DESIGN.md, "ReSTIR DI under motion").
TEST_F(ReSTIRDIConvergenceTest, SpatiotemporalRayTracedMatchesTheReferenceUnderMotionOnOrbit) {
    auto t0 = std::chrono::steady_clock::now();
    auto scene = load("Orbit");
    const std::vector<double> times = {0.75, 0.85, 0.95, 1.05};
    Moments estimate = independentRunsInMotion(scene, spatiotemporal("RayTraced"), kRuns, times);
    Moments ref = reference(scene); // at the runs' last time
    expectUnbiased("Orbit", "Spatiotemporal RayTraced in motion (64 runs x 4 frames, 0.1 s apart)", estimate, ref);
    std::cout << "  " << secondsSince(t0) << " s\n";
}

/// A glossy ground under an emissive quad whose node's animated scale stretches it non-uniformly
/// (x 0.4 → 2.0 and z 0.4 → 1.2 over 0.4 s, LINEAR; with `shrinking` the other way), plus a
/// point light. The runs render it at 0.0, 0.1, 0.2 and 0.3 s, where the growing quad's area is
/// 0.16, 0.48, 0.96 and 1.6 (×3, ×2 and ×1.67 a frame) and the shrinking one's 2.4, 1.6, 0.96
/// and 0.48 (×0.67, ×0.6, ×0.5), so a reused light sample's area-measure W belongs to a triangle
/// of another area every frame. Nothing occludes a light anywhere (the quad faces the ground,
/// the point light is below the quad's height), so Pairwise must be unbiased here too.
std::shared_ptr<Scene> scaledEmitterScene(const std::shared_ptr<Device>& device, bool shrinking) {
    SceneData data;
    data.sourcePath = shrinking ? "shrinking-emitter" : "growing-emitter";
    Material ground;
    ground.baseColor = vec4(0.6f, 0.55f, 0.5f, 1);
    ground.metallic = 0.2f;
    ground.roughness = 0.4f;
    Material glow;
    glow.baseColor = vec4(0, 0, 0, 1);
    glow.emissive = vec3(3.0f, 2.5f, 2.0f);
    data.materials = {ground, glow};
    data.meshes = {quadMesh("ground", vec3(0), vec2(3), 0), quadMesh("lamp", vec3(0), vec2(0.5f), 1)};
    const vec4 small(0.4f, 1, 0.4f, 0), large(2.0f, 1, 1.2f, 0);
    SceneNode lamp;
    lamp.name = "Lamp";
    lamp.translation = vec3(0, 1.2f, 0);
    lamp.scale = vec3(shrinking ? large : small);
    data.nodes = {lamp};
    data.instances = {{0, kNoNode, mat4(1)}, {1, 0, lamp.localTransform()}};
    AnimationChannel stretch;
    stretch.nodeIndex = 0;
    stretch.path = AnimationPath::Scale;
    stretch.times = {0.0f, 0.4f};
    stretch.values = shrinking ? std::vector<vec4>{large, small} : std::vector<vec4>{small, large};
    data.animations = {Animation{"stretch", {stretch}}};
    PunctualLight light;
    light.position = vec3(2.5f, 0.8f, 1.5f);
    light.intensity = 2.0f;
    data.lights = {light};
    Camera cam;
    cam.position = vec3(0, 2.2f, 4.0f);
    cam.target = vec3(0, 0, -0.3f);
    cam.verticalFovRadians = 1.0f;
    data.cameras = {cam};
    return Scene::create(device, data);
}

// A scale-animated emitter changes its triangles' areas between frames: temporal reuse maps the
// history's sample (light, uv) to the same (light, uv) on this frame's triangle, so its W (area
// measure of last frame's triangle) needs the shift's Jacobian A_now / A_prev, and the history's
// target in the MIS weights its inverse (docs/DESIGN.md, "ReSTIR DI under motion"). Without the
// Jacobian the growing emitter's image is 20 % dark with RayTraced, the shrinking one's 34 %
// bright with Pairwise, most pixels outside 4.5 SE; with it the wrong way round (A_prev / A_now)
// 30 % dark and 104 % bright.
TEST_F(ReSTIRDIConvergenceTest, SpatiotemporalRayTracedMatchesTheReferenceWhileAnEmitterGrows) {
    auto t0 = std::chrono::steady_clock::now();
    auto scene = scaledEmitterScene(device, /*shrinking*/ false);
    const std::vector<double> times = {0.0, 0.1, 0.2, 0.3};
    Moments estimate = independentRunsInMotion(scene, spatiotemporal("RayTraced"), kRuns, times);
    Moments ref = reference(scene); // at the runs' last time
    expectUnbiased("GrowingEmitter", "Spatiotemporal RayTraced (64 runs x 4 frames, 0.1 s apart)", estimate, ref);
    std::cout << "  " << secondsSince(t0) << " s\n";
}

TEST_F(ReSTIRDIConvergenceTest, SpatiotemporalPairwiseMatchesTheReferenceWhileAnEmitterShrinks) {
    auto t0 = std::chrono::steady_clock::now();
    auto scene = scaledEmitterScene(device, /*shrinking*/ true);
    const std::vector<double> times = {0.0, 0.1, 0.2, 0.3};
    Moments estimate = independentRunsInMotion(scene, spatiotemporal("Pairwise"), kRuns, times);
    Moments ref = reference(scene);
    expectUnbiased("ShrinkingEmitter", "Spatiotemporal Pairwise (64 runs x 4 frames, 0.1 s apart)", estimate, ref);
    std::cout << "  " << secondsSince(t0) << " s\n";
}

// ---- Off, Basic and Pairwise: measured, not asserted ----------------------------------------------

// The three corrections are documented as biased (docs/USAGE.md), so their bias is printed for
// the record with its standard error; only finiteness is required. One test per scene keeps each
// under ~20 s on lavapipe. Pillars' is measured against the long shared reference (nothing
// per pixel is asserted here).
class ReSTIRDIConvergenceBiasTest : public ReSTIRDIConvergenceTest {
protected:
    void measure(const char* sceneName) {
        auto t0 = std::chrono::steady_clock::now();
        auto scene = load(sceneName);
        Moments ref = std::string(sceneName) == "Pillars" ? sharedReference(sceneName) : reference(scene);
        for (const char* bias : {"Off", "Basic", "Pairwise"}) {
            Moments m = independentRuns(scene, spatiotemporal(bias), kRuns / 2, kFramesPerRun);
            EXPECT_EQ(m.nonFinite, 0u) << sceneName << " " << bias;
            Agreement a = compare(m, ref);
            EXPECT_TRUE(std::isfinite(a.relativeBias) && std::isfinite(a.relativeSE));
            std::cout << sceneName << " Spatiotemporal " << bias << " (32 runs x 4 frames): " << a << "\n";
        }
        std::cout << "  " << secondsSince(t0) << " s\n";
    }
};

TEST_F(ReSTIRDIConvergenceBiasTest, OffBasicAndPairwiseInSpatiotemporalOnCornellLights) { measure("CornellLights"); }
TEST_F(ReSTIRDIConvergenceBiasTest, OffBasicAndPairwiseInSpatiotemporalOnPillars) { measure("Pillars"); }

// ---- Finite output on every suite scene ---------------------------------------------------------

TEST_F(ReSTIRDIConvergenceTest, DefaultSpatiotemporalIsFiniteInEveryFrameOnEverySuiteScene) {
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(sourcePath("Scenes")))
        if (entry.path().extension() == ".gltf") files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    ASSERT_GE(files.size(), 7u) << "the suite lists seven scenes";
    for (const auto& file : files) {
        SCOPED_TRACE(file.filename().string());
        auto t0 = std::chrono::steady_clock::now();
        auto scene = Scene::load(device, file.string());
        auto g = makeGraph("ReSTIRDI", json::object(), scene);
        for (int frame = 0; frame < 4; ++frame) {
            // Animated scenes (Orbit) move between frames, so reprojection and disocclusion run too;
            // static scenes report no change.
            scene->update(frame / 30.0);
            render(*g);
            std::vector<float> c = g->getOutput("ReSTIRDI.color")->readRGBA();
            size_t bad = 0;
            for (float v : c) bad += std::isfinite(v) ? 0 : 1;
            ASSERT_EQ(bad, 0u) << "non-finite values in frame " << frame;
        }
        std::cout << file.filename().string() << ": 4 frames finite, " << secondsSince(t0) << " s\n";
    }
}

// ---- The configurations compared in docs/RESULTS.md ---------------------------------------------

/// One configuration on one scene. `unbiased`: asserted to converge to the reference; otherwise
/// its bias is measured and printed (Basic's, which docs/USAGE.md documents).
struct ConfigurationCase {
    const char* name;
    const char* scene;
    bool animated;          ///< Orbit in motion (8 frames 0.1 s apart, across the block's jump)
    const char* biasCorrection;
    bool cache;             ///< VisCache final visibility
    bool cacheSelection;    ///< the RIS target weighted by the cache's µ
    bool unbiased;
    const char* tracing = "Compacted"; ///< ReSTIRDI `cacheTracing` (the default: Compacted)
    const char* visibility = "Full";   ///< ReSTIRDI `visibility` where the cache is not used
    bool discardInvisibleSamples = false;
    bool cachedCandidates = false;     ///< the cache gates the candidate test (cachedCandidateVisibility)
    uint32_t runs = 64;                ///< independent runs (more where the test must see a small bias)
    /// A biased configuration's documented bias of the image mean, in percent (measured once, at
    /// these settings): the test asserts the measured bias agrees with it, so a change that moves
    /// the bias is seen. NaN for the unbiased ones.
    double expectedBiasPercent = std::numeric_limits<double>::quiet_NaN();
    bool candidateVisibility = true;   ///< the candidate test (false: no traced visibility in any RIS target)
};

/// `c` without the candidate test: no RIS target holds a traced visibility (BRDF candidates'
/// rays see only the emitters then), so Pairwise's ray-free MIS weights are exact
/// (docs/DESIGN.md, "µ in the RIS target").
ConfigurationCase withoutCandidateTest(ConfigurationCase c) {
    c.candidateVisibility = false;
    return c;
}

class ReSTIRDIConfigurationTest : public ReSTIRDIConvergenceTest, public testing::WithParamInterface<ConfigurationCase> {
protected:
    static constexpr uint32_t kStaticFramesPerRun = 24, kStaticAveragedFrames = 12;
};

// A bias this large would be seen 90 % of the time: the 4.5-SE bound plus 1.28 SE (the 90 %
// quantile of the estimate's own error), both in units of the image mean's standard error.
constexpr double kDetectableBiasInSE = kAgreementSigmas + 1.2816;

TEST_P(ReSTIRDIConfigurationTest, ConvergesToTheReferenceOrReportsItsBias) {
    const ConfigurationCase c = GetParam();
    auto t0 = std::chrono::steady_clock::now();
    auto scene = load(c.scene);
    // In motion 8 frames a run, 0.1 s apart across the block's jump, so a run's cache has learned
    // for 7 frames before the kept one (the reference is of the last frame's pose). A static
    // scene's runs are kStaticFramesPerRun long and their sample is the mean of the last
    // kStaticAveragedFrames (the cache has learned for 12 to 23 frames, ReSTIR's history has
    // reached its cap, maxHistoryLength 20): the power of Pillars' cases (below).
    std::vector<double> times(c.animated ? 8 : kStaticFramesPerRun, -1.0);
    if (c.animated)
        for (size_t f = 0; f < times.size(); ++f) times[f] = 0.75 + 0.1 * double(f);
    json props = spatiotemporal(c.biasCorrection);
    // fallback off: Pillars and Orbit are small enough that the shipped graph traces every ray
    // (tested below as FallbackToTracing); here the cache itself is under test.
    json cacheProps = json{{"seed", 3}, {"fallback", false}};
    props["cacheTracing"] = c.tracing;
    props["visibility"] = c.visibility;
    props["discardInvisibleSamples"] = c.discardInvisibleSamples;
    props["candidateVisibility"] = c.candidateVisibility;
    props["cacheSelection"] = c.cacheSelection; // with Full final visibility: µ learned from Full's rays
    if (c.cache) {
        props["visibility"] = "VisCache";
        props["cachedCandidateVisibility"] = c.cachedCandidates;
    }
    // NEE++'s rule keeps its voxel-pair counts in a VisCache pass's table.
    const bool nee = std::string(c.visibility) == "NEE++";
    if (nee) cacheProps.update(neePlusPlusTableProperties());
    const bool table = c.cache || c.cacheSelection || nee;
    Moments estimate = independentRunsInMotion(scene, props, c.runs, times, table ? &cacheProps : nullptr,
                                               c.animated ? 1 : kStaticAveragedFrames);
    // In motion at the runs' last pose; a static scene's is the long one its tests share.
    Moments ref = c.animated ? reference(scene) : sharedReference(c.scene);
    const std::string label = std::string(c.name) + (c.animated ? " in motion" : "") + " (" + std::to_string(c.runs) + " runs x " +
                              std::to_string(times.size()) + " frames" +
                              (c.animated ? std::string() : ", the last " + std::to_string(kStaticAveragedFrames) + " averaged") + ")";
    const Agreement a = c.unbiased ? test::expectUnbiased(std::string(c.scene) + " " + label, estimate, ref)
                                   : compare(estimate, ref);
    if (!c.unbiased) {
        EXPECT_EQ(estimate.nonFinite, 0u);
        std::cout << c.scene << " " << label << ": " << a << "\n";
        // Against the documented bias, itself measured with about this standard error: the two
        // agree within 4.5 standard errors of their difference.
        ASSERT_FALSE(std::isnan(c.expectedBiasPercent)) << "a biased configuration documents its bias";
        EXPECT_NEAR(100.0 * a.relativeBias, c.expectedBiasPercent, kAgreementSigmas * std::sqrt(2.0) * 100.0 * a.relativeSE)
            << c.scene << " " << label << ": the bias moved from the documented " << c.expectedBiasPercent << "%";
    }
    // The standard error's two parts, each relative to the reference's image mean.
    const auto relativeSE = [&](const Moments& m) { return 100.0 * std::sqrt(m.imageMeanVariance()) / ref.imageMean(); };
    std::cout << "  detectable bias (90 % power): " << 100.0 * kDetectableBiasInSE * a.relativeSE << "% of the image mean (1 SE "
              << 100.0 * a.relativeSE << "%: the reference's " << relativeSE(ref) << "%, the estimate's " << relativeSE(estimate) << "%); "
              << secondsSince(t0) << " s\n";
}

INSTANTIATE_TEST_SUITE_P(
    Shipped, ReSTIRDIConfigurationTest,
    // The shipped graph (scripts/graphs/ReSTIRDI_VisCache.py's SHIPPED, preset cached_target) is
    // CachedTarget below; VisCacheWithCandidateTest is the cache on final visibility in the
    // candidate-test pipeline (RayTraced, no cacheSelection), the shipped graph before it.
    // Power (1 SE of the image mean; 5.78 SE are detected with 90 % power): with 64 runs of 8
    // frames against a 16-frame reference Pillars' was 1.05-1.22 % (6.1-7.1 % detectable), the
    // reference's 0.90 % and the estimate's 0.56-0.82 % (384 runs alone: 0.92 %). Its cases now
    // compare 24-frame runs, each the mean of its last 12 frames, with the 1024-frame reference
    // all of them share: 0.33 % (the reference's 0.13 %, the estimate's 0.30 %), 1.9 %
    // detectable; CachedCandidates 0.38 % and RussianRoulette 0.37 % (2.2 and 2.1 %), whose final
    // rays' noise is new every frame, so the mean of 12 helps most there (CachedCandidates: 0.86 %
    // for the 24th frame alone). A late frame is what helps elsewhere: once ReSTIR's history
    // is full a frame is half as noisy as the 8th (VisCacheWithCandidateTest: 0.28 % at frame 24, 0.55 %
    // at frame 8). A frame costs 4-6 ms, so the 16 frames more cost 4-8 s a case
    // (setting the scene again for a run keeps ReSTIRDI's pipelines: CachedTarget on Pillars
    // takes 9 s where rebuilding them for every run took 94 s). Orbit's, in motion: 0.22-0.57 %.
    testing::Values(ConfigurationCase{"UnbiasedFull", "Pillars", false, "RayTraced", false, false, true},
                    ConfigurationCase{"UnbiasedFull", "Orbit", true, "RayTraced", false, false, true},
                    ConfigurationCase{"VisCacheWithCandidateTest", "Pillars", false, "RayTraced", true, false, true},
                    ConfigurationCase{"VisCacheWithCandidateTest", "Orbit", true, "RayTraced", true, false, true},
                    // The other tracing modes: one number per subgroup (the lanes' decisions are
                    // correlated, each stays unbiased) and per lane, traced inline.
                    ConfigurationCase{"SubgroupTracing", "Pillars", false, "RayTraced", true, false, true, "Subgroup"},
                    ConfigurationCase{"SubgroupTracing", "Orbit", true, "RayTraced", true, false, true, "Subgroup"},
                    ConfigurationCase{"PerLaneTracing", "Pillars", false, "RayTraced", true, false, true, "PerLane"},
                    // The cache on candidate visibility too: untested samples stay in the reservoirs
                    // and reach neighbours and the history (docs/DESIGN-NOTES.md derives why ray-traced
                    // bias correction keeps that unbiased).
                    ConfigurationCase{"CachedCandidates", "Pillars", false, "RayTraced", true, false, true, "Compacted", "Full", false, true},
                    ConfigurationCase{"CachedCandidates", "Orbit", true, "RayTraced", true, false, true, "Compacted", "Full", false, true},
                    ConfigurationCase{"RayTracedVisCacheSelection", "Pillars", false, "RayTraced", true, true, true},
                    ConfigurationCase{"RayTracedVisCacheSelection", "Orbit", true, "RayTraced", true, true, true},
                    // The biased ones assert their documented bias (measured at these settings, +- its
                    // 1 SE): within 4.5·√2 SE of it, about +-2.1 % on Pillars (+-1.7 % in Basic's 128
                    // runs) and +-1.4-1.8 % on Orbit. Basic's on Pillars grows with the run's history
                    // (single frames: -1.2 % +- 0.6 % at the 6th, -1.8 % +- 0.4 % at the 24th; it
                    // measured -0.57 % +- 1.05 % in 8-frame runs, unseen). Its 128 runs see it: marked
                    // unbiased, the case fails with "Pillars BasicVisCacheSelection (128 runs x 24
                    // frames, the last 12 averaged): 99.90% of pixels within 4.50 SE (1 outside);
                    // image mean bias -1.88% +- 0.26% (1 SE)", 7.2 SE (the bound 4.5 SE, 1.19 %).
                    ConfigurationCase{"BasicVisCacheSelection", "Pillars", false, "Basic", true, true, false, "Compacted", "Full", false, false, 128, -1.89 /* +- 0.26 */},
                    ConfigurationCase{"BasicVisCacheSelection", "Orbit", true, "Basic", true, true, false, "Compacted", "Full", false, false, 64, -3.04 /* +- 0.22 */},
                    // The competitors' rules: discardInvisibleSamples empties a reservoir whose final
                    // ray found its sample occluded, which ray-traced bias correction accounts for
                    // (the history's target carries its visibility), with Full and with the cache;
                    // RTXDI's final-visibility reuse is biased by design, its bias printed, and so is
                    // NEE++'s rule (a voxel pair whose samples were all occluded is never traced again).
                    ConfigurationCase{"DiscardInvisible", "Pillars", false, "RayTraced", false, false, true, "Compacted", "Full", true},
                    ConfigurationCase{"DiscardInvisible", "Orbit", true, "RayTraced", false, false, true, "Compacted", "Full", true},
                    ConfigurationCase{"DiscardInvisibleVisCache", "Orbit", true, "RayTraced", true, false, true, "Compacted", "Full", true},
                    ConfigurationCase{"ReuseFinalVisibility", "Pillars", false, "RayTraced", false, false, false, "Compacted", "Reuse", true, false, 64, -0.11 /* +- 0.33 */},
                    ConfigurationCase{"ReuseFinalVisibility", "Orbit", true, "RayTraced", false, false, false, "Compacted", "Reuse", true, false, 64, +1.25 /* +- 0.29 */},
                    ConfigurationCase{"NeePlusPlus", "Pillars", false, "RayTraced", false, false, false, "Compacted", "NEE++", false, false, 64, -0.29 /* +- 0.33 */},
                    ConfigurationCase{"NeePlusPlus", "Orbit", true, "RayTraced", false, false, false, "Compacted", "NEE++", false, false, 64, -0.21 /* +- 0.29 */},
                    // Russian roulette of the final ray without a prediction: unbiased for any p.
                    ConfigurationCase{"RussianRoulette", "Pillars", false, "RayTraced", false, false, true, "Compacted", "RussianRoulette"},
                    // No traced visibility in any RIS target (no candidate test), Pairwise: exact
                    // with no bias-correction ray. Every final ray traced (Full.unshadowed); µ in every
                    // target learned from Full's final rays; and the cache's pipeline, the shipped
                    // graph (preset cached_target: µ in every target, the cache's estimate as final
                    // visibility).
                    withoutCandidateTest({"FullUnshadowed", "CornellLights", false, "Pairwise", false, false, true}),
                    withoutCandidateTest({"FullUnshadowed", "Pillars", false, "Pairwise", false, false, true}),
                    withoutCandidateTest({"FullUnshadowed", "Orbit", true, "Pairwise", false, false, true}),
                    withoutCandidateTest({"FullTarget", "Pillars", false, "Pairwise", false, true, true}),
                    withoutCandidateTest({"FullTarget", "Orbit", true, "Pairwise", false, true, true}),
                    withoutCandidateTest({"CachedTarget", "CornellLights", false, "Pairwise", true, true, true}),
                    withoutCandidateTest({"CachedTarget", "Pillars", false, "Pairwise", true, true, true}),
                    withoutCandidateTest({"CachedTarget", "Orbit", true, "Pairwise", true, true, true})),
    [](const testing::TestParamInfo<ConfigurationCase>& info) {
        return std::string(info.param.name) + "_" + info.param.scene + (info.param.animated ? "_InMotion" : "");
    });

} // namespace
} // namespace viscache::test
