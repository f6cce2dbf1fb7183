// Keys: what a visibility query is cached under, at one level of detail.
//
// Mode PosNormDirDist: shading-point cell (position at the level's cell size) + quantized
// normal × octahedral direction bin (finer per level) + log-distance bin (63 = infinite, for
// directional lights). Mode PosPos: two position cells. Both fit the same 8-word key, so both
// live in one table; the header word carries mode and level, so no two modes or levels alias.
//
// Cell sizes come from the pixel footprint, never from metric constants: at distance d from the
// camera a pixel covers d·footprintScale; the distance LOD k = floor(log2(d / referenceDistance))
// picks cells of cellPixels·footprintScale·referenceDistance·2^k at the finest level and twice
// that per coarser level. referenceDistance is scene-relative (it scales with the scene), so a
// scene scaled by s with its camera produces the same keys.
//
// Keys must come out bit for bit the same on every device and in the C++ build (a key one bit
// off is another entry): the arithmetic here follows the rules in Portable.glsl (float
// literals with the f suffix, VC_PRECISE intermediates, powers of two from exponent bits).
#ifndef VISCACHE_KEY_GLSL
#define VISCACHE_KEY_GLSL
#include "VisCache/Params.glsl"

VC_BEGIN_NAMESPACE

struct VisCacheKey {
    uvec4 lo;
    uvec4 hi;
};

/// One visibility query. `distance` may be +inf (or >= 3.0e38) for directional lights.
struct VisCacheQuery {
    vec3 posW;      ///< shading point (PosPos: endpoint A)
    vec3 normalW;   ///< unit surface normal (PosNormDirDist)
    vec3 dirW;      ///< unit direction toward the light (PosNormDirDist)
    float distance; ///< to the light sample (PosNormDirDist)
    vec3 posB;      ///< endpoint B (PosPos)
    uint mode;
};

const float kInfiniteDistance = 3.0e38f;
const int kMaxLod = 30;
const int kMaxCellCoord = 1073741824; // 2^30: coordinates are clamped, never wrapped
const int kDistanceBinOffset = 8;     // bins below the cell size: 8/binsPerOctave octaves

VC_FUNC bool isFiniteFloat(float x) { return !(isnan(x) || isinf(x)); }
VC_FUNC bool isFiniteVec3(vec3 v) { return isFiniteFloat(v.x) && isFiniteFloat(v.y) && isFiniteFloat(v.z); }

/// NaN/Inf anywhere (but an infinite distance) makes a query uncacheable: it is traced and not
/// inserted, so bad data can never poison the table.
VC_FUNC bool isCacheableQuery(VisCacheQuery q) {
    if (!isFiniteVec3(q.posW)) return false;
    if (q.mode == kModePosPos) return isFiniteVec3(q.posB);
    if (q.mode != kModePosNormDirDist) return false;
    if (!isFiniteVec3(q.normalW) || !isFiniteVec3(q.dirW)) return false;
    if (dot(q.normalW, q.normalW) < 1e-12f || dot(q.dirW, q.dirW) < 1e-12f) return false;
    return !isnan(q.distance) && q.distance >= 0.0f;
}

/// floor(log2(x)) of a positive float, exact, from its exponent bits (lavapipe's log2 is a
/// polynomial approximation, so a ratio just above a power of two could land on either side).
/// Subnormals give -127 (their true value is lower still; callers clamp far above), +inf 128.
VC_FUNC int floorLog2(float x) { return int((floatBitsToUint(x) >> 23u) & 0xffu) - 127; }

/// 2^e, exact, built from its exponent bits (e is clamped to the normal range [-126, 127]).
VC_FUNC float exp2Int(int e) { return uintBitsToFloat(uint(clamp(e, -126, 127) + 127) << 23u); }

/// Distance LOD: floor(log2(d / referenceDistance)), 0 when distance LOD is off. A distance
/// whose square overflows is as far as it gets (kMaxLod).
VC_FUNC int distanceLod(vec3 posW, VisCacheParams p) {
    if ((p.flags & kFlagDistanceLod) == 0u) return 0;
    VC_PRECISE vec3 toCamera = posW - vec3(p.cameraPosW.x, p.cameraPosW.y, p.cameraPosW.z);
    VC_PRECISE float squared = (toCamera.x * toCamera.x + toCamera.y * toCamera.y) + toCamera.z * toCamera.z;
    VC_PRECISE float ratio = sqrt(squared) / p.referenceDistance;
    if (!(ratio > 0.0f)) return -kMaxLod;
    return clamp(floorLog2(ratio), -kMaxLod, kMaxLod);
}

