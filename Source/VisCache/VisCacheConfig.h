#pragma once
#include "Core/Math.h"
#include "VisCache/VisCacheShared.h"
#include <cstdint>

namespace viscache {

/// The user-facing knobs of the cache, with their defaults, units and ranges (validate()
/// throws naming the knob). They become the shader's VisCacheParams via makeShaderParams().
struct VisCacheConfig {
    uint32_t levels = 4;               ///< 1..8 levels, level 0 the coarsest (cells double per coarser level)
    float cellPixels = 16.0f;          ///< finest cell size in pixel footprints, (0, 4096]
    float varThreshold = 0.2f;         ///< µ(1-µ) at which p reaches 1, (0, 0.25]
    float pMin = 0.2f;                 ///< lowest trace probability, (0, 1]; 1/pMin bounds the weight of a traced ray
    float fireflyBudget = 0.0f;        ///< bound on C·|V-µ|/p in the contribution's units; 0 = off
    float muMin = 0.2f;                ///< RIS selection floor max(µ, muMin), (0, 1]; docs/DESIGN.md, "µ in the RIS target", measured 0.05–0.5
    uint32_t trustThreshold = 4;       ///< samples before µ is used, 1..65535
    uint32_t maxHistory = 1024;        ///< counts are rescaled to stay <= this, 2..65535 (µ preserved within 1/maxHistory)
    float refineVariance = 0.01f;      ///< parent µ(1-µ) at which inserts refine, [0, 0.25]
    uint32_t dirResolution = 8;        ///< octahedral direction bins per side at level 0 (doubling per level), 1..256
    uint32_t normalResolution = 4;     ///< octahedral normal bins per side, 1..16
    uint32_t distanceBinsPerOctave = 2;///< log-distance bins per doubling, 1..8
    uint32_t maxMonotoneBins = 4;      ///< extra distance bins one ray may update, 0..62
    uint32_t maxCasRetries = 16;       ///< bounded CAS retry loop, 1..1024
    uint32_t flags = shader::kDefaultFlags; ///< ablation switches (shader::kFlag*)

    void validate() const;
};

/// What the camera contributes to the cell sizes (pixel footprint) and the distance LOD.
struct VisCacheView {
    vec3 cameraPosW{0.0f};
    float verticalFovRadians = 0.785398f;
    uint32_t heightPixels = 256;
    /// Scene-relative length unit of the distance LOD (e.g. the scene's bounding radius), so a
    /// scaled scene produces the same keys.
    float referenceDistance = 1.0f;
    /// Where the cell grid is anchored (e.g. the scene's lower bounds corner): cells are
    /// quantized from it, so a scene moved anywhere gets the same cells around its geometry.
    vec3 gridOriginW{0.0f};
};

shader::VisCacheParams makeShaderParams(const VisCacheConfig& config, const VisCacheView& view, uint32_t bucketCount,
                                        uint32_t seed, uint32_t frameIndex);

/// Entries a frame needs by default: one per pixel and level, rounded up to whole buckets. A
/// pixel's queries touch up to `levels` entries each, but neighbouring pixels share them: on the
/// benchmark scenes this size is 25-46 % occupied with a handful of evictions per frame, and four
/// times as many entries were no faster (docs/DESIGN.md, "What the cache costs"). (Callers cap it
/// by what the device can address.)
uint64_t defaultEntryCount(uvec2 frameDims, uint32_t levels);

} // namespace viscache
