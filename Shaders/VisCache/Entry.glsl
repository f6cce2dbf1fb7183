// One table entry is ONE 64-bit word: [fingerprint:32 | visible:16 | total:16]; 0 = empty.
// Every change (claim, add, saturation rescale, eviction, decay) is a single compare-and-swap
// of the whole word, so no reader ever sees a fingerprint with another key's counts.
#ifndef VISCACHE_ENTRY_GLSL
#define VISCACHE_ENTRY_GLSL
#include "VisCache/Portable.glsl"

VC_BEGIN_NAMESPACE

const uint kMaxEntryCount = 65535u;

VC_FUNC uint64_t packEntry(uint fingerprint, uint visible, uint total) {
    return (uint64_t(fingerprint) << 32u) | (uint64_t(visible & 0xffffu) << 16u) | uint64_t(total & 0xffffu);
}
VC_FUNC uint entryFingerprint(uint64_t e) { return uint(e >> 32u); }
VC_FUNC uint entryVisible(uint64_t e) { return uint(e >> 16u) & 0xffffu; }
VC_FUNC uint entryTotal(uint64_t e) { return uint(e) & 0xffffu; }

/// Fingerprints are never 0, so a nonzero word is always an occupied entry.
VC_FUNC uint makeFingerprint(uint h) { return h == 0u ? 1u : h; }

/// Adds samples to counts, keeping total <= maxHistory: when the sum would exceed it, both
/// counts are scaled by the same factor first (halving, repeated), with the visible count
/// rounded to nearest. One halving of total t to total' = floor(t/2) rounds visible·total'/t,
/// a fraction with denominator t, so µ = visible/total moves by at most 1/t (<= 1/(2·total'))
/// per halving; a single new sample on a full history halves it once from t = maxHistory, so
/// µ moves by at most 1/maxHistory. A batch of more than maxHistory samples (combined lanes)
/// replaces the history, scaled to maxHistory samples with its visible fraction kept (rounded
/// to nearest).
/// Returns the new (visible, total) as uvec2.
VC_FUNC uvec2 addToCounts(uint visible, uint total, uint addVisible, uint addTotal, uint maxHistory) {
    uint h = clamp(maxHistory, 2u, kMaxEntryCount);
    addVisible = min(addVisible, addTotal);
    if (addTotal > h) {
        // round(addVisible·h/addTotal) in 64 bits; clamping both counts to h instead would
        // turn, e.g., 20 visible of 32 into 16 of 16 (µ 0.625 -> 1).
        addVisible = uint((uint64_t(addVisible) * uint64_t(2u * h) + uint64_t(addTotal)) / (uint64_t(addTotal) * 2ul));
        addTotal = h;
    }
    while (total + addTotal > h && total > 0u) {
        uint halfTotal = total >> 1u;
        // round(visible * halfTotal / total), exact in 32 bits since both are <= 65535
        visible = (2u * visible * halfTotal + total) / (2u * total);
        total = halfTotal;
        visible = min(visible, total);
    }
    return uvec2(visible + addVisible, total + addTotal);
}

VC_END_NAMESPACE

#endif
