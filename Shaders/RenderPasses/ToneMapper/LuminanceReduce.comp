#version 460
// Auto exposure, stage 2 of 2: one workgroup sums the per-workgroup partials of stage 1 and
// writes the exposure scale key / exp(mean log luminance) to a 1x1 texture that the tone-mapping
// stage reads, so the exposure never goes through the host (no read-back stall in the frame).
// A frame without a single finite pixel gets scale 1.
layout(local_size_x = 256) in;

#include "RenderPasses/ToneMapper/ToneMapping.glsl"

layout(rg32f) uniform readonly image2D gPartials;
layout(r32f) uniform writeonly image2D gExposure;

layout(std140) uniform PassParams {
    uvec2 gPartialDim;
};

shared vec2 sSums[256];

void main() {
    const uint index = gl_LocalInvocationIndex;
    const uint count = gPartialDim.x * gPartialDim.y;
    vec2 sum = vec2(0.0);
    for (uint i = index; i < count; i += 256u)
        sum += imageLoad(gPartials, ivec2(i % gPartialDim.x, i / gPartialDim.x)).xy;
    sSums[index] = sum;
    barrier();
    for (uint stride = 128u; stride > 0u; stride >>= 1u) {
        if (index < stride) sSums[index] += sSums[index + stride];
        barrier();
    }
    if (index == 0u) {
        const vec2 total = sSums[0];
        // exp(-mean) rather than key / exp(mean): the mean is at least log(delta) ~ -9.2, so the
        // factor stays below 1e4 and finite either way, but one operation less rounds less.
        const float scale = total.y > 0.0 ? kAutoExposureKey * exp(-total.x / total.y) : 1.0;
        imageStore(gExposure, ivec2(0), vec4(scale, 0.0, 0.0, 0.0));
    }
}