/// Cell size of `level` (0 = coarsest) at distance LOD `lod`, in world units.
VC_FUNC float cellSize(uint level, int lod, VisCacheParams p) {
    int octave = lod + int(p.levelCount) - 1 - int(level);
    VC_PRECISE float finest = p.cellPixels * p.footprintScale * p.referenceDistance;
    VC_PRECISE float size = finest * exp2Int(octave);
    // Never below the smallest normal float: a zero or subnormal size would make quantization
    // 0/0 (or lose all precision) for a scene given an absurdly small reference distance.
    return max(size, 1.17549435e-38f);
}

/// floor(x / size + jitter - 0.5), clamped to ±2^30 so huge coordinates saturate instead of
/// wrapping onto other cells.
VC_FUNC int quantizeCoordinate(float x, float size, float jitter) {
    VC_PRECISE float shift = jitter - 0.5f;
    VC_PRECISE float scaled = x / size;
    VC_PRECISE float c = floor(scaled + shift);
    c = clamp(c, -float(kMaxCellCoord), float(kMaxCellCoord));
    return int(c);
}

VC_FUNC uvec3 quantizePosition(vec3 posW, float size, vec3 jitter) {
    return uvec3(uint(quantizeCoordinate(posW.x, size, jitter.x)), uint(quantizeCoordinate(posW.y, size, jitter.y)),
                 uint(quantizeCoordinate(posW.z, size, jitter.z)));
}

/// Octahedral map of a unit vector onto [0,1]^2 (Cigolle et al. 2014).
VC_FUNC vec2 octahedralUv(vec3 v) {
    VC_PRECISE float l1 = (abs(v.x) + abs(v.y)) + abs(v.z);
    VC_PRECISE vec3 n = v / l1;
    VC_PRECISE vec2 e = vec2(n.x, n.y);
    if (n.z < 0.0f) {
        e = vec2((1.0f - abs(n.y)) * (n.x >= 0.0f ? 1.0f : -1.0f), (1.0f - abs(n.x)) * (n.y >= 0.0f ? 1.0f : -1.0f));
    }
    VC_PRECISE vec2 uv = e * 0.5f + vec2(0.5f);
    return uv;
}

/// The res × res bin of octahedral coordinates uv.
VC_FUNC uint octahedralUvBin(vec2 uv, uint res) {
    VC_PRECISE float sx = max(uv.x, 0.0f) * float(res);
    VC_PRECISE float sy = max(uv.y, 0.0f) * float(res);
    uint ix = min(uint(sx), res - 1u);
    uint iy = min(uint(sy), res - 1u);
    return ix + iy * res;
}

/// octahedralUv binned res × res.
VC_FUNC uint octahedralBin(vec3 v, uint res) { return octahedralUvBin(octahedralUv(v), res); }

VC_FUNC uint directionResolution(uint level, VisCacheParams p) { return min(p.dirResolution << level, 256u); }

/// Log-distance bin: binsPerOctave bins per doubling, relative to the level's cell size; bin 0
/// also holds everything nearer, bin 62 everything farther (but finite), 63 is infinity.
/// floor(log2(r)·bpo) = e·bpo + floor(log2(m^bpo)) for r = m·2^e, m in [1, 2): the mantissa's
/// power by repeated (correctly rounded) multiplication and its exponent bits give the bin
/// without log2, so every device and the C++ build agree (see floorLog2).
VC_FUNC uint distanceBin(float distance, float size, VisCacheParams p) {
    if (distance >= kInfiniteDistance || isinf(distance)) return kInfiniteDistanceBin;
    if (!(distance > 0.0f)) return 0u;
    VC_PRECISE float ratio = distance / size;
    if (!(ratio > 0.0f)) return 0u;
    if (isinf(ratio)) return kDistanceBinCount - 1u;
    int bpo = int(clamp(p.distanceBinsPerOctave, 1u, 8u));
    VC_PRECISE float mantissa = uintBitsToFloat((floatBitsToUint(ratio) & 0x007fffffu) | 0x3f800000u);
    VC_PRECISE float power = mantissa;
    for (int i = 1; i < bpo; ++i) power *= mantissa;
    int t = floorLog2(ratio) * bpo + min(floorLog2(power), bpo - 1) + kDistanceBinOffset;
    return uint(clamp(t, 0, int(kDistanceBinCount - 1u)));
}

