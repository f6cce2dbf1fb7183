#version 460
// Running mean of the input over frames (Falcor's AccumulatePass).
//
// The mean is updated incrementally, mean_n = mean_{n-1} + (x_n - mean_{n-1}) / n, in one
// RGBA32F texture, rather than as a float sum divided by n. A plain float sum loses precision
// as it grows (after 2^24 frames of 1.0 it stops changing at all); the incremental mean stays at
// the magnitude of the signal, and its rounding errors (<= eps |mean| per frame, entering the
// final mean with weight k/n) add up to about eps * sqrt(n) relative error -- for n = 10^6
// frames about 6e-5, an order of magnitude below the Monte Carlo noise (~1/sqrt(n) = 1e-3
// relative for a unit-variance estimator) of the image being averaged. A Kahan-compensated sum would be more accurate still, but needs a second
// RGBA32F texture and the `precise` qualifier on every step (or the compiler may legally fold
// the compensation away), for an error that is already far below the noise.
layout(local_size_x = 16, local_size_y = 16) in;

#ifndef INPUT_FORMAT
#define INPUT_FORMAT rgba32f
#endif

// Must match AccumulatePass.cpp's Mode.
#define MODE_PASS_THROUGH 0u
#define MODE_ACCUMULATE 1u
#define MODE_HOLD 2u

layout(INPUT_FORMAT) uniform readonly image2D gInput;
layout(rgba32f) uniform image2D gMean;
layout(rgba32f) uniform writeonly image2D gOutput;

layout(std140) uniform PassParams {
    uvec2 gFrameDim;
    uint gMode;
    uint gSampleCount; ///< n: the index of this frame's sample in the mean, starting at 1
};

void main() {
    const uvec2 pixel = gl_GlobalInvocationID.xy;
    if (any(greaterThanEqual(pixel, gFrameDim))) return;
    const ivec2 p = ivec2(pixel);

    vec4 result;
    if (gMode == MODE_PASS_THROUGH) {
        result = imageLoad(gInput, p);
    } else if (gMode == MODE_HOLD) {
        result = imageLoad(gMean, p);
    } else {
        const vec4 x = imageLoad(gInput, p);
        // The first sample replaces the mean outright: the old contents (another scene, another
        // size, or never written) must not leak in, not even as 0 * NaN.
        if (gSampleCount <= 1u) {
            result = x;
        } else {
            const vec4 mean = imageLoad(gMean, p);
            result = mean + (x - mean) / float(gSampleCount);
        }
        imageStore(gMean, p, result);
    }
    imageStore(gOutput, p, result);
}
