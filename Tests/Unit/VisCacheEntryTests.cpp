// The VisCache entry (Shaders/VisCache/Entry.glsl): one 64-bit word
// [fingerprint:32 | visible:16 | total:16], 0 = empty, and the saturating count update that
// keeps total <= maxHistory while preserving µ = visible/total.
#include "VisCache/VisCacheShared.h"
#include <gtest/gtest.h>
#include <cmath>
#include <cstdint>
#include <random>

namespace viscache::test {
namespace {

using namespace viscache::shader;

// The history lengths the saturation tests sweep: the smallest allowed, a short window, the
// default and the largest that fits 16 bits (odd, so halving rounds down).
const uint kHistories[] = {2u, 16u, 1024u, 65535u};

TEST(VisCacheEntry, PackUnpackRoundTrips) {
    std::mt19937 rng(11);
    for (int i = 0; i < 100000; ++i) {
        uint fingerprint = rng();
        uint total = rng() & 0xffffu;
        uint visible = total == 0 ? 0 : rng() % (total + 1);
        uint64_t e = packEntry(fingerprint, visible, total);
        ASSERT_EQ(entryFingerprint(e), fingerprint);
        ASSERT_EQ(entryVisible(e), visible);
        ASSERT_EQ(entryTotal(e), total);
    }
}

TEST(VisCacheEntry, PackKeepsFieldsApartWhenCountsOverflow16Bits) {
    // A count wider than its field must not spill into the neighbouring field.
    uint64_t e = packEntry(0x12345678u, 0x1fffeu, 0x30001u);
    EXPECT_EQ(entryFingerprint(e), 0x12345678u);
    EXPECT_EQ(entryVisible(e), 0xfffeu);
    EXPECT_EQ(entryTotal(e), 0x0001u);
}

TEST(VisCacheEntry, FingerprintZeroIsRemappedSoEntriesWithoutSamplesStillReadAsOccupied) {
    EXPECT_NE(makeFingerprint(0u), 0u);
    EXPECT_NE(packEntry(makeFingerprint(0u), 0u, 0u), 0ull);
    // Every other hash is its own fingerprint (the remap costs no other key its identity).
    std::mt19937 rng(12);
    for (int i = 0; i < 10000; ++i) {
        uint h = rng() | 1u;
        ASSERT_EQ(makeFingerprint(h), h);
    }
    EXPECT_EQ(makeFingerprint(0xffffffffu), 0xffffffffu);
}

TEST(VisCacheEntry, AddBelowMaxHistoryIsExact) {
    std::mt19937 rng(13);
    for (uint h : kHistories) {
        for (int i = 0; i < 20000; ++i) {
            uint total = rng() % (h + 1);
            uint visible = rng() % (total + 1);
            uint addTotal = rng() % (h - total + 1);
            uint addVisible = rng() % (addTotal + 1);
            uvec2 r = addToCounts(visible, total, addVisible, addTotal, h);
            ASSERT_EQ(r.x, visible + addVisible) << "H=" << h;
            ASSERT_EQ(r.y, total + addTotal) << "H=" << h;
        }
    }
}

TEST(VisCacheEntry, TotalNeverExceedsMaxHistoryAndVisibleNeverExceedsTotal) {
    std::mt19937 rng(14);
    for (uint h : kHistories) {
        for (int i = 0; i < 200000; ++i) {
            uint total = rng() % (h + 1);
            uint visible = rng() % (total + 1);
            // Batches up to 4·H: combined subgroup updates may carry more samples than the history.
            uint addTotal = rng() % (4 * h + 1);
            uint addVisible = rng() % (addTotal + 1);
            uvec2 r = addToCounts(visible, total, addVisible, addTotal, h);
            ASSERT_LE(r.y, h) << "H=" << h << " total=" << total << " add=" << addTotal;
            ASSERT_LE(r.x, r.y) << "H=" << h;
            ASSERT_GE(r.y, std::min(addTotal, h)) << "the new samples are never discarded";
        }
    }
}

/// The totals the rescale loop goes through: it halves (rounding down) while the sum would
/// exceed H. An independent restatement of the documented policy, to bound each step's error.
std::vector<uint> halvingChain(uint total, uint addTotal, uint h) {
    std::vector<uint> chain{total};
    while (chain.back() + addTotal > h && chain.back() > 0) chain.push_back(chain.back() >> 1);
    return chain;
}

TEST(VisCacheEntry, RescaleOfAFullHistoryMovesMuByAtMostOneOverMaxHistory) {
    // The record path: one sample arrives at an entry whose history is full (total = H). The
    // header's bound: one halving to total' = floor(H/2), moving µ by at most 1/(2·total')
    // (the rounding of visible·total'/total to an integer); as visible·total'/total is a fraction
    // with denominator H, its rounding error is at most floor(H/2)/H, so the move is at most
    // 1/H exactly — for odd H too, where 1/(2·total') = 1/(H-1) would be looser.
    // addVisible = 0 exposes the rescaled old counts: visible' = r.x, total' = r.y - 1.
    for (uint h : kHistories) {
        uint halvings = 0;
        double worst = 0.0;
        for (uint visible = 0; visible <= h; visible += (h > 2048 ? 7 : 1)) {
            uvec2 r = addToCounts(visible, h, 0u, 1u, h);
            uint rescaledTotal = r.y - 1u;
            ASSERT_EQ(rescaledTotal, h / 2) << "a single halving";
            double before = double(visible) / h;
            double after = double(r.x) / rescaledTotal;
            double moved = std::abs(after - before);
            ASSERT_LE(moved, 1.0 / (2.0 * rescaledTotal) + 1e-15) << "H=" << h << " visible=" << visible;
            ASSERT_LE(moved, 1.0 / h + 1e-15) << "H=" << h << " visible=" << visible;
            worst = std::max(worst, moved * h);
            ++halvings;
        }
        EXPECT_GT(halvings, 0u);
        // The bound is tight (attained up to rounding), so it is the right statement.
        EXPECT_GT(worst, 0.49) << "H=" << h;
    }
}

TEST(VisCacheEntry, EveryHalvingMovesMuByAtMostOneOverTheTotalItHalves) {
    // Random (visible, total, add): each halving of a total t rounds visible·floor(t/2)/t, a
    // fraction with denominator t, so µ moves by at most 1/t per halving (<= 1/(2·total') as the
    // header states); the moves of a chain of halvings add up at most.
    std::mt19937 rng(15);
    for (uint h : kHistories) {
        for (int i = 0; i < 200000; ++i) {
            uint total = 1 + rng() % h;
            uint visible = rng() % (total + 1);
            uint addTotal = 1 + rng() % h;
            uvec2 r = addToCounts(visible, total, 0u, addTotal, h);
            uint rescaledTotal = r.y - addTotal;
            std::vector<uint> chain = halvingChain(total, addTotal, h);
            ASSERT_EQ(rescaledTotal, chain.back());
            if (rescaledTotal == 0) continue; // the old history was dropped whole: no µ to compare
            double bound = 0.0;
            for (size_t k = 0; k + 1 < chain.size(); ++k) bound += 1.0 / chain[k];
            double moved = std::abs(double(r.x) / rescaledTotal - double(visible) / total);
            ASSERT_LE(moved, bound + 1e-12) << "H=" << h << " visible=" << visible << " total=" << total
                                            << " add=" << addTotal;
        }
    }
}

TEST(VisCacheEntry, ABatchLargerThanTheHistoryKeepsItsVisibleFraction) {
    // A combined update may carry more samples than maxHistory; it must be scaled down, not
    // truncated (truncating the total first and then the visible count biases µ toward 1).
    std::mt19937 rng(16);
    for (uint h : kHistories) {
        for (int i = 0; i < 20000; ++i) {
            uint addTotal = h + 1 + rng() % (3 * h);
            uint addVisible = rng() % (addTotal + 1);
            uint total = rng() % (h + 1);
            uint visible = rng() % (total + 1);
            uvec2 r = addToCounts(visible, total, addVisible, addTotal, h);
            ASSERT_EQ(r.y, h) << "the batch alone fills the history";
            double fraction = double(addVisible) / addTotal;
            ASSERT_LE(std::abs(double(r.x) / r.y - fraction), 0.5 / h + 1e-12)
                << "H=" << h << " batch " << addVisible << "/" << addTotal << " -> " << r.x << "/" << r.y;
        }
    }
}

TEST(VisCacheEntry, CountsNeverExceed16Bits) {
    // Whatever is asked (maxHistory beyond 16 bits, huge batches), the counts fit their fields,
    // so packing them loses nothing.
    std::mt19937 rng(17);
    for (int i = 0; i < 200000; ++i) {
        uint total = rng() & 0xffffu;
        uint visible = rng() % (total + 1);
        uint addTotal = rng() % (1u << 20);
        uint addVisible = rng() % (addTotal + 1);
        uint h = (i % 2) ? 65535u : rng();
        uvec2 r = addToCounts(visible, total, addVisible, addTotal, h);
        ASSERT_LE(r.y, kMaxEntryCount);
        ASSERT_LE(r.x, r.y);
        uint64_t e = packEntry(1u, r.x, r.y);
        ASSERT_EQ(entryVisible(e), r.x);
        ASSERT_EQ(entryTotal(e), r.y);
    }
}

TEST(VisCacheEntry, AHistoryAboveALoweredMaxHistoryIsRescaledEvenWithoutNewSamples) {
    // maxHistory can be lowered between frames; the next update brings old entries within it.
    uvec2 r = addToCounts(900u, 1000u, 0u, 0u, 16u);
    EXPECT_LE(r.y, 16u);
    EXPECT_GT(r.y, 0u);
    EXPECT_NEAR(double(r.x) / r.y, 0.9, 1.0 / 16.0);
}

} // namespace
} // namespace viscache::test
