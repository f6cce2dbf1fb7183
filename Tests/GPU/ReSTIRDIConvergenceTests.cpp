// ReSTIR DI against a DirectLighting reference on the suite's many-light scenes: statistical
// tests of unbiasedness that can fail (NoResampling RIS and Spatiotemporal with ray-traced bias
// correction), the measured (not asserted) bias of the Off and Basic corrections, and finite
// output on every suite scene.
//
// Statistics. Every comparison is on per-pixel luminance. A pixel agrees when its two means
// differ by at most kSigmas standard errors of the difference, the standard error of each side
// estimated from the spread of its own independent samples; at least 99% of the pixels must
// agree. The reference's standard error is included, so a noisy reference cannot hide bias
// and cannot produce failures by itself. The checks have power: with visibility "None" and no
// candidate visibility (a biased estimator) CornellLights' NoResampling has 110 of 1024 pixels
// outside and the image means of both scenes are 13-15 standard errors off (+1.6% and +20%).
// Pillars' per-pixel spread is large at 32x32 (its image-mean SE is ~1.3%), so there the
// image-mean check is the sharper one.
#include "RenderGraph/RenderGraph.h"
#include "Scene/Scene.h"
#include "Support/GpuTest.h"
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>

namespace viscache::test {
namespace {

constexpr uvec2 kDims{32, 32};
constexpr double kSigmas = 4.5;
constexpr double kMinAgreeingFraction = 0.99;
// Reference: 64 light samples per pixel in each of 16 independent frames (1024 spp).
constexpr uint32_t kReferenceSpp = 64, kReferenceFrames = 16;

const char* const kGBufferChannels[] = {"posW", "normW", "faceNormalW", "albedo", "viewW", "mtlParams", "emissive"};

/// Per-pixel luminance moments of independent samples (frames or runs), plus each sample's
/// image mean for the standard error of the image mean.
struct Moments {
    std::vector<double> sum, sumSq;
    std::vector<double> imageMeans;
    size_t nonFinite = 0;

    void add(const std::vector<float>& rgba) {
        const size_t pixels = rgba.size() / 4;
        if (sum.empty()) sum.assign(pixels, 0.0), sumSq.assign(pixels, 0.0);
        double image = 0;
        for (size_t i = 0; i < pixels; ++i) {
            double y = 0.2126 * rgba[i * 4] + 0.7152 * rgba[i * 4 + 1] + 0.0722 * rgba[i * 4 + 2];
            if (!std::isfinite(y)) {
                ++nonFinite;
                continue;
            }
            sum[i] += y;
            sumSq[i] += y * y;
            image += y / double(pixels);
        }
        imageMeans.push_back(image);
    }
    double n() const { return double(imageMeans.size()); }
    double mean(size_t i) const { return sum[i] / n(); }
    /// Unbiased sample variance divided by n: the variance of the mean.
    double varianceOfMean(size_t i) const {
        double m = mean(i);
        return std::max(sumSq[i] - n() * m * m, 0.0) / (n() - 1) / n();
    }
    double imageMean() const {
        double s = 0;
        for (double v : imageMeans) s += v;
        return s / n();
    }
    double imageMeanVariance() const {
        double m = imageMean(), s = 0;
        for (double v : imageMeans) s += (v - m) * (v - m);
        return s / (n() - 1) / n();
    }
};

struct Agreement {
    double fraction = 0;      ///< pixels within kSigmas standard errors
    size_t disagreeing = 0;
    double relativeBias = 0;  ///< (image mean − reference image mean) / reference image mean
    double relativeSE = 0;    ///< its standard error, relative to the reference image mean
};

Agreement compare(const Moments& a, const Moments& reference) {
    Agreement r;
    size_t agree = 0;
    for (size_t i = 0; i < a.sum.size(); ++i) {
        double ma = a.mean(i), mb = reference.mean(i);
        double se = std::sqrt(a.varianceOfMean(i) + reference.varianceOfMean(i));
        // Float round-off where both sides are exact (full shadow, constant emission).
        if (std::abs(ma - mb) <= kSigmas * se + 1e-6 * std::max(ma, mb) + 1e-7) ++agree;
    }
    r.fraction = double(agree) / double(a.sum.size());
    r.disagreeing = a.sum.size() - agree;
    const double ref = reference.imageMean();
    r.relativeBias = (a.imageMean() - ref) / ref;
    r.relativeSE = std::sqrt(a.imageMeanVariance() + reference.imageMeanVariance()) / ref;
    return r;
}

std::ostream& operator<<(std::ostream& os, const Agreement& a) {
    return os << std::fixed << std::setprecision(2) << 100.0 * a.fraction << "% of pixels within " << kSigmas
              << " SE (" << a.disagreeing << " outside); image mean bias " << std::showpos << 100.0 * a.relativeBias
              << std::noshowpos << "% +- " << 100.0 * a.relativeSE << "% (1 SE)";
}

class ReSTIRDIConvergenceTest : public GpuTest {
protected:
    using json = Properties::json;

