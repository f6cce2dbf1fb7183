#include "Support/Convergence.h"
#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <iomanip>
#include <iostream>

namespace viscache::test {

Properties::json neePlusPlusTableProperties() {
    return {{"keyMode", "PosPos"}, {"levels", 1}, {"jitter", false}, {"distanceLod", false}, {"trustThreshold", 1}, {"maxHistory", 255},
            {"capacity", 1 << 20}};
}

void Moments::add(const std::vector<float>& rgba) {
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

double Moments::varianceOfMean(size_t i) const {
    double m = mean(i);
    return std::max(sumSq[i] - n() * m * m, 0.0) / (n() - 1) / n();
}

double Moments::imageMean() const {
    double s = 0;
    for (double v : imageMeans) s += v;
    return s / n();
}

double Moments::imageMeanVariance() const {
    double m = imageMean(), s = 0;
    for (double v : imageMeans) s += (v - m) * (v - m);
    return s / (n() - 1) / n();
}

Agreement compare(const Moments& estimate, const Moments& reference) {
    Agreement r;
    size_t agree = 0;
    for (size_t i = 0; i < estimate.sum.size(); ++i) {
        double ma = estimate.mean(i), mb = reference.mean(i);
        double se = std::sqrt(estimate.varianceOfMean(i) + reference.varianceOfMean(i));
        // Float round-off where both sides are exact (full shadow, constant emission).
        if (std::abs(ma - mb) <= kAgreementSigmas * se + 1e-6 * std::max(ma, mb) + 1e-7) ++agree;
    }
    r.fraction = double(agree) / double(estimate.sum.size());
    r.disagreeing = estimate.sum.size() - agree;
    const double ref = reference.imageMean();
    r.relativeBias = (estimate.imageMean() - ref) / ref;
    r.relativeSE = std::sqrt(estimate.imageMeanVariance() + reference.imageMeanVariance()) / ref;
    return r;
}

std::ostream& operator<<(std::ostream& os, const Agreement& a) {
    return os << std::fixed << std::setprecision(2) << 100.0 * a.fraction << "% of pixels within " << kAgreementSigmas
              << " SE (" << a.disagreeing << " outside); image mean bias " << std::showpos << 100.0 * a.relativeBias
              << std::noshowpos << "% +- " << 100.0 * a.relativeSE << "% (1 SE)";
}

Agreement expectUnbiased(const std::string& label, const Moments& estimate, const Moments& reference) {
    EXPECT_EQ(estimate.nonFinite, 0u) << label;
    EXPECT_EQ(reference.nonFinite, 0u) << "reference";
    Agreement a = compare(estimate, reference);
    std::cout << label << ": " << a << "\n";
    EXPECT_GE(a.fraction, kMinAgreeingFraction) << label << ": " << a;
    // The image mean averages every pixel, so this is the tightest check of a global bias.
    EXPECT_LE(std::abs(a.relativeBias), kAgreementSigmas * a.relativeSE) << label << ": " << a;
    return a;
}

void connectGBuffer(RenderGraph& g, const std::string& pass, bool motionVectors) {
    for (const char* c : {"posW", "normW", "faceNormalW", "albedo", "viewW", "mtlParams", "emissive"})
        g.addEdge(std::string("GBufferRT.") + c, pass + "." + c);
    if (motionVectors) g.addEdge("GBufferRT.mvec", pass + ".mvec");
}

void renderFrame(RenderContext& ctx, RenderGraph& g) {
    ctx.begin();
    try {
        g.execute(ctx);
    } catch (...) {
        ctx.submit(); // close the half-recorded frame (as Mogwai does), so a test can go on
        throw;
    }
    ctx.submit();
    g.endFrame(ctx);
    expectNoNonFiniteValues(g);
}

void expectNoNonFiniteValues(const RenderGraph& g) {
    for (const auto& [pass, stats] : g.getStatistics()) {
        auto it = stats.find("nonFiniteValues");
        if (it != stats.end()) EXPECT_EQ(it->second, 0.0) << g.getName() << "." << pass << " met NaN or Inf values and wrote them as zero";
    }
}

Moments directLightingReference(const std::shared_ptr<Device>& device, RenderContext& ctx,
                                const std::shared_ptr<Scene>& scene, uvec2 dims, uint32_t frames) {
    auto g = RenderGraph::create(device, "DirectLightingReference");
    g->createPass("GBufferRT", "GBufferRT");
    g->createPass("DirectLighting", "DirectLighting",
                  Properties(Properties::json{{"samplesPerPixel", kReferenceSpp}, {"seed", 1001}}));
    connectGBuffer(*g, "DirectLighting", false);
    g->markOutput("DirectLighting.color");
    g->onResize(dims);
    g->setScene(ctx, scene);
    Moments m;
    for (uint32_t i = 0; i < frames; ++i) {
        renderFrame(ctx, *g);
        m.add(g->getOutput("DirectLighting.color")->readRGBA());
    }
    return m;
}

} // namespace viscache::test
