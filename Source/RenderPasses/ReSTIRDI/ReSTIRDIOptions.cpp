#include "RenderPasses/ReSTIRDI/ReSTIRDIOptions.h"
#include <limits>

namespace viscache {

namespace {
using O = ReSTIRDIOptions;

OptionTable<O> makeTable() {
    OptionTable<O> t("ReSTIRDI");
    t.choice("mode", &O::mode,
             {{O::Mode::NoResampling, "NoResampling"}, {O::Mode::Temporal, "Temporal"}, {O::Mode::Spatial, "Spatial"},
              {O::Mode::Spatiotemporal, "Spatiotemporal"}},
             "which reuse stages run");
    t.choice("lightSampler", &O::lightSampler, {{LightSamplerType::Uniform, "Uniform"}, {LightSamplerType::Power, "Power"}},
             "how light candidates pick a light: uniformly or in proportion to power");
    t.range<uint32_t>("initialLightSamples", &O::initialLightSamples, 1, 64, "candidates", "light candidates per pixel per frame",
                      "gInitialLightSamples");
    t.range<uint32_t>("initialBrdfSamples", &O::initialBrdfSamples, 0, 1, "candidates",
                      "BRDF candidates (one closest-hit ray each); they find only emissive triangles", "gInitialBrdfSamples");
    t.flag("candidateVisibility", &O::candidateVisibility, "one shadow ray after the initial RIS; an occluded sample is dropped before reuse",
           "gCandidateVisibility");
    t.flag("cachedCandidateVisibility", &O::cachedCandidateVisibility,
           "the cache gates the candidate test (needs candidateVisibility and visibility \"VisCache\")")
        .ablation();
    t.flag("sameFrameSkip", &O::sameFrameSkip, "no final ray where this frame's candidate test traced that very ray (exact)").ablation();
    t.choice("biasCorrection", &O::biasCorrection,
             {{O::BiasCorrection::Off, "Off"},
              {O::BiasCorrection::Basic, "Basic"},
              {O::BiasCorrection::Pairwise, "Pairwise"},
              {O::BiasCorrection::RayTraced, "RayTraced"}},
             "normalization of reused reservoirs", "gBiasCorrection");
    t.range<double>("maxHistoryLength", &O::maxHistoryLength, 0.0, 1.0e6, "× current M",
                    "cap on the history's confidence M relative to the current reservoir's", "gMaxHistoryLength");
    t.range<uint32_t>("spatialSamples", &O::spatialSamples, 1, O::kMaxSpatialSamples, "neighbours", "neighbours per pixel in spatial reuse",
                      "gSpatialSamples");
    t.range<uint32_t>("spatialIterations", &O::spatialIterations, 1, O::kMaxSpatialIterations, "passes",
                      "mode Spatial only: spatial passes per frame");
    t.range<double>("spatialRadius", &O::spatialRadius, 1.0, 1024.0, "pixels", "radius of the disk neighbours are drawn from",
                    "gSpatialRadius");
    t.range<double>("depthThreshold", &O::depthThreshold, 0.0, 1.0e6, "relative",
                    "a neighbour is reused only if its linear depth is within this fraction", "gDepthThreshold");
    t.range<double>("normalThreshold", &O::normalThreshold, -1.0, 1.0, "cosine",
                    "... and if the shading normals' dot product is at least this", "gNormalThreshold");
    t.range<uint32_t>("seed", &O::seed, 0, std::numeric_limits<uint32_t>::max(), "", "separates independent runs", "gSeed");
    t.choice("visibility", &O::visibility,
             {{O::Visibility::Full, "Full"},
              {O::Visibility::Reuse, "Reuse"},
              {O::Visibility::VisCache, "VisCache"},
              {O::Visibility::NeePlusPlus, "NEE++"},
              {O::Visibility::None, "None"}},
             "the final visibility rule");
    t.range<uint32_t>("finalVisibilityMaxAge", &O::finalVisibilityMaxAge, 1, 255, "frames",
                      "Reuse: a stored final visibility answers while at most this old", "gFinalVisibilityMaxAge");
    t.range<double>("finalVisibilityMaxDistance", &O::finalVisibilityMaxDistance, 0.0, 1.0e6, "pixels",
                    "Reuse: ... and while spatial reuse moved its sample less than this", "gFinalVisibilityMaxDistance");
    t.flag("discardInvisibleSamples", &O::discardInvisibleSamples, "a final ray that finds its sample occluded empties the reservoir");
    t.flag("cacheSelection", &O::cacheSelection, "RIS target p̂·max(µ, µmin) from the cache (needs a VisCache pass)");
    return t;
}
} // namespace

const OptionTable<ReSTIRDIOptions>& reSTIRDIOptionTable() {
    static const OptionTable<ReSTIRDIOptions> table = makeTable();
    return table;
}

} // namespace viscache
