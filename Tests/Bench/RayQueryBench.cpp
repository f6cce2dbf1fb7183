// Shadow-ray throughput on the same cluttered scenes and the same rays: Vulkan ray queries on
// the device with presorted and with as-generated triangle order, and Embree 3 on the CPU.
// Usage: RayQueryBench [triangles...]   (default 10000 50000 100000)
#include "Support/EmbreeOracle.h"
#include "Support/GpuShadowRays.h"
#include "Support/RandomScene.h"
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

using namespace viscache;
using namespace viscache::test;

namespace {

/// Best of `repeats` after one warm-up run (lavapipe JIT-compiles the shader at the first
/// dispatch; Embree's first queries touch cold memory).
template <typename F> double bestMs(int repeats, F&& run) {
    run();
    double best = 1e300;
    for (int i = 0; i < repeats; ++i) {
        auto start = std::chrono::steady_clock::now();
        run();
        best = std::min(best, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    }
    return best;
}

double raysPerSecond(size_t rays, double ms) { return double(rays) / (ms * 1e-3); }

size_t countMismatches(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b, size_t n) {
    size_t m = 0;
    for (size_t i = 0; i < n; ++i) m += a[i] != b[i];
    return m;
}

} // namespace

int main(int argc, char** argv) {
    std::vector<uint32_t> sizes;
    for (int i = 1; i < argc; ++i) sizes.push_back(uint32_t(std::strtoul(argv[i], nullptr, 10)));
    if (sizes.empty()) sizes = {10000, 50000, 100000};
    try {
        auto device = Device::create();
        RenderContext ctx(device);
        unsigned cores = std::max(1u, std::thread::hardware_concurrency());
        std::printf("device: %s; host: %u hardware threads; Embree with %u query threads\n", device->name().c_str(), cores, cores);
        std::printf("%9s %8s %8s | %12s %12s %12s %12s | %10s %10s | %s\n", "triangles", "rays", "unsorted", "presorted/s",
                    "unsorted/s", "embree1/s", "embree16/s", "pre/unsort", "embree/pre", "BLAS build ms (pre, unsorted)");
        for (uint32_t size : sizes) {
            TriangleSoup scene = makeClutteredScene(size, 1234);
            const size_t rayCount = 100000;
            // Unsorted order makes every ray visit most of the BVH: far fewer rays keep it short.
            const size_t unsortedRayCount = 2000;
            std::vector<ShadowRay> rays = makeShadowRays(scene, rayCount, 5678);
            std::vector<ShadowRay> fewRays(rays.begin(), rays.begin() + unsortedRayCount);

            GpuShadowRays presorted(device, scene, true);
            presorted.setRays(rays);
            double presortedMs = bestMs(3, [&] { presorted.trace(ctx); });
            std::vector<uint8_t> gpuResult = presorted.occluded();

            GpuShadowRays unsorted(device, scene, false);
            unsorted.setRays(fewRays);
            double unsortedMs = bestMs(2, [&] { unsorted.trace(ctx); });
            std::vector<uint8_t> unsortedResult = unsorted.occluded();

            EmbreeOracle embree(scene);
            std::vector<uint8_t> embreeResult;
            double embree1Ms = bestMs(3, [&] { embreeResult = embree.occluded(rays, EmbreeQueryMode::Single, cores); });
            double embree16Ms = bestMs(3, [&] { embree.occluded(rays, EmbreeQueryMode::Packet16, cores); });

            double pre = raysPerSecond(rayCount, presortedMs), uns = raysPerSecond(unsortedRayCount, unsortedMs);
            double emb = std::max(raysPerSecond(rayCount, embree1Ms), raysPerSecond(rayCount, embree16Ms));
            std::printf("%9zu %8zu %8zu | %12.4g %12.4g %12.4g %12.4g | %10.1f %10.1f | %.1f, %.1f\n", scene.triangleCount(),
                        rayCount, unsortedRayCount, pre, uns, raysPerSecond(rayCount, embree1Ms),
                        raysPerSecond(rayCount, embree16Ms), pre / uns, emb / pre, presorted.blasBuildMs(),
                        unsorted.blasBuildMs());
            std::printf("%9s mismatches vs Embree: presorted %zu of %zu, unsorted %zu of %zu\n", "",
                        countMismatches(gpuResult, embreeResult, rayCount), rayCount,
                        countMismatches(unsortedResult, embreeResult, unsortedRayCount), unsortedRayCount);
            std::fflush(stdout);
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "RayQueryBench: %s\n", e.what());
        return 1;
    }
    return 0;
}
