#pragma once
// Walker's alias method with Vose's linear-time construction (M. D. Vose, "A linear algorithm
// for generating random numbers with a given distribution", IEEE TSE 17(9), 1991), laid out and
// sampled as pbrt-v4's AliasTable (Pharr, Jakob, Humphreys, 4th ed., Section A.1): one column
// per outcome, each column holding its own outcome with probability `probability[i]` and
// `alias[i]` otherwise. Sampling is O(1) whatever the distribution, which is what a GPU wants
// from a table of thousands of lights.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace viscache {

class AliasTable {
public:
    AliasTable() = default;
    /// Weights need not be normalized; each must be finite and >= 0 and their sum > 0
    /// (otherwise throws viscache::Exception naming the offending weight).
    explicit AliasTable(const std::vector<double>& weights);

    size_t size() const { return mProbability.size(); }
    /// Column i keeps outcome i when the coin is below this (stored as the shaders read it).
    const std::vector<float>& probabilities() const { return mProbability; }
    const std::vector<uint32_t>& aliases() const { return mAlias; }
    /// weight[i] / Σ weight, in double: the distribution the table was built for.
    double pmf(size_t i) const { return mPmf[i]; }
    /// The distribution the stored (float) table actually realizes:
    /// (probability[i] + Σ_{j: alias[j] = i} (1 − probability[j])) / N.
    std::vector<double> impliedPmf() const;

    /// The host mirror of Shaders/Scene/LightSampling.glsl: `uColumn` picks a column, `uCoin`
    /// decides between it and its alias; both in [0, 1).
    uint32_t sample(float uColumn, float uCoin) const;
    /// One number: the fractional part of u·N is the coin, as pbrt-v4's AliasTable::Sample does.
    uint32_t sample(float u) const;

private:
    std::vector<float> mProbability;
    std::vector<uint32_t> mAlias;
    std::vector<double> mPmf;
};

} // namespace viscache
