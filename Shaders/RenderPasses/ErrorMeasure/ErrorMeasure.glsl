// Shared by ErrorMeasure.comp and ErrorReduce.comp: the per-workgroup partial sums and the
// layout of the final result the host reads back (ErrorMeasure.cpp's MeasureResult mirrors it).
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

#endif
