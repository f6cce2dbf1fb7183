// The scale and translation sweep of docs/DESIGN-NOTES.md ("Scale-free numerics"): for each lighting
// pipeline, a scene rendered scaled by 1e-18 ... 1e18 and moved 10^2 ... 10^6 scene sizes from
// the origin, each copy against the x1 render of the same seed, with the noise between seeds at
// x1 beside it (Tests/GPU/ScaleSweepTests.cpp asserts on the CI subset). Prints markdown rows.
//
//   build/release/bin/ScaleSweepBench [scene.gltf ...]    (default: Scenes/CornellBox.gltf)
#include "Core/Device.h"
#include "Core/Error.h"
#include "Core/RenderContext.h"
#include "Scene/SceneImporter.h"
#include "Support/ScaleSweep.h"
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using namespace viscache;
using namespace viscache::test;

int main(int argc, char** argv) {
    std::vector<std::string> scenes;
    for (int i = 1; i < argc; ++i) scenes.push_back(argv[i]);
    if (scenes.empty()) scenes.push_back(std::string(VISCACHE_SOURCE_DIR) + "/Scenes/CornellBox.gltf");
    std::vector<SweepCopy> copies = ciSweepCopies();
    // Beyond CI's range: where float itself runs out (lengths squared and areas underflow
    // below about 1e-19, overflow above about 1e19).
    for (float scale : {1e-6f, 1e-12f, 1e-18f, 1e6f, 1e12f, 1e18f}) {
        char label[32];
        std::snprintf(label, sizeof(label), "x1e%d", int(std::lround(std::log10(scale))));
        copies.push_back({label, scale, 0});
    }
    for (float sizes : {1e3f, 1e4f, 1e5f, 1e6f}) {
        char label[32];
        std::snprintf(label, sizeof(label), "+1e%d sizes", int(std::log10(sizes) + 0.5f));
        copies.push_back({label, 1.0f, sizes});
    }
    try {
        auto device = Device::create();
        RenderContext ctx(device);
        const SweepSettings settings;
        for (const std::string& path : scenes) {
            const SceneData data = importScene(path);
            std::printf("scene %s: size %.4g (bounding-box diagonal), %ux%u, %u frames, 6 seeds at x1\n", path.c_str(),
                        sceneSize(data), settings.dims.x, settings.dims.y, settings.frames);
            std::printf("%s\n", sweepTableHeader().c_str());
            for (SweepPipeline pipeline :
                 {SweepPipeline::DirectLighting, SweepPipeline::ReSTIRDI, SweepPipeline::ReSTIRDIVisCache}) {
                const SweepResult sweep = runSweep(device, ctx, data, pipeline, settings, copies, 6);
                std::printf("| %s | x1, 6 seeds | mean %.4f, SD %.4f | | seed-to-seed %.3g | | %.4f rays/px | %.3f | %.3f |\n",
                            toString(pipeline), sweep.unit.imageMean, sweep.noise.meanSD, sweep.noise.seedToSeedRelMSE,
                            sweep.unit.raysPerPixel, sweep.unit.hitRate, sweep.unit.meanLevel);
                for (const SweepRow& row : sweep.rows) std::printf("%s\n", formatSweepRow(pipeline, row).c_str());
                std::fflush(stdout);
            }
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "ScaleSweepBench: %s\n", e.what());
        return 1;
    }
    return 0;
}
