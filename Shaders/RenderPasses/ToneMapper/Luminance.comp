#version 460
// Auto exposure, stage 1 of 2: each 16x16 workgroup sums log(delta + L) over its finite pixels and
// counts them. Non-finite pixels are left out, so one NaN or Inf does not set the exposure of the
// whole frame. The partial sums go to one texel per workgroup (the count is a float: exact up to
// 2^24, far above the 256 pixels of a group and the pixels of any frame we render).
layout(local_size_x = 16, local_size_y = 16) in;

#include "RenderPasses/ToneMapper/ToneMapping.glsl"

#ifndef INPUT_FORMAT
#define INPUT_FORMAT rgba32f
#endif

layout(INPUT_FORMAT) uniform readonly image2D gSrc;
layout(rg32f) uniform writeonly image2D gPartials;

layout(std140) uniform PassParams {
    uvec2 gFrameDim;
};

shared vec2 sSums[256];

void main() {
    const uvec2 pixel = gl_GlobalInvocationID.xy;
    vec2 value = vec2(0.0);
    // No early return: every invocation must reach the barriers below.
    if (all(lessThan(pixel, gFrameDim))) {
        const vec3 color = imageLoad(gSrc, ivec2(pixel)).rgb;
        if (isFinite(color)) value = vec2(log(kLogLuminanceDelta + max(luminance(color), 0.0)), 1.0);
    }
    const uint index = gl_LocalInvocationIndex;
    sSums[index] = value;
    barrier();
    for (uint stride = 128u; stride > 0u; stride >>= 1u) {
        if (index < stride) sSums[index] += sSums[index + stride];
        barrier();
    }
    if (index == 0u) imageStore(gPartials, ivec2(gl_WorkGroupID.xy), vec4(sSums[0], 0.0, 0.0));
}
