// ErrorMeasure on the device: every statistic and output channel against a double-precision
// CPU computation of the definitions in ErrorMeasure.h (mse, relMSE with eps, mae, non-finite
// count; the per-pixel bias and standard error of the mean over frames).
//
// The pass lives in a plugin library, so it is created through the PluginRegistry, as a render
// graph creates it; its inline controls (reset(), getters) are reachable through the header.
#include "Core/ImageIO.h"
#include "RenderGraph/PluginRegistry.h"
#include "RenderPasses/ErrorMeasure/ErrorMeasure.h"
#include "Support/GpuTest.h"
#include "Support/ScratchDirectory.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <random>

namespace viscache {
namespace {

using test::GpuTest;

std::vector<float> randomImage(uint32_t width, uint32_t height, uint32_t seed, float lo, float hi) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> dist(lo, hi);
    std::vector<float> v(size_t(width) * height * 4);
    for (float& x : v) x = dist(rng);
    return v;
}

bool finiteRGB(const std::vector<float>& image, size_t pixel) {
    for (int c = 0; c < 3; ++c)
        if (!std::isfinite(image[4 * pixel + c])) return false;
    return true;
}

/// The statistics as ErrorMeasure.h defines them, in double.
struct CpuMetrics {
    double mse = 0, relMSE = 0, mae = 0;
    double nonFinite = 0;
};

CpuMetrics cpuMetrics(const std::vector<float>& a, const std::vector<float>& b, double eps) {
    CpuMetrics m;
    size_t finite = 0;
    for (size_t p = 0; p < a.size() / 4; ++p) {
        if (!finiteRGB(a, p) || !finiteRGB(b, p)) {
            m.nonFinite += 1;
            continue;
        }
        ++finite;
        for (int c = 0; c < 3; ++c) {
            const double d = double(a[4 * p + c]) - b[4 * p + c];
            m.mse += d * d / 3;
            m.relMSE += d * d / (double(b[4 * p + c]) * b[4 * p + c] + eps) / 3;
            m.mae += std::abs(d) / 3;
        }
    }
    m.mse /= finite, m.relMSE /= finite, m.mae /= finite;
    return m;
}

class ErrorMeasureTest : public GpuTest {
protected:
    std::shared_ptr<ErrorMeasure> createPass(const Properties& props = {}) {
        std::shared_ptr<RenderPass> pass = PluginRegistry::instance().createPass(ErrorMeasure::kType, device, props);
        EXPECT_EQ(pass->getType(), ErrorMeasure::kType);
        return std::static_pointer_cast<ErrorMeasure>(pass); // the registry used ErrorMeasure's factory
    }
    std::shared_ptr<Texture> texture(uint32_t width, uint32_t height, const std::vector<float>& rgba) {
        auto tex = Texture::create(device, width, height, ResourceFormat::RGBA32Float);
        tex->setData(rgba.data(), rgba.size() * sizeof(float));
        return tex;
    }
    std::shared_ptr<Texture> output(uint32_t width, uint32_t height) {
        return Texture::create(device, width, height, ResourceFormat::RGBA32Float);
    }
    /// One frame as the graph runs it: execute, submit, endFrame; returns the statistics.
    PassStatistics runFrame(ErrorMeasure& pass, const std::map<std::string, std::shared_ptr<Texture>>& resources) {
        const auto& source = resources.at("source");
        RenderData data(resources, dictionary, uvec2(source->width(), source->height()), frameIndex++);
        ctx->begin();
        pass.execute(*ctx, data);
        ctx->submit();
        pass.endFrame(*ctx);
        return pass.getStatistics();
    }

