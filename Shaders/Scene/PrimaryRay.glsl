#ifndef VISCACHE_SCENE_PRIMARY_RAY_GLSL
#define VISCACHE_SCENE_PRIMARY_RAY_GLSL
// The camera ray of a pixel as GBufferRT and VBufferRT shoot it: through the pixel centre
// (samplePattern "Center") or through a random point of the pixel, new each frame ("Uniform").
#include "Common/Random.glsl"

layout(local_size_x = 8, local_size_y = 8) in;

layout(std140) uniform PrimaryRayParams {
    uvec2 gFrameDim;
    uint gFrameIndex;
    uint gSeed;
    uint gJitter;
};

vec2 primaryRayJitter(uvec2 pixel) {
    if (gJitter == 0u) return vec2(0.5);
    SampleGenerator sg = createSampleGenerator(pixel, gFrameIndex, gSeed, 0x6b75u);
    return sampleNext2D(sg);
}

#endif
