#pragma once
// Statistical tests of unbiasedness: per-pixel luminance moments of independent samples, their
// agreement with a converged DirectLighting reference, and the bounds every convergence test
// shares.
//
// A pixel agrees when its two means differ by at most kAgreementSigmas standard errors of the
// difference, the standard error of each side estimated from the spread of its own samples; at
// least kMinAgreeingFraction of the pixels must agree, and the image means must agree within
// kAgreementSigmas standard errors of their difference. The reference's standard error is
// included, so a noisy reference cannot hide bias and cannot produce failures by itself.
#include "RenderGraph/RenderGraph.h"
#include "Scene/Scene.h"
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

namespace viscache::test {

/// Bound on a pixel's (and the image mean's) difference, in standard errors of the difference.
/// For Gaussian errors 4.5 SE leaves an unbiased pixel outside with probability ~7e-6, so the
/// 1% allowance absorbs the heavier tails of few-sample standard errors, not chance.
constexpr double kAgreementSigmas = 4.5;
constexpr double kMinAgreeingFraction = 0.99;
/// The reference: kReferenceSpp light samples per pixel in each of kReferenceFrames
/// independent frames (1024 spp).
constexpr uint32_t kReferenceSpp = 64, kReferenceFrames = 16;

/// The VisCache properties of NEE++'s table, as scripts/graphs/ReSTIRDI_VisCache.py's
/// NEE_PLUS_PLUS_TABLE sets them (ReSTIRDI refuses visibility "NEE++" over any other table).
Properties::json neePlusPlusTableProperties();

/// Per-pixel luminance moments of samples (frames or runs), plus each sample's image mean for
/// the standard error of the image mean. The standard errors assume the samples are
/// uncorrelated (independent frames or runs, or frames whose errors have zero conditional mean
/// given the earlier frames).
struct Moments {
    std::vector<double> sum, sumSq;
    std::vector<double> imageMeans;
    size_t nonFinite = 0;

    /// Adds one RGBA32F image; non-finite pixels are counted, not accumulated.
    void add(const std::vector<float>& rgba);
    double n() const { return double(imageMeans.size()); }
    double mean(size_t i) const { return sum[i] / n(); }
    /// Unbiased sample variance divided by n: the variance of the mean.
    double varianceOfMean(size_t i) const;
    double imageMean() const;
    double imageMeanVariance() const;
};

struct Agreement {
    double fraction = 0;      ///< pixels within kAgreementSigmas standard errors
    size_t disagreeing = 0;
    double relativeBias = 0;  ///< (image mean − reference image mean) / reference image mean
    double relativeSE = 0;    ///< its standard error, relative to the reference image mean
};

Agreement compare(const Moments& estimate, const Moments& reference);
std::ostream& operator<<(std::ostream& os, const Agreement& a);

/// Prints "<label>: <agreement>" and expects both bounds (pixels and image mean); fails first
/// on any non-finite sample. Returns the agreement for further reporting.
Agreement expectUnbiased(const std::string& label, const Moments& estimate, const Moments& reference);

/// Connects GBufferRT's surface channels to the lighting pass `pass` (and the motion vectors
/// for passes that reproject).
void connectGBuffer(RenderGraph& g, const std::string& pass, bool motionVectors);
/// Records, submits (waiting for the GPU) and ends one frame of `g`.
void renderFrame(RenderContext& ctx, RenderGraph& g);
/// Fails the test if a pass of `g` reports NaN or Inf values met in its last frame (statistic
/// "nonFiniteValues"): the passes write such values as zero, so the image alone cannot show them.
/// renderFrame() checks it after every frame.
void expectNoNonFiniteValues(const RenderGraph& g);
/// `frames` independent frames of kReferenceSpp-sample next-event estimation (DirectLighting,
/// its own seed) at `dims`.
Moments directLightingReference(const std::shared_ptr<Device>& device, RenderContext& ctx,
                                const std::shared_ptr<Scene>& scene, uvec2 dims, uint32_t frames = kReferenceFrames);
/// directLightingReference of the scene file `scenePath`, loaded and left static (its time never
/// set), rendered once and kept in a file of the build tree (test-references/), so the tests that
/// compare with the same long reference share it although CTest runs each in its own process.
/// The file is named by a hash of everything that can change the reference: the files of the
/// scene's folder, every file of the device's shader directory, the test executable, the
/// framework library and the GBufferRT and DirectLighting plugins, the device and driver, the
/// pass properties, `dims` and `frames`; a changed input names another file, so a stale one is
/// never read. The first test to need it renders it under an exclusive lock of that name (tests
/// running in parallel wait for it, then load it) and writes it to a temporary name that it
/// renames, so no reader sees half a file; a test that failed while rendering keeps nothing.
Moments sharedDirectLightingReference(const std::shared_ptr<Device>& device, RenderContext& ctx,
                                      const std::string& scenePath, uvec2 dims, uint32_t frames);

} // namespace viscache::test