/// [lower, upper) distances of a finite bin (bin 0 starts at 0, bin 62 never ends).
VC_FUNC vec2 distanceBinRange(uint bin, float size, VisCacheParams p) {
    float bpo = float(p.distanceBinsPerOctave);
    float lower = bin == 0u ? 0.0f : size * exp2((float(bin) - float(kDistanceBinOffset)) / bpo);
    float upper = bin >= kDistanceBinCount - 1u ? kInfiniteDistance
                                                : size * exp2((float(bin) + 1.0f - float(kDistanceBinOffset)) / bpo);
    return vec2(lower, upper);
}

/// The parts of a PosNormDirDist key that do not depend on the distance bin.
struct KeyFrame {
    VisCacheKey key;  ///< with distance bin 0
    float cellSize;
};

/// What a query's keys share at every level, computed once per query: a lookup walks up to
/// kMaxLevels levels and a record writes as many, and the distance LOD (a square root and a
/// division), the normal bin and the direction's octahedral coordinates do not depend on the
/// level. Each level's key is then its quantization and a bin of dirUv (keyFrameAt), bit for bit
/// the key makeKeyFrame always made.
struct KeyBasis {
    int lod;
    uint header;   ///< mode, and the normal bin for PosNormDirDist (level and distance bin added per level)
    vec2 dirUv;    ///< octahedral coordinates of the direction (PosNormDirDist)
    vec3 jitter;   ///< the quantization offset in effect (0.5: no jitter)
    vec3 cellPosA; ///< posW relative to the grid's origin (gridOriginW)
    vec3 cellPosB; ///< posB relative to it (PosPos)
};

VC_FUNC KeyBasis makeKeyBasis(VisCacheQuery q, VisCacheParams p, vec3 jitter) {
    KeyBasis b;
    b.lod = distanceLod(q.posW, p);
    b.jitter = (p.flags & kFlagJitter) != 0u ? jitter : vec3(0.5f);
    b.header = q.mode;
    b.dirUv = vec2(0.0f);
    // Cells are counted from the scene's own corner, not from the world's origin: a scene
    // moved anywhere keeps its cells (and its cache statistics), and coordinates stay small.
    VC_PRECISE vec3 origin = vec3(p.gridOriginW.x, p.gridOriginW.y, p.gridOriginW.z);
    b.cellPosA = q.posW - origin;
    b.cellPosB = q.mode == kModePosPos ? q.posB - origin : vec3(0.0f);
    if (q.mode != kModePosPos) {
        b.header |= octahedralBin(q.normalW, p.normalResolution) << 6u;
        b.dirUv = octahedralUv(q.dirW);
    }
    return b;
}

VC_FUNC KeyFrame keyFrameAt(KeyBasis b, VisCacheQuery q, uint level, VisCacheParams p) {
    KeyFrame f;
    f.cellSize = cellSize(level, b.lod, p);
    uvec3 cellA = quantizePosition(b.cellPosA, f.cellSize, b.jitter);
    f.key.lo = uvec4(b.header | (level << 2u), cellA.x, cellA.y, cellA.z);
    if (q.mode == kModePosPos) {
        uvec3 cellB = quantizePosition(b.cellPosB, f.cellSize, b.jitter);
        f.key.hi = uvec4(cellB.x, cellB.y, cellB.z, uint(b.lod));
    } else {
        f.key.hi = uvec4(octahedralUvBin(b.dirUv, directionResolution(level, p)), uint(b.lod), 0u, 0u);
    }
    return f;
}

VC_FUNC KeyFrame makeKeyFrame(VisCacheQuery q, uint level, VisCacheParams p, vec3 jitter) {
    return keyFrameAt(makeKeyBasis(q, p, jitter), q, level, p);
}


/// Header bits 16..21 hold the distance bin (PosNormDirDist only).
VC_FUNC VisCacheKey withDistanceBin(VisCacheKey k, uint bin) {
    VisCacheKey r = k;
    r.lo.x = (k.lo.x & ~(63u << 16u)) | (bin << 16u);
    return r;
}

/// The key of `level` (with its distance bin for PosNormDirDist) from the query's basis.
VC_FUNC VisCacheKey keyAt(KeyBasis b, VisCacheQuery q, uint level, VisCacheParams p) {
    KeyFrame f = keyFrameAt(b, q, level, p);
    if (q.mode == kModePosPos) return f.key;
    return withDistanceBin(f.key, distanceBin(q.distance, f.cellSize, p));
}

VC_FUNC VisCacheKey makeKey(VisCacheQuery q, uint level, VisCacheParams p, vec3 jitter) {
    KeyFrame f = makeKeyFrame(q, level, p, jitter);
    if (q.mode == kModePosPos) return f.key;
    return withDistanceBin(f.key, distanceBin(q.distance, f.cellSize, p));
}

VC_END_NAMESPACE

#endif
