#version 460
#extension GL_GOOGLE_include_directive : require
// Per-pixel error of `source` against `reference`, the running per-pixel moments of the source
// (for its mean bias and standard error), and one partial sum per 16x16 workgroup.
//
// Metrics (RGB only; alpha is ignored), per pixel averaged over the three channels:
//   squared error          (a - b)^2
//   relative squared error (a - b)^2 / (b^2 + eps)    eps = gEpsilon (default 1e-2), so a black
//                          reference pixel weighs like one of value 0.1 instead of dividing by 0
//   absolute error         |a - b|
//
// Moments: Welford's update (Welford 1962; Chan, Golub & LeVeque 1983) of the mean and of
// M2 = sum (x - mean)^2, rather than plain float sums of x and x^2. Both need two RGBA32F
// textures, but var = (sum x^2 - (sum x)^2 / n) / (n - 1) cancels catastrophically in float once
// the mean is large against the spread (a bright pixel with little noise loses every digit of
// its variance after a few thousand frames); Welford's M2 only ever adds non-negative terms of
// the size of the spread itself.
#include "RenderPasses/ErrorMeasure/ErrorMeasure.glsl"

#ifndef SOURCE_FORMAT
#define SOURCE_FORMAT rgba32f
#endif
#ifndef REFERENCE_FORMAT
#define REFERENCE_FORMAT rgba32f
#endif
#ifndef is_valid_gError
#define is_valid_gError 0
#endif
#ifndef is_valid_gBias
#define is_valid_gBias 0
#endif
#ifndef is_valid_gBiasStdErr
#define is_valid_gBiasStdErr 0
#endif

layout(local_size_x = 16, local_size_y = 16) in;

layout(std140) uniform ErrorMeasureParams {
    uvec2 gFrameDim;
    float gEpsilon;
    float gBiasSigma;   ///< k in |bias| <= k * stderr
    uint gBiasFrames;   ///< n: the index of this frame's sample in the moments, starting at 1
};

layout(SOURCE_FORMAT) uniform readonly image2D gSource;
layout(REFERENCE_FORMAT) uniform readonly image2D gReference;
layout(rgba32f) uniform image2D gMomentMean; ///< rgb: mean of the source over the n frames
layout(rgba32f) uniform image2D gMomentM2;   ///< rgb: sum of squared deviations from that mean
#if is_valid_gError
layout(rgba32f) uniform writeonly image2D gError;
#endif
#if is_valid_gBias
layout(rgba32f) uniform writeonly image2D gBias;
#endif
#if is_valid_gBiasStdErr
layout(rgba32f) uniform writeonly image2D gBiasStdErr;
#endif

layout(std430) buffer ErrorPartials { ErrorPartial gPartials[]; };

void main() {
    const uvec2 pixel = gl_GlobalInvocationID.xy;
    const bool inside = all(lessThan(pixel, gFrameDim));
    const ivec2 p = ivec2(pixel);

    vec4 floatSums = vec4(0.0);  // squared, relative squared, absolute error, bias
    uvec4 countSums = uvec4(0u); // finite, non-finite, bias-finite, within k sigma
    // Threads outside the frame contribute zeros but still take part in the reduction's barriers.
    if (inside) {
        const vec3 a = imageLoad(gSource, p).rgb;
        const vec3 b = imageLoad(gReference, p).rgb;
        const vec3 diff = a - b;
        const vec3 squared = diff * diff;
        const vec3 relative = squared / (b * b + vec3(gEpsilon));
        if (isFiniteRGB(a) && isFiniteRGB(b)) {
            floatSums.x = (squared.r + squared.g + squared.b) / 3.0;
            floatSums.y = (relative.r + relative.g + relative.b) / 3.0;
            floatSums.z = (abs(diff.r) + abs(diff.g) + abs(diff.b)) / 3.0;
            countSums.x = 1u;
        } else {
            countSums.y = 1u;
        }
#if is_valid_gError
        // Non-finite pixels stay non-finite here: the heat map shows them, it does not hide them.
        imageStore(gError, p, vec4(relative, 1.0));
#endif

        // The first frame replaces the moments outright: the old contents (another size, a
        // reset, never written) must not leak in, not even as 0 * NaN.
        vec3 mean = a;
        vec3 m2 = vec3(0.0);
        if (gBiasFrames > 1u) {
            const vec3 oldMean = imageLoad(gMomentMean, p).rgb;
            mean = oldMean + (a - oldMean) / float(gBiasFrames);
            m2 = imageLoad(gMomentM2, p).rgb + (a - oldMean) * (a - mean);
        }
        imageStore(gMomentMean, p, vec4(mean, 1.0));
        imageStore(gMomentM2, p, vec4(m2, 1.0));

        // Standard error of the mean with the unbiased sample variance M2 / (n - 1); with a
        // single frame there is no spread to measure and it is 0.
        const float n = float(gBiasFrames);
        const vec3 stdErr = gBiasFrames > 1u ? sqrt(max(m2, vec3(0.0)) / ((n - 1.0) * n)) : vec3(0.0);
        const vec3 bias = mean - b;
#if is_valid_gBias
        imageStore(gBias, p, vec4(bias, 1.0));
#endif
#if is_valid_gBiasStdErr
        imageStore(gBiasStdErr, p, vec4(stdErr, 1.0));
#endif
        if (isFiniteRGB(bias) && isFiniteRGB(stdErr)) {
            floatSums.w = (bias.r + bias.g + bias.b) / 3.0;
            countSums.z = 1u;
            countSums.w = all(lessThanEqual(abs(bias), gBiasSigma * stdErr)) ? 1u : 0u;
        }
    }

    const ErrorPartial partial = reduceErrorPartial(floatSums, countSums);
    if (gl_LocalInvocationIndex == 0u) {
        const uint group = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
        gPartials[group] = partial;
    }
}
