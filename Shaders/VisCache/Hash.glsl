// Hashing of VisCache keys. A key is 8 words; it is hashed whole (no XOR-folding of one
// endpoint into another, which made distinct (A,B) pairs alias in the reference sketch), in
// one pass whose 128-bit state is finished twice: one 32-bit result picks the bucket, the
// other is the entry's fingerprint. The mixing is xxHash32's (Collet), which Jarzynski & Olano
// 2020 ("Hash Functions for GPU Rendering", JCGT 9(3)) rank at the top for quality among GPU
// hashes, for 32 bytes of input.
//
// Why two finishes of one state rather than two seeded hashes: the eight rounds are most of a
// hash's cost and a lookup hashes one key per level. Why not one 32-bit result split into
// bucket and fingerprint bits (or a fingerprint remixed from the bucket hash): keys of one
// bucket would then share the bucket's bits, leaving 32 - log2(buckets) bits (about 15) to
// tell them apart. The two finishes combine the four lane accumulators with different
// rotations, so for two keys the pair (bucket, fingerprint) collides only where both
// combinations of the 128-bit state do.
#ifndef VISCACHE_HASH_GLSL
#define VISCACHE_HASH_GLSL
#include "VisCache/Portable.glsl"

VC_BEGIN_NAMESPACE

const uint kXXPrime1 = 2654435761u;
const uint kXXPrime2 = 2246822519u;
const uint kXXPrime3 = 3266489917u;
const uint kXXPrime4 = 668265263u;

VC_FUNC uint rotl32(uint x, uint r) { return (x << r) | (x >> (32u - r)); }

VC_FUNC uint xxRound(uint acc, uint lane) { return rotl32(acc + lane * kXXPrime2, 13u) * kXXPrime1; }

/// xxHash32's final avalanche.
VC_FUNC uint xxAvalanche(uint h) {
    h ^= h >> 15u;
    h *= kXXPrime2;
    h ^= h >> 13u;
    h *= kXXPrime3;
    h ^= h >> 16u;
    return h;
}

const uint kHashSeed = 0x9e3779b9u;
/// Added to the second finish so that it differs from the first even where every lane
/// accumulator happens to be rotation-invariant (all-zero or all-one words).
const uint kFingerprintSalt = 0x85ebca6bu;

/// The 32 bytes lo.xyzw, hi.xyzw (little-endian words) hashed once: x is xxHash32 (seed
/// kHashSeed), y a second finish of the same state (the lane accumulators rotated otherwise).
VC_FUNC uvec2 hashKeyWords(uvec4 lo, uvec4 hi) {
    uint a1 = kHashSeed + kXXPrime1 + kXXPrime2;
    uint a2 = kHashSeed + kXXPrime2;
    uint a3 = kHashSeed;
    uint a4 = kHashSeed - kXXPrime1;
    a1 = xxRound(a1, lo.x); a2 = xxRound(a2, lo.y); a3 = xxRound(a3, lo.z); a4 = xxRound(a4, lo.w);
    a1 = xxRound(a1, hi.x); a2 = xxRound(a2, hi.y); a3 = xxRound(a3, hi.z); a4 = xxRound(a4, hi.w);
    uint h = rotl32(a1, 1u) + rotl32(a2, 7u) + rotl32(a3, 12u) + rotl32(a4, 18u) + 32u; // + input length
    uint g = (rotl32(a1, 18u) ^ rotl32(a2, 12u)) + (rotl32(a3, 7u) ^ rotl32(a4, 1u)) + kFingerprintSalt;
    return uvec2(xxAvalanche(h), xxAvalanche(g * kXXPrime1));
}

/// A hash in [0, 2^32) mapped onto [0, n) without modulo bias and never out of range
/// (Lemire's multiply-shift). n must be > 0.
VC_FUNC uint mapToRange(uint h, uint n) { return uint((uint64_t(h) * uint64_t(n)) >> 32u); }

/// Per-query random numbers for jitter and eviction: PCG hash (Jarzynski & Olano 2020).
VC_FUNC uint pcgHashVc(uint v) {
    uint state = v * 747796405u + 2891336453u;
    uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

VC_END_NAMESPACE

#endif
