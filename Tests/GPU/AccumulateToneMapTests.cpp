// AccumulatePass and ToneMapper on the device: the accumulated mean, when it restarts, and the
// tone-mapping math against the CPU formulas of the papers the shaders implement.
//
// The passes live in plugin libraries, so they are created through the PluginRegistry, as a
// render graph creates them; their inline controls (reset(), setEnabled(), getters) are
// reachable through the headers.
#include "RenderGraph/PluginRegistry.h"
#include "RenderPasses/AccumulatePass/AccumulatePass.h"
#include "RenderPasses/ToneMapper/ToneMapper.h"
#include "Support/GpuTest.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <set>

namespace viscache {
namespace {

using test::GpuTest;

std::set<std::string> keysOf(const Properties& props) {
    std::set<std::string> keys;
    for (auto it = props.toJson().begin(); it != props.toJson().end(); ++it) keys.insert(it.key());
    return keys;
}

class PassTest : public GpuTest {
protected:
    template <typename T> std::shared_ptr<T> createPass(const Properties& props = {}) {
        std::shared_ptr<RenderPass> pass = PluginRegistry::instance().createPass(T::kType, device, props);
        EXPECT_EQ(pass->getType(), T::kType);
        // The registry created it from T's factory, so the static cast is exact.
        return std::static_pointer_cast<T>(pass);
    }

    std::shared_ptr<Texture> texture(uint32_t width, uint32_t height, const std::vector<float>& rgba,
                                     ResourceFormat format = ResourceFormat::RGBA32Float) {
        auto tex = Texture::create(device, width, height, format);
        tex->setData(rgba.data(), rgba.size() * sizeof(float));
        return tex;
    }
    std::shared_ptr<Texture> output(uint32_t width, uint32_t height) {
        return Texture::create(device, width, height, ResourceFormat::RGBA32Float);
    }

    void runFrame(RenderPass& pass, const std::map<std::string, std::shared_ptr<Texture>>& resources) {
        const auto& any = resources.begin()->second;
        RenderData data(resources, dictionary, uvec2(any->width(), any->height()), frameIndex++);
        ctx->begin();
        pass.execute(*ctx, data);
        ctx->submit();
    }

