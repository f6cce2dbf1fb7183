// VisCache table throughput on the device: lookups and inserts of uniform random keys in a
// half-full table, and inserts under heavy contention (1 and 8 keys), with subgroup combining
// on and off. Drives the same test shaders as the GPU table tests (Tests/GPU/VisCacheKernels.h).
// Usage: VisCacheBench [million operations per run (default 16)] [table entries (default 2^20)]
#include "GPU/VisCacheKernels.h"
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <thread>

using namespace viscache;
using namespace viscache::test;
using namespace viscache::shader;

namespace {

/// Best of `repeats` timed runs after one untimed warm-up run of the same size (lavapipe
/// JIT-compiles a pipeline at its first dispatch; the warm-up also brings the table into the
/// state the timed runs measure).
double bestSeconds(int repeats, const std::function<void()>& run) {
    run();
    double best = 1e300;
    for (int i = 0; i < repeats; ++i) {
        auto start = std::chrono::steady_clock::now();
        run();
        best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
    return best;
}

struct Bench {
    std::shared_ptr<Device> device;
    RenderContext& ctx;
    VisCacheKernels& kernels;
    uint64_t operations;

    std::shared_ptr<VisCacheTable> makeTable(uint64_t entries, uint32_t flags) {
        auto table = VisCacheTable::create(device, entries);
        table->setParams(syntheticTableParams(table->bucketCount(), flags, 1024, 16));
        return table;
    }

    double inserts(VisCacheTable& table, const SyntheticRun& run) {
        return bestSeconds(2, [&] {
            ctx.begin();
            kernels.recordInserts(ctx, table, run);
            ctx.submit();
        });
    }

    double lookups(VisCacheTable& table, const SyntheticRun& run, std::shared_ptr<Buffer> results) {
        return bestSeconds(2, [&] {
            ctx.begin();
            kernels.recordLookups(ctx, table, run, results);
            ctx.submit();
        });
    }

    /// One result line; for inserts also the CAS retries and dropped samples per insert of all
    /// runs on this table so far.
    void print(const char* what, const char* keys, const char* combining, double seconds, VisCacheTable& table) {
        std::printf("%-8s %-28s %-9s %10.2f M/s   (%.3f s per %.1fM", what, keys, combining, double(operations) / seconds * 1e-6,
                    seconds, double(operations) * 1e-6);
        VisCacheCounters c = table.readCounters();
        double samples = double(c[kStatSamplesLanded] + c[kStatSamplesDropped]);
        if (std::string(what) == "insert" && samples > 0)
            std::printf("; CAS retries %.3f, dropped %.4f per sample", double(c[kStatCasRetries]) / samples,
                        double(c[kStatSamplesDropped]) / samples);
        std::printf(")\n");
    }
};

} // namespace

int main(int argc, char** argv) {
    double millions = argc > 1 ? std::strtod(argv[1], nullptr) : 16.0;
    uint64_t tableEntries = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : (1ull << 20);
    if (!(millions > 0.0) || tableEntries < kBucketSize) {
        std::fprintf(stderr, "usage: VisCacheBench [million operations per run > 0] [table entries >= %u]\n", kBucketSize);
        return 2;
    }
    try {
        auto device = Device::create();
        RenderContext ctx(device);
        VisCacheKernels kernels(device);
        Bench bench{device, ctx, kernels, uint64_t(millions * 1e6)};
        std::printf("device: %s (subgroup size %u), %u host threads, validation layer %s\n", device->name().c_str(),
                    device->subgroupSize(), std::max(1u, std::thread::hardware_concurrency()),
                    device->validationEnabled() ? "ON (timings include it)" : "off");
        std::printf("entry: %zu bytes; bucket: %u entries = %zu bytes (one cache line, scanned whole)\n", sizeof(uint64_t),
                    kBucketSize, kBucketSize * sizeof(uint64_t));
        std::printf("%.1fM operations per run, best of 2 after a warm-up run\n\n", millions);
        std::printf("%-8s %-28s %-9s %14s\n", "op", "keys", "combining", "throughput");

        auto results = Buffer::create(device, VisCacheKernels::kThreadsPerDispatch * sizeof(uint64_t));

        // Uniform random keys: a table half full of distinct keys, then lookups (all hits) and
        // inserts (updates of those keys) drawn uniformly among them.
        for (bool combine : {false, true}) {
            auto table = bench.makeTable(tableEntries, kDefaultFlags & ~(combine ? 0u : kFlagSubgroupCombine));
            SyntheticRun fill;
            fill.keyCount = uint32_t(table->entryCount() / 2);
            fill.threads = fill.keyCount;
            fill.salt = 11;
            ctx.begin();
            kernels.recordInserts(ctx, *table, fill);
            ctx.submit();
            VisCacheTableScan scan = scanTable(table->readEntries());
            char keys[64];
            std::snprintf(keys, sizeof(keys), "uniform of %u (load %.2f)", fill.keyCount, scan.occupancy);
            SyntheticRun random;
            random.threads = bench.operations;
            random.keyCount = fill.keyCount;
            random.randomKeys = true;
            random.salt = fill.salt;
            if (!combine) bench.print("lookup", keys, "-", bench.lookups(*table, random, results), *table);
            ctx.begin();
            table->clearCounters(ctx);
            ctx.submit();
            bench.print("insert", keys, combine ? "on" : "off", bench.inserts(*table, random), *table);
        }

        // Heavy contention: every thread updates one of 1 or 8 keys (t mod K).
        for (uint32_t keyCount : {1u, 8u}) {
            for (bool combine : {false, true}) {
                auto table = bench.makeTable(tableEntries, kDefaultFlags & ~(combine ? 0u : kFlagSubgroupCombine));
                SyntheticRun run;
                run.threads = bench.operations;
                run.keyCount = keyCount;
                run.salt = 13;
                char keys[64];
                std::snprintf(keys, sizeof(keys), "%u (t mod %u)", keyCount, keyCount);
                double insertSeconds = bench.inserts(*table, run);
                bench.print("insert", keys, combine ? "on" : "off", insertSeconds, *table);
                if (!combine) bench.print("lookup", keys, "-", bench.lookups(*table, run, results), *table);
            }
        }
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "VisCacheBench: %s\n", e.what());
        return 1;
    }
}
