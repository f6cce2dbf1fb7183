// The GPU and the C++ build of the VisCache core headers must compute the same keys, slots,
// cacheability and estimator decisions, bit for bit: the CPU tests only vouch for the GPU if
// both run the same arithmetic, and a key that differs by one bit is a different cache entry.
#include "Support/GpuTest.h"
#include "VisCache/VisCacheShared.h"
#include "VisCache/VisCacheTable.h"
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

namespace viscache::test {
namespace {

using namespace shader;

/// One query as Shaders/Tests/VisCache/Agreement.comp reads it (floats as bits).
struct AgreementQuery {
    uint32_t posMode[4];
    uint32_t normalDistance[4];
    uint32_t dirLevel[4];
    uint32_t posBParams[4];
    uint32_t jitterU[4];
    uint32_t counts[4];
};
static_assert(sizeof(AgreementQuery) == 96);

/// Four uvec4 per query: key.lo, key.hi, (bucket, fingerprint, cacheable, cellSize bits),
/// (mu bits, p bits, trace | trusted << 1, distance LOD).
struct AgreementResult {
    uint32_t words[16];
};

uint32_t bits(float f) { return floatBitsToUint(f); }
float fromBits(uint32_t u) { return uintBitsToFloat(u); }

class QueryGenerator {
public:
    explicit QueryGenerator(uint64_t seed) : mRng(seed) {}

    float uniform(float lo, float hi) { return std::uniform_real_distribution<float>(lo, hi)(mRng); }
    uint32_t integer(uint32_t lo, uint32_t hi) { return std::uniform_int_distribution<uint32_t>(lo, hi)(mRng); }
    bool chance(double p) { return std::bernoulli_distribution(p)(mRng); }
    /// Log-uniform magnitude with a random sign: exercises every exponent the keys see.
    float logUniform(float lo, float hi) {
        float v = std::exp2(uniform(std::log2(lo), std::log2(hi)));
        return chance(0.5) ? -v : v;
    }
    vec3 unitVector() {
        std::normal_distribution<float> n;
        vec3 v(n(mRng), n(mRng), n(mRng));
        float len = std::sqrt(dot(v, v));
        return len > 1e-6f ? v / len : vec3(0, 0, 1);
    }
    /// A float that poisons a query: NaN, +-Inf.
    float badFloat() {
        switch (integer(0, 2)) {
        case 0: return std::numeric_limits<float>::quiet_NaN();
        case 1: return std::numeric_limits<float>::infinity();
        default: return -std::numeric_limits<float>::infinity();
        }
    }

    VisCacheParams params() {
        VisCacheParams p{};
        p.bucketCount = chance(0.2) ? integer(1, 64) : integer(1, 1u << 24);
        p.levelCount = integer(1, kMaxLevels);
        p.trustThreshold = integer(1, 64);
        p.maxHistory = integer(p.trustThreshold < 2 ? 2 : p.trustThreshold, 65535);
        p.varThreshold = chance(0.1) ? 0.0f : uniform(0.001f, 0.25f);
        p.pMin = uniform(0.001f, 1.0f);
        p.fireflyBudget = chance(0.5) ? 0.0f : std::fabs(logUniform(0.01f, 100.0f));
        p.muMin = uniform(0.01f, 1.0f);
        p.cellPixels = std::fabs(logUniform(0.25f, 64.0f));
        float fov = uniform(0.1f, 2.5f);
        p.footprintScale = 2.0f * std::tan(0.5f * fov) / float(integer(16, 4096));
        p.referenceDistance = std::fabs(logUniform(1e-3f, 1e3f));
        p.refineVariance = uniform(0.0f, 0.25f);
        vec3 cam = unitVector() * std::fabs(logUniform(1e-3f, 1e4f)) * p.referenceDistance;
        p.cameraPosW = vec4(cam, 0.0f);
        p.dirResolution = integer(1, 64);
        p.normalResolution = integer(1, 16);
        p.distanceBinsPerOctave = integer(1, 8);
        p.flags = kDefaultFlags & ~(kFlagJitter | kFlagDistanceLod);
        if (chance(0.5)) p.flags |= kFlagJitter;
        if (chance(0.8)) p.flags |= kFlagDistanceLod;
        p.maxMonotoneBins = integer(0, 8);
        p.maxCasRetries = 16;
        p.seed = integer(0, 0xffffffffu);
        p.frameIndex = integer(0, 1000);
        return p;
    }