    std::shared_ptr<Scene> load(const std::string& name) { return Scene::load(device, sourcePath("Scenes/" + name + ".gltf")); }

    std::shared_ptr<RenderGraph> makeGraph(const std::string& passType, const json& props, const std::shared_ptr<Scene>& scene) {
        auto g = RenderGraph::create(device, "ReSTIRDIConvergence");
        g->createPass("GBufferRT", "GBufferRT");
        g->createPass(passType, passType, Properties(props));
        for (const char* c : kGBufferChannels) g->addEdge(std::string("GBufferRT.") + c, passType + "." + c);
        if (passType == "ReSTIRDI") g->addEdge("GBufferRT.mvec", "ReSTIRDI.mvec");
        g->markOutput(passType + ".color");
        g->onResize(kDims);
        g->setScene(*ctx, scene);
        return g;
    }

    void render(RenderGraph& g) {
        ctx->begin();
        g.execute(*ctx);
        ctx->submit();
        g.endFrame(*ctx);
    }

    /// 16 independent frames of 64-spp next-event estimation.
    Moments reference(const std::shared_ptr<Scene>& scene) {
        auto g = makeGraph("DirectLighting", json{{"samplesPerPixel", kReferenceSpp}, {"seed", 1001}}, scene);
        Moments m;
        for (uint32_t i = 0; i < kReferenceFrames; ++i) {
            render(*g);
            m.add(g->getOutput("DirectLighting.color")->readRGBA());
        }
        return m;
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
        auto g = makeGraph("ReSTIRDI", props, scene);
        Moments m;
        for (uint32_t r = 0; r < runs; ++r) {
            g->setScene(*ctx, scene);
            for (uint32_t f = 0; f < framesPerRun; ++f) render(*g);
            m.add(g->getOutput("ReSTIRDI.color")->readRGBA());
        }
        return m;
    }

    static double secondsSince(std::chrono::steady_clock::time_point t0) {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }

    /// The unbiasedness check shared by the scenes: `estimate` against the reference.
    void expectUnbiased(const std::string& sceneName, const std::string& label, const Moments& estimate, const Moments& ref) {
        ASSERT_EQ(estimate.nonFinite, 0u) << label;
        ASSERT_EQ(ref.nonFinite, 0u) << "reference";
        Agreement a = compare(estimate, ref);
        std::cout << sceneName << " " << label << ": " << a << "\n";
        EXPECT_GE(a.fraction, kMinAgreeingFraction) << a;
        // The image mean averages 1024 pixels, so this is the tightest check of a global bias.
        EXPECT_LE(std::abs(a.relativeBias), kSigmas * a.relativeSE) << a;
    }

    // 128 independent frames of NoResampling; 64 independent runs of 4 frames of reuse.
    static constexpr uint32_t kRisFrames = 128, kRuns = 64, kFramesPerRun = 4;