    Dictionary dictionary;
    uint64_t frameIndex = 0;
};

std::vector<float> randomImage(uint32_t width, uint32_t height, uint32_t seed, float lo, float hi) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> dist(lo, hi);
    std::vector<float> v(size_t(width) * height * 4);
    for (float& x : v) x = dist(rng);
    return v;
}

// ---------------------------------------------------------------------------------------------
// AccumulatePass

class AccumulatePassTest : public PassTest {
protected:
    std::vector<float> accumulate(AccumulatePass& pass, const std::shared_ptr<Texture>& in,
                                  const std::shared_ptr<Texture>& out) {
        runFrame(pass, {{"input", in}, {"output", out}});
        return out->readRGBA();
    }
};

TEST_F(AccumulatePassTest, ConstantInputGivesExactlyThatInput) {
    const uint32_t w = 19, h = 7; // not a multiple of the 16x16 workgroup
    const std::vector<float> image = randomImage(w, h, 1, -5.0f, 1000.0f);
    auto pass = createPass<AccumulatePass>();
    auto in = texture(w, h, image);
    auto out = output(w, h);
    std::vector<float> result;
    for (int frame = 0; frame < 6; ++frame) result = accumulate(*pass, in, out);
    // x + (x - x)/n == x in floating point, so the mean of a constant is exact.
    EXPECT_EQ(result, image);
    EXPECT_EQ(pass->getStatistics().at("accumulatedFrames"), 6.0);
}

TEST_F(AccumulatePassTest, OutputIsTheMeanOfAllFrames) {
    const uint32_t w = 17, h = 9;
    const int frames = 12;
    auto pass = createPass<AccumulatePass>();
    auto in = output(w, h);
    auto out = output(w, h);
    std::vector<double> sum(size_t(w) * h * 4, 0.0);
    std::vector<float> result;
    for (int frame = 0; frame < frames; ++frame) {
        const std::vector<float> image = randomImage(w, h, 100 + frame, 0.0f, 10.0f);
        for (size_t i = 0; i < image.size(); ++i) sum[i] += image[i];
        in->setData(image.data(), image.size() * sizeof(float));
        result = accumulate(*pass, in, out);
        for (size_t i = 0; i < result.size(); ++i) {
            const double mean = sum[i] / (frame + 1);
            // A few float roundings per frame on values up to 10.
            ASSERT_NEAR(result[i], mean, 1e-5 * std::max(1.0, mean)) << "frame " << frame << " value " << i;
        }
    }
    EXPECT_EQ(pass->getFrameCount(), uint32_t(frames));
}

TEST_F(AccumulatePassTest, FrameSizeChangeRestartsTheMean) {
    auto pass = createPass<AccumulatePass>();
    auto big = texture(8, 8, std::vector<float>(8 * 8 * 4, 3.0f));
    auto bigOut = output(8, 8);
    for (int frame = 0; frame < 3; ++frame) accumulate(*pass, big, bigOut);
    ASSERT_EQ(pass->getFrameCount(), 3u);

    const std::vector<float> small = randomImage(5, 6, 7, 0.0f, 1.0f);
    auto smallOut = output(5, 6);
    EXPECT_EQ(accumulate(*pass, texture(5, 6, small), smallOut), small);
    EXPECT_EQ(pass->getStatistics().at("accumulatedFrames"), 1.0);
}

TEST_F(AccumulatePassTest, ResetAndSetSceneRestartTheMean) {
    auto pass = createPass<AccumulatePass>();
    auto out = output(4, 4);
    auto a = texture(4, 4, std::vector<float>(64, 1.0f));
    auto b = texture(4, 4, std::vector<float>(64, 5.0f));
    accumulate(*pass, a, out);
    EXPECT_EQ(accumulate(*pass, b, out), std::vector<float>(64, 3.0f));

    pass->reset();
    EXPECT_EQ(accumulate(*pass, b, out), std::vector<float>(64, 5.0f));
    EXPECT_EQ(accumulate(*pass, a, out), std::vector<float>(64, 3.0f));

    pass->setScene(*ctx, nullptr);
    EXPECT_EQ(pass->getFrameCount(), 0u);
    EXPECT_EQ(accumulate(*pass, a, out), std::vector<float>(64, 1.0f));
}

TEST_F(AccumulatePassTest, MaxFrameCountHoldsTheMean) {
    Properties props;
    props.set("maxFrameCount", 2);
    auto pass = createPass<AccumulatePass>(props);
    auto out = output(3, 3);
    accumulate(*pass, texture(3, 3, std::vector<float>(36, 1.0f)), out);
    accumulate(*pass, texture(3, 3, std::vector<float>(36, 3.0f)), out);
    EXPECT_EQ(accumulate(*pass, texture(3, 3, std::vector<float>(36, 100.0f)), out), std::vector<float>(36, 2.0f));
    EXPECT_EQ(pass->getStatistics().at("accumulatedFrames"), 2.0);
}

TEST_F(AccumulatePassTest, OverflowModesResetOrTurnIntoAnExponentialMovingAverage) {
    // Falcor's overflowMode after maxFrameCount = 2 frames of 1 and 3: Reset starts a new mean
    // with the third frame; EMA weighs it 1/2 (mean 2 → 2 + (100 − 2) / 2 = 51), then 1/2 again.
    auto out = output(2, 2);
    auto image = [&](float v) { return texture(2, 2, std::vector<float>(16, v)); };
    for (const char* mode : {"Reset", "EMA"}) {
        SCOPED_TRACE(mode);
        Properties props;
        props.set("maxFrameCount", 2);
        props.set("overflowMode", std::string(mode));
        auto pass = createPass<AccumulatePass>(props);
        EXPECT_TRUE(props.unknownKeys().empty());
        accumulate(*pass, image(1.0f), out);
        accumulate(*pass, image(3.0f), out);
        const std::vector<float> third = accumulate(*pass, image(100.0f), out);
        const std::vector<float> fourth = accumulate(*pass, image(0.0f), out);
        if (std::string(mode) == "Reset") {
            EXPECT_EQ(third, std::vector<float>(16, 100.0f));
            EXPECT_EQ(fourth, std::vector<float>(16, 50.0f));
        } else {
            EXPECT_EQ(third, std::vector<float>(16, 51.0f));
            EXPECT_EQ(fourth, std::vector<float>(16, 25.5f));
        }
        EXPECT_EQ(pass->getProperties().get<std::string>("overflowMode", ""), mode);
    }
    Properties bad;
    bad.set("overflowMode", std::string("Wrap"));
    try {
        createPass<AccumulatePass>(bad);
        ADD_FAILURE() << "overflowMode Wrap was accepted";
    } catch (const std::exception& e) {
        EXPECT_NE(std::string(e.what()).find("'overflowMode' must be \"Stop\", \"Reset\" or \"EMA\", got \"Wrap\""),
                  std::string::npos) << e.what();
    }
}

TEST_F(AccumulatePassTest, FalcorsPrecisionModesAreAcceptedAndTheMeanStaysIncremental) {
    for (const char* precision : {"Single", "SingleCompensated", "Double"}) {
        Properties props;
        props.set("precisionMode", std::string(precision));
        props.set("autoReset", true);
        auto pass = createPass<AccumulatePass>(props);
        EXPECT_TRUE(props.unknownKeys().empty());
        auto out = output(2, 2);
        accumulate(*pass, texture(2, 2, std::vector<float>(16, 1.0f)), out);
        EXPECT_EQ(accumulate(*pass, texture(2, 2, std::vector<float>(16, 2.0f)), out), std::vector<float>(16, 1.5f));
    }
}

TEST_F(AccumulatePassTest, DisabledPassCopiesInputAndRestartsWhenEnabled) {
    Properties props;
    props.set("enabled", false);
    auto pass = createPass<AccumulatePass>(props);
    auto out = output(4, 2);
    const std::vector<float> first = randomImage(4, 2, 3, 0.0f, 1.0f);
    const std::vector<float> second = randomImage(4, 2, 4, 0.0f, 1.0f);
    EXPECT_EQ(accumulate(*pass, texture(4, 2, first), out), first);
    EXPECT_EQ(accumulate(*pass, texture(4, 2, second), out), second);
    EXPECT_EQ(pass->getFrameCount(), 0u);

    pass->setEnabled(true);
    auto constant = texture(4, 2, std::vector<float>(32, 0.5f));
    EXPECT_EQ(accumulate(*pass, constant, out), std::vector<float>(32, 0.5f));
    EXPECT_EQ(pass->getFrameCount(), 1u);
}

TEST_F(AccumulatePassTest, AcceptsAnyFloatInputFormat) {
    auto pass = createPass<AccumulatePass>();
    auto out = output(2, 2);
    // One channel: the missing channels read as (0, 0, 1).
    std::vector<float> red = {1.0f, 2.0f, 3.0f, 4.0f};
    auto in = Texture::create(device, 2, 2, ResourceFormat::R32Float);
    in->setData(red.data(), red.size() * sizeof(float));
    EXPECT_EQ(accumulate(*pass, in, out),
              (std::vector<float>{1, 0, 0, 1, 2, 0, 0, 1, 3, 0, 0, 1, 4, 0, 0, 1}));
    // Switching the format recompiles for it; the mean goes on (same size, same pass).
    std::vector<float> rg = {3, 1, 4, 1, 5, 9, 2, 6};
    auto in2 = Texture::create(device, 2, 2, ResourceFormat::RG32Float);
    in2->setData(rg.data(), rg.size() * sizeof(float));
    EXPECT_EQ(accumulate(*pass, in2, out),
              (std::vector<float>{2, 0.5f, 0, 1, 3, 0.5f, 0, 1, 4, 4.5f, 0, 1, 3, 3, 0, 1}));
}

TEST_F(AccumulatePassTest, PropertiesRoundTripAndUnknownKeysAreReported) {
    Properties props;
    props.set("enabled", false);
    props.set("maxFrameCount", 64);
    props.set("maxFrameCout", 3); // a typo must be reported, not silently accepted
    auto pass = createPass<AccumulatePass>(props);
    EXPECT_EQ(props.unknownKeys(), (std::set<std::string>{"maxFrameCout"}));
    const Properties out = pass->getProperties();
    EXPECT_EQ(keysOf(out), (std::set<std::string>{"enabled", "maxFrameCount", "overflowMode", "precisionMode"}));
    EXPECT_EQ(out.get<bool>("enabled", true), false);
    EXPECT_EQ(out.get<uint32_t>("maxFrameCount", 0), 64u);

    Properties negative;
    negative.set("maxFrameCount", -1);
    try {
        createPass<AccumulatePass>(negative);
        ADD_FAILURE() << "a negative maxFrameCount was accepted";
    } catch (const std::exception& e) {
        EXPECT_NE(std::string(e.what()).find("maxFrameCount"), std::string::npos) << e.what();
    }
}

TEST_F(AccumulatePassTest, ReflectsInputAndOutputChannels) {
    auto pass = createPass<AccumulatePass>();
    const RenderPassReflection r = pass->reflect(CompileData{});
    ASSERT_EQ(r.fields().size(), 2u);
    const auto* in = r.findField("input");
    const auto* out = r.findField("output");
    ASSERT_TRUE(in && out);
    EXPECT_TRUE(in->isInput());
    EXPECT_TRUE(out->isOutput());
    EXPECT_EQ(out->format, ResourceFormat::RGBA32Float);

    // The input takes on the connected float format, so the graph's edge check passes.
    CompileData connected;
    connected.connectedInputs["input"] = ResourceFormat::RGBA16Float;
    EXPECT_EQ(pass->reflect(connected).findField("input")->format, ResourceFormat::RGBA16Float);
    EXPECT_EQ(pass->reflect(connected).findField("output")->format, ResourceFormat::RGBA32Float);
    connected.connectedInputs["input"] = ResourceFormat::R32Uint;
    EXPECT_THROW(pass->reflect(connected), std::exception);
}

// ---------------------------------------------------------------------------------------------
// ToneMapper: CPU references of the formulas in ToneMapping.glsl.

float cpuLuminance(float r, float g, float b) { return 0.2126f * r + 0.7152f * g + 0.0722f * b; }
float cpuSrgb(float c) { return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f; }
float cpuAces(float c) {
    const float x = 0.6f * c;
    return (x * (2.51f * x + 0.03f)) / (x * (2.43f * x + 0.59f) + 0.14f);
}

/// The tone-mapped, sRGB-encoded color of one pixel.
std::array<float, 3> cpuToneMap(const float* rgb, float scale, ToneMapper::Operator op, bool clampOutput) {
    float c[3];
    for (int i = 0; i < 3; ++i) c[i] = std::clamp(rgb[i] * scale, 0.0f, 65504.0f);
    const float l = cpuLuminance(c[0], c[1], c[2]);
    std::array<float, 3> out;
    for (int i = 0; i < 3; ++i) {
        float m = c[i];
        if (op == ToneMapper::Operator::Aces) m = cpuAces(c[i]);
        if (op == ToneMapper::Operator::Reinhard) m = c[i] / (1.0f + l);
        if (clampOutput) m = std::clamp(m, 0.0f, 1.0f);
        out[i] = cpuSrgb(m);
    }
    return out;
}

class ToneMapperTest : public PassTest {
protected:
    std::vector<float> toneMap(const Properties& props, uint32_t w, uint32_t h, const std::vector<float>& rgba,
                               ResourceFormat format = ResourceFormat::RGBA32Float) {
        auto pass = createPass<ToneMapper>(props);
        auto out = output(w, h);
        runFrame(*pass, {{"src", texture(w, h, rgba, format)}, {"dst", out}});
        return out->readRGBA();
    }
    void expectMatchesCpu(const std::vector<float>& in, const std::vector<float>& out, float scale,
                          ToneMapper::Operator op, bool clampOutput, const char* what) {
        ASSERT_EQ(in.size(), out.size());
        for (size_t p = 0; p < in.size() / 4; ++p) {
            const auto expected = cpuToneMap(&in[p * 4], scale, op, clampOutput);
            // GPU pow/division differ from libm by a few ulp; the sRGB slope (<= 12.92) scales that.
            for (int c = 0; c < 3; ++c)
                ASSERT_NEAR(out[p * 4 + c], expected[c], 2e-5f * std::max(1.0f, expected[c]))
                    << what << ": pixel " << p << " channel " << c << " input " << in[p * 4 + c];
            ASSERT_EQ(out[p * 4 + 3], 1.0f) << what << ": pixel " << p;
        }
    }
};

/// HDR test values: black, the sRGB linear segment, mid-tones, highlights, very bright, negative.
std::vector<float> hdrRamp(uint32_t count) {
    std::vector<float> v(size_t(count) * 4);
    for (uint32_t i = 0; i < count; ++i) {
        const float t = float(i) / float(count - 1);
        v[i * 4 + 0] = 1e-4f * std::pow(1e6f, t);        // 1e-4 .. 100
        v[i * 4 + 1] = 0.5f * t;                          // 0 .. 0.5
        v[i * 4 + 2] = (i % 5 == 0) ? -0.3f : 4.0f * t;  // some negative values
        v[i * 4 + 3] = 0.25f;                             // alpha is not passed through
    }
    v[4] = 1.0e6f; // far brighter than any operator's knee
    return v;
}

TEST_F(ToneMapperTest, OperatorsAndExposureMatchTheFormulas) {
    const uint32_t w = 23, h = 3;
    const std::vector<float> in = hdrRamp(w * h);
    for (ToneMapper::Operator op : {ToneMapper::Operator::Linear, ToneMapper::Operator::Aces,
                                    ToneMapper::Operator::Reinhard}) {
        const char* name = op == ToneMapper::Operator::Linear ? "Linear"
                           : op == ToneMapper::Operator::Aces ? "Aces" : "Reinhard";
        for (float ev : {0.0f, 1.5f, -2.0f}) {
            Properties props;
            props.set("operator", std::string(name));
            props.set("exposure", ev);
            const std::vector<float> out = toneMap(props, w, h, in);
            expectMatchesCpu(in, out, std::exp2(ev), op, true, concat(name, " EV ", ev).c_str());
        }
    }
}

TEST_F(ToneMapperTest, DefaultIsAcesWithClamp) {
    const std::vector<float> in = hdrRamp(16);
    auto pass = createPass<ToneMapper>();
    EXPECT_EQ(pass->getOperator(), ToneMapper::Operator::Aces);
    EXPECT_TRUE(pass->getClamp());
    EXPECT_FALSE(pass->getAutoExposure());
    EXPECT_EQ(pass->getExposure(), 0.0f);
    const std::vector<float> out = toneMap({}, 16, 1, in);
    expectMatchesCpu(in, out, 1.0f, ToneMapper::Operator::Aces, true, "defaults");
    for (size_t i = 0; i < out.size(); ++i) {
        EXPECT_GE(out[i], 0.0f);
        EXPECT_LE(out[i], 1.0f);
    }
}

TEST_F(ToneMapperTest, WithoutClampLinearKeepsValuesAboveOne) {
    Properties props;
    props.set("operator", std::string("Linear"));
    props.set("clamp", false);
    const std::vector<float> in = {4.0f, 1.0f, 0.25f, 1.0f};
    const std::vector<float> out = toneMap(props, 1, 1, in);
    expectMatchesCpu(in, out, 1.0f, ToneMapper::Operator::Linear, false, "unclamped");
    EXPECT_GT(out[0], 1.5f); // sRGB(4) = 1.7...
}

TEST_F(ToneMapperTest, NonFinitePixelsBecomeBlackAndLeaveOthersAlone) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    const std::vector<float> in = {
        nan, 0.5f, 0.5f, 1.0f,  //
        0.5f, inf, 0.5f, 1.0f,  //
        -inf, 0.5f, 0.5f, 1.0f, //
        0.5f, 0.5f, 0.5f, nan,  // NaN in alpha only: the color is fine
        0.3f, 0.2f, 0.1f, 1.0f, //
        std::numeric_limits<float>::max(), 1.0f, 1.0f, 1.0f,
    };
    for (const char* op : {"Linear", "Aces", "Reinhard"}) {
        for (bool autoExposure : {false, true}) {
            Properties props;
            props.set("operator", std::string(op));
            props.set("autoExposure", autoExposure);
            props.set("exposure", 3.0f);
            const std::vector<float> out = toneMap(props, 3, 2, in);
            for (size_t i = 0; i < out.size(); ++i)
                ASSERT_TRUE(std::isfinite(out[i])) << op << " auto " << autoExposure << " value " << i;
            for (int p = 0; p < 3; ++p)
                for (int c = 0; c < 3; ++c) EXPECT_EQ(out[p * 4 + c], 0.0f) << op << " pixel " << p;
            EXPECT_GT(out[5 * 4 + 0], 0.0f) << op; // FLT_MAX is finite: bright, not black
            if (!autoExposure) { // (with auto exposure, the FLT_MAX pixel darkens the others to ~0)
                EXPECT_GT(out[3 * 4 + 0], 0.0f) << op;
                EXPECT_GT(out[4 * 4 + 0], 0.0f) << op;
            }
        }
    }
}

