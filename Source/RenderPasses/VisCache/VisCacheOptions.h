#pragma once
#include "Core/Error.h"
#include "RenderGraph/OptionTable.h"
#include "VisCache/VisCacheConfig.h"
#include "VisCache/VisCacheTable.h"
#include <cstdint>
#include <string>

namespace viscache {

/// The VisCache pass's options: the cache's knobs (VisCacheConfig, which checks their ranges and
/// becomes the shader's parameters) and the pass's own. Their property names, docs and groups
/// are in visCacheOptionTable(), their full description in docs/USAGE.md, "VisCache".
struct VisCacheOptions : VisCacheConfig {
    /// Below this many triangles a shadow ray costs less than the cache's work for it (measured
    /// on lavapipe: docs/DESIGN.md, "What the cache costs"), so by default the pass falls back
    /// to tracing every ray.
    static constexpr uint64_t kDefaultFallbackTriangles = 16384;
    /// ... unless its triangles overlap so much that a random line crosses this many of their
    /// bounding boxes (meanBoxCrossings in Scene.h): there rays are dear however few the
    /// triangles (Gratings: 2,140 triangles, 19.5 crossings, the cache pays; every other small
    /// benchmark scene has 1.7-5.4 and the cache loses or breaks even).
    static constexpr double kDefaultFallbackBoxCrossings = 10.0;

    uint32_t decayPeriod = 0;         ///< frames per full decay sweep (0 = off)
    uint64_t capacity = 0;            ///< table entries; 0 = defaultEntryCount(frame, levels)
    uint32_t keyMode = shader::kModePosNormDirDist;
    uint32_t seed = 0;
    bool statistics = false;          ///< consumers count (VISCACHE_STATISTICS); off: only the decay sweep counts
    bool fallback = true;             ///< trace everything where the scene is small and uncluttered
    uint64_t fallbackTriangles = kDefaultFallbackTriangles;
    double fallbackBoxCrossings = kDefaultFallbackBoxCrossings;

    /// The config's ranges (VisCacheConfig::validate), then the pass's own; throws naming the
    /// property. Checked after parsing, as one, because some ranges involve two properties.
    void validate() const {
        VisCacheConfig::validate();
        if (!(fallbackBoxCrossings >= 0.0 && fallbackBoxCrossings <= 1e30))
            throwError("VisCache: property 'fallbackBoxCrossings' must be a number >= 0, got ", fallbackBoxCrossings);
    }
};

/// The table of the VisCache pass's properties, in the order getProperties() reports them. The
/// cache's numbers are value() entries: VisCacheOptions::validate() checks their ranges with the
/// messages scripts match, so the "unit, range" texts below restate those ranges for the docs.
inline const OptionTable<VisCacheOptions>& visCacheOptionTable() {
    using O = VisCacheOptions;
    static const OptionTable<O> table = [] {
        OptionTable<O> t("VisCache");
        t.value("levels", &O::levels, "1–" + std::to_string(shader::kMaxLevels), "levels of detail, level 0 the coarsest");
        t.value("cellPixels", &O::cellPixels, "pixel footprints, (0, 4096]", "finest cell size in pixel footprints");
        t.value("varThreshold", &O::varThreshold, "µ(1−µ), (0, 0.25]", "µ(1−µ) at which the trace probability reaches 1");
        t.value("pMin", &O::pMin, "probability, (0, 1]", "lowest trace probability");
        t.value("fireflyBudget", &O::fireflyBudget, "contribution units, ≥ 0, 0 = off", "bound on C·|V−µ|/p");
        t.value("muMin", &O::muMin, "(0, 1]", "selection floor: RIS target × max(µ, muMin)");
        t.value("trustThreshold", &O::trustThreshold, "samples, 1–65535, ≤ maxHistory", "samples before an entry's µ is used");
        t.value("maxHistory", &O::maxHistory, "samples, 2–65535", "counts are halved to stay at most this");
        t.value("refineVariance", &O::refineVariance, "µ(1−µ), 0–0.25", "parent µ(1−µ) at which inserts refine");
        t.value("dirResolution", &O::dirResolution, "octahedral bins per side, 1–256", "direction bins at level 0");
        t.value("normalResolution", &O::normalResolution, "octahedral bins per side, 1–16", "normal bins");
        t.value("distanceBinsPerOctave", &O::distanceBinsPerOctave, "bins, 1–8", "log-distance bins per doubling");
        t.value("maxMonotoneBins", &O::maxMonotoneBins, "bins, 0–62", "extra distance bins one ray updates by monotonicity")
            .ablation();
        t.flagBit("jitter", &O::flags, shader::kFlagJitter, "shift the quantization grid randomly each frame").ablation();
        t.flagBit("distanceLod", &O::flags, shader::kFlagDistanceLod, "cell size grows with distance to the camera").ablation();
        t.flagBit("varianceGatedWrites", &O::flags, shader::kFlagVarianceGatedWrites, "smooth regions update coarse levels only")
            .ablation();
        t.flagBit("subgroupCombining", &O::flags, shader::kFlagSubgroupCombine, "lanes updating one entry share one CAS").ablation();
        t.flagBit("eviction", &O::flags, shader::kFlagEviction, "a full bucket replaces its weakest entry").ablation();
        t.flagBit("distanceMonotonicity", &O::flags, shader::kFlagMonotonicity, "one ray also updates the distance bins it implies")
            .ablation();
        t.flagBit("fixedProbability", &O::flags, shader::kFlagFixedProbability, "baseline: a constant trace probability").ablation();
        t.value("decayPeriod", &O::decayPeriod, "frames, 0 = off", "frames per full aging sweep");
        t.value("capacity", &O::capacity, "entries, 0 = auto", "table size");
        // The table's, not a consumer's: entries are meaningful only under the key that wrote them,
        // so every consumer of one table must query it with the same key.
        t.choiceInProse("keyMode", &O::keyMode, {{shader::kModePosNormDirDist, "PosNormDirDist"}, {shader::kModePosPos, "PosPos"}},
                        "the table's key: shading point × query, or position × position");
        t.value("seed", &O::seed, "", "seeds the quantization jitter");
        t.flag("statistics", &O::statistics, "consumers count lookups, hits, updates and retries").ablation();
        t.flag("fallback", &O::fallback, "trace every final ray on a small, uncluttered scene");
        t.value("fallbackTriangles", &O::fallbackTriangles, "triangles", "fallback below this many triangles ...");
        t.value("fallbackBoxCrossings", &O::fallbackBoxCrossings, "boxes, ≥ 0", "... and below this many box crossings");
        return t;
    }();
    return table;
}

} // namespace viscache
