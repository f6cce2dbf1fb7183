#pragma once
// The scale and translation sweep (docs/DESIGN-NOTES.md, "Scale-free numerics"): one seeded scene,
// uniformly scaled with its camera and lights, or moved far from the origin, rendered by each
// lighting pipeline and compared with the untransformed render. A renderer whose numerics are
// scale-free renders every copy alike, up to the noise between seeds, which the sweep measures
// at ×1 to calibrate its bounds.
#include "Core/RenderContext.h"
#include "Scene/SceneData.h"
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace viscache::test {

/// `data` with every length multiplied by `scale` and then moved by `offset`: instance
/// transforms, punctual lights (positions, ranges, and point/spot intensities × scale² so every
/// irradiance stays), cameras (position, target, clip planes). Radiance is unchanged, so the
/// image must be too. The node hierarchy is dropped (the transforms are baked into the
/// instances); an animated scene is refused, naming the file.
SceneData scaledAndMoved(SceneData data, float scale, vec3 offset);

/// The diagonal of the bounding box of `data`'s instances: the "scene size" that translations
/// are measured in.
float sceneSize(const SceneData& data);

enum class SweepPipeline { DirectLighting, ReSTIRDI, ReSTIRDIVisCache };
const char* toString(SweepPipeline p);

/// One pipeline's render of one scene copy: the per-pixel luminance averaged over the frames,
/// and the counts the sweep compares.
struct SweepRender {
    std::vector<double> luminance;
    double imageMean = 0;
    double raysPerPixel = 0;  ///< all shadow rays of all frames, per pixel and frame
    double hitRate = 0;       ///< VisCache: lookups answered by a trusted level (0 otherwise)
    double meanLevel = 0;     ///< VisCache: mean level of those answers
    size_t nonFinite = 0;     ///< pixel values that were NaN or Inf, over all frames
};

struct SweepSettings {
    uvec2 dims{64, 64};
    uint32_t frames = 16;
};

/// Renders `frames` frames of `pipeline` over `data` with every pass seeded by `seed`.
/// ReSTIRDI runs its defaults with visibility Full (unbiased: its bias correction RayTraced);
/// the VisCache pipeline the shipped cache with its fallback off, so the cache is what is swept.
SweepRender renderSweep(const std::shared_ptr<Device>& device, RenderContext& ctx, const SceneData& data,
                        SweepPipeline pipeline, const SweepSettings& settings, uint32_t seed);

/// relMSE of `a` against `b` on 4×4-pixel box-filtered luminance, (a − b)² / (b² + 0.01)
/// averaged: the filter keeps the comparison about the image, not its per-pixel noise.
double downsampledRelMSE(const std::vector<double>& a, const std::vector<double>& b, uvec2 dims);

/// What the ×1 renders of several seeds say about a pipeline's noise.
struct SweepNoise {
    double meanSD = 0;            ///< standard deviation of one render's image mean between seeds
    double seedToSeedRelMSE = 0;  ///< downsampledRelMSE between renders of consecutive seeds
    double hitRateSD = 0, meanLevelSD = 0; ///< VisCache: standard deviations between seeds
};
SweepNoise measureNoise(const std::vector<SweepRender>& seeds, uvec2 dims);

/// One transformed copy against the ×1 render of the same seed, with the sweep's bounds.
struct SweepComparison {
    double meanRatio = 0, meanDifferenceSE = 0; ///< difference of image means in SEs of a difference
    double relMSE = 0, relMSERatio = 0;         ///< relMSE and its ratio to the seed-to-seed relMSE
    double raysRatio = 0, hitRateRatio = 0, meanLevelRatio = 0;
};
SweepComparison compareSweep(const SweepRender& copy, const SweepRender& unit, const SweepNoise& noise, uvec2 dims);

/// One copy of the scene: scaled by `scale` about the origin, then moved by `sceneSizes` scene
/// sizes along a fixed oblique direction (so no coordinate stays near 0).
struct SweepCopy {
    std::string label;
    float scale = 1.0f;
    float sceneSizes = 0.0f;
};
/// The copies the CI sweep asserts on: ×0.001, ×0.01, ×0.03, ×100, ×1000 and 10² scene sizes away.
std::vector<SweepCopy> ciSweepCopies();

struct SweepRow {
    SweepCopy copy;
    SweepRender render;
    SweepComparison comparison;
    std::string error; ///< the message, when the copy could not be loaded or rendered (nothing else is set)
};
struct SweepResult {
    SweepNoise noise;
    SweepRender unit;           ///< ×1, the first seed's render (every copy renders with that seed)
    std::vector<SweepRow> rows;
};
/// Renders ×1 with `seeds` seeds (1, 2, ...) for the noise, then every copy with seed 1, each
/// compared with ×1's seed-1 render.
SweepResult runSweep(const std::shared_ptr<Device>& device, RenderContext& ctx, const SceneData& data,
                     SweepPipeline pipeline, const SweepSettings& settings, const std::vector<SweepCopy>& copies,
                     uint32_t seeds);
/// The row as docs/DESIGN-NOTES.md's sweep table prints it (markdown).
std::string formatSweepRow(SweepPipeline pipeline, const SweepRow& row);
std::string sweepTableHeader();

} // namespace viscache::test
