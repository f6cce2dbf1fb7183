#ifndef VISCACHE_COMMON_RANDOM_GLSL
#define VISCACHE_COMMON_RANDOM_GLSL

/// PCG hash (Jarzynski & Olano 2020, "Hash Functions for GPU Rendering"): one 32-bit state
/// per pixel, good statistical quality at a handful of instructions.
uint pcgHash(uint v) {
    uint state = v * 747796405u + 2891336453u;
    uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

/// A per-pixel, per-frame random stream (Falcor's SampleGenerator in spirit). `seed` separates
/// independent runs; `stream` separates passes that must not share numbers.
struct SampleGenerator {
    uint state;
};

SampleGenerator createSampleGenerator(uvec2 pixel, uint frame, uint seed, uint stream) {
    SampleGenerator sg;
    sg.state = pcgHash(pixel.x ^ pcgHash(pixel.y ^ pcgHash(frame ^ pcgHash(seed ^ pcgHash(stream)))));
    return sg;
}

/// Uniform in [0, 1): 24 high-quality bits mapped exactly to floats.
float sampleNext1D(inout SampleGenerator sg) {
    sg.state = pcgHash(sg.state);
    return float(sg.state >> 8) * (1.0 / 16777216.0);
}

vec2 sampleNext2D(inout SampleGenerator sg) {
    float x = sampleNext1D(sg);
    return vec2(x, sampleNext1D(sg));
}

#endif