TEST_F(ToneMapperTest, AutoExposureMapsLogAverageLuminanceToMiddleGrey) {
    const uint32_t w = 37, h = 21; // several luminance tiles, partial tiles at the edges
    std::vector<float> in = randomImage(w, h, 11, 0.0f, 8.0f);
    in[0] = std::numeric_limits<float>::quiet_NaN(); // ignored by the average
    in[4 * 5 + 1] = std::numeric_limits<float>::infinity();
    double logSum = 0.0;
    size_t count = 0;
    for (size_t p = 0; p < size_t(w) * h; ++p) {
        const float* c = &in[p * 4];
        if (!std::isfinite(c[0]) || !std::isfinite(c[1]) || !std::isfinite(c[2])) continue;
        logSum += std::log(1e-4 + std::max(0.0f, cpuLuminance(c[0], c[1], c[2])));
        ++count;
    }
    const float ev = 0.5f;
    const float scale = float(0.18 / std::exp(logSum / double(count))) * std::exp2(ev);

    Properties props;
    props.set("operator", std::string("Linear"));
    props.set("autoExposure", true);
    props.set("exposure", ev);
    const std::vector<float> out = toneMap(props, w, h, in);
    // Compare only the finite pixels (the others are black, tested elsewhere); the float
    // reduction over ~800 pixels rounds differently from the double sum, hence the tolerance.
    for (size_t p = 0; p < size_t(w) * h; ++p) {
        const float* c = &in[p * 4];
        if (std::isfinite(c[0]) && std::isfinite(c[1]) && std::isfinite(c[2])) {
            const auto expected = cpuToneMap(c, scale, ToneMapper::Operator::Linear, true);
            for (int k = 0; k < 3; ++k) ASSERT_NEAR(out[p * 4 + k], expected[k], 1e-4f) << "pixel " << p;
        }
    }
}

