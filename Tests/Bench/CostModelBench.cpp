// What the cache costs against what it saves, per query, on this device: the parts of a
// cache-evaluated shadow query (lookup, decision, record, statistics counting and flush) and one
// shadow ray, each timed by GPU timestamps over the same queries (Shaders/Tests/CostModel.comp,
// one pipeline per part; the baseline, loading a query and writing a word, is subtracted), on
// cluttered scenes of several sizes, with the queries in coherent order (neighbouring threads
// ask from neighbouring points in similar directions, as neighbouring pixels do) and in random
// order. The cache is the default VisCacheConfig with a table sized for a 256x256 frame, filled
// by recording these queries first (their visibility precomputed by the ray part), so lookups
// find what rendering would have put there.
// Usage: CostModelBench [triangles...]   (default 1000 100000 1000000)
#include "Core/RenderContext.h"
#include "Support/GpuShadowRays.h"
#include "Support/RandomScene.h"
#include "VisCache/VisCacheConfig.h"
#include "VisCache/VisCacheTable.h"
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <numeric>
#include <string>
#include <vector>

using namespace viscache;
using namespace viscache::test;

namespace {

enum Part : uint32_t { kBaseline = 0, kShadowRay, kLookup, kDecision, kRecord, kLookupCounted, kPartCount };

/// Interleaves the bits of three 10-bit coordinates (Morton order).
uint32_t morton3(uint32_t x, uint32_t y, uint32_t z) {
    auto spread = [](uint32_t v) {
        v &= 0x3ffu;
        v = (v | (v << 16)) & 0x030000ffu;
        v = (v | (v << 8)) & 0x0300f00fu;
        v = (v | (v << 4)) & 0x030c30c3u;
        return (v | (v << 2)) & 0x09249249u;
    };
    return spread(x) | (spread(y) << 1) | (spread(z) << 2);
}

/// The rays in coherent order: by Morton code of the origin (1/64 of the scene per cell), then
/// by direction octant, so a subgroup's queries start close together and point alike.
std::vector<ShadowRay> coherentOrder(std::vector<ShadowRay> rays, float extent) {
    auto key = [extent](const ShadowRay& r) {
        auto cell = [extent](float v) { return uint32_t(std::clamp(v / extent * 64.0f, 0.0f, 1023.0f)); };
        uint32_t octant = (r.direction.x > 0 ? 1u : 0u) | (r.direction.y > 0 ? 2u : 0u) | (r.direction.z > 0 ? 4u : 0u);
        return (uint64_t(morton3(cell(r.origin.x), cell(r.origin.y), cell(r.origin.z))) << 3) | octant;
    };
    std::stable_sort(rays.begin(), rays.end(), [&](const ShadowRay& a, const ShadowRay& b) { return key(a) < key(b); });
    return rays;
}

/// Three vec4 per query (CostModel.comp): (origin, tMax), (direction, 0), (normal, visibility).
/// The normal is the hemisphere of the direction around +y (a surface the ray leaves).
std::vector<vec4> packQueries(const std::vector<ShadowRay>& rays, const std::vector<uint32_t>& occluded) {
    std::vector<vec4> q;
    q.reserve(3 * rays.size());
    for (size_t i = 0; i < rays.size(); ++i) {
        q.push_back(vec4(rays[i].origin, rays[i].tMax));
        q.push_back(vec4(rays[i].direction, 0.0f));
        q.push_back(vec4(0.0f, rays[i].direction.y >= 0.0f ? 1.0f : -1.0f, 0.0f, occluded.empty() || !occluded[i] ? 1.0f : 0.0f));
    }
    return q;
}

class CostModel {
public:
    CostModel(std::shared_ptr<Device> device, RenderContext& ctx) : mDevice(device), mCtx(ctx) {
        for (uint32_t part = 0; part < kPartCount; ++part)
            mParts[part] = ComputePass::create(device, "Tests/CostModel.comp",
                                               {{"COST_PART", std::to_string(part)},
                                                {"VISCACHE_STATISTICS", part == kLookupCounted ? "1" : "0"}});
    }

