// The bridge that lets the VisCache core headers compile both as GLSL (glslang, Vulkan) and as
// C++17 (GLM), so the CPU tests run the very code the GPU runs. Only what the core needs:
//   VC_FUNC               `inline` in C++ (header functions), nothing in GLSL
//   VC_INOUT(T)/VC_OUT(T) inout/out parameters (references in C++)
//   VC_TABLE_PARAM/ARG    the table a function works on: a buffer in GLSL (global), a view in C++
//   VC_TABLE_LOAD/CAS     a 64-bit load and compare-and-swap of one table entry
//   VC_TABLE_FENCE        orders a thread's table CAS before its later table loads
//   VC_STATS_*            statistics counters
//   VC_PRECISE            `precise` in GLSL (no contraction or reassociation), nothing in C++
// Bit-for-bit agreement between the two builds (Tests/GPU/VisCacheAgreementTests.cpp) rests on
// these rules for the float arithmetic that feeds a key or an estimator decision:
//  - float literals carry the f suffix: in C++ a bare 1.0 or 0.5 makes the expression double
//    and it rounds once at the end instead of after every operation as GLSL does (this put
//    quantized coordinates one cell apart and the trace probability 1 ulp apart);
//  - no log2/exp2: lavapipe evaluates them by polynomial approximation (about 8% of log2 and
//    65% of exp2 results differ from std::), so their integer uses go through the exponent
//    bits (floorLog2, exp2Int in Key.glsl); only + - * / sqrt, conversions, floor, min/max,
//    which both sides round correctly;
//  - intermediates are VC_PRECISE: lavapipe happens not to fuse or reassociate them, but
//    SPIR-V allows any driver to (an FMA rounds once), and `precise` forbids it.
#ifndef VISCACHE_PORTABLE_GLSL
#define VISCACHE_PORTABLE_GLSL

#ifdef __cplusplus

#include <glm/glm.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace viscache::shader {

using uint = uint32_t;
using glm::bvec3;
using glm::ivec2;
using glm::ivec3;
using glm::uvec2;
using glm::uvec3;
using glm::uvec4;
using glm::vec2;
using glm::vec3;
using glm::vec4;
using glm::abs;
using glm::clamp;
using glm::dot;
using glm::floor;
using glm::log2;
using glm::max;
using glm::min;
using glm::normalize;
using glm::sign;

inline uint floatBitsToUint(float f) { uint u; std::memcpy(&u, &f, 4); return u; }
inline float uintBitsToFloat(uint u) { float f; std::memcpy(&f, &u, 4); return f; }
inline int floatBitsToInt(float f) { int i; std::memcpy(&i, &f, 4); return i; }
inline bool isnan(float x) { return std::isnan(x); }
inline bool isinf(float x) { return std::isinf(x); }
inline float exp2(float x) { return std::exp2(x); }
inline float sqrt(float x) { return std::sqrt(x); }
// GLSL mixes float variables with literals freely; these overloads give C++ the same
// conversions where GLM's templates would refuse mixed float/double arguments.
inline float clamp(float x, float lo, float hi) { return glm::clamp(x, lo, hi); }
inline float min(float a, float b) { return glm::min(a, b); }
inline float max(float a, float b) { return glm::max(a, b); }

/// The C++ side of the table: plain memory with GCC's atomic builtins (the same 64-bit CAS
/// semantics as GLSL's atomicCompSwap: returns the value found).
struct VisCacheTableView {
    uint64_t* entries = nullptr;
    uint64_t* counters = nullptr;   ///< statistics, may be null
    /// Called before every load and CAS of an entry where set. Some races need other threads'
    /// whole updates to fall between two loads of one bucket scan: common on a GPU (thousands of
    /// threads, each load hundreds of cycles), rare between CPU threads. The table tests run
    /// those updates from it, at an exact access of the delayed one.
    void (*beforeAccess)(void* context) = nullptr;
    void* accessContext = nullptr;
    uint64_t load(uint index) const {
        if (beforeAccess) beforeAccess(accessContext);
        return __atomic_load_n(&entries[index], __ATOMIC_RELAXED);
    }
    uint64_t cas(uint index, uint64_t expected, uint64_t desired) const {
        if (beforeAccess) beforeAccess(accessContext);
        __atomic_compare_exchange_n(&entries[index], &expected, desired, false, __ATOMIC_RELAXED, __ATOMIC_RELAXED);
        return expected; // on failure the builtin wrote the value found into `expected`
    }
    void addCounter(uint counter, uint64_t n) const {
        if (counters && n) __atomic_fetch_add(&counters[counter], n, __ATOMIC_RELAXED);
    }
};

} // namespace viscache::shader

#define VC_FUNC inline
#define VC_INOUT(T) T&
#define VC_OUT(T) T&
#define VC_TABLE_PARAM const VisCacheTableView& table,
#define VC_TABLE_ARG table,
#define VC_TABLE_LOAD(index) table.load(index)
#define VC_TABLE_CAS(index, expected, desired) table.cas(index, expected, desired)
// Two threads that each CAS one slot and then load the other's must not both miss the other's
// CAS (Table.glsl's mergeDuplicate): relaxed atomics allow that, seq_cst fences between do not.
#define VC_TABLE_FENCE() __atomic_thread_fence(__ATOMIC_SEQ_CST)
#define VC_COUNTER_ADD(counter, n) table.addCounter(counter, uint64_t(n))
// C++: the default x86-64 target has no FMA, so GCC has nothing to contract into; a build with
// -mfma or -march=native needs -ffp-contract=off to keep the agreement.
#define VC_PRECISE
#define VC_BEGIN_NAMESPACE namespace viscache::shader {
#define VC_END_NAMESPACE }

#else // GLSL

#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#extension GL_EXT_shader_atomic_int64 : require

#define VC_FUNC
#define VC_INOUT(T) inout T
#define VC_OUT(T) out T
#define VC_TABLE_PARAM
#define VC_TABLE_ARG
// The table and counter buffers are declared by VisCache/VisCacheGpu.glsl.
#define VC_TABLE_LOAD(index) gVisCacheEntries[index]
#define VC_TABLE_CAS(index, expected, desired) atomicCompSwap(gVisCacheEntries[index], expected, desired)
// GLSL's strongest ordering of an invocation's buffer accesses (without the Vulkan memory model).
#define VC_TABLE_FENCE() memoryBarrierBuffer()
#define VC_COUNTER_ADD(counter, n) atomicAdd(gVisCacheCounters[counter], uint64_t(n))
#define VC_PRECISE precise
#define VC_BEGIN_NAMESPACE
#define VC_END_NAMESPACE

#endif

#endif
