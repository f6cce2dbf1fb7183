// The hash table: buckets of kBucketSize entries (64 bytes, one cache line), scanned whole;
// no tombstones. An insert updates the entry with the key's fingerprint if the bucket holds
// one, else claims the FIRST empty slot (so racing inserts of one new key collide on the same
// slot and the loser finds the winner's entry), else, under pressure, replaces the weakest
// entry (fewest samples) with probability 1/total — strong entries survive a flood of new keys.
// Each of these is one 64-bit compare-and-swap; a CAS that loses a race to an update of the same
// key retries from the word it found, one that loses to another key rescans the bucket; at most
// maxCasRetries retries, after which the update is dropped and counted (never a hang).
#ifndef VISCACHE_TABLE_GLSL
#define VISCACHE_TABLE_GLSL
#include "VisCache/Entry.glsl"
#include "VisCache/Hash.glsl"
#include "VisCache/Key.glsl"
#include "VisCache/Statistics.glsl"

VC_BEGIN_NAMESPACE

/// Where a key lives: its bucket and its fingerprint, the two results of one hash (Hash.glsl).
struct VisCacheSlot {
    uint bucket;
    uint fingerprint;
};

VC_FUNC VisCacheSlot slotOfKey(VisCacheKey k, VisCacheParams p) {
    VisCacheSlot s;
    uvec2 h = hashKeyWords(k.lo, k.hi);
    s.bucket = mapToRange(h.x, p.bucketCount);
    s.fingerprint = makeFingerprint(h.y);
    return s;
}

/// The entry word of the slot's key, or 0 if the bucket does not hold it.
VC_FUNC uint64_t findEntry(VC_TABLE_PARAM VisCacheSlot s, VC_INOUT(VisCacheLocalStats) stats) {
    uint base = s.bucket * kBucketSize;
    for (uint i = 0u; i < kBucketSize; ++i) {
        uint64_t e = VC_TABLE_LOAD(base + i);
        if (e != 0ul && entryFingerprint(e) == s.fingerprint) {
            VC_STAT_ADD(stats, kStatProbeSlots, i + 1u);
            return e;
        }
    }
    VC_STAT_ADD(stats, kStatProbeSlots, kBucketSize);
    return 0ul;
}

