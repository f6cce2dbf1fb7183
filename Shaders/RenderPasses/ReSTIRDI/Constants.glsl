// The numbers ReSTIRDI's C++ side and its shaders must agree on, defined once: this header
// compiles as GLSL and as C++ (through VisCache/Portable.glsl), and the C++ enums of ReSTIRDI.h
// take their values from it, so the two can never drift apart.
#ifndef VISCACHE_RESTIRDI_CONSTANTS_GLSL
#define VISCACHE_RESTIRDI_CONSTANTS_GLSL
#include "VisCache/Portable.glsl"

// Values of the define RESTIRDI_VISCACHE_TRACING, the option cacheTracing: how the table rules
// trace the final rays they keep (defines, as the shaders choose their code with #if).
#define RESTIRDI_VISCACHE_TRACING_PER_LANE 0
#define RESTIRDI_VISCACHE_TRACING_SUBGROUP 1
#define RESTIRDI_VISCACHE_TRACING_COMPACTED 2

VC_BEGIN_NAMESPACE

// Normalizations of reused reservoirs: the value of gBiasCorrection.
const uint kBiasCorrectionOff = 0u;
const uint kBiasCorrectionBasic = 1u;
const uint kBiasCorrectionRayTraced = 2u;
const uint kBiasCorrectionPairwise = 3u;

// Slots of the ReSTIRDICounters buffer, each a uint64 the stages add to and the pass reads back
// at the end of the frame.
const uint kCounterCandidates = 0u;       ///< shadow rays of the candidate test
const uint kCounterTemporal = 1u;         ///< RayTraced bias-correction rays of temporal reuse
const uint kCounterSpatial = 2u;          ///< ... of spatial reuse
const uint kCounterFinal = 3u;            ///< final visibility rays
const uint kCounterBrdfRays = 4u;         ///< closest-hit rays of the BRDF candidates
const uint kCounterSameFrameSkips = 5u;   ///< final evaluations answered by this frame's candidate test
const uint kCounterReusedVisibility = 6u; ///< final evaluations answered by a stored visibility (Reuse)
const uint kCounterNonFinite = 7u;        ///< NaN or Inf values the stages met and replaced by zero
const uint kCounterCount = 8u;

VC_END_NAMESPACE

#endif