    /// Best of `repeats` GPU times of `part` over the queries, in ms (after one warm-up run).
    double time(uint32_t part, const std::shared_ptr<Buffer>& queries, uint32_t count, const std::shared_ptr<TopLevelAS>& tlas,
                VisCacheTable& table, int repeats = 5) {
        auto& vars = mParts[part]->vars();
        vars.setBuffer("Queries", queries);
        if (!mResults || mResults->size() < VkDeviceSize(count) * 4) mResults = Buffer::create(mDevice, VkDeviceSize(count) * 4);
        vars.setBuffer("Results", mResults);
        vars.set("gQueryCount", count);
        if (vars.hasVariable("gScene")) vars.setAccelerationStructure("gScene", tlas);
        table.bind(vars);
        double best = 1e300;
        for (int r = 0; r <= repeats; ++r) {
            vars.set("gFrame", uint32_t(mFrame++));
            mCtx.begin();
            mCtx.beginTimer("part");
            mParts[part]->execute(mCtx, count);
            mCtx.endTimer("part");
            mCtx.submit();
            if (r > 0) best = std::min(best, mCtx.timing("part"));
        }
        return best;
    }

    std::vector<uint32_t> results(uint32_t count) const { return mResults->read<uint32_t>(count); }

private:
    std::shared_ptr<Device> mDevice;
    RenderContext& mCtx;
    std::shared_ptr<ComputePass> mParts[kPartCount];
    std::shared_ptr<Buffer> mResults;
    uint32_t mFrame = 0;
};

} // namespace

int main(int argc, char** argv) {
    std::vector<uint32_t> sizes;
    for (int i = 1; i < argc; ++i) sizes.push_back(uint32_t(std::strtoul(argv[i], nullptr, 10)));
    if (sizes.empty()) sizes = {1000, 100000, 1000000};
    try {
        auto device = Device::create();
        RenderContext ctx(device);
        CostModel model(device, ctx);
        const uint32_t queryCount = 1u << 16; // a 256x256 frame's final-visibility queries
        std::printf("device: %s; %u queries per part, ns per query (GPU timestamps, best of 5 after a warm-up run, "
                    "baseline subtracted)\n", device->name().c_str(), queryCount);
        std::printf("%9s %-10s | %8s %10s %8s %9s %8s %8s | %s\n", "triangles", "order", "baseline", "shadow ray", "lookup",
                    "decision", "record", "counting", "(lookup + decision) / shadow ray");
        for (uint32_t size : sizes) {
            TriangleSoup scene = makeClutteredScene(size, 1234);
            GpuShadowRays tracer(device, scene, true);
            std::vector<ShadowRay> random = makeShadowRays(scene, queryCount, 5678);
            for (bool coherent : {true, false}) {
                std::vector<ShadowRay> rays = coherent ? coherentOrder(random, scene.extent) : random;
                std::vector<uint8_t> occluded = tracer.occluded(ctx, rays);
                auto queries = Buffer::createFrom(device, packQueries(rays, std::vector<uint32_t>(occluded.begin(), occluded.end())));
                // The cache: default configuration, a camera above the scene's centre looking down
                // at 256 pixels of height, the table a 256x256 frame gets by default.
                VisCacheConfig config;
                VisCacheView view;
                view.cameraPosW = vec3(0.5f * scene.extent, 0.5f * scene.extent, 0.5f * scene.extent);
                view.referenceDistance = 0.5f * scene.extent;
                auto table = VisCacheTable::create(device, defaultEntryCount(uvec2(256, 256), config.levels));
                table->setParams(makeShaderParams(config, view, table->bucketCount(), 1, 0));
                ctx.begin();
                table->clear(ctx);
                ctx.submit();
                // Warm: four recordings of every query, so entries are trusted and refined as
                // rendering would leave them.
                for (int i = 0; i < 4; ++i) model.time(kRecord, queries, queryCount, nullptr, *table, 0);
                double ms[kPartCount];
                for (uint32_t part = 0; part < kPartCount; ++part)
                    ms[part] = model.time(part, queries, queryCount, part == kShadowRay ? tracer.tlas() : nullptr, *table);
                auto ns = [&](uint32_t part) { return (ms[part] - ms[kBaseline]) * 1e6 / queryCount; };
                double decision = ns(kDecision) - ns(kLookup), counting = ns(kLookupCounted) - ns(kLookup);
                std::printf("%9zu %-10s | %8.1f %10.1f %8.1f %9.1f %8.1f %8.1f | %.3f\n", scene.triangleCount(),
                            coherent ? "coherent" : "random", ms[kBaseline] * 1e6 / queryCount, ns(kShadowRay), ns(kLookup),
                            decision, ns(kRecord), counting, ns(kDecision) / ns(kShadowRay));
                std::fflush(stdout);
            }
        }
        std::printf("shadow ray, lookup, record: ns per query above the baseline; decision: (lookup+decision) - lookup;\n"
                    "counting: (lookup, counted and flushed) - lookup, the price of the statistics property.\n");
    } catch (const std::exception& e) {
        std::fprintf(stderr, "CostModelBench: %s\n", e.what());
        return 1;
    }
    return 0;
}