TEST_F(ToneMapperTest, AutoExposureOfConstantImageIsKeyOverLuminance) {
    const float grey = 0.02f;
    Properties props;
    props.set("operator", std::string("Linear"));
    props.set("autoExposure", true);
    std::vector<float> in(40 * 40 * 4, grey);
    const std::vector<float> out = toneMap(props, 40, 40, in);
    // Mean of log(delta + L) over equal pixels is log(delta + L).
    const float expected = cpuSrgb(grey * 0.18f / (grey + 1e-4f));
    for (size_t p = 0; p < 40 * 40; ++p) ASSERT_NEAR(out[p * 4], expected, 2e-5f) << "pixel " << p;
}

TEST_F(ToneMapperTest, AcceptsHalfFloatInput) {
    const std::vector<float> in = {0.5f, 2.0f, 0.125f, 1.0f, 8.0f, 0.0f, 1.0f, 1.0f}; // exact in half
    std::vector<uint16_t> half = {0x3800, 0x4000, 0x3000, 0x3C00, 0x4800, 0x0000, 0x3C00, 0x3C00};
    auto pass = createPass<ToneMapper>();
    auto src = Texture::create(device, 2, 1, ResourceFormat::RGBA16Float);
    src->setData(half.data(), half.size() * sizeof(uint16_t));
    auto dst = output(2, 1);
    runFrame(*pass, {{"src", src}, {"dst", dst}});
    expectMatchesCpu(in, dst->readRGBA(), 1.0f, ToneMapper::Operator::Aces, true, "RGBA16Float");
}