    static json noResampling() { return json{{"mode", "NoResampling"}, {"seed", 7}}; }
    /// The default initialBrdfSamples 1 is kept on purpose: the pass documents a small bias of
    /// BRDF candidates under reuse (their MIS weight assumes the light is visible, so a
    /// reservoir reused elsewhere carries a slightly low W; docs/USAGE.md, "Known limitations"),
    /// and on these scenes it stays within the test's resolution (with 0 the numbers are within
    /// a fraction of a standard error of these). Should it ever fail here, that bias is the
    /// first suspect: compare with initialBrdfSamples 0 before anything else.
    static json spatiotemporal(const char* biasCorrection) {
        return json{{"mode", "Spatiotemporal"}, {"biasCorrection", biasCorrection}, {"initialBrdfSamples", 1}, {"seed", 9}};
    }
};

// ---- Unbiasedness -------------------------------------------------------------------------------

TEST_F(ReSTIRDIConvergenceTest, NoResamplingRisMatchesTheReferenceOnCornellLights) {
    auto t0 = std::chrono::steady_clock::now();
    auto scene = load("CornellLights");
    Moments ref = reference(scene);
    expectUnbiased("CornellLights", "NoResampling (128 frames)", independentFrames(scene, noResampling(), kRisFrames), ref);
    std::cout << "  " << secondsSince(t0) << " s\n";
}

TEST_F(ReSTIRDIConvergenceTest, NoResamplingRisMatchesTheReferenceOnPillars) {
    auto t0 = std::chrono::steady_clock::now();
    auto scene = load("Pillars");
    Moments ref = reference(scene);
    expectUnbiased("Pillars", "NoResampling (128 frames)", independentFrames(scene, noResampling(), kRisFrames), ref);
    std::cout << "  " << secondsSince(t0) << " s\n";
}

TEST_F(ReSTIRDIConvergenceTest, SpatiotemporalRayTracedMatchesTheReferenceOnCornellLights) {
    auto t0 = std::chrono::steady_clock::now();
    auto scene = load("CornellLights");
    Moments ref = reference(scene);
    expectUnbiased("CornellLights", "Spatiotemporal RayTraced (64 runs x 4 frames)",
                   independentRuns(scene, spatiotemporal("RayTraced"), kRuns, kFramesPerRun), ref);
    std::cout << "  " << secondsSince(t0) << " s\n";
}

TEST_F(ReSTIRDIConvergenceTest, SpatiotemporalRayTracedMatchesTheReferenceOnPillars) {
    auto t0 = std::chrono::steady_clock::now();
    auto scene = load("Pillars");
    Moments ref = reference(scene);
    expectUnbiased("Pillars", "Spatiotemporal RayTraced (64 runs x 4 frames)",
                   independentRuns(scene, spatiotemporal("RayTraced"), kRuns, kFramesPerRun), ref);
    std::cout << "  " << secondsSince(t0) << " s\n";
}

// ---- Off and Basic: measured, not asserted ------------------------------------------------------

// Both corrections are documented as biased (docs/USAGE.md), so their bias is printed for the
// record with its standard error; only finiteness is required. One test per scene keeps each
// under ~12 s on lavapipe.
class ReSTIRDIConvergenceBiasTest : public ReSTIRDIConvergenceTest {
protected:
    void measure(const char* sceneName) {
        auto t0 = std::chrono::steady_clock::now();
        auto scene = load(sceneName);
        Moments ref = reference(scene);
        for (const char* bias : {"Off", "Basic"}) {
            Moments m = independentRuns(scene, spatiotemporal(bias), kRuns / 2, kFramesPerRun);
            EXPECT_EQ(m.nonFinite, 0u) << sceneName << " " << bias;
            Agreement a = compare(m, ref);
            EXPECT_TRUE(std::isfinite(a.relativeBias) && std::isfinite(a.relativeSE));
            std::cout << sceneName << " Spatiotemporal " << bias << " (32 runs x 4 frames): " << a << "\n";
        }
        std::cout << "  " << secondsSince(t0) << " s\n";
    }
};

TEST_F(ReSTIRDIConvergenceBiasTest, OffAndBasicInSpatiotemporalOnCornellLights) { measure("CornellLights"); }
TEST_F(ReSTIRDIConvergenceBiasTest, OffAndBasicInSpatiotemporalOnPillars) { measure("Pillars"); }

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

} // namespace
} // namespace viscache::test
