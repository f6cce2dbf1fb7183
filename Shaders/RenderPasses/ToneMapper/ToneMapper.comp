#version 460
// Tone mapping for display: exposure, an operator (TONE_MAPPER_OPERATOR), optional clamp to
// [0,1], and sRGB encoding, so the output can be written to an 8-bit PNG as it is.
//
// Non-finite policy: a pixel with any NaN or Inf channel is written as opaque black. Its value is
// unknown, and black keeps it visible as a defect instead of passing for a highlight.
// Negative values (which unbiased control-variate estimates can produce) are set to 0 before the
// operator: a display has no negative light, and Reinhard's c/(1+L) has a pole at L = -1.
// Alpha is written as 1: a display image is opaque whatever the renderer left in alpha.
layout(local_size_x = 16, local_size_y = 16) in;

#include "RenderPasses/ToneMapper/ToneMapping.glsl"

#ifndef INPUT_FORMAT
#define INPUT_FORMAT rgba32f
#endif
#ifndef AUTO_EXPOSURE
#define AUTO_EXPOSURE 0
#endif
// Must match ToneMapper.cpp's Operator.
#define OPERATOR_LINEAR 0
#define OPERATOR_ACES 1
#define OPERATOR_REINHARD 2
#ifndef TONE_MAPPER_OPERATOR
#define TONE_MAPPER_OPERATOR OPERATOR_ACES
#endif

layout(INPUT_FORMAT) uniform readonly image2D gSrc;
layout(rgba32f) uniform writeonly image2D gDst;
#if AUTO_EXPOSURE
layout(r32f) uniform readonly image2D gExposure;
#endif

layout(std140) uniform PassParams {
    uvec2 gFrameDim;
    float gExposureScale; ///< 2^exposure (EV)
    uint gClamp;          ///< non-zero: clamp the operator's output to [0,1]
};

vec3 toneMap(vec3 color) {
#if TONE_MAPPER_OPERATOR == OPERATOR_LINEAR
    return color;
#elif TONE_MAPPER_OPERATOR == OPERATOR_ACES
    return toneMapAces(color);
#elif TONE_MAPPER_OPERATOR == OPERATOR_REINHARD
    return toneMapReinhard(color);
#else
#error unknown TONE_MAPPER_OPERATOR
#endif
}

void main() {
    const uvec2 pixel = gl_GlobalInvocationID.xy;
    if (any(greaterThanEqual(pixel, gFrameDim))) return;
    const ivec2 p = ivec2(pixel);

    const vec3 color = imageLoad(gSrc, p).rgb;
    vec3 result = vec3(0.0);
    if (isFinite(color)) {
        float scale = gExposureScale;
#if AUTO_EXPOSURE
        scale *= imageLoad(gExposure, ivec2(0)).x;
#endif
        vec3 mapped = toneMap(clamp(color * scale, 0.0, kMaxScaledRadiance));
        if (gClamp != 0u) mapped = clamp(mapped, 0.0, 1.0);
        result = linearToSrgb(mapped);
    }
    imageStore(gDst, p, vec4(result, 1.0));
}
