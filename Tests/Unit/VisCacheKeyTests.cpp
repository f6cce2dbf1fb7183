// VisCache keys and their hashes (Shaders/VisCache/Key.glsl, Hash.glsl): what a visibility
// query is cached under. Every field must separate keys, the hashes must spread them, scaled
// scenes must produce the same keys, and no input — NaN, Inf, denormal, huge or tiny — may
// produce an index outside the table.
#include "VisCache/VisCacheConfig.h"
#include "VisCache/VisCacheShared.h"
#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <tuple>
#include <vector>

namespace viscache::test {
namespace {

using namespace viscache::shader;

const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();
const float kDenormal = std::numeric_limits<float>::denorm_min() * 1000.0f;

VisCacheParams makeParams(const VisCacheConfig& config = {}, const VisCacheView& view = {}, uint bucketCount = 1u << 16) {
    return makeShaderParams(config, view, bucketCount, 1u, 0u);
}

VisCacheQuery surfaceQuery(vec3 pos, vec3 normal, vec3 dir, float distance) {
    VisCacheQuery q{};
    q.posW = pos;
    q.normalW = normal;
    q.dirW = dir;
    q.distance = distance;
    q.posB = vec3(0.0f);
    q.mode = kModePosNormDirDist;
    return q;
}

VisCacheQuery pairQuery(vec3 a, vec3 b) {
    VisCacheQuery q{};
    q.posW = a;
    q.normalW = vec3(0.0f, 0.0f, 1.0f);
    q.dirW = vec3(0.0f, 0.0f, 1.0f);
    q.distance = 1.0f;
    q.posB = b;
    q.mode = kModePosPos;
    return q;
}

bool sameKey(const VisCacheKey& a, const VisCacheKey& b) { return a.lo == b.lo && a.hi == b.hi; }

std::tuple<uint, uint, uint, uint, uint, uint, uint, uint> keyWords(const VisCacheKey& k) {
    return {k.lo.x, k.lo.y, k.lo.z, k.lo.w, k.hi.x, k.hi.y, k.hi.z, k.hi.w};
}

vec3 randomUnit(std::mt19937& rng) {
    std::normal_distribution<float> g;
    for (;;) {
        vec3 v(g(rng), g(rng), g(rng));
        float l2 = dot(v, v);
        if (l2 > 1e-6f) return v / std::sqrt(l2);
    }
}

/// Inverse of the octahedral map: the unit vector at the centre of bin `bin` of res × res.
vec3 octahedralBinCentre(uint bin, uint res) {
    float u = (float(bin % res) + 0.5f) / float(res) * 2.0f - 1.0f;
    float v = (float(bin / res) + 0.5f) / float(res) * 2.0f - 1.0f;
    vec3 n(u, v, 1.0f - std::abs(u) - std::abs(v));
    if (n.z < 0.0f) {
        float x = (1.0f - std::abs(v)) * (u >= 0.0f ? 1.0f : -1.0f);
        float y = (1.0f - std::abs(u)) * (v >= 0.0f ? 1.0f : -1.0f);
        n.x = x;
        n.y = y;
    }
    return glm::normalize(n);
}

/// How many pairs among `keys` share a key, a fingerprint or a bucket.
struct PairCounts {
    uint64_t pairs = 0, sameKey = 0, sameFingerprint = 0, sameBucket = 0;
    void add(const PairCounts& o) {
        pairs += o.pairs;
        sameKey += o.sameKey;
        sameFingerprint += o.sameFingerprint;
        sameBucket += o.sameBucket;
    }
};

uint64_t equalPairs(std::vector<uint64_t> values) {
    std::sort(values.begin(), values.end());
    uint64_t pairs = 0;
    for (size_t i = 0, j; i < values.size(); i = j) {
        for (j = i; j < values.size() && values[j] == values[i]; ++j) {}
        pairs += uint64_t(j - i) * (j - i - 1) / 2;
    }
    return pairs;
}

PairCounts countPairs(const std::vector<VisCacheKey>& keys, const VisCacheParams& p) {
    PairCounts c;
    c.pairs = uint64_t(keys.size()) * (keys.size() - 1) / 2;
    std::vector<std::tuple<uint, uint, uint, uint, uint, uint, uint, uint>> words;
    std::vector<uint64_t> fingerprints, buckets;
    for (const VisCacheKey& k : keys) {
        words.push_back(keyWords(k));
        VisCacheSlot s = slotOfKey(k, p);
        fingerprints.push_back(s.fingerprint);
        buckets.push_back(s.bucket);
    }
    std::sort(words.begin(), words.end());
    for (size_t i = 0, j; i < words.size(); i = j) {
        for (j = i; j < words.size() && words[j] == words[i]; ++j) {}
        c.sameKey += uint64_t(j - i) * (j - i - 1) / 2;
    }
    c.sameFingerprint = equalPairs(fingerprints);
    c.sameBucket = equalPairs(buckets);
    return c;
}

/// Distinct keys must never alias; their fingerprints and buckets collide only by chance:
/// pairs·2^-32 expected fingerprint collisions (at most 2 allowed: for the largest family here,
/// 32M pairs, a false failure has probability < 1e-7) and pairs/bucketCount expected bucket
/// collisions (a Poisson bound at about 6 sigma).
void expectDistinct(const PairCounts& c, const VisCacheParams& p, const char* family) {
    double expectedBuckets = double(c.pairs) / p.bucketCount;
    EXPECT_EQ(c.sameKey, 0u) << family << ": distinct queries share a key";
    EXPECT_LE(c.sameFingerprint, 2u) << family << ": " << c.pairs << " pairs";
    EXPECT_LE(double(c.sameBucket), expectedBuckets + 6.0 * std::sqrt(expectedBuckets) + 6.0)
        << family << ": " << c.pairs << " pairs, " << expectedBuckets << " expected";
}

TEST(VisCacheKey, PosPosPairsAreOrdered) {
    VisCacheParams p = makeParams();
    std::mt19937 rng(21);
    std::uniform_real_distribution<float> u(-10.0f, 10.0f);
    int checked = 0;
    for (int i = 0; i < 10000; ++i) {
        vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
        for (uint level = 0; level < p.levelCount; ++level) {
            VisCacheKey ab = makeKey(pairQuery(a, b), level, p, vec3(0.5f));
            VisCacheKey ba = makeKey(pairQuery(b, a), level, p, vec3(0.5f));
            if (ab.lo.y == ab.hi.x && ab.lo.z == ab.hi.y && ab.lo.w == ab.hi.z) continue; // one cell: (A,A)
            ASSERT_FALSE(sameKey(ab, ba)) << "(A,B) aliases (B,A)";
            ASSERT_NE(slotOfKey(ab, p).fingerprint, slotOfKey(ba, p).fingerprint);
            ++checked;
        }
    }
    EXPECT_GT(checked, 30000);
}

TEST(VisCacheKey, DistinctCellsGiveDistinctKeys) {
    VisCacheConfig c;
    c.flags = 0; // fixed cell size (no distance LOD), unjittered: cell (i,j,k) holds its centre
    VisCacheParams p = makeParams(c);
    for (uint level : {0u, 3u}) {
        float size = makeKeyFrame(surfaceQuery(vec3(0.0f), vec3(0, 0, 1), vec3(0, 0, 1), 1.0f), level, p, vec3(0.5f)).cellSize;
        std::vector<VisCacheKey> surface, pairs;
        for (int i = -10; i < 10; ++i)
            for (int j = -10; j < 10; ++j)
                for (int k = -10; k < 10; ++k) {
                    vec3 centre = (vec3(float(i), float(j), float(k)) + 0.5f) * size;
                    VisCacheKey key = makeKey(surfaceQuery(centre, vec3(0, 0, 1), vec3(0, 1, 0), 1.0f), level, p, vec3(0.5f));
                    ASSERT_EQ(int(key.lo.y), i);
                    ASSERT_EQ(int(key.lo.z), j);
                    ASSERT_EQ(int(key.lo.w), k);
                    surface.push_back(key);
                    pairs.push_back(makeKey(pairQuery(vec3(0.5f * size), centre), level, p, vec3(0.5f)));
                }
        expectDistinct(countPairs(surface, p), p, "PosNormDirDist cells");
        expectDistinct(countPairs(pairs, p), p, "PosPos endpoint-B cells");
    }
}

TEST(VisCacheKey, DistinctLevelsGiveDistinctKeys) {
    VisCacheConfig c;
    c.levels = kMaxLevels;
    VisCacheParams p = makeParams(c);
    std::mt19937 rng(22);
    std::uniform_real_distribution<float> u(-10.0f, 10.0f);
    PairCounts total;
    for (int i = 0; i < 2000; ++i) {
        vec3 pos(u(rng), u(rng), u(rng));
        VisCacheQuery queries[2] = {surfaceQuery(pos, randomUnit(rng), randomUnit(rng), std::abs(u(rng))),
                                    pairQuery(pos, vec3(u(rng), u(rng), u(rng)))};
        for (const VisCacheQuery& q : queries) {
            std::vector<VisCacheKey> keys;
            for (uint level = 0; level < kMaxLevels; ++level) keys.push_back(makeKey(q, level, p, vec3(0.5f)));
            total.add(countPairs(keys, p));
        }
    }
    expectDistinct(total, p, "levels");
}

TEST(VisCacheKey, DistinctModesGiveDistinctKeys) {
    // Both modes share one table: a PosPos key must never alias a PosNormDirDist key, even
    // when every other word could coincide.
    VisCacheParams p = makeParams();
    std::mt19937 rng(23);
    std::uniform_real_distribution<float> u(-10.0f, 10.0f);
    PairCounts total;
    for (int i = 0; i < 5000; ++i) {
        vec3 pos(u(rng), u(rng), u(rng));
        for (uint level = 0; level < p.levelCount; ++level) {
            VisCacheKey surface = makeKey(surfaceQuery(pos, vec3(0, 0, 1), vec3(0, 0, 1), 0.0f), level, p, vec3(0.5f));
            VisCacheKey pair = makeKey(pairQuery(pos, pos), level, p, vec3(0.5f));
            ASSERT_NE(surface.lo.x & 3u, pair.lo.x & 3u) << "the mode bits differ";
            total.add(countPairs({surface, pair}, p));
        }
    }
    expectDistinct(total, p, "modes");
}

TEST(VisCacheKey, DistinctNormalBinsGiveDistinctKeys) {
    VisCacheConfig c;
    c.normalResolution = 16; // the largest: 256 bins, the full 8 bits of the header field
    VisCacheParams p = makeParams(c);
    std::vector<VisCacheKey> keys;
    for (uint bin = 0; bin < 256; ++bin) {
        vec3 n = octahedralBinCentre(bin, 16);
        ASSERT_EQ(octahedralBin(n, 16), bin) << "the bin centre maps back to its bin";
        keys.push_back(makeKey(surfaceQuery(vec3(1.0f), n, vec3(0, 0, 1), 1.0f), 0, p, vec3(0.5f)));
    }
    expectDistinct(countPairs(keys, p), p, "normal bins");
}

TEST(VisCacheKey, DistinctDirectionBinsGiveDistinctKeys) {
    VisCacheConfig c;
    c.dirResolution = 64; // level 0: 64², the finest levels clamp at 256² bins
    VisCacheParams p = makeParams(c);
    for (uint level : {0u, 2u}) {
        uint res = directionResolution(level, p);
        ASSERT_EQ(res, 64u << level);
        std::vector<VisCacheKey> keys;
        for (uint bin = 0; bin < res * res; bin += (level == 0 ? 1u : 7u)) {
            vec3 d = octahedralBinCentre(bin, res);
            ASSERT_EQ(octahedralBin(d, res), bin);
            keys.push_back(makeKey(surfaceQuery(vec3(1.0f), vec3(0, 0, 1), d, 1.0f), level, p, vec3(0.5f)));
        }
        expectDistinct(countPairs(keys, p), p, "direction bins");
    }
}

TEST(VisCacheKey, DistinctDistanceBinsGiveDistinctKeys) {
    VisCacheParams p = makeParams();
    VisCacheQuery q = surfaceQuery(vec3(1.0f), vec3(0, 0, 1), vec3(0, 0, 1), 1.0f);
    for (uint level = 0; level < p.levelCount; ++level) {
        KeyFrame f = makeKeyFrame(q, level, p, vec3(0.5f));
        std::vector<VisCacheKey> keys;
        for (uint bin = 0; bin <= kInfiniteDistanceBin; ++bin) {
            float d = kInf;
            if (bin < kDistanceBinCount) {
                vec2 r = distanceBinRange(bin, f.cellSize, p);
                d = bin == 0 ? 0.5f * r.y : bin == kDistanceBinCount - 1 ? 2.0f * r.x : std::sqrt(r.x * r.y);
            }
            q.distance = d;
            ASSERT_EQ(distanceBin(d, f.cellSize, p), bin);
            VisCacheKey k = makeKey(q, level, p, vec3(0.5f));
            ASSERT_TRUE(sameKey(k, withDistanceBin(f.key, bin)));
            keys.push_back(k);
        }
        expectDistinct(countPairs(keys, p), p, "distance bins");
    }
}

/// A random scene of N queries (surface and point-pair) around a camera, at scale 1.
struct SceneQueries {
    std::vector<VisCacheQuery> queries;
    std::vector<vec3> jitters;
    VisCacheView view;
};

SceneQueries makeSceneQueries(size_t n, uint32_t seed) {
    SceneQueries s;
    s.view.cameraPosW = vec3(3.0f, 5.0f, 40.0f);
    s.view.referenceDistance = 20.0f;
    s.view.heightPixels = 720;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> box(-20.0f, 20.0f), unit(0.0f, 1.0f), logDist(-8.0f, 8.0f);
    for (size_t i = 0; i < n; ++i) {
        vec3 pos(box(rng), box(rng), box(rng));
        VisCacheQuery q;
        if (i % 4 == 3) {
            q = pairQuery(pos, vec3(box(rng), box(rng), box(rng)));
        } else {
            float d = i % 16 == 0 ? kInf : std::exp2(logDist(rng));
            q = surfaceQuery(pos, randomUnit(rng), randomUnit(rng), d);
        }
        s.queries.push_back(q);
        s.jitters.push_back(vec3(unit(rng), unit(rng), unit(rng)));
    }
    return s;
}

VisCacheQuery scaled(VisCacheQuery q, float s) {
    q.posW *= s;
    q.posB *= s;
    q.distance *= s; // inf stays inf
    return q;
}

bool nearInteger(double v) { return std::abs(v - std::round(v)) <= 1e-5 * std::max(1.0, std::abs(v)); }

/// Whether query q (at scale 1) lies within float rounding of a quantization boundary of
/// `level`: a cell face, a distance-LOD octave or a distance-bin edge, in double precision.
bool nearQuantizationBoundary(const VisCacheQuery& q, uint level, const VisCacheParams& p, vec3 jitter) {
    vec3 j = (p.flags & kFlagJitter) != 0u ? jitter : vec3(0.5f);
    glm::dvec3 toCamera = glm::dvec3(q.posW) - glm::dvec3(p.cameraPosW);
    double lodExact = std::log2(glm::length(toCamera) / p.referenceDistance);
    if (nearInteger(lodExact)) return true;
    double size = cellSize(level, distanceLod(q.posW, p), p);
    for (int a = 0; a < 3; ++a) {
        if (nearInteger(double(q.posW[a]) / size + (j[a] - 0.5))) return true;
        if (q.mode == kModePosPos && nearInteger(double(q.posB[a]) / size + (j[a] - 0.5))) return true;
    }
    if (q.mode == kModePosNormDirDist && std::isfinite(q.distance) &&
        nearInteger(std::log2(double(q.distance) / size) * p.distanceBinsPerOctave))
        return true;
    return false;
}

/// Counts the queries whose key at some level differs between the scene at scale 1 and at
/// scale s; every such query must sit on a quantization boundary.
size_t scaleMismatches(const SceneQueries& s, float scale, uint flags, size_t& unexplained) {
    VisCacheConfig c;
    c.flags = flags;
    VisCacheView v1 = s.view, vs = s.view;
    vs.cameraPosW *= scale;
    vs.referenceDistance *= scale;
    VisCacheParams p1 = makeParams(c, v1), ps = makeParams(c, vs);
    size_t mismatches = 0;
    unexplained = 0;
    for (size_t i = 0; i < s.queries.size(); ++i) {
        bool differs = false, explained = false;
        for (uint level = 0; level < p1.levelCount; ++level) {
            if (!sameKey(makeKey(s.queries[i], level, p1, s.jitters[i]), makeKey(scaled(s.queries[i], scale), level, ps, s.jitters[i]))) {
                differs = true;
                explained = explained || nearQuantizationBoundary(s.queries[i], level, p1, s.jitters[i]);
            }
        }
        mismatches += differs;
        unexplained += differs && !explained;
    }
    return mismatches;
}

TEST(VisCacheKey, ScaledScenesGiveTheSameKeys) {
    // Cell sizes come from the pixel footprint and a scene-relative reference distance, so a
    // scene scaled by s (points, camera, light distances, reference distance) has the same keys.
    // Scales that are not powers of two round differently, which flips a key only where a
    // coordinate sits within a few ulps of a quantization boundary: at most 1 query in 10^4,
    // and every flip must be such a boundary case.
    const size_t n = 200000;
    SceneQueries s = makeSceneQueries(n, 24);
    for (uint flags : {kDefaultFlags, kDefaultFlags | kFlagJitter}) {
        for (float scale : {0.01f, 1.0f, 100.0f}) {
            size_t unexplained = 0;
            size_t mismatches = scaleMismatches(s, scale, flags, unexplained);
            std::printf("[ scale x%g, %s ] %zu of %zu queries change key (%.2e)\n", scale,
                        (flags & kFlagJitter) ? "jittered" : "unjittered", mismatches, n, double(mismatches) / n);
            EXPECT_LE(double(mismatches), 1e-4 * n) << "scale " << scale;
            EXPECT_EQ(unexplained, 0u) << "key changes away from any quantization boundary, scale " << scale;
            if (scale == 1.0f) {
                EXPECT_EQ(mismatches, 0u);
            }
        }
    }
}

TEST(VisCacheKey, ScalingByAPowerOfTwoGivesBitIdenticalKeys) {
    // A power-of-two scale is exact in floating point, so not even boundary cases may differ.
    SceneQueries s = makeSceneQueries(50000, 25);
    for (float scale : {0x1p-10f, 0x1p-1f, 0x1p+3f, 0x1p+12f}) {
        size_t unexplained = 0;
        EXPECT_EQ(scaleMismatches(s, scale, kDefaultFlags | kFlagJitter, unexplained), 0u) << "scale " << scale;
    }
}

TEST(VisCacheKey, NonFiniteQueriesAreNotCacheable) {
    const vec3 good(1.0f, 2.0f, 3.0f), n(0, 0, 1);
    ASSERT_TRUE(isCacheableQuery(surfaceQuery(good, n, n, 1.0f)));
    ASSERT_TRUE(isCacheableQuery(pairQuery(good, -good)));
    for (float bad : {kNaN, kInf, -kInf}) {
        for (int axis = 0; axis < 3; ++axis) {
            vec3 v = good;
            v[axis] = bad;
            vec3 u = n;
            u[axis] = bad;
            EXPECT_FALSE(isCacheableQuery(surfaceQuery(v, n, n, 1.0f))) << "position " << bad;
            EXPECT_FALSE(isCacheableQuery(surfaceQuery(good, u, n, 1.0f))) << "normal " << bad;
            EXPECT_FALSE(isCacheableQuery(surfaceQuery(good, n, u, 1.0f))) << "direction " << bad;
            EXPECT_FALSE(isCacheableQuery(pairQuery(v, good))) << "endpoint A " << bad;
            EXPECT_FALSE(isCacheableQuery(pairQuery(good, v))) << "endpoint B " << bad;
        }
    }
    EXPECT_FALSE(isCacheableQuery(surfaceQuery(good, n, n, kNaN)));
    EXPECT_FALSE(isCacheableQuery(surfaceQuery(good, n, n, -kInf)));
    EXPECT_FALSE(isCacheableQuery(surfaceQuery(good, n, n, -1.0f)));
    EXPECT_FALSE(isCacheableQuery(surfaceQuery(good, vec3(0.0f), n, 1.0f))) << "zero normal";
    EXPECT_FALSE(isCacheableQuery(surfaceQuery(good, n, vec3(0.0f), 1.0f))) << "zero direction";
    VisCacheQuery unknownMode = surfaceQuery(good, n, n, 1.0f);
    unknownMode.mode = 3u;
    EXPECT_FALSE(isCacheableQuery(unknownMode));
}

TEST(VisCacheKey, AnInfiniteLightDistanceIsCacheable) {
    EXPECT_TRUE(isCacheableQuery(surfaceQuery(vec3(1.0f), vec3(0, 0, 1), vec3(0, 0, 1), kInf)));
    EXPECT_TRUE(isCacheableQuery(surfaceQuery(vec3(1.0f), vec3(0, 0, 1), vec3(0, 0, 1), kInfiniteDistance)));
}

/// The invariants of any key the table may see: cell coordinates clamped to ±2^30, a bucket
/// inside the table, a nonzero fingerprint, bins inside their fields.
void expectKeyInRange(const VisCacheKey& k, const VisCacheQuery& q, const VisCacheParams& p) {
    for (uint w : {k.lo.y, k.lo.z, k.lo.w}) EXPECT_LE(std::abs(int64_t(int(w))), int64_t(kMaxCellCoord));
    if (q.mode == kModePosPos)
        for (uint w : {k.hi.x, k.hi.y, k.hi.z}) EXPECT_LE(std::abs(int64_t(int(w))), int64_t(kMaxCellCoord));
    else {
        EXPECT_LE((k.lo.x >> 16u) & 63u, kInfiniteDistanceBin);
        EXPECT_LT(k.hi.x, 256u * 256u);
        EXPECT_LE(std::abs(int(k.hi.y)), kMaxLod);
    }
    VisCacheSlot s = slotOfKey(k, p);
    EXPECT_LT(s.bucket, p.bucketCount);
    EXPECT_NE(s.fingerprint, 0u);
}

TEST(VisCacheKey, DenormalPositionsAndDistancesAreCacheableAndStayInRange) {
    // Denormals are finite: a denormal position is a point next to the origin and a denormal
    // distance is a light touching the surface (bin 0). They are cached like any other query.
    VisCacheParams p = makeParams(VisCacheConfig{}, VisCacheView{}, 1000u);
    const vec3 n(0, 0, 1);
    std::vector<VisCacheQuery> queries = {
        surfaceQuery(vec3(kDenormal, -kDenormal, kDenormal), n, n, 1.0f),
        surfaceQuery(vec3(1.0f), n, n, kDenormal),
        pairQuery(vec3(kDenormal), vec3(-kDenormal)),
    };
    for (const VisCacheQuery& q : queries) {
        ASSERT_TRUE(isCacheableQuery(q));
        for (uint level = 0; level < p.levelCount; ++level) expectKeyInRange(makeKey(q, level, p, vec3(0.5f)), q, p);
    }
    EXPECT_EQ(distanceBin(kDenormal, 1.0f, p), 0u);
}

TEST(VisCacheKey, DenormalNormalsAndDirectionsAreNotCacheable) {
    // A vector whose squared length underflows has no direction to bin: such a query is traced
    // and never inserted (a normalized-then-binned zero vector would land in an arbitrary bin).
    const vec3 tiny(kDenormal, kDenormal, kDenormal), n(0, 0, 1);
    EXPECT_FALSE(isCacheableQuery(surfaceQuery(vec3(1.0f), tiny, n, 1.0f)));
    EXPECT_FALSE(isCacheableQuery(surfaceQuery(vec3(1.0f), n, tiny, 1.0f)));
    // One denormal component beside a normal one is just a nearly axis-aligned unit vector.
    VisCacheQuery q = surfaceQuery(vec3(1.0f), vec3(kDenormal, 0.0f, 1.0f), vec3(1.0f, kDenormal, 0.0f), 1.0f);
    EXPECT_TRUE(isCacheableQuery(q));
    EXPECT_EQ(octahedralBin(q.normalW, 8), octahedralBin(vec3(0, 0, 1), 8));
}

TEST(VisCacheKey, ExtremeCoordinatesGiveClampedCellsAndInRangeBuckets) {
    std::vector<VisCacheView> views(3);
    views[1].cameraPosW = vec3(1e7f, -1e7f, 1e7f);
    views[2].referenceDistance = 1e-7f;
    const float extremes[] = {1e7f, -1e7f, 1e-7f, -1e-7f, 0.0f, 3.0e38f, -3.0e38f};
    for (const VisCacheView& view : views) {
        VisCacheParams p = makeParams(VisCacheConfig{}, view, 12345u);
        for (float x : extremes)
            for (float y : extremes) {
                vec3 pos(x, y, -x);
                std::vector<VisCacheQuery> queries = {surfaceQuery(pos, vec3(0, 0, 1), vec3(1, 0, 0), 1.0f),
                                                      surfaceQuery(pos, vec3(0, 0, 1), vec3(1, 0, 0), 3.0e38f),
                                                      pairQuery(pos, vec3(y, x, y))};
                for (const VisCacheQuery& q : queries) {
                    ASSERT_TRUE(isCacheableQuery(q));
                    for (uint level = 0; level < p.levelCount; ++level) expectKeyInRange(makeKey(q, level, p, vec3(0.5f)), q, p);
                }
            }
    }
}

TEST(VisCacheKey, PointsBeyondFloatRangeFromTheCameraGetTheCoarsestDistanceLod) {
    // The squared camera distance of a point at ±3e38 overflows to +inf; the distance LOD must
    // still be the farthest one (+kMaxLod), not an undefined float-to-int conversion.
    VisCacheParams p = makeParams();
    EXPECT_EQ(distanceLod(vec3(3.0e38f, 3.0e38f, -3.0e38f), p), kMaxLod);
    EXPECT_EQ(distanceLod(vec3(1e30f, 0.0f, 0.0f), p), kMaxLod);
    EXPECT_EQ(distanceLod(vec3(p.cameraPosW), p), -kMaxLod) << "the camera's own position is the nearest LOD";
    VisCacheView tinyReference;
    tinyReference.referenceDistance = 1e-30f;
    EXPECT_EQ(distanceLod(vec3(1e10f, 0.0f, 0.0f), makeParams(VisCacheConfig{}, tinyReference)), kMaxLod);
}

TEST(VisCacheKey, DistanceZeroIsBinZeroAndInfinityIsBin63) {
    VisCacheParams p = makeParams();
    for (float size : {1e-6f, 1.0f, 1e6f}) {
        EXPECT_EQ(distanceBin(0.0f, size, p), 0u);
        EXPECT_EQ(distanceBin(-0.0f, size, p), 0u);
        EXPECT_EQ(distanceBin(kInf, size, p), kInfiniteDistanceBin);
        EXPECT_EQ(distanceBin(kInfiniteDistance, size, p), kInfiniteDistanceBin);
        EXPECT_EQ(distanceBin(std::numeric_limits<float>::max(), size, p), kInfiniteDistanceBin);
        EXPECT_EQ(distanceBin(1e37f, size, p), kDistanceBinCount - 1u) << "finite but far: the last finite bin";
    }
}

TEST(VisCacheKey, EveryDistanceLiesInItsBinsRange) {
    std::mt19937 rng(26);
    std::uniform_real_distribution<float> logUniform(-40.0f, 40.0f);
    for (uint bpo = 1; bpo <= 8; ++bpo) {
        VisCacheConfig c;
        c.distanceBinsPerOctave = bpo;
        VisCacheParams p = makeParams(c);
        for (int i = 0; i < 20000; ++i) {
            float size = std::exp2(logUniform(rng) * 0.5f);
            float d = std::exp2(logUniform(rng));
            uint bin = distanceBin(d, size, p);
            ASSERT_LT(bin, kDistanceBinCount);
            vec2 r = distanceBinRange(bin, size, p);
            ASSERT_LE(r.x, d) << "bin " << bin << " size " << size << " bpo " << bpo;
            ASSERT_LT(d, r.y) << "bin " << bin << " size " << size << " bpo " << bpo;
        }
        // The ranges tile [0, inf) without gaps or overlaps.
        EXPECT_EQ(distanceBinRange(0, 1.0f, p).x, 0.0f);
        for (uint b = 0; b + 1 < kDistanceBinCount; ++b)
            EXPECT_EQ(distanceBinRange(b, 1.0f, p).y, distanceBinRange(b + 1, 1.0f, p).x) << "bin " << b;
        EXPECT_GE(distanceBinRange(kDistanceBinCount - 1, 1.0f, p).y, kInfiniteDistance);
    }
}

TEST(VisCacheKey, OctahedralBinsStayBelowResolutionSquared) {
    std::mt19937 rng(27);
    std::vector<vec3> vectors = {vec3(1, 0, 0), vec3(-1, 0, 0), vec3(0, 1, 0), vec3(0, -1, 0), vec3(0, 0, 1),
                                 vec3(0, 0, -1), vec3(-0.0f, -0.0f, -1.0f), vec3(1, 1, 1), vec3(-1, -1, -1),
                                 vec3(1e30f, 1e30f, -1e30f), vec3(3e38f, -3e38f, 3e38f), vec3(1e-6f, 0, 0)};
    for (int i = 0; i < 100000; ++i) vectors.push_back(randomUnit(rng));
    for (uint res : {1u, 2u, 3u, 7u, 16u, 255u, 256u})
        for (const vec3& v : vectors) ASSERT_LT(octahedralBin(v, res), res * res) << "res " << res;
}

TEST(VisCacheKey, MapToRangeStaysBelowN) {
    std::mt19937 rng(28);
    for (uint n : {1u, 7u, 1u << 31, 0xffffffffu}) {
        for (uint h : {0u, 1u, 0x7fffffffu, 0x80000000u, 0xfffffffeu, 0xffffffffu}) ASSERT_LT(mapToRange(h, n), n) << n;
        for (int i = 0; i < 100000; ++i) ASSERT_LT(mapToRange(rng(), n), n) << n;
    }
    EXPECT_EQ(mapToRange(0xffffffffu, 0xffffffffu), 0xfffffffeu) << "the top of the hash range reaches the last slot";
}

/// Chi-square of bucket occupancy and fingerprint collision pairs of `keys`.
void expectUniformHash(const std::vector<VisCacheKey>& keys, const char* family) {
    const uint buckets = 1u << 16;
    VisCacheParams p = makeParams(VisCacheConfig{}, VisCacheView{}, buckets);
    std::vector<uint> occupancy(buckets, 0);
    std::vector<uint64_t> fingerprints;
    fingerprints.reserve(keys.size());
    for (const VisCacheKey& k : keys) {
        VisCacheSlot s = slotOfKey(k, p);
        ++occupancy[s.bucket];
        fingerprints.push_back(s.fingerprint);
    }
    double expected = double(keys.size()) / buckets, chi2 = 0.0;
    for (uint c : occupancy) chi2 += (c - expected) * (c - expected) / expected;
    double dof = buckets - 1.0;
    double z = (chi2 - dof) / std::sqrt(2.0 * dof);
    // Fingerprint collisions among n keys: Poisson with mean n²/2^33.
    double n = double(keys.size()), expectedCollisions = n * (n - 1) / 2.0 / 4294967296.0;
    uint64_t collisions = equalPairs(fingerprints);
    std::printf("[ %s ] chi2/dof %.4f (z %.2f), fingerprint collisions %llu (expected %.1f)\n", family, chi2 / dof, z,
                (unsigned long long)collisions, expectedCollisions);
    // Loose bounds: a sound hash sits within a few sigma; a weak one (e.g. one that folds
    // words together or ignores high bits) is off by hundreds. Fewer fingerprint collisions
    // than chance are fine (xxHash32 is a bijection of any single varying word: 0 collisions).
    EXPECT_LT(std::abs(z), 8.0) << family;
    EXPECT_LE(double(collisions), expectedCollisions + 6.0 * std::sqrt(expectedCollisions)) << family;
}

TEST(VisCacheKey, SequentialKeysSpreadUniformlyOverBuckets) {
    const uint n = 1u << 20;
    std::vector<VisCacheKey> keys(n);
    for (uint i = 0; i < n; ++i) keys[i] = {uvec4(kModePosNormDirDist, i, 0u, 0u), uvec4(0u)};
    expectUniformHash(keys, "sequential x cells");
    for (uint i = 0; i < n; ++i) keys[i] = {uvec4(kModePosNormDirDist, i & 127u, (i >> 7) & 127u, i >> 14), uvec4(0u)};
    expectUniformHash(keys, "sequential 128x128x64 cell block");
    for (uint i = 0; i < n; ++i) keys[i] = {uvec4(kModePosPos, 0u, 0u, 0u), uvec4(i & 1023u, 0u, i >> 10, 0u)};
    expectUniformHash(keys, "sequential PosPos endpoint B");
    for (uint i = 0; i < n; ++i) keys[i] = {uvec4(kModePosNormDirDist | ((i & 63u) << 16u), 5u, 5u, 5u), uvec4(i >> 6, 0u, 0u, 0u)};
    expectUniformHash(keys, "sequential direction x distance bins");
}

} // namespace
} // namespace viscache::test
