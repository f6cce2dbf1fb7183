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
    const ErrorPartial result = reduceErrorPartial(floatSums, countSums);
    if (index == 0u) gResult = result;
}
