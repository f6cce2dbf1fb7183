// The VisCache pass in the ReSTIR DI pipeline: it saves final-visibility rays, a graph without
// the pass falls back to full shadow rays, and the image converges to the DirectLighting
// reference on CornellLights, Pillars and Blinds, with and without cache-driven selection, also
// when the cache holds deliberately wrong predictions.
#include "RenderGraph/RenderGraph.h"
#include "RenderPasses/VisCache/VisCache.h"
#include "Scene/Scene.h"
#include "Support/Convergence.h"
#include "Support/GpuTest.h"
#include <algorithm>
#include <chrono>
#include <iostream>
#include <string>
#include <vector>

namespace viscache::test {
namespace {

constexpr uvec2 kDims{48, 48};

class VisCachePipelineTest : public GpuTest {
protected:
    /// GBufferRT -> [VisCache ->] ReSTIRDI(NoResampling); `visibility` is ReSTIRDI's property.
    std::shared_ptr<RenderGraph> makeGraph(const std::shared_ptr<Scene>& scene, const std::string& visibility, bool withCache,
                                           uint32_t seed, bool cacheSelection = false, uvec2 dims = kDims,
                                           Properties::json cacheProperties = Properties::json::object(),
                                           const Properties::json& restirProperties = Properties::json::object()) {
        auto g = RenderGraph::create(device, "VisCachePipeline");
        g->createPass("GBufferRT", "GBufferRT");
        cacheProperties["seed"] = seed;
        cacheProperties["statistics"] = true; // the tests compare the cache's counters with ReSTIRDI's
        // The test scenes are small enough for the default fallback to tracing: unless a test asks
        // for it, the cache itself is under test.
        if (!cacheProperties.contains("fallback")) cacheProperties["fallback"] = false;
        if (withCache) g->createPass("VisCache", "VisCache", Properties(cacheProperties));
        Properties::json restir{{"mode", "NoResampling"}, {"candidateVisibility", false}, {"seed", seed},
                                {"visibility", visibility}, {"cacheSelection", cacheSelection}};
        restir.update(restirProperties);
        g->createPass("ReSTIRDI", "ReSTIRDI", Properties(restir));
        connectGBuffer(*g, "ReSTIRDI", true);
        if (withCache) g->addEdge("VisCache", "ReSTIRDI");
        g->markOutput("ReSTIRDI.color");
        g->onResize(dims);
        g->setScene(*ctx, scene);
        return g;
    }

    /// Renders one frame; returns ReSTIRDI's final-visibility ray count.
    double renderFrame(RenderGraph& g) {
        test::renderFrame(*ctx, g);
        return g.getStatistics().at("ReSTIRDI").at("shadowRays.final");
    }

