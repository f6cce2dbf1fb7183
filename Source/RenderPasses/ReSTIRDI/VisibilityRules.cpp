#include "RenderPasses/ReSTIRDI/VisibilityRules.h"
#include "Core/Error.h"
#include "RenderPasses/ReSTIRDI/ReSTIRDIOptions.h"
#include "Scene/Scene.h"
#include <algorithm>

namespace viscache {

namespace {

/// NEE++'s voxel grid: voxels per axis over the scene's bounds, as its open implementation runs
/// it (a constant: the competitor is measured as published, never tuned).
constexpr uint32_t kNeePlusPlusGridSize = 16;

/// NEE++'s rule reads voxel-pair counts: the VisCache pass must key position × position at one
/// level, with fixed cells (no jitter, no distance LOD) and every count trusted. Anything else
/// would be a different rule, so it stops here naming the property.
void requireNeePlusPlusTable(const VisCacheBinding& binding) {
    const shader::VisCacheParams& p = binding.params;
    const char* wrong = binding.keyMode != shader::kModePosPos ? "keyMode \"PosPos\""
                        : p.levelCount != 1                   ? "levels 1"
                        : (p.flags & shader::kFlagJitter)      ? "jitter false"
                        : (p.flags & shader::kFlagDistanceLod) ? "distanceLod false"
                        : p.trustThreshold != 1                ? "trustThreshold 1"
                        : p.maxHistory != 255                  ? "maxHistory 255 (NEE++'s 8-bit counters)"
                                                               : nullptr;
    if (wrong)
        throwError("ReSTIRDI: visibility \"NEE++\" keeps voxel-pair counts in the VisCache pass's table, which needs ", wrong,
                   " (scripts/graphs/ReSTIRDI_VisCache.py sets them up for visibility \"NEE++\")");
}

/// NEE++'s grid: kNeePlusPlusGridSize voxels along each axis of the scene's bounds (a flat axis
/// gets voxels of the longest axis's size, so it is never divided by zero).
void bindNeePlusPlusGrid(ComputeVars& vars, const Scene& scene) {
    if (!vars.hasVariable("gNeeGridOrigin")) return;
    vec3 lo = scene.boundsMin(), extent = scene.boundsMax() - lo;
    float floorExtent = std::max(std::max(extent.x, std::max(extent.y, extent.z)), 1e-30f);
    vec3 scale = float(kNeePlusPlusGridSize) / glm::max(extent, vec3(floorExtent / float(kNeePlusPlusGridSize)));
    vars.set("gNeeGridOrigin", vec4(lo, float(kNeePlusPlusGridSize)));
    vars.set("gNeeGridScale", vec4(scale, 0.0f));
}

// The knobs each rule alone reads (ReSTIRDIOptions' rule knobs), declared as ReSTIRDI options.
using Options = ReSTIRDIOptions;

void declareReuseOptions(OptionTable<Options>& t) {
    t.range<uint32_t>("finalVisibilityMaxAge", &Options::finalVisibilityMaxAge, 1, 255, "frames",
                      "Reuse: a stored final visibility answers while at most this old", "gFinalVisibilityMaxAge");
    t.range<double>("finalVisibilityMaxDistance", &Options::finalVisibilityMaxDistance, 0.0, 1.0e6, "pixels",
                    "Reuse: ... and while spatial reuse moved its sample less than this", "gFinalVisibilityMaxDistance");
}

/// VisCache's and NEE++'s (both decide through TableRule.glsl); declared once, with VisCache.
void declareTableRuleOptions(OptionTable<Options>& t) {
    t.choiceInProse("cacheTracing", &Options::cacheTracing,
                    {{Options::CacheTracing::PerLane, "PerLane"}, {Options::CacheTracing::Subgroup, "Subgroup"},
                     {Options::CacheTracing::Compacted, "Compacted"}},
                    "VisCache, NEE++: how the final rays the estimator keeps are traced")
        .ablation();
}

void declareRussianRouletteOptions(OptionTable<Options>& t) {
    t.range<double>("finalVisibilityProbability", &Options::finalVisibilityProbability, 0.01, 1.0, "probability",
                    "RussianRoulette: the final ray's trace probability (its V is weighted by the inverse)",
                    "gFinalVisibilityProbability");
}

std::vector<VisibilityRule> makeRules() {
    //                     name        shader (in Shaders/RenderPasses/ReSTIRDI/Visibility/)     table  cache  writes
    return {VisibilityRule{"Full", "RenderPasses/ReSTIRDI/Visibility/Full.glsl", false, false, false, {}, {}},
            VisibilityRule{"Reuse", "RenderPasses/ReSTIRDI/Visibility/Reuse.glsl", false, false, true, {}, {}, declareReuseOptions},
            VisibilityRule{"VisCache", "RenderPasses/ReSTIRDI/Visibility/VisCache.glsl", true, true, false, {}, {},
                           declareTableRuleOptions},
            VisibilityRule{"NEE++", "RenderPasses/ReSTIRDI/Visibility/NeePlusPlus.glsl", true, false, false, requireNeePlusPlusTable,
                           bindNeePlusPlusGrid},
            VisibilityRule{"None", "RenderPasses/ReSTIRDI/Visibility/None.glsl", false, false, false, {}, {}},
            VisibilityRule{"RussianRoulette", "RenderPasses/ReSTIRDI/Visibility/RussianRoulette.glsl", false, false, false, {}, {},
                           declareRussianRouletteOptions}};
}

} // namespace

const std::vector<VisibilityRule>& visibilityRules() {
    static const std::vector<VisibilityRule> rules = makeRules();
    return rules;
}

} // namespace viscache