TEST_F(ToneMapperTest, ReflectsSrcInConnectedFormatAndDst) {
    auto pass = createPass<ToneMapper>();
    CompileData connected;
    connected.connectedInputs["src"] = ResourceFormat::RGBA16Float;
    const RenderPassReflection r = pass->reflect(connected);
    ASSERT_EQ(r.fields().size(), 2u);
    ASSERT_TRUE(r.findField("src") && r.findField("dst"));
    EXPECT_TRUE(r.findField("src")->isInput());
    EXPECT_EQ(r.findField("src")->format, ResourceFormat::RGBA16Float);
    EXPECT_TRUE(r.findField("dst")->isOutput());
    EXPECT_EQ(r.findField("dst")->format, ResourceFormat::RGBA32Float);
}

TEST_F(ToneMapperTest, PropertiesRoundTripAndBadValuesNameTheKey) {
    Properties props;
    props.set("exposure", -1.25f);
    props.set("autoExposure", true);
    props.set("operator", std::string("Reinhard"));
    props.set("clamp", false);
    auto pass = createPass<ToneMapper>(props);
    EXPECT_TRUE(props.unknownKeys().empty());
    const Properties out = pass->getProperties();
    EXPECT_EQ(keysOf(out), (std::set<std::string>{"exposure", "autoExposure", "operator", "clamp"}));
    EXPECT_EQ(out.get<float>("exposure", 0.0f), -1.25f);
    EXPECT_EQ(out.get<bool>("autoExposure", false), true);
    EXPECT_EQ(out.get<std::string>("operator", ""), "Reinhard");
    EXPECT_EQ(out.get<bool>("clamp", true), false);

    auto expectError = [&](const char* key, Properties::json value, const char* mention) {
        Properties bad;
        bad.set(key, value);
        try {
            createPass<ToneMapper>(bad);
            ADD_FAILURE() << key << " = " << value.dump() << " was accepted";
        } catch (const std::exception& e) {
            EXPECT_NE(std::string(e.what()).find(mention), std::string::npos) << e.what();
        }
    };
    expectError("operator", "Filmic", "Filmic");
    Properties both;
    both.set("exposure", 1.0f);
    both.set("exposureCompensation", 1.0f);
    try {
        createPass<ToneMapper>(both);
        ADD_FAILURE() << "exposure and exposureCompensation together were accepted";
    } catch (const std::exception& e) {
        EXPECT_NE(std::string(e.what()).find("are one setting"), std::string::npos) << e.what();
    }
    expectError("exposure", 100.0, "exposure");
    expectError("clamp", "yes", "clamp");
}