    std::shared_ptr<Scene> load(const std::string& name) { return Scene::load(device, sourcePath("Scenes/" + name + ".gltf")); }
    std::shared_ptr<Scene> pillars() { return load("Pillars"); }
};

// Ray counts, not time (deterministic seeds). At 192x192 after 48 frames the default cache
// (pMin 0.2) traces about 40 % of Full's final rays on Pillars (docs/DESIGN.md); the bound is
// the design target, fewer than half. Smaller frames see fewer samples per cell and save less
// (47 % at 128x128).
TEST_F(VisCachePipelineTest, TracesFewerThanHalfOfFullsFinalRaysOnPillarsAfterWarmUp) {
    constexpr uvec2 kRayCountDims{192, 192};
    auto scene = pillars();
    auto full = makeGraph(scene, "Full", false, 1, false, kRayCountDims);
    auto cached = makeGraph(scene, "VisCache", true, 1, false, kRayCountDims);
    double fullRays = 0, cachedRays = 0;
    for (int frame = 0; frame < 48; ++frame) {
        fullRays = renderFrame(*full);
        cachedRays = renderFrame(*cached);
    }
    std::cout << "final-visibility rays in frame 48: Full " << fullRays << ", VisCache " << cachedRays << " ("
              << 100.0 * (1.0 - cachedRays / fullRays) << "% fewer)\n";
    EXPECT_GT(fullRays, 0.5 * kRayCountDims.x * kRayCountDims.y);
    EXPECT_LT(cachedRays, 0.5 * fullRays);
    auto stats = cached->getStatistics().at("VisCache");
    EXPECT_EQ(stats.at("traced"), cachedRays) << "every traced final ray is counted by the cache";
    EXPECT_EQ(stats.at("traced") + stats.at("skipped"), stats.at("lookups")) << "every lookup is traced or skipped";
    EXPECT_EQ(stats.at("lookups"), fullRays) << "one final-visibility query per pixel Full traces";
}

TEST_F(VisCachePipelineTest, WithoutAVisCachePassReSTIRFallsBackToFullRaysAndSaysSoOnce) {
    auto scene = pillars();
    auto full = makeGraph(scene, "Full", false, 3);
    auto orphan = makeGraph(scene, "VisCache", false, 3);
    testing::internal::CaptureStderr();
    double orphanRays = 0, fullRays = 0;
    for (int frame = 0; frame < 3; ++frame) {
        orphanRays = renderFrame(*orphan);
        fullRays = renderFrame(*full);
    }
    std::string err = testing::internal::GetCapturedStderr();
    EXPECT_EQ(orphanRays, fullRays);
    size_t first = err.find("needs a VisCache pass in the graph");
    ASSERT_NE(first, std::string::npos) << err;
    EXPECT_EQ(err.find("needs a VisCache pass in the graph", first + 1), std::string::npos) << "warned more than once:\n" << err;
}

// The pass reports what its options table parsed (every entry kind: a config number, a flag
// bit, a prose choice, a bool, the pass's own numbers), and a pass made from its report reports
// the same; the table's own round trip of every property is VisCacheOptions.* in the Unit suite.
TEST_F(VisCachePipelineTest, PropertiesRoundTrip) {
    const Properties::json in{{"levels", 2},       {"pMin", 0.5},         {"distanceLod", false}, {"jitter", true},
                              {"keyMode", "PosPos"}, {"statistics", true}, {"capacity", 4096},     {"fallbackBoxCrossings", 3.5}};
    auto g = RenderGraph::create(device, "Props");
    const Properties::json out = g->createPass("VisCache", "VisCache", Properties(in))->getProperties().toJson();
    EXPECT_EQ(out, visCacheOptionTable().write(visCacheOptionTable().parse(Properties(in))).toJson());
    for (auto it = in.begin(); it != in.end(); ++it) EXPECT_EQ(out.at(it.key()), it.value()) << it.key();
    EXPECT_EQ(g->createPass("Again", "VisCache", Properties(out))->getProperties().toJson(), out);
    EXPECT_EQ(g->createPass("Defaults", "VisCache", Properties())->getProperties().toJson(),
              visCacheOptionTable().write(VisCacheOptions{}).toJson());
}

// Pillars has 770 triangles, below the default fallbackTriangles, and a random line crosses 2.4
// of their boxes, below the default fallbackBoxCrossings: the shipped VisCache pass traces every
// final ray (the same rays as Full, frame for frame) and says so; with either threshold below
// Pillars' value it caches.
TEST_F(VisCachePipelineTest, FallsBackToTracingEveryRayWhereTheSceneIsTooSmallForTheCacheToPay) {
    auto scene = pillars();
    auto full = makeGraph(scene, "Full", false, 5);
    auto fallback = makeGraph(scene, "VisCache", true, 5, false, kDims, {{"fallback", true}});
    auto caching = makeGraph(scene, "VisCache", true, 5, false, kDims, {{"fallback", true}, {"fallbackTriangles", 0}});
    double fullRays = 0, fallbackRays = 0, cachingRays = 0;
    for (int frame = 0; frame < 8; ++frame) {
        fullRays = renderFrame(*full);
        fallbackRays = renderFrame(*fallback);
        cachingRays = renderFrame(*caching);
        EXPECT_EQ(fallbackRays, fullRays) << "frame " << frame;
    }
    EXPECT_LT(cachingRays, fullRays) << "with fallbackTriangles 0 the cache skips rays";
    EXPECT_NEAR(scene->boxCrossings(), 2.4, 0.05);
    auto cluttered = makeGraph(scene, "VisCache", true, 5, false, kDims, {{"fallback", true}, {"fallbackBoxCrossings", 2.0}});
    renderFrame(*cluttered);
    EXPECT_EQ(cluttered->getStatistics().at("VisCache").at("fallback"), 0.0)
        << "a scene whose boxes a line crosses more often than fallbackBoxCrossings caches";
    EXPECT_EQ(fallback->getStatistics().at("VisCache").at("fallback"), 1.0);
    EXPECT_EQ(fallback->getStatistics().at("ReSTIRDI").at("cacheFallback"), 1.0);
    EXPECT_EQ(caching->getStatistics().at("VisCache").at("fallback"), 0.0);
    EXPECT_EQ(caching->getStatistics().at("ReSTIRDI").at("cacheFallback"), 0.0);
    EXPECT_EQ(fallback->getStatistics().at("VisCache").at("lookups"), 0.0) << "nothing looks the cache up";
    EXPECT_EQ(fallback->getStatistics().at("VisCache").count("tableBytes"), 0u) << "a pass that falls back keeps no table";
}

// NEE++'s rule on the table: a pair without counts traces (the first frame traces every ray Full
// does), every traced ray is counted into its voxel pair, and a ray is skipped only where its
// pair's visible fraction is below 0.025 (Pillars' shadowed pairs).
TEST_F(VisCachePipelineTest, NeePlusPlusTracesPairsWithoutCountsAndSkipsOnlyTheAlmostOccluded) {
    auto scene = pillars();
    auto full = makeGraph(scene, "Full", false, 7);
    auto nee = makeGraph(scene, "NEE++", true, 7, false, kDims, neePlusPlusTableProperties());
    double fullRays = renderFrame(*full), neeRays = renderFrame(*nee);
    EXPECT_EQ(neeRays, fullRays) << "an empty table traces every final ray";
    for (int frame = 1; frame < 12; ++frame) {
        fullRays = renderFrame(*full);
        neeRays = renderFrame(*nee);
    }
    auto stats = nee->getStatistics().at("VisCache");
    std::cout << "NEE++ final rays in frame 12: " << neeRays << " of Full's " << fullRays << "\n";
    std::cout << "  lookups " << stats.at("lookups") << ", misses " << stats.at("misses") << ", evictions " << stats.at("evictions") << "\n";
    EXPECT_LT(neeRays, fullRays) << "the fully shadowed pairs are skipped";
    EXPECT_GT(neeRays, 0.5 * fullRays) << "most pairs are visible well above 0.025 and always traced";
    EXPECT_EQ(stats.at("traced"), neeRays);
    EXPECT_EQ(stats.at("traced") + stats.at("skipped"), stats.at("lookups"));
    EXPECT_EQ(stats.at("lookups"), fullRays);
}

// Any other table would be another rule: ReSTIRDI stops and names what NEE++ needs.
TEST_F(VisCachePipelineTest, NeePlusPlusOverATableKeyedForTheCacheStopsNamingTheProperty) {
    auto scene = pillars();
    Properties::json table = neePlusPlusTableProperties();
    for (const auto& [key, expected] : std::vector<std::pair<const char*, const char*>>{
             {"keyMode", "keyMode \"PosPos\""}, {"levels", "levels 1"}, {"maxHistory", "maxHistory 255"}}) {
        Properties::json wrong = table;
        wrong.erase(key); // the cache's default for it
        auto g = makeGraph(scene, "NEE++", true, 1, false, kDims, wrong);
        try {
            renderFrame(*g);
            ADD_FAILURE() << "no error without " << key;
        } catch (const std::exception& e) {
            EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
        }
    }
}

// The cache on candidate visibility: an empty table tests the candidates as Full does; once it
// has learned, it skips tests (counted by the cache beside the final evaluations: every lookup
// is traced or skipped) and the same-frame skip still answers only tested-visible samples.
TEST_F(VisCachePipelineTest, CachedCandidateVisibilityTestsEveryCandidateFirstAndSkipsTestsOnceItHasLearned) {
    auto scene = pillars();
    const Properties::json withTest{{"mode", "Spatiotemporal"}, {"biasCorrection", "RayTraced"}, {"candidateVisibility", true}};
    Properties::json gated = withTest;
    gated["cachedCandidateVisibility"] = true;
    auto full = makeGraph(scene, "Full", false, 9, false, kDims, Properties::json::object(), withTest);
    auto cached = makeGraph(scene, "VisCache", true, 9, false, kDims, Properties::json::object(), gated);
    auto candidateRays = [](RenderGraph& g) { return g.getStatistics().at("ReSTIRDI").at("shadowRays.candidates"); };
    renderFrame(*full);
    renderFrame(*cached);
    // Tests recorded earlier in the same dispatch are visible to later subgroups, so a few
    // entries gain trust within the first frame already.
    EXPECT_GT(candidateRays(*cached), 0.95 * candidateRays(*full)) << "an empty table tests (almost) every candidate";
    for (int frame = 1; frame < 12; ++frame) {
        renderFrame(*full);
        renderFrame(*cached);
    }
    const auto restir = cached->getStatistics().at("ReSTIRDI");
    const auto vc = cached->getStatistics().at("VisCache");
    std::cout << "candidate rays in frame 12: Full " << candidateRays(*full) << ", cached " << candidateRays(*cached)
              << "; final rays " << full->getStatistics().at("ReSTIRDI").at("shadowRays.final") << ", "
              << restir.at("shadowRays.final") << "\n";
    EXPECT_LT(candidateRays(*cached), 0.7 * candidateRays(*full));
    EXPECT_GT(candidateRays(*cached), 0.0);
    EXPECT_EQ(vc.at("traced"), restir.at("shadowRays.candidates") + restir.at("shadowRays.final"))
        << "the cache counts both stages' rays";
    EXPECT_EQ(vc.at("traced") + vc.at("skipped"), vc.at("lookups"));
}

// ---- Unbiasedness of the whole pipeline ---------------------------------------------------------

/// What the cache holds while the pipeline is measured.
enum class CacheState {
    Learned,    ///< what rendering put there, still learning from every traced ray
    Inverted,   ///< every entry's µ replaced by 1 − µ (counts kept)
    AllVisible, ///< every entry µ = 1 at maxHistory samples: p = pMin, so most rays are skipped
};

const char* cacheStateName(CacheState s) {
    switch (s) {
    case CacheState::Learned: return "LearnedCache";
    case CacheState::Inverted: return "InvertedCache";
    case CacheState::AllVisible: return "AllVisibleCache";
    }
    return "?";
}

/// The adversary's version of every occupied entry (fingerprints kept, so each key the
/// pipeline has touched still finds its entry, now with a wrong µ); `altered` counts them.
std::vector<uint64_t> adversarialEntries(std::vector<uint64_t> entries, CacheState state, uint32_t maxHistory, size_t& altered) {
    altered = 0;
    for (auto& e : entries) {
        if (!e) continue;
        uint32_t total = shader::entryTotal(e), visible = shader::entryVisible(e);
        if (state == CacheState::Inverted) e = shader::packEntry(shader::entryFingerprint(e), total - visible, total);
        else e = shader::packEntry(shader::entryFingerprint(e), maxHistory, maxHistory);
        ++altered;
    }
    return entries;
}

struct PipelineCase {
    std::string scene;
    bool cacheSelection = false;
    CacheState state = CacheState::Learned;
};

/// The test name's suffix, e.g. "Pillars_WithCacheSelection_InvertedCache".
std::string caseName(const PipelineCase& c) {
    return c.scene + (c.cacheSelection ? "_WithCacheSelection_" : "_WithoutCacheSelection_") + cacheStateName(c.state);
}
void PrintTo(const PipelineCase& c, std::ostream* os) { *os << caseName(c); }

/// Every scene x cacheSelection x cache state, but one AllVisible case per scene: with every
/// µ = 1 each candidate's selection weight max(µ, muMin) is 1, so cacheSelection selects exactly
/// as without it (both rendered the same image to the last pixel).
std::vector<PipelineCase> pipelineCases() {
    std::vector<PipelineCase> cases;
    for (const char* scene : {"CornellLights", "Pillars", "Blinds"})
        for (bool cacheSelection : {false, true})
            for (CacheState state : {CacheState::Learned, CacheState::Inverted, CacheState::AllVisible})
                if (!(cacheSelection && state == CacheState::AllVisible)) cases.push_back({scene, cacheSelection, state});
    return cases;
}

// Bounds and reference of the ReSTIR DI convergence tests (Support/Convergence.h): 32x32, the
// 1024-spp DirectLighting reference, per-pixel and image-mean agreement within 4.5 SE, at least
// 99% of the pixels. Those tests measure 128 frames; these measure 1024, because a wrong or
// confident µ makes rare large samples (µ + (V − µ)/p with p = pMin = 0.05 is 20x the
// contribution): at 128 frames a pixel sees a handful of them, its mean is skewed toward the
// common value and its sample SE too small: up to 33 of 1024 pixels fell outside 4.5 SE, each
// inspected one on the side of the common value; at 512 frames up to 10, at 1024 at most 3.
//
// The cache carries state from frame to frame, so the frames are not independent; but given
// the cache a frame sees, its estimate is unbiased (µ + (V − µ)/p has expectation E[V] for any
// µ, and selection by max(µ, muMin) is unbiased RIS for any µ), so each frame's error has zero
// mean given the earlier frames. Such errors are uncorrelated, which is all the standard errors
// need. The adversarial states are written back before every measured frame: the frame's
// traced rays would otherwise correct them, and this way every frame sees the same wrong cache
// (the frames are then independent and identically distributed).
class VisCachePipelineUnbiasedTest : public VisCachePipelineTest, public testing::WithParamInterface<PipelineCase> {
protected:
    static constexpr uvec2 kConvergenceDims{32, 32};
    static constexpr uint32_t kFillFrames = 16, kMeasuredFrames = 1024;
    static constexpr float kStressPMin = 0.05f;
};

TEST_P(VisCachePipelineUnbiasedTest, NoResamplingConvergesToTheReference) {
    const auto& [sceneName, cacheSelection, state] = GetParam();
    auto t0 = std::chrono::steady_clock::now();
    auto scene = load(sceneName);
    Moments ref = directLightingReference(device, *ctx, scene, kConvergenceDims);
    // pMin 0.05, below the default 0.2: the hard case, skipped rays are 20x-weighted when traced.
    // Four entries per pixel and level, not the default one: without resampling each frame asks
    // about a new light sample in every pixel, and the adversary must find the keys still there
    // (at the default size the fill frames leave the table full and evicting).
    auto g = makeGraph(scene, "VisCache", true, 7, cacheSelection, kConvergenceDims,
                       {{"pMin", kStressPMin}, {"capacity", 4 * kConvergenceDims.x * kConvergenceDims.y * 4}});
    for (uint32_t frame = 0; frame < kFillFrames; ++frame) renderFrame(*g);

    auto cachePass = std::static_pointer_cast<VisCache>(g->getPass("VisCache"));
    auto table = cachePass->table();
    std::vector<uint64_t> adversary;
    size_t altered = 0;
    if (state != CacheState::Learned) {
        adversary = adversarialEntries(table->readEntries(), state, cachePass->config().maxHistory, altered);
        ASSERT_GT(altered, 100u) << "the fill frames left too few entries to alter";
    }
    Moments m;
    double traced = 0, skipped = 0;
    for (uint32_t frame = 0; frame < kMeasuredFrames; ++frame) {
        if (!adversary.empty()) table->writeEntries(adversary);
        renderFrame(*g);
        m.add(g->getOutput("ReSTIRDI.color")->readRGBA());
        auto stats = g->getStatistics().at("VisCache");
        traced += stats.at("traced");
        skipped += stats.at("skipped");
    }
    const std::string label = sceneName + " NoResampling + VisCache" + (cacheSelection ? " + cacheSelection" : "") + ", " +
                              cacheStateName(state) + " (" + std::to_string(kMeasuredFrames) + " frames)";
    expectUnbiased(label, m, ref);
    const double skippedFraction = skipped / std::max(traced + skipped, 1.0);
    std::cout << "  " << altered << " entries altered; " << 100.0 * skippedFraction << "% of final rays skipped; "
              << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s\n";
    // The adversary reached the lookups: µ = 1 everywhere traces only with p = pMin (~95% skipped
    // where keys hit; measured 90-95%).
    if (state == CacheState::AllVisible) {
        EXPECT_GT(skippedFraction, 0.8);
    }
}

INSTANTIATE_TEST_SUITE_P(Scenes, VisCachePipelineUnbiasedTest, testing::ValuesIn(pipelineCases()),
                         [](const testing::TestParamInfo<PipelineCase>& info) { return caseName(info.param); });

} // namespace
} // namespace viscache::test