    AgreementQuery query(const std::vector<VisCacheParams>& paramSets) {
        AgreementQuery a{};
        uint32_t paramIndex = integer(0, uint32_t(paramSets.size() - 1));
        const VisCacheParams& p = paramSets[paramIndex];
        uint32_t mode = chance(0.5) ? kModePosNormDirDist : kModePosPos;
        if (chance(0.01)) mode = integer(0, 3); // invalid modes must be uncacheable
        vec3 cam(p.cameraPosW.x, p.cameraPosW.y, p.cameraPosW.z);
        // Distances from the camera span the whole LOD range and beyond (clamped coordinates,
        // overflowing squared distances).
        float scale = chance(0.02) ? std::fabs(logUniform(1e10f, 1e37f)) : std::fabs(logUniform(1e-6f, 1e6f)) * p.referenceDistance;
        vec3 pos = cam + unitVector() * scale;
        if (chance(0.01)) pos = cam; // distance 0 to the camera
        vec3 normal = unitVector();
        vec3 dir = unitVector();
        if (chance(0.01)) dir = vec3(0.0f, 0.0f, chance(0.5) ? 1.0f : -1.0f); // octahedral seams
        float distance;
        switch (integer(0, 9)) {
        case 0: distance = std::numeric_limits<float>::infinity(); break;
        case 1: distance = kInfiniteDistance; break;
        case 2: distance = 0.0f; break;
        case 3: distance = std::fabs(logUniform(1e-30f, 3e38f)); break;
        default: distance = std::fabs(logUniform(1e-4f, 1e4f)) * scale; break;
        }
        vec3 posB = pos + unitVector() * std::fabs(logUniform(1e-3f, 1e3f)) * scale;
        vec3 jitter(uniform(0, 1), uniform(0, 1), uniform(0, 1));
        // A few poisoned queries: each must come out uncacheable on both sides.
        if (chance(0.02)) {
            switch (integer(0, 4)) {
            case 0: pos[integer(0, 2)] = badFloat(); break;
            case 1: normal[integer(0, 2)] = badFloat(); break;
            case 2: dir[integer(0, 2)] = badFloat(); break;
            case 3: posB[integer(0, 2)] = badFloat(); break;
            default: distance = chance(0.5) ? std::numeric_limits<float>::quiet_NaN() : -1.0f; break;
            }
        }
        uint32_t level = chance(0.05) ? integer(0, kMaxLevels - 1) : integer(0, p.levelCount - 1);
        uint32_t total = chance(0.1) ? 0u : integer(0, chance(0.5) ? 64u : 65535u);
        uint32_t visible = chance(0.05) ? integer(0, 65535) : (total ? integer(0, total) : 0u);
        float contribution = chance(0.05) ? (chance(0.5) ? badFloat() : -1.0f) : std::fabs(logUniform(1e-4f, 1e4f));
        float u = chance(0.01) ? badFloat() : uniform(0.0f, 1.0f);

        a.posMode[0] = bits(pos.x); a.posMode[1] = bits(pos.y); a.posMode[2] = bits(pos.z); a.posMode[3] = mode;
        a.normalDistance[0] = bits(normal.x); a.normalDistance[1] = bits(normal.y); a.normalDistance[2] = bits(normal.z);
        a.normalDistance[3] = bits(distance);
        a.dirLevel[0] = bits(dir.x); a.dirLevel[1] = bits(dir.y); a.dirLevel[2] = bits(dir.z); a.dirLevel[3] = level;
        a.posBParams[0] = bits(posB.x); a.posBParams[1] = bits(posB.y); a.posBParams[2] = bits(posB.z); a.posBParams[3] = paramIndex;
        a.jitterU[0] = bits(jitter.x); a.jitterU[1] = bits(jitter.y); a.jitterU[2] = bits(jitter.z); a.jitterU[3] = bits(u);
        a.counts[0] = visible; a.counts[1] = total; a.counts[2] = bits(contribution);
        return a;
    }

private:
    std::mt19937_64 mRng;
};

/// The C++ build of what Agreement.comp computes.
AgreementResult computeOnCpu(const AgreementQuery& a, const VisCacheParams& p) {
    VisCacheQuery q;
    q.posW = vec3(fromBits(a.posMode[0]), fromBits(a.posMode[1]), fromBits(a.posMode[2]));
    q.mode = a.posMode[3];
    q.normalW = vec3(fromBits(a.normalDistance[0]), fromBits(a.normalDistance[1]), fromBits(a.normalDistance[2]));
    q.distance = fromBits(a.normalDistance[3]);
    q.dirW = vec3(fromBits(a.dirLevel[0]), fromBits(a.dirLevel[1]), fromBits(a.dirLevel[2]));
    q.posB = vec3(fromBits(a.posBParams[0]), fromBits(a.posBParams[1]), fromBits(a.posBParams[2]));
    vec3 jitter(fromBits(a.jitterU[0]), fromBits(a.jitterU[1]), fromBits(a.jitterU[2]));
    uint level = a.dirLevel[3];
    bool cacheable = isCacheableQuery(q);
    KeyFrame f = makeKeyFrame(q, level, p, jitter);
    VisCacheKey key = makeKey(q, level, p, jitter);
    VisCacheSlot slot = slotOfKey(key, p);
    VisCacheDecision d = visCacheDecide(a.counts[0], a.counts[1], fromBits(a.counts[2]), fromBits(a.jitterU[3]), p);
    AgreementResult r{};
    for (int i = 0; i < 4; ++i) {
        r.words[i] = key.lo[i];
        r.words[4 + i] = key.hi[i];
    }
    r.words[8] = slot.bucket;
    r.words[9] = slot.fingerprint;
    r.words[10] = cacheable ? 1u : 0u;
    r.words[11] = bits(f.cellSize);
    r.words[12] = bits(d.mu);
    r.words[13] = bits(d.p);
    r.words[14] = (d.trace ? 1u : 0u) | (d.trusted ? 2u : 0u);
    r.words[15] = uint32_t(distanceLod(q.posW, p));
    return r;
}

const char* kWordNames[16] = {"key.lo.x", "key.lo.y", "key.lo.z", "key.lo.w", "key.hi.x", "key.hi.y", "key.hi.z", "key.hi.w",
                              "bucket", "fingerprint", "cacheable", "cellSize", "mu", "p", "trace|trusted", "distanceLod"};

class VisCacheAgreementTest : public GpuTest {};

TEST_F(VisCacheAgreementTest, GpuAndCppBuildsOfTheCoreHeadersAgreeBitForBitOnAMillionQueries) {
    const uint32_t queryCount = 1u << 20;
    QueryGenerator gen(20240611);
    std::vector<VisCacheParams> paramSets(256);
    for (auto& p : paramSets) p = gen.params();
    std::vector<AgreementQuery> queries(queryCount);
    for (auto& q : queries) q = gen.query(paramSets);

    auto pass = ComputePass::create(device, "Tests/VisCache/Agreement.comp");
    // The core's table buffers are declared by VisCacheGpu.glsl; bind a small table so every
    // variable the program reflects is bound.
    auto table = VisCacheTable::create(device, kBucketSize);
    VisCacheParams tableParams = paramSets[0];
    tableParams.bucketCount = table->bucketCount();
    table->setParams(tableParams);
    table->bind(pass->vars());
    auto queryBuffer = Buffer::createFrom(device, queries);
    auto paramBuffer = Buffer::createFrom(device, paramSets);
    auto resultBuffer = Buffer::create(device, uint64_t(queryCount) * sizeof(AgreementResult));
    pass->vars().setBuffer("AgreementQueries", queryBuffer);
    pass->vars().setBuffer("AgreementParamSets", paramBuffer);
    pass->vars().setBuffer("AgreementResults", resultBuffer);
    pass->vars().set("gQueryCount", queryCount);
    ctx->begin();
    pass->execute(*ctx, queryCount);
    ctx->submit();
    std::vector<AgreementResult> gpu = resultBuffer->read<AgreementResult>(queryCount);

    uint64_t compared = 0, cacheableCount = 0, mismatches = 0;
    uint64_t mismatchesPerWord[16] = {};
    for (uint32_t i = 0; i < queryCount; ++i) {
        const AgreementQuery& a = queries[i];
        AgreementResult cpu = computeOnCpu(a, paramSets[a.posBParams[3]]);
        bool cacheable = cpu.words[10] != 0;
        cacheableCount += cacheable;
        for (int w = 0; w < 16; ++w) {
            // Keys and slots of an uncacheable query are never used (it is traced and not
            // inserted) and come from NaN/Inf arithmetic: only its cacheability and the
            // estimator decision must agree.
            bool keyWord = w < 10 || w == 11 || w == 15;
            if (keyWord && !cacheable) continue;
            ++compared;
            if (cpu.words[w] == gpu[i].words[w]) continue;
            ++mismatches;
            if (mismatchesPerWord[w]++ < 3) {
                ADD_FAILURE() << "query " << i << ": " << kWordNames[w] << " gpu 0x" << std::hex << gpu[i].words[w] << " cpu 0x"
                              << cpu.words[w] << std::dec << " (mode " << a.posMode[3] << ", level " << a.dirLevel[3] << ", pos ("
                              << fromBits(a.posMode[0]) << ", " << fromBits(a.posMode[1]) << ", " << fromBits(a.posMode[2])
                              << "), distance " << fromBits(a.normalDistance[3]) << ", cellSize gpu "
                              << fromBits(gpu[i].words[11]) << " cpu " << fromBits(cpu.words[11]) << ")";
            }
        }
    }
    std::printf("[ agreement ] %u queries (%llu cacheable), %llu result words compared, %llu differ\n", queryCount,
                (unsigned long long)cacheableCount, (unsigned long long)compared, (unsigned long long)mismatches);
    for (int w = 0; w < 16; ++w)
        if (mismatchesPerWord[w]) std::printf("[ agreement ]   %s: %llu differ\n", kWordNames[w], (unsigned long long)mismatchesPerWord[w]);
    EXPECT_EQ(mismatches, 0u);
    EXPECT_GT(cacheableCount, queryCount / 2);
    EXPECT_LT(cacheableCount, queryCount);
}

} // namespace
} // namespace viscache::test
