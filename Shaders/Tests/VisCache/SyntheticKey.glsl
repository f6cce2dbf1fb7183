// The keys the VisCache table tests and the benchmark insert and look up, shared by their
// shaders and the C++ side (which computes where each key must live). A table only ever sees
// a key's two hashes, so a synthetic key numbered k stands for any real one.
#ifndef VISCACHE_TESTS_SYNTHETIC_KEY_GLSL
#define VISCACHE_TESTS_SYNTHETIC_KEY_GLSL
#include "VisCache/Key.glsl"
#include "VisCache/Hash.glsl"

VC_BEGIN_NAMESPACE

/// Key number k of the key set `salt` (a salt tells strong keys from a flood of new ones).
VC_FUNC VisCacheKey syntheticKey(uint k, uint salt) {
    VisCacheKey key;
    key.lo = uvec4(kModePosPos, k, salt, 0u);
    key.hi = uvec4(0u);
    return key;
}

/// The key number thread t of a run uses: t mod keyCount (every key equally often, in turn),
/// or a hash of t mapped onto [0, keyCount) (uniform random keys).
VC_FUNC uint syntheticKeyIndex(uint t, uint keyCount, bool randomKeys, uint salt) {
    return randomKeys ? mapToRange(pcgHashVc(t ^ salt), keyCount) : t % keyCount;
}

/// Thread t's sample is visible iff (t / keyCount) % 4 == 0: with keys taken in turn every key
/// sees 1,0,0,0,... in its own sample order, so its exact visible share is 1/4.
VC_FUNC uint syntheticVisible(uint t, uint keyCount) { return ((t / keyCount) % 4u) == 0u ? 1u : 0u; }

VC_END_NAMESPACE

#endif