TEST_F(ToneMapperTest, FalcorsOptionNamesMapToOurs) {
    // RTXDI.py's ToneMapper: {'autoExposure': False, 'exposureCompensation': 0.0}; and a script
    // saved by Falcor's UI, which writes every option at its default.
    Properties props;
    props.set("exposureCompensation", -2.5);
    props.set("autoExposure", false);
    props.set("operator", std::string("Linear"));
    for (const auto& [key, value] : std::initializer_list<std::pair<const char*, Properties::json>>{
             {"exposureValue", 0.0}, {"filmSpeed", 100.0}, {"whiteBalance", false}, {"whitePoint", 6500.0},
             {"clamp", true}, {"whiteMaxLuminance", 1.0}, {"whiteScale", 11.199999809265137}, {"fNumber", 1.0},
             {"shutter", 1.0}, {"exposureMode", "AperturePriority"}})
        props.set(key, value);
    auto pass = createPass<ToneMapper>(props);
    EXPECT_TRUE(props.unknownKeys().empty());
    EXPECT_EQ(pass->getExposure(), -2.5f);
    EXPECT_EQ(pass->getOperator(), ToneMapper::Operator::Linear);
    for (const char* unmodelled : {"ReinhardModified", "HejiHableAlu", "HableUc2"}) {
        Properties op;
        op.set("operator", std::string(unmodelled));
        EXPECT_EQ(createPass<ToneMapper>(op)->getOperator(), ToneMapper::Operator::Aces) << unmodelled;
    }
}

} // namespace
} // namespace viscache
