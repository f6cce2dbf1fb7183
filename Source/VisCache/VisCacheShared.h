#pragma once
// The VisCache core, compiled as C++: the very headers the GPU compiles (Shaders/VisCache/),
// in namespace viscache::shader, so CPU tests and host code run the shaders' own logic.
#include "VisCache/Portable.glsl"
#include "VisCache/VisCache.glsl"

namespace viscache::shader {

static_assert(sizeof(VisCacheParams) == 112, "VisCacheParams must match its std430 layout in Params.glsl");

/// Adds a thread's local statistics to the table view's counters (the C++ twin of the GPU's
/// subgroup-aggregated flush).
inline void flushVisCacheStats(const VisCacheTableView& table, const VisCacheLocalStats& s) {
    for (uint i = 0; i < kStatCounterCount; ++i) table.addCounter(i, s.counters[i]);
}

} // namespace viscache::shader
