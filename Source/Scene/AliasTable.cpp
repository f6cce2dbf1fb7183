#include "Scene/AliasTable.h"
#include "Core/Error.h"
#include <algorithm>
#include <cmath>

namespace viscache {

AliasTable::AliasTable(const std::vector<double>& weights) {
    const size_t n = weights.size();
    if (n == 0) throwError("AliasTable: no weights");
    if (n > size_t(UINT32_MAX)) throwError("AliasTable: ", n, " weights exceed 32-bit indices");
    double total = 0.0;
    for (size_t i = 0; i < n; ++i) {
        if (!std::isfinite(weights[i]) || weights[i] < 0.0)
            throwError("AliasTable: weight ", i, " is ", weights[i], " (must be finite and >= 0)");
        total += weights[i];
    }
    if (!(total > 0.0)) throwError("AliasTable: the ", n, " weights sum to zero");

    mPmf.resize(n);
    mProbability.assign(n, 1.0f);
    mAlias.resize(n);
    // Vose's method: scale every weight so the mean column holds exactly 1, then repeatedly pair
    // one under-full column with one over-full column; the over-full one donates what fills the
    // under-full one and goes back to the list it now belongs to. Each step finishes one column,
    // so the build is O(N). Working in double keeps the donated remainders exact enough that the
    // float table realizes the pmf to float precision (checked by the unit tests).
    std::vector<double> scaled(n);
    std::vector<uint32_t> small, large;
    small.reserve(n);
    large.reserve(n);
    for (size_t i = 0; i < n; ++i) {
        mPmf[i] = weights[i] / total;
        scaled[i] = mPmf[i] * double(n);
        mAlias[i] = uint32_t(i);
        (scaled[i] < 1.0 ? small : large).push_back(uint32_t(i));
    }
    while (!small.empty() && !large.empty()) {
        uint32_t under = small.back();
        small.pop_back();
        uint32_t over = large.back();
        mProbability[under] = float(scaled[under]);
        mAlias[under] = over;
        scaled[over] = (scaled[over] + scaled[under]) - 1.0;
        if (scaled[over] < 1.0) {
            large.pop_back();
            small.push_back(over);
        }
    }
    // What is left is 1 up to rounding (Vose's remark on numerical stability): these columns
    // keep their own outcome with certainty.
    for (uint32_t i : large) mProbability[i] = 1.0f, mAlias[i] = i;
    for (uint32_t i : small) mProbability[i] = 1.0f, mAlias[i] = i;
}

std::vector<double> AliasTable::impliedPmf() const {
    const size_t n = size();
    std::vector<double> p(n, 0.0);
    for (size_t i = 0; i < n; ++i) {
        p[i] += double(mProbability[i]);
        p[mAlias[i]] += 1.0 - double(mProbability[i]);
    }
    for (double& x : p) x /= double(n);
    return p;
}

uint32_t AliasTable::sample(float uColumn, float uCoin) const {
    const uint32_t n = uint32_t(size());
    uint32_t column = std::min(uint32_t(uColumn * float(n)), n - 1u);
    return uCoin < mProbability[column] ? column : mAlias[column];
}

uint32_t AliasTable::sample(float u) const {
    const uint32_t n = uint32_t(size());
    float scaled = u * float(n);
    uint32_t column = std::min(uint32_t(scaled), n - 1u);
    float coin = std::min(scaled - float(column), 0x1.fffffep-1f);
    return coin < mProbability[column] ? column : mAlias[column];
}

} // namespace viscache
