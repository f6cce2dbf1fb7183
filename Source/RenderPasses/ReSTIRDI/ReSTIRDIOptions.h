#pragma once
#include "RenderGraph/OptionTable.h"
#include "Scene/LightCollection.h"
#include "RenderPasses/ReSTIRDI/Constants.glsl"
#include "RenderPasses/ReSTIRDI/VisibilityRules.h"
#include <limits>
#include <cstdint>

namespace viscache {

/// ReSTIRDI's options, one member each; their property names, ranges, docs and uniforms are in
/// the table below, their full description in docs/USAGE.md, "ReSTIRDI". The enums take their
/// values from the shaders' Constants.glsl.
struct ReSTIRDIOptions {
    enum class Mode : uint32_t { NoResampling, Temporal, Spatial, Spatiotemporal };
    enum class BiasCorrection : uint32_t {
        Off = shader::kBiasCorrectionOff,
        Basic = shader::kBiasCorrectionBasic,
        RayTraced = shader::kBiasCorrectionRayTraced,
        Pairwise = shader::kBiasCorrectionPairwise,
    };
    /// How the table rules (VisCache, NEE++) trace the final rays their decisions (trace iff
    /// u < p) keep (docs/DESIGN.md, "What the cache costs").
    enum class CacheTracing : uint32_t {
        PerLane = RESTIRDI_VISCACHE_TRACING_PER_LANE,     ///< each query its own u, traced where it was decided
        Subgroup = RESTIRDI_VISCACHE_TRACING_SUBGROUP,    ///< one u per subgroup and use: the lanes that skip skip together
        Compacted = RESTIRDI_VISCACHE_TRACING_COMPACTED,  ///< each query its own u; the kept rays traced in a dense dispatch
    };
    static constexpr uint32_t kMaxSpatialSamples = 32; ///< = kMaxSpatialSamples in SpatialResampling.comp
    static constexpr uint32_t kMaxSpatialIterations = 16;
    static constexpr uint32_t kMaxCacheLevels = 8; ///< = kMaxLevels in Shaders/VisCache/Params.glsl (ReSTIRDI.cpp asserts it)

    Mode mode = Mode::Spatiotemporal;
    LightSamplerType lightSampler = LightSamplerType::Power;
    uint32_t initialLightSamples = 8;
    uint32_t initialBrdfSamples = 1;
    bool candidateVisibility = true;
    bool cachedCandidateVisibility = false;
    bool sameFrameSkip = true;
    BiasCorrection biasCorrection = BiasCorrection::Basic;
    // Real-valued options are doubles so they round-trip through the JSON properties exactly;
    // the shaders read them as floats.
    double maxHistoryLength = 20.0;
    uint32_t spatialSamples = 1;
    uint32_t spatialIterations = 1;
    double spatialRadius = 30.0;
    double depthThreshold = 0.1;
    double normalThreshold = 0.5;
    uint32_t seed = 0;
    uint32_t visibility = 0; ///< the final visibility rule: an index into visibilityRules()
    bool discardInvisibleSamples = false;
    bool cacheSelection = false;
    uint32_t cacheSelectionLevels = 1;
    // Rule knobs: each is read by one visibility rule only and declared with that rule
    // (VisibilityRules.cpp, declareOptions).
    uint32_t finalVisibilityMaxAge = 4;                  ///< Reuse
    double finalVisibilityMaxDistance = 16.0;            ///< Reuse
    CacheTracing cacheTracing = CacheTracing::Compacted; ///< the table rules, VisCache and NEE++
    double finalVisibilityProbability = 0.5;             ///< RussianRoulette
};

/// The table of ReSTIRDI's options: for each member above its property name, range or choices,
/// doc and uniform (the shaders' g<Name>, declared in ReSTIRDIParams through the define
/// RESTIRDI_OPTION_UNIFORMS). A new option is a member and an entry here (or, where one visibility
/// rule alone reads it, in that rule's declareOptions), its use in a shader and its row in
/// docs/USAGE.md (Tests/Unit/ReSTIRDIOptionsTests.cpp holds the row to the entry).
inline OptionTable<ReSTIRDIOptions> makeReSTIRDIOptionTable() {
    using O = ReSTIRDIOptions;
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
    std::vector<OptionChoice<uint32_t>> rules;
    for (uint32_t i = 0; i < visibilityRules().size(); ++i) rules.push_back({i, visibilityRules()[i].name});
    t.choice("visibility", &O::visibility, rules, "the final visibility rule (VisibilityRules.cpp)");
    for (const VisibilityRule& rule : visibilityRules())
        if (rule.declareOptions) rule.declareOptions(t);
    t.flag("discardInvisibleSamples", &O::discardInvisibleSamples, "a final ray that finds its sample occluded empties the reservoir");
    t.flag("cacheSelection", &O::cacheSelection, "RIS target p̂·max(µ, µmin) from the cache (needs a VisCache pass)");
    t.range<uint32_t>("cacheSelectionLevels", &O::cacheSelectionLevels, 1, O::kMaxCacheLevels, "levels",
                      "cacheSelection: the levels its lookup walks, coarse to fine (1: the coarsest only)", "gCacheSelectionLevels");
    return t;
}

/// The one table, built on first use; RTXDIPass forwards its names.
inline const OptionTable<ReSTIRDIOptions>& reSTIRDIOptionTable() {
    static const OptionTable<ReSTIRDIOptions> table = makeReSTIRDIOptionTable();
    return table;
}

} // namespace viscache
