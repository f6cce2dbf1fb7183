// Shared by ErrorMeasure.comp and ErrorReduce.comp: the per-workgroup partial sums, the
// layout of the final result the host reads back (ErrorMeasure.cpp's MeasureResult mirrors it)
// and the workgroup reduction both stages end with.
#ifndef ERROR_MEASURE_GLSL
#define ERROR_MEASURE_GLSL

#define ERROR_MEASURE_GROUP_SIZE 256u

// One workgroup's sums (std430: 8 words, 32 bytes). Floats are sums of per-pixel values that
// are already averaged over RGB; the counts are exact integers.
struct ErrorPartial {
    float squaredError;         ///< sum over finite pixels of mean_c (a - b)^2
    float relativeSquaredError; ///< sum over finite pixels of mean_c (a - b)^2 / (b^2 + eps)
    float absoluteError;        ///< sum over finite pixels of mean_c |a - b|
    float biasSum;              ///< sum over pixels with a finite bias of mean_c (mean(x) - b)
    uint finitePixels;          ///< pixels whose source and reference RGB are all finite
    uint nonFinitePixels;       ///< the others (each pixel counted once)
    uint biasFinitePixels;      ///< pixels whose accumulated bias and standard error are finite
    uint biasWithinSigma;       ///< of those, pixels with |bias_c| <= k * stderr_c in every channel
};

// Bit test rather than isnan()/isinf(): a compiler that assumes finite math may fold those to
// false, and a metric that silently skips a NaN is worse than no metric.
bool isFiniteFloat(float x) { return (floatBitsToUint(x) & 0x7f800000u) != 0x7f800000u; }
bool isFiniteRGB(vec3 v) { return isFiniteFloat(v.r) && isFiniteFloat(v.g) && isFiniteFloat(v.b); }

// reduceErrorPartial's scratch: one slot per invocation of the workgroup.
shared vec4 sFloatSums[ERROR_MEASURE_GROUP_SIZE];
shared uvec4 sCountSums[ERROR_MEASURE_GROUP_SIZE];

/// The sum over the workgroup of every invocation's `floatSums` (squared, relative squared,
/// absolute error, bias) and `countSums` (finite, non-finite, bias-finite, within k sigma), as
/// one ErrorPartial. Every invocation must call it (it holds barriers); the result is the same
/// in all of them. A tree reduction in shared memory: log2(256) = 8 rounding steps per sum, so
/// the relative error of a sum stays near 8 * 2^-24 instead of growing with the pixel count.
ErrorPartial reduceErrorPartial(vec4 floatSums, uvec4 countSums) {
    const uint index = gl_LocalInvocationIndex;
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
    const vec4 f = sFloatSums[0];
    const uvec4 c = sCountSums[0];
    return ErrorPartial(f.x, f.y, f.z, f.w, c.x, c.y, c.z, c.w);
}

#endif
