// Scale-free numerics: CornellBox (point lights and emissive quads) scaled by 0.001 ... 1000 and
// moved 10² scene sizes from the origin must render the ×1 image with every lighting pipeline,
// up to the noise between seeds, which the test measures at ×1 (six seeds). The cache's images
// are not bit-reproducible (the order of its CASes varies), so bounds come from that noise:
//   - image mean within 3 standard errors of a difference of two renders;
//   - relMSE (4×4 box-filtered) at most twice the relMSE between two seeds at ×1;
//   - shadow rays per pixel and the cache's hit rate within 5 %, its mean level within 5 % or
//     3 standard errors of a difference, whichever is larger (it is noisier than 5 %);
//   - DirectLighting, deterministic for a seed, also within 0.5 % in mean.
// What it catches: any length constant in the shaders (ray offsets, shortening, cell sizes,
// distance bins, guards) that does not scale with the scene. An absolute ray offset of 2^-16
// made ×0.01 lose 42 % of an emitter-lit scene's light. `ScaleSweepBench` prints the same
// table with translations pushed until shadows break (docs/DESIGN-NOTES.md, "Scale-free numerics").
#include "Scene/SceneImporter.h"
#include "Support/GpuTest.h"
#include "Support/ScaleSweep.h"
#include <algorithm>
#include <cmath>
#include <iostream>

namespace viscache::test {
namespace {

class ScaleSweepTest : public GpuTest, public ::testing::WithParamInterface<SweepPipeline> {};

TEST_P(ScaleSweepTest, EveryScaleAndAFarTranslationRenderTheUnitImage) {
    const SweepPipeline pipeline = GetParam();
    const SceneData data = importScene(sourcePath("Scenes/CornellBox.gltf"));
    const SweepSettings settings;
    const SweepResult sweep = runSweep(device, *ctx, data, pipeline, settings, ciSweepCopies(), 6);
    ASSERT_EQ(sweep.unit.nonFinite, 0u);
    ASSERT_GT(sweep.noise.seedToSeedRelMSE, 0.0) << "seeds must differ, or the bounds mean nothing";
    std::cout << "x1: image mean " << sweep.unit.imageMean << ", SD between seeds " << sweep.noise.meanSD
              << ", seed-to-seed relMSE " << sweep.noise.seedToSeedRelMSE << ", rays/px " << sweep.unit.raysPerPixel << ", hit rate " << sweep.unit.hitRate << " (SD "
              << sweep.noise.hitRateSD << "), mean level " << sweep.unit.meanLevel << " (SD " << sweep.noise.meanLevelSD << ")"
              << "\n" << sweepTableHeader() << "\n";
    for (const SweepRow& row : sweep.rows) {
        std::cout << formatSweepRow(pipeline, row) << "\n";
        SCOPED_TRACE(row.copy.label);
        ASSERT_EQ(row.error, "");
        const SweepComparison& c = row.comparison;
        EXPECT_EQ(row.render.nonFinite, 0u);
        EXPECT_LE(c.meanDifferenceSE, 3.0) << "mean ratio " << c.meanRatio;
        EXPECT_LE(c.relMSE, 2.0 * sweep.noise.seedToSeedRelMSE);
        EXPECT_NEAR(c.raysRatio, 1.0, 0.05);
        if (pipeline == SweepPipeline::DirectLighting) EXPECT_NEAR(c.meanRatio, 1.0, 0.005);
        if (pipeline == SweepPipeline::ReSTIRDIVisCache) {
            EXPECT_GT(sweep.unit.hitRate, 0.1) << "the cache must answer lookups for its statistics to be compared";
            EXPECT_NEAR(c.hitRateRatio, 1.0, 0.05);
            // The mean level is mostly level 0 here (about 0.08) and varies 14 % between seeds:
            // 5 % is below its noise, so its bound is the larger of 5 % and 3 SE of a difference.
            const double levelBound = std::max(0.05 * sweep.unit.meanLevel, 3.0 * std::sqrt(2.0) * sweep.noise.meanLevelSD);
            EXPECT_NEAR(row.render.meanLevel, sweep.unit.meanLevel, levelBound);
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Pipelines, ScaleSweepTest,
                         ::testing::Values(SweepPipeline::DirectLighting, SweepPipeline::ReSTIRDI,
                                           SweepPipeline::ReSTIRDIVisCache),
                         [](const ::testing::TestParamInfo<SweepPipeline>& info) {
                             switch (info.param) {
                             case SweepPipeline::DirectLighting: return std::string("DirectLighting");
                             case SweepPipeline::ReSTIRDI: return std::string("ReSTIRDI");
                             case SweepPipeline::ReSTIRDIVisCache: return std::string("ReSTIRDIVisCache");
                             }
                             return std::string("Unknown");
                         });

} // namespace
} // namespace viscache::test
