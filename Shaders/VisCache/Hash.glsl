// Hashing of VisCache keys. A key is 8 words; it is hashed whole (no XOR-folding of one
// endpoint into another, which made distinct (A,B) pairs alias in the reference sketch), with
// two seeds: one hash picks the bucket, an independent one is the entry's fingerprint.
// The mixing is xxHash32's (Collet), which Jarzynski & Olano 2020 ("Hash Functions for GPU
// Rendering", JCGT 9(3)) rank at the top for quality among GPU hashes, for 32 bytes of input.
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

/// xxHash32 of the 32 bytes lo.xyzw, hi.xyzw (little-endian words) with `seed`.
VC_FUNC uint hashKeyWords(uvec4 lo, uvec4 hi, uint seed) {
    uint a1 = seed + kXXPrime1 + kXXPrime2;
    uint a2 = seed + kXXPrime2;
    uint a3 = seed;
    uint a4 = seed - kXXPrime1;
    a1 = xxRound(a1, lo.x); a2 = xxRound(a2, lo.y); a3 = xxRound(a3, lo.z); a4 = xxRound(a4, lo.w);
    a1 = xxRound(a1, hi.x); a2 = xxRound(a2, hi.y); a3 = xxRound(a3, hi.z); a4 = xxRound(a4, hi.w);
    uint h = rotl32(a1, 1u) + rotl32(a2, 7u) + rotl32(a3, 12u) + rotl32(a4, 18u);
    h += 32u; // input length in bytes
    h ^= h >> 15u;
    h *= kXXPrime2;
    h ^= h >> 13u;
    h *= kXXPrime3;
    h ^= h >> 16u;
    return h;
}

/// Seeds of the two hashes; any two distinct values give independent outputs.
const uint kAddressSeed = 0x9e3779b9u;
const uint kFingerprintSeed = 0x85ebca6bu;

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
