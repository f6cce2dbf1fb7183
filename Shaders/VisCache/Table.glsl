// The hash table: buckets of kBucketSize entries (64 bytes, one cache line), scanned whole;
// no tombstones. An insert updates the entry with the key's fingerprint if the bucket holds
// one, else claims the FIRST empty slot (so racing inserts of one new key collide on the same
// slot and the loser finds the winner's entry), else, under pressure, replaces the weakest
// entry (fewest samples) with probability 1/total — strong entries survive a flood of new keys.
// Each of these is one 64-bit compare-and-swap; a CAS that loses a race to an update of the same
// key retries from the word it found, one that loses to another key rescans the bucket; at most
// maxCasRetries retries, after which the update is dropped and counted (never a hang).
// A scan is no snapshot: a thread delayed between two loads of one scan can miss a copy of its
// key that another thread put into a slot it had read already, and evict a slot of its later
// loads for the same key. So every claim and eviction re-checks the bucket, and a second copy
// is merged into the earlier one (mergeDuplicate).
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

/// Called after a claim or eviction put a new entry for the slot's key at `placed` (word
/// `placedWord`): if another slot of the bucket holds the key too, the copy in the later slot
/// is emptied (one CAS, retried while updates land on it) and its counts are added to the
/// earlier copy (one CAS, retried likewise). Of two racing placements of one key, the later
/// one's re-check sees the earlier (VC_TABLE_FENCE), so no copy outlives both re-checks; whoever
/// sees a pair merges it, and a second merger's CAS finds the slot emptied and stops. Drained
/// counts whose earlier copy was evicted (or emptied) before they landed leave the table as if
/// they had landed first, and are counted as evicted. Returns `before` unchanged, or, where this
/// thread's own entry was the one merged, the counts the earlier copy held before the merge.
VC_FUNC uvec2 mergeDuplicate(VC_TABLE_PARAM VisCacheSlot s, uint placed, uint64_t placedWord, uvec2 before, VisCacheParams p,
                             VC_INOUT(VisCacheLocalStats) stats) {
    uint base = s.bucket * kBucketSize;
    VC_TABLE_FENCE();
    int other = -1;
    uint64_t otherWord = 0ul;
    // Not counted as probe slots: the bucket's cache line was just read, and probe slots
    // measure what finding a key costs.
    for (uint i = 0u; i < kBucketSize; ++i) {
        if (i == placed) continue;
        uint64_t e = VC_TABLE_LOAD(base + i);
        if (e != 0ul && entryFingerprint(e) == s.fingerprint) {
            other = int(i);
            otherWord = e;
            break;
        }
    }
    if (other < 0) return before;
    uint earlier = min(placed, uint(other));
    uint later = max(placed, uint(other));
    uint64_t earlierWord = earlier == placed ? placedWord : otherWord;
    uint64_t laterWord = later == placed ? placedWord : otherWord;
    bool drained = false;
    for (uint attempt = 0u; attempt <= p.maxCasRetries; ++attempt) {
        uint64_t found = VC_TABLE_CAS(base + later, laterWord, 0ul);
        if (found == laterWord) {
            drained = true;
            break;
        }
        // Emptied by another merger, or since evicted: nothing of this key left to move.
        if (found == 0ul || entryFingerprint(found) != s.fingerprint) break;
        VC_STAT_ADD(stats, kStatCasRetries, 1u);
        laterWord = found; // an update landed on the later copy: move it with the rest
    }
    if (!drained) return before;
    VC_STAT_ADD(stats, kStatDuplicatesMerged, 1u);
    for (uint attempt = 0u; attempt <= p.maxCasRetries; ++attempt) {
        if (earlierWord == 0ul || entryFingerprint(earlierWord) != s.fingerprint) break;
        uvec2 counts = addToCounts(entryVisible(earlierWord), entryTotal(earlierWord), entryVisible(laterWord),
                                   entryTotal(laterWord), p.maxHistory);
        uint64_t found = VC_TABLE_CAS(base + earlier, earlierWord, packEntry(s.fingerprint, counts.x, counts.y));
        if (found == earlierWord) {
            if (later == placed) before = uvec2(entryVisible(earlierWord), entryTotal(earlierWord));
            return before;
        }
        VC_STAT_ADD(stats, kStatCasRetries, 1u);
        earlierWord = found;
    }
    VC_STAT_ADD(stats, kStatSamplesEvicted, entryTotal(laterWord));
    return before;
}

/// One pass over a bucket: the slot holding `fingerprint` (the scan stops there), else the first
/// empty slot and the weakest occupied one (fewest samples), with the words read.
struct BucketScan {
    int match;
    int firstEmpty;
    int weakest;
    uint weakestTotal;
    uint64_t matchWord;
    uint64_t weakestWord;
};

VC_FUNC BucketScan scanBucket(VC_TABLE_PARAM uint base, uint fingerprint) {
    BucketScan r;
    r.match = -1;
    r.firstEmpty = -1;
    r.weakest = -1;
    r.weakestTotal = 0xffffffffu;
    r.matchWord = 0ul;
    r.weakestWord = 0ul;
    for (uint i = 0u; i < kBucketSize; ++i) {
        uint64_t e = VC_TABLE_LOAD(base + i);
        if (e == 0ul) {
            if (r.firstEmpty < 0) r.firstEmpty = int(i);
        } else if (entryFingerprint(e) == fingerprint) {
            r.match = int(i);
            r.matchWord = e;
            break;
        } else if (entryTotal(e) < r.weakestTotal) {
            r.weakest = int(i);
            r.weakestWord = e;
            r.weakestTotal = entryTotal(e);
        }
    }
    return r;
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
        BucketScan scan = scanBucket(VC_TABLE_ARG base, s.fingerprint);
        int match = scan.match;
        int firstEmpty = scan.firstEmpty;
        int weakest = scan.weakest;
        uint weakestTotal = scan.weakestTotal;
        uint64_t matchWord = scan.matchWord;
        uint64_t weakestWord = scan.weakestWord;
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
            if (match < 0 && firstEmpty < 0) {
                VC_STAT_ADD(stats, kStatEvictions, 1u);
                VC_STAT_ADD(stats, kStatSamplesEvicted, entryTotal(expected));
            }
            if (match < 0) before = mergeDuplicate(VC_TABLE_ARG s, target, desired, before, p, stats);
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
