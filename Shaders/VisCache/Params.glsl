// The cache's parameters, one struct for the GPU (a std430 buffer) and the C++ side. Only
// scalars and vec4s, so std430 and C++ agree on the layout (asserted in
// Source/VisCache/VisCacheShared.h).
#ifndef VISCACHE_PARAMS_GLSL
#define VISCACHE_PARAMS_GLSL
#include "VisCache/Portable.glsl"

VC_BEGIN_NAMESPACE

// Ablation switches (VisCacheParams::flags).
const uint kFlagJitter = 1u;              ///< jittered quantization (Binder et al. 2018)
const uint kFlagDistanceLod = 2u;         ///< cell size grows with distance to the camera
const uint kFlagVarianceGatedWrites = 4u; ///< inserts refine only below high-variance parents
const uint kFlagSubgroupCombine = 8u;     ///< lanes hitting one entry share one CAS
const uint kFlagEviction = 16u;           ///< full buckets evict their weakest entry
const uint kFlagMonotonicity = 32u;       ///< one ray also updates the implied distance bins
const uint kFlagFixedProbability = 64u;   ///< baseline: p = pMin for every trusted entry (Szécsi et al. 2003)
// Distance monotonicity is off by default: a direction cell is a cone several degrees wide, so
// "visible up to D" from one point in a cell says little about a nearer light elsewhere in the
// cone; on Pillars it raised the share of mixed-µ lookups and cost rays (docs/DESIGN.md).
const uint kDefaultFlags = 2u | 4u | 8u | 16u;

// Key modes (two bits in the key header).
const uint kModePosNormDirDist = 1u; ///< shading point (position + normal) × query (direction + distance)
const uint kModePosPos = 2u;         ///< two position cells (GI / VPL style queries)

const uint kMaxLevels = 8u;
const uint kBucketSize = 8u;         ///< entries per bucket: 64 bytes, one cache line
const uint kInfiniteDistanceBin = 63u;
const uint kDistanceBinCount = 63u;  ///< finite bins 0..62

struct VisCacheParams {
    uint bucketCount;        ///< table entries = bucketCount × kBucketSize
    uint levelCount;         ///< 1..kMaxLevels, level 0 is the coarsest
    uint trustThreshold;     ///< samples before an entry's µ is used
    uint maxHistory;         ///< counts are rescaled to stay <= this (2..65535)

    float varThreshold;      ///< p = clamp(µ(1-µ)/varThreshold, pFloor, 1)
    float pMin;              ///< lowest trace probability, > 0
    float fireflyBudget;     ///< bound on C·|V-µ|/p; <= 0 disables the firefly floor
    float muMin;             ///< RIS selection weight floor: max(µ, muMin)

    float cellPixels;        ///< finest-level cell size in pixel footprints
    float footprintScale;    ///< pixel footprint per unit distance: 2·tan(fovY/2) / heightPixels
    float referenceDistance; ///< scene-relative length the distance LOD is measured in
    float refineVariance;    ///< a parent with µ(1-µ) >= this lets inserts refine below it

    vec4 cameraPosW;         ///< xyz

    uint dirResolution;      ///< octahedral direction bins per side at level 0 (doubles per level)
    uint normalResolution;   ///< octahedral normal bins per side (all levels)
    uint distanceBinsPerOctave;
    uint flags;

    uint maxMonotoneBins;    ///< extra distance bins one ray may update
    uint maxCasRetries;      ///< bounded retry loop; a give-up is a counted dropped update
    uint seed;
    uint frameIndex;
    vec4 gridOriginW;        ///< xyz: where the cell grid starts (the scene's lower bounds corner)
};

VC_END_NAMESPACE

#endif