    Dictionary dictionary;
    uint64_t frameIndex = 0;
};

void expectRelativelyNear(double gpu, double cpu, const char* what) {
    // A float tree reduction over a few thousand values: a few 1e-7 relative; 1e-5 leaves
    // margin without hiding a wrong formula (a missing /3 or a wrong eps is off by far more).
    EXPECT_NEAR(gpu, cpu, 1e-5 * std::abs(cpu)) << what;
}

TEST_F(ErrorMeasureTest, MetricsMatchTheirDefinitions) {
    const uint32_t w = 37, h = 29; // not a multiple of the 16x16 workgroup: partial tiles count right
    const auto a = randomImage(w, h, 1, 0.0f, 2.0f);
    const auto b = randomImage(w, h, 2, 0.0f, 2.0f);
    auto pass = createPass();
    const PassStatistics stats = runFrame(*pass, {{"source", texture(w, h, a)}, {"reference", texture(w, h, b)}});
    const CpuMetrics cpu = cpuMetrics(a, b, 1e-2);
    expectRelativelyNear(stats.at("mse"), cpu.mse, "mse");
    expectRelativelyNear(stats.at("relMSE"), cpu.relMSE, "relMSE");
    expectRelativelyNear(stats.at("mae"), cpu.mae, "mae");
    EXPECT_EQ(stats.at("nonFinite"), 0.0);
}

TEST_F(ErrorMeasureTest, IdenticalImagesMeasureExactlyZero) {
    const auto a = randomImage(20, 20, 3, -1.0f, 100.0f);
    auto pass = createPass();
    auto tex = texture(20, 20, a);
    const PassStatistics stats = runFrame(*pass, {{"source", tex}, {"reference", tex}});
    EXPECT_EQ(stats.at("mse"), 0.0);
    EXPECT_EQ(stats.at("relMSE"), 0.0);
    EXPECT_EQ(stats.at("mae"), 0.0);
}

TEST_F(ErrorMeasureTest, EpsilonIsTheRelativeMseGuard) {
    // A black reference: relMSE = mean a^2 / eps exactly, so the property is visibly used.
    const uint32_t w = 8, h = 8;
    const auto a = randomImage(w, h, 4, 0.0f, 1.0f);
    const std::vector<float> black(a.size(), 0.0f);
    Properties props;
    props.set("epsilon", 0.25);
    auto pass = createPass(props);
    EXPECT_FLOAT_EQ(pass->getEpsilon(), 0.25f);
    const PassStatistics stats = runFrame(*pass, {{"source", texture(w, h, a)}, {"reference", texture(w, h, black)}});
    const CpuMetrics cpu = cpuMetrics(a, black, 0.25);
    expectRelativelyNear(stats.at("relMSE"), cpu.relMSE, "relMSE with eps 0.25");
    expectRelativelyNear(stats.at("relMSE"), stats.at("mse") / 0.25, "relMSE = mse / eps against black");
}

TEST_F(ErrorMeasureTest, NonFinitePixelsAreCountedOnceAndLeftOutOfTheMeans) {
    const uint32_t w = 16, h = 5;
    auto a = randomImage(w, h, 5, 0.0f, 1.0f);
    auto b = randomImage(w, h, 6, 0.0f, 1.0f);
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    a[4 * 3 + 0] = nan;  // pixel 3: NaN in the source
    a[4 * 7 + 2] = -inf; // pixel 7: -Inf in the source
    b[4 * 7 + 1] = nan;  // ... and NaN in the reference: still one pixel
    b[4 * 40 + 1] = inf; // pixel 40: Inf in the reference
    a[4 * 50 + 3] = nan; // pixel 50: NaN in alpha only, which is not measured
    auto pass = createPass();
    auto error = output(w, h);
    const PassStatistics stats =
        runFrame(*pass, {{"source", texture(w, h, a)}, {"reference", texture(w, h, b)}, {"error", error}});
    EXPECT_EQ(stats.at("nonFinite"), 3.0);
    const CpuMetrics cpu = cpuMetrics(a, b, 1e-2);
    ASSERT_EQ(cpu.nonFinite, 3.0);
    expectRelativelyNear(stats.at("mse"), cpu.mse, "mse over the finite pixels");
    expectRelativelyNear(stats.at("mae"), cpu.mae, "mae over the finite pixels");
    // The heat map shows a broken pixel instead of hiding it.
    const auto heat = error->readRGBA();
    EXPECT_TRUE(std::isnan(heat[4 * 3 + 0]));
    EXPECT_TRUE(std::isfinite(heat[4 * 4 + 0]));
}

TEST_F(ErrorMeasureTest, AllPixelsNonFiniteGiveNaNMetricsNotZero) {
    const std::vector<float> nans(4 * 4 * 4, std::numeric_limits<float>::quiet_NaN());
    auto pass = createPass();
    auto tex = texture(4, 4, nans);
    const PassStatistics stats = runFrame(*pass, {{"source", tex}, {"reference", texture(4, 4, std::vector<float>(64, 1.0f))}});
    EXPECT_EQ(stats.at("nonFinite"), 16.0);
    EXPECT_TRUE(std::isnan(stats.at("mse")));
}

TEST_F(ErrorMeasureTest, ErrorOutputIsPerChannelRelativeSquaredError) {
    const uint32_t w = 9, h = 3;
    const auto a = randomImage(w, h, 7, 0.0f, 3.0f);
    const auto b = randomImage(w, h, 8, 0.0f, 3.0f);
    auto pass = createPass();
    auto error = output(w, h);
    runFrame(*pass, {{"source", texture(w, h, a)}, {"reference", texture(w, h, b)}, {"error", error}});
    const auto heat = error->readRGBA();
    for (size_t p = 0; p < size_t(w) * h; ++p) {
        for (int c = 0; c < 3; ++c) {
            const double d = double(a[4 * p + c]) - b[4 * p + c];
            const double expected = d * d / (double(b[4 * p + c]) * b[4 * p + c] + 1e-2);
            ASSERT_NEAR(heat[4 * p + c], expected, 1e-5 * std::max(1.0, expected)) << "pixel " << p << " channel " << c;
        }
        ASSERT_EQ(heat[4 * p + 3], 1.0f);
    }
}

TEST_F(ErrorMeasureTest, BiasAndStandardErrorMatchTheSampleStatisticsOverFrames) {
    const uint32_t w = 21, h = 18, frames = 7;
    // Samples around 5 with spread 1: large mean against the spread is where a sum-of-squares
    // variance loses its digits and Welford's does not.
    const auto reference = randomImage(w, h, 9, 4.5f, 5.5f);
    Properties props;
    props.set("biasSigma", 2.0);
    auto pass = createPass(props);
    auto ref = texture(w, h, reference);
    auto source = output(w, h);
    auto bias = output(w, h);
    auto stdErr = output(w, h);
    std::vector<std::vector<float>> samples;
    PassStatistics stats;
    for (uint32_t f = 0; f < frames; ++f) {
        samples.push_back(randomImage(w, h, 100 + f, 4.5f, 5.5f));
        source->setData(samples.back().data(), samples.back().size() * sizeof(float));
        stats = runFrame(*pass, {{"source", source}, {"reference", ref}, {"bias", bias}, {"biasStdErr", stdErr}});
    }
    EXPECT_EQ(stats.at("biasFrames"), double(frames));
    EXPECT_EQ(pass->getBiasFrames(), frames);

    const auto gpuBias = bias->readRGBA();
    const auto gpuStdErr = stdErr->readRGBA();
    double biasSum = 0.0;
    size_t withinTight = 0, withinLoose = 0;
    for (size_t p = 0; p < size_t(w) * h; ++p) {
        bool tight = true, loose = true;
        for (int c = 0; c < 3; ++c) {
            const size_t i = 4 * p + c;
            double mean = 0.0;
            for (const auto& s : samples) mean += s[i];
            mean /= frames;
            double squares = 0.0; // two-pass variance in double: the textbook answer
            for (const auto& s : samples) squares += (s[i] - mean) * (s[i] - mean);
            const double expectedStdErr = std::sqrt(squares / (frames - 1) / frames);
            const double expectedBias = mean - reference[i];
            ASSERT_NEAR(gpuBias[i], expectedBias, 1e-5) << "bias, pixel " << p << " channel " << c;
            ASSERT_NEAR(gpuStdErr[i], expectedStdErr, 1e-5) << "stderr, pixel " << p << " channel " << c;
            biasSum += expectedBias / 3;
            // The GPU decides in float: pixels within rounding of the boundary may go either way.
            tight = tight && std::abs(expectedBias) <= 2.0 * expectedStdErr * (1 - 1e-4);
            loose = loose && std::abs(expectedBias) <= 2.0 * expectedStdErr * (1 + 1e-4);
        }
        withinTight += tight;
        withinLoose += loose;
    }
    const double pixels = double(w) * h;
    EXPECT_NEAR(stats.at("biasMean"), biasSum / pixels, 1e-6);
    EXPECT_GE(stats.at("biasWithinSigma"), withinTight / pixels);
    EXPECT_LE(stats.at("biasWithinSigma"), withinLoose / pixels);
    // The reference is an independent draw, not the mean, so some pixels must fall outside 2
    // sigma: the statistic measures something.
    EXPECT_LT(stats.at("biasWithinSigma"), 1.0);
}

TEST_F(ErrorMeasureTest, ResetResizeAndSetSceneRestartTheAccumulation) {
    auto pass = createPass();
    auto ones = texture(4, 4, std::vector<float>(64, 1.0f));
    auto threes = texture(4, 4, std::vector<float>(64, 3.0f));
    auto bias = output(4, 4);
    auto stdErr = output(4, 4);
    runFrame(*pass, {{"source", ones}, {"reference", ones}, {"bias", bias}, {"biasStdErr", stdErr}});
    runFrame(*pass, {{"source", threes}, {"reference", ones}, {"bias", bias}, {"biasStdErr", stdErr}});
    EXPECT_EQ(bias->readRGBA()[0], 1.0f); // mean 2 - reference 1
    EXPECT_EQ(stdErr->readRGBA()[0], 1.0f); // s^2 = 2, n = 2: sqrt(2/2)

    pass->reset();
    auto stats = runFrame(*pass, {{"source", threes}, {"reference", ones}, {"bias", bias}, {"biasStdErr", stdErr}});
    EXPECT_EQ(stats.at("biasFrames"), 1.0);
    EXPECT_EQ(bias->readRGBA()[0], 2.0f);
    EXPECT_EQ(stdErr->readRGBA()[0], 0.0f) << "one frame has no measurable spread";

    pass->setScene(*ctx, nullptr);
    EXPECT_EQ(pass->getBiasFrames(), 0u);

    runFrame(*pass, {{"source", ones}, {"reference", ones}});
    auto small = texture(2, 3, std::vector<float>(24, 5.0f));
    stats = runFrame(*pass, {{"source", small}, {"reference", small}});
    EXPECT_EQ(stats.at("biasFrames"), 1.0) << "a new frame size starts a new accumulation";
    EXPECT_EQ(stats.at("biasMean"), 0.0);
    EXPECT_EQ(stats.at("biasWithinSigma"), 1.0) << "bias exactly 0 is within k * 0";
}

class ErrorMeasureReferenceFileTest : public ErrorMeasureTest {
protected:
    std::string writeReference(const std::string& name, uint32_t w, uint32_t h, const std::vector<float>& pixels) {
        const std::string path = scratch.file(name);
        writeExr(path, ImageRGBA{w, h, pixels});
        return path;
    }
    test::ScratchDirectory scratch;
};

TEST_F(ErrorMeasureReferenceFileTest, LoadedReferenceMeasuresLikeAConnectedOne) {
    const uint32_t w = 13, h = 11;
    const auto a = randomImage(w, h, 10, 0.0f, 1.0f);
    const auto b = randomImage(w, h, 11, 0.0f, 1.0f);
    Properties props;
    props.set("referenceImagePath", writeReference("reference.exr", w, h, b));
    auto fromFile = createPass(props);
    auto connected = createPass();
    auto source = texture(w, h, a);
    const PassStatistics fileStats = runFrame(*fromFile, {{"source", source}});
    const PassStatistics edgeStats = runFrame(*connected, {{"source", source}, {"reference", texture(w, h, b)}});
    for (const char* key : {"mse", "relMSE", "mae", "nonFinite", "biasMean"})
        EXPECT_EQ(fileStats.at(key), edgeStats.at(key)) << key;
    EXPECT_EQ(fromFile->getProperties().toJson().at("referenceImagePath"), props.toJson().at("referenceImagePath"));
}

TEST_F(ErrorMeasureReferenceFileTest, ReferenceOfAnotherSizeIsAnErrorNamingTheFile) {
    Properties props;
    const std::string path = writeReference("small.exr", 4, 4, std::vector<float>(64, 0.5f));
    props.set("referenceImagePath", path);
    auto pass = createPass(props);
    try {
        runFrame(*pass, {{"source", texture(5, 4, std::vector<float>(80, 0.5f))}});
        FAIL() << "expected an error";
    } catch (const Exception& e) {
        EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("4x4"), std::string::npos) << e.what();
    }
}

