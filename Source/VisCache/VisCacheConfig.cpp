#include "VisCache/VisCacheConfig.h"
#include "Core/Error.h"
#include <cmath>

namespace viscache {

namespace {
template <typename T> void requireRange(const char* name, T value, T lo, T hi, const char* unit) {
    if (!(value >= lo && value <= hi)) throwError("VisCache: '", name, "' must be in [", lo, ", ", hi, "]", unit, ", got ", value);
}
void requirePositive(const char* name, float value, float hi) {
    if (!(value > 0.0f && value <= hi)) throwError("VisCache: '", name, "' must be in (0, ", hi, "], got ", value);
}
} // namespace

void VisCacheConfig::validate() const {
    requireRange<uint32_t>("levels", levels, 1, shader::kMaxLevels, "");
    requirePositive("cellPixels", cellPixels, 4096.0f);
    requirePositive("varThreshold", varThreshold, 0.25f);
    requirePositive("pMin", pMin, 1.0f);
    requireRange<float>("fireflyBudget", fireflyBudget, 0.0f, 3.0e38f, " (0 = off)");
    requirePositive("muMin", muMin, 1.0f);
    requireRange<uint32_t>("trustThreshold", trustThreshold, 1, 65535, " samples");
    requireRange<uint32_t>("maxHistory", maxHistory, 2, 65535, " samples");
    requireRange<float>("refineVariance", refineVariance, 0.0f, 0.25f, "");
    requireRange<uint32_t>("dirResolution", dirResolution, 1, 256, " bins per side");
    requireRange<uint32_t>("normalResolution", normalResolution, 1, 16, " bins per side");
    requireRange<uint32_t>("distanceBinsPerOctave", distanceBinsPerOctave, 1, 8, "");
    requireRange<uint32_t>("maxMonotoneBins", maxMonotoneBins, 0, 62, " bins");
    requireRange<uint32_t>("maxCasRetries", maxCasRetries, 1, 1024, "");
    if (trustThreshold > maxHistory) throwError("VisCache: 'trustThreshold' (", trustThreshold, ") must not exceed 'maxHistory' (", maxHistory, ")");
}

shader::VisCacheParams makeShaderParams(const VisCacheConfig& c, const VisCacheView& view, uint32_t bucketCount, uint32_t seed,
                                        uint32_t frameIndex) {
    c.validate();
    if (bucketCount == 0) throwError("VisCache: the table needs at least one bucket");
    if (!(view.heightPixels > 0) || !(view.verticalFovRadians > 0.0f && view.verticalFovRadians < 3.14159f))
        throwError("VisCache: camera field of view ", view.verticalFovRadians, " rad or height ", view.heightPixels, " px is invalid");
    if (!(view.referenceDistance > 0.0f) || !std::isfinite(view.referenceDistance))
        throwError("VisCache: reference distance must be positive and finite, got ", view.referenceDistance);
    // Cell sizes grow to finest·2^(30 + levels): keep them far from float overflow (tiny sizes
    // are clamped to the smallest normal float in cellSize()).
    const float finest = c.cellPixels * 2.0f * std::tan(0.5f * view.verticalFovRadians) / float(view.heightPixels) * view.referenceDistance;
    if (!(finest > 0.0f && finest * std::ldexp(1.0f, int(c.levels) + 31) < 1e30f))
        throwError("VisCache: the finest cell size ", finest, " (cellPixels × pixel footprint × reference distance ",
                   view.referenceDistance, ") must be positive and below 1e30 / 2^(levels + 31) for float keys");
    shader::VisCacheParams p{};
    p.bucketCount = bucketCount;
    p.levelCount = c.levels;
    p.trustThreshold = c.trustThreshold;
    p.maxHistory = c.maxHistory;
    p.varThreshold = c.varThreshold;
    p.pMin = c.pMin;
    p.fireflyBudget = c.fireflyBudget;
    p.muMin = c.muMin;
    p.cellPixels = c.cellPixels;
    p.footprintScale = 2.0f * std::tan(0.5f * view.verticalFovRadians) / float(view.heightPixels);
    p.referenceDistance = view.referenceDistance;
    p.refineVariance = c.refineVariance;
    p.cameraPosW = vec4(view.cameraPosW, 0.0f);
    p.dirResolution = c.dirResolution;
    p.normalResolution = c.normalResolution;
    p.distanceBinsPerOctave = c.distanceBinsPerOctave;
    p.flags = c.flags;
    p.maxMonotoneBins = c.maxMonotoneBins;
    p.maxCasRetries = c.maxCasRetries;
    p.seed = seed;
    p.frameIndex = frameIndex;
    p.gridOriginW = vec4(view.gridOriginW, 0.0f);
    return p;
}

uint64_t defaultEntryCount(uvec2 frameDims, uint32_t levels) {
    uint64_t entries = uint64_t(frameDims.x) * frameDims.y * std::max(levels, 1u);
    return (entries + shader::kBucketSize - 1) / shader::kBucketSize * shader::kBucketSize;
}

} // namespace viscache
