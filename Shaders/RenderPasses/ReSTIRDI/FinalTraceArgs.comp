#version 460
// The indirect dispatch arguments of FinalTrace.comp: one group per 64 queued final rays
// (FinalShading.comp counted them). One thread.
layout(local_size_x = 1) in;

layout(std430) buffer FinalTraceArgs {
    uint gFinalTraceGroupsX;
    uint gFinalTraceGroupsY;
    uint gFinalTraceGroupsZ;
    uint gFinalTraceCount;
};

const uint kFinalTraceGroupSize = 64u; // = kFinalTraceGroupSize in RenderPasses/ReSTIRDI/VisCacheHooks.glsl

void main() {
    gFinalTraceGroupsX = (gFinalTraceCount + kFinalTraceGroupSize - 1u) / kFinalTraceGroupSize;
    gFinalTraceGroupsY = 1u;
    gFinalTraceGroupsZ = 1u;
}