TEST_F(ErrorMeasureTest, MissingReferenceFileFailsAtCreationNamingIt) {
    Properties props;
    props.set("referenceImagePath", "/nonexistent/reference.exr");
    try {
        createPass(props);
        FAIL() << "expected an error";
    } catch (const Exception& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent/reference.exr"), std::string::npos) << e.what();
    }
}

TEST_F(ErrorMeasureTest, WithoutAnyReferenceCompileFailsAndSaysHowToGiveOne) {
    auto pass = createPass();
    CompileData data;
    data.connectedInputs["source"] = ResourceFormat::RGBA32Float;
    try {
        pass->compile(*ctx, data);
        FAIL() << "expected an error";
    } catch (const Exception& e) {
        EXPECT_NE(std::string(e.what()).find("referenceImagePath"), std::string::npos) << e.what();
    }
    data.connectedInputs["reference"] = ResourceFormat::RGBA32Float;
    EXPECT_NO_THROW(pass->compile(*ctx, data));
}

TEST_F(ErrorMeasureTest, InvalidPropertiesAreRejectedNamingTheKey) {
    for (const char* key : {"epsilon", "biasSigma"}) {
        for (double value : {0.0, -1.0}) {
            Properties props;
            props.set(key, value);
            try {
                createPass(props);
                FAIL() << key << " = " << value << " was accepted";
            } catch (const Exception& e) {
                EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
            }
        }
    }
    Properties typo;
    typo.set("epsilom", 0.1);
    createPass(typo);
    EXPECT_EQ(typo.unknownKeys(), (std::set<std::string>{"epsilom"}));
}

} // namespace
} // namespace viscache
