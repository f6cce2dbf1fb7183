#version 460
#extension GL_GOOGLE_include_directive : require
// Stage 6b of ReSTIR DI with compacted cache tracing (VisCache property tracing = "Compacted"):
// the final shadow rays FinalShading.comp decided to trace, one per thread of a dense indirect
// dispatch. Each ray is traced, recorded into the cache, and its correction f·W·(V - µ)/p added
// to the pixel FinalShading shaded with f·W·µ, so the pixel holds the estimate µ + (V - µ)/p.
#include "RenderPasses/ReSTIRDI/ReSTIRDICommon.glsl"

#ifndef RESTIRDI_FINAL_TRACE_QUEUE
#error FinalTrace.comp needs a table rule of final visibility (VisCache, NEE++) with RESTIRDI_VISCACHE_TRACING Compacted
#endif

layout(rgba32f) uniform image2D gColor;
#if RESTIRDI_DISCARD_INVISIBLE
layout(std430) buffer ReservoirsIn { Reservoir gReservoirsIn[]; }; // this frame's final reservoirs
#endif

void main() {
    visCacheBeginInvocation();
    uint index = gl_WorkGroupID.x * kFinalTraceGroupSize + gl_LocalInvocationIndex;
    bool inside = index < gFinalTraceCount;
    ivec2 ip = ivec2(0);
    uint rays = 0u;
    if (inside) {
        FinalTraceRequest r = gFinalTraceQueue[index];
        ip = ivec2(r.pixelU.x & 0xffffu, r.pixelU.x >> 16u);
        float hitT = traceOcclusionDistance(r.originTMax.xyz, r.rayDir.xyz, r.originTMax.w);
        bool visible = hitT < 0.0;
        rays = 1u;
        VisCacheQuery q = tableRuleQuery(r.posMu.xyz, r.normalP.xyz, r.dirDistance.xyz, r.dirDistance.w);
        visCacheRecord(q, visible, hitT, visCacheFrameJitter(), uintBitsToFloat(r.pixelU.y), gVisCacheParams, gVisCacheStats);
        float mu = r.posMu.w, p = r.normalP.w;
        vec3 L = imageLoad(gColor, ip).rgb + r.weight.rgb * (((visible ? 1.0 : 0.0) - mu) / p);
        // As FinalShading: a non-finite pixel is written as black and counted, never propagated.
        imageStore(gColor, ip, vec4(finiteOrZero(L), 1.0));
#if RESTIRDI_DISCARD_INVISIBLE
        // discardInvisibleSamples, as in FinalShading: the traced sample is occluded here.
        if (!visible) {
            uint pixelIndex = uint(ip.y) * gFrameDim.x + uint(ip.x);
            gReservoirsIn[pixelIndex] = emptyReservoir(gReservoirsIn[pixelIndex].M);
        }
#endif
    }
    countRays(kCounterFinal, rays, ip, inside, false);
    endStage();
}
