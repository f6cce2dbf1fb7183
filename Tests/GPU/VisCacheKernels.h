#pragma once
// Drives Shaders/Tests/VisCache/Insert.comp and Lookup.comp on a VisCacheTable: runs of
// synthetic keys (Shaders/Tests/VisCache/SyntheticKey.glsl) for the GPU table tests and for
// VisCacheBench, and the C++ side's view of where those keys live.
#include "Core/RenderContext.h"
#include "VisCache/VisCacheConfig.h"
#include "VisCache/VisCacheShared.h"
#include "VisCache/VisCacheTable.h"
#include "Tests/VisCache/SyntheticKey.glsl"
#include <algorithm>
#include <cstdint>
#include <memory>
#include <vector>

namespace viscache::test {

/// Threads [firstThread, firstThread + threads) of a run; thread t uses key
/// shader::syntheticKeyIndex(t, keyCount, randomKeys, salt) of key set `salt`.
struct SyntheticRun {
    uint64_t firstThread = 0;
    uint64_t threads = 0;
    uint32_t keyCount = 1;
    bool randomKeys = false;
    uint32_t salt = 0;
};

class VisCacheKernels {
public:
    /// Threads per dispatch: lavapipe allows 65535 workgroups per dimension (of 64 threads).
    static constexpr uint32_t kThreadsPerDispatch = 1u << 21;

    explicit VisCacheKernels(std::shared_ptr<Device> device)
        : mDevice(device), mInsert(ComputePass::create(device, "Tests/VisCache/Insert.comp")),
          mLookup(ComputePass::create(device, "Tests/VisCache/Lookup.comp")) {}

    /// Records one sample per thread of `run` into `table` (as many dispatches as it takes).
    void recordInserts(RenderContext& ctx, const VisCacheTable& table, const SyntheticRun& run) {
        record(ctx, *mInsert, table, run);
    }

    /// Records lookups; the entry word found by thread firstThread + i of each dispatch lands
    /// in results[i], so `results` needs min(threads, kThreadsPerDispatch) words (runs longer
    /// than one dispatch overwrite earlier results: for throughput only).
    void recordLookups(RenderContext& ctx, const VisCacheTable& table, const SyntheticRun& run,
                       std::shared_ptr<Buffer> results) {
        mLookup->vars().setBuffer("LookupResults", std::move(results));
        record(ctx, *mLookup, table, run);
    }

    static uint64_t resultWords(const SyntheticRun& run) { return std::min<uint64_t>(run.threads, kThreadsPerDispatch); }

    /// The entry words lookups find for keys 0..keys-1 of key set `salt`, one thread per key
    /// (at most one dispatch), submitted and read back.
    std::vector<uint64_t> lookUpEach(RenderContext& ctx, const VisCacheTable& table, uint32_t keys, uint32_t salt) {
        SyntheticRun run;
        run.threads = keys;
        run.keyCount = keys;
        run.salt = salt;
        auto found = Buffer::create(mDevice, resultWords(run) * 8);
        ctx.begin();
        recordLookups(ctx, table, run, found);
        ctx.submit();
        return found->read<uint64_t>();
    }

private:
    static void record(RenderContext& ctx, ComputePass& pass, const VisCacheTable& table, const SyntheticRun& run) {
        auto& vars = pass.vars();
        table.bind(vars);
        vars.set("gKeyCount", run.keyCount);
        vars.set("gRandomKeys", run.randomKeys ? 1u : 0u);
        vars.set("gKeySalt", run.salt);
        for (uint64_t done = 0; done < run.threads; done += kThreadsPerDispatch) {
            uint32_t count = uint32_t(std::min<uint64_t>(kThreadsPerDispatch, run.threads - done));
            vars.set("gFirstThread", uint32_t(run.firstThread + done));
            vars.set("gThreadCount", count);
            pass.execute(ctx, count);
        }
    }

    std::shared_ptr<Device> mDevice;
    std::shared_ptr<ComputePass> mInsert;
    std::shared_ptr<ComputePass> mLookup;
};

/// The parameters of a table test: no jitter or LOD (synthetic keys do not use them), the
/// given history bound and retry budget, and `flags` as the ablation switches.
inline shader::VisCacheParams syntheticTableParams(uint32_t bucketCount, uint32_t flags, uint32_t maxHistory = 65535,
                                                   uint32_t maxCasRetries = 1024, uint32_t seed = 1) {
    VisCacheConfig config;
    config.maxHistory = maxHistory;
    config.maxCasRetries = maxCasRetries;
    config.flags = flags;
    return makeShaderParams(config, VisCacheView{}, bucketCount, seed, 0);
}

/// Where key k of key set `salt` lives under `params`.
inline shader::VisCacheSlot syntheticSlot(uint32_t k, uint32_t salt, const shader::VisCacheParams& params) {
    return shader::slotOfKey(shader::syntheticKey(k, salt), params);
}

/// The entry word of key k in a table read back from the GPU, or 0 if its bucket lacks it.
inline uint64_t findSyntheticEntry(const std::vector<uint64_t>& entries, uint32_t k, uint32_t salt,
                                   const shader::VisCacheParams& params) {
    shader::VisCacheSlot s = syntheticSlot(k, salt, params);
    for (uint32_t i = 0; i < shader::kBucketSize; ++i) {
        uint64_t e = entries[size_t(s.bucket) * shader::kBucketSize + i];
        if (e != 0 && shader::entryFingerprint(e) == s.fingerprint) return e;
    }
    return 0;
}

} // namespace viscache::test
