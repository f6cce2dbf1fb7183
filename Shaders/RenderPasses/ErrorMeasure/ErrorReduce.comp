#version 460
#extension GL_GOOGLE_include_directive : require
// Stage 2 of 2: one workgroup sums the per-workgroup partials of ErrorMeasure.comp into one
// ErrorPartial that the host reads back after the frame (ErrorMeasure::endFrame), so the frame
// itself never waits on the host.
#include "RenderPasses/ErrorMeasure/ErrorMeasure.glsl"

layout(local_size_x = 256) in;

layout(std140) uniform ErrorReduceParams {
    uint gPartialCount;
};

layout(std430) readonly buffer ErrorPartials { ErrorPartial gPartials[]; };
layout(std430) writeonly buffer ErrorResult { ErrorPartial gResult; };

shared vec4 sFloatSums[ERROR_MEASURE_GROUP_SIZE];
shared uvec4 sCountSums[ERROR_MEASURE_GROUP_SIZE];

void main() {
    const uint index = gl_LocalInvocationIndex;
    vec4 floatSums = vec4(0.0);
    uvec4 countSums = uvec4(0u);
    for (uint i = index; i < gPartialCount; i += ERROR_MEASURE_GROUP_SIZE) {
        const ErrorPartial partial = gPartials[i];
        floatSums += vec4(partial.squaredError, partial.relativeSquaredError, partial.absoluteError, partial.biasSum);
        countSums += uvec4(partial.finitePixels, partial.nonFinitePixels, partial.biasFinitePixels,
                           partial.biasWithinSigma);
    }
    sFloatSums[index] = floatSums;
    sCountSums[index] = countSums;
    barrier();
    for (uint stride = ERROR_MEASURE_GROUP_SIZE / 2u; stride > 0u; stride >>= 1u) {
        if (index < stride) {
            sFloatSums[index] += sFloatSums[index + stride];
            sCountSums[index] += sCountSums[index + stride];
        }
        barrier();
    }
    if (index == 0u) {
        const vec4 f = sFloatSums[0];
        const uvec4 c = sCountSums[0];
        gResult = ErrorPartial(f.x, f.y, f.z, f.w, c.x, c.y, c.z, c.w);
    }
}