/// Adds (addVisible, addTotal) samples to the slot's entry, creating it if needed.
/// Returns the entry's counts BEFORE the update as (visible, total) — (0,0) for a new entry —
/// or (0, 0xffffffff) if the update was dropped.
VC_FUNC uvec2 insertSamples(VC_TABLE_PARAM VisCacheSlot s, uint addVisible, uint addTotal, float uEvict, VisCacheParams p,
                            VC_INOUT(VisCacheLocalStats) stats) {
    // No samples, nothing to record: an entry with total 0 would be a torn entry.
    if (addTotal == 0u) return uvec2(0u, 0xffffffffu);
    uint base = s.bucket * kBucketSize;
    for (uint attempt = 0u; attempt <= p.maxCasRetries; ++attempt) {
        int match = -1;
        int firstEmpty = -1;
        int weakest = -1;
        uint weakestTotal = 0xffffffffu;
        uint64_t matchWord = 0ul;
        uint64_t weakestWord = 0ul;
        for (uint i = 0u; i < kBucketSize; ++i) {
            uint64_t e = VC_TABLE_LOAD(base + i);
            if (e == 0ul) {
                if (firstEmpty < 0) firstEmpty = int(i);
            } else if (entryFingerprint(e) == s.fingerprint) {
                match = int(i);
                matchWord = e;
                break;
            } else if (entryTotal(e) < weakestTotal) {
                weakest = int(i);
                weakestWord = e;
                weakestTotal = entryTotal(e);
            }
        }
        VC_STAT_ADD(stats, kStatProbeSlots, match >= 0 ? uint(match) + 1u : kBucketSize);

        uint target;
        uint64_t expected;
        uvec2 before = uvec2(0u, 0u);
        uvec2 counts;
        if (match >= 0) {
            target = uint(match);
            expected = matchWord;
            before = uvec2(entryVisible(matchWord), entryTotal(matchWord));
            counts = addToCounts(before.x, before.y, addVisible, addTotal, p.maxHistory);
        } else if (firstEmpty >= 0) {
            target = uint(firstEmpty);
            expected = 0ul;
            counts = addToCounts(0u, 0u, addVisible, addTotal, p.maxHistory);
        } else {
            // Full bucket: a newcomer replaces the weakest entry with probability 1/total.
            bool evict = (p.flags & kFlagEviction) != 0u && weakest >= 0 && uEvict * float(weakestTotal) < 1.0f;
            if (!evict) {
                VC_STAT_ADD(stats, kStatDroppedUpdates, 1u);
                VC_STAT_ADD(stats, kStatSamplesDropped, addTotal);
                return uvec2(0u, 0xffffffffu);
            }
            target = uint(weakest);
            expected = weakestWord;
            counts = addToCounts(0u, 0u, addVisible, addTotal, p.maxHistory);
        }
        uint64_t desired = packEntry(s.fingerprint, counts.x, counts.y);
        uint64_t found = VC_TABLE_CAS(base + target, expected, desired);
        // A CAS that lost to an update of this very key (another thread added samples, or
        // claimed the slot for it first) continues from the word the CAS returned: no rescan,
        // and no reload, which on a GPU with incoherent caches could return a stale word again.
        while (found != expected && entryFingerprint(found) == s.fingerprint && attempt < p.maxCasRetries) {
            VC_STAT_ADD(stats, kStatCasRetries, 1u);
            ++attempt;
            match = int(target); // the slot holds this key now: an update, not a claim or eviction
            expected = found;
            before = uvec2(entryVisible(found), entryTotal(found));
            counts = addToCounts(before.x, before.y, addVisible, addTotal, p.maxHistory);
            desired = packEntry(s.fingerprint, counts.x, counts.y);
            found = VC_TABLE_CAS(base + target, expected, desired);
        }
        if (found == expected) {
            VC_STAT_ADD(stats, kStatInserts, 1u);
            VC_STAT_ADD(stats, kStatSamplesLanded, addTotal);
            if (match < 0 && firstEmpty >= 0) VC_STAT_ADD(stats, kStatClaims, 1u);
            if (match < 0 && firstEmpty < 0) VC_STAT_ADD(stats, kStatEvictions, 1u);
            return before;
        }
        VC_STAT_ADD(stats, kStatCasRetries, 1u);
    }
    VC_STAT_ADD(stats, kStatDroppedUpdates, 1u);
    VC_STAT_ADD(stats, kStatSamplesDropped, addTotal);
    return uvec2(0u, 0xffffffffu);
}

/// Ages one entry (decay sweep): both counts halve (visible rounded to nearest); an entry left
/// with no sample is cleared. One CAS, retried a bounded number of times.
VC_FUNC void decayEntry(VC_TABLE_PARAM uint index, VisCacheParams p, VC_INOUT(uint) decayed, VC_INOUT(uint) cleared) {
    uint64_t e = VC_TABLE_LOAD(index);
    for (uint attempt = 0u; attempt <= p.maxCasRetries; ++attempt) {
        if (e == 0ul) return;
        uint total = entryTotal(e);
        uint visible = entryVisible(e);
        uint halfTotal = total >> 1u;
        uint64_t desired = 0ul;
        if (halfTotal > 0u) {
            uint halfVisible = min((2u * visible * halfTotal + total) / (2u * total), halfTotal);
            desired = packEntry(entryFingerprint(e), halfVisible, halfTotal);
        }
        uint64_t found = VC_TABLE_CAS(index, e, desired);
        if (found == e) {
            decayed += 1u;
            if (desired == 0ul) cleared += 1u;
            return;
        }
        e = found; // continue from the word the CAS returned
    }
}

VC_END_NAMESPACE

#endif
