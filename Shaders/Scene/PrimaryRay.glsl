#ifndef VISCACHE_SCENE_PRIMARY_RAY_GLSL
#define VISCACHE_SCENE_PRIMARY_RAY_GLSL
// The camera ray of a pixel as GBufferRT and VBufferRT shoot it: through the pixel centre
// (samplePattern "Center") or through a random point of the pixel, new each frame ("Uniform");
// from a random point of the camera's lens where it has an aperture (Falcor's thin lens).
#include "Common/Math.glsl"
#include "Common/Random.glsl"

layout(local_size_x = 8, local_size_y = 8) in;

layout(std140) uniform PrimaryRayParams {
    uvec2 gFrameDim;
    uint gFrameIndex;
    uint gSeed;
    uint gJitter;
    uint gUseDof;    // Falcor's useDOF: 0 keeps the pinhole whatever the aperture
};

vec2 primaryRayJitter(uvec2 pixel) {
    if (gJitter == 0u) return vec2(0.5);
    SampleGenerator sg = createSampleGenerator(pixel, gFrameIndex, gSeed, 0x6b75u);
    return sampleNext2D(sg);
}

/// The depth a rasterizer would store (Falcor's `depth`): NDC z of a [0, 1] depth range
/// between the camera's near and far planes, for the view depth `linearZ`.
float ndcDepth(float linearZ) {
    vec4 nearFar = gSceneConstants.camera.nearFar;
    return nearFar.y / (nearFar.y - nearFar.x) * (1.0 - nearFar.x / linearZ);
}

/// The camera ray through `pixel` + `jitter`. With an aperture radius r > 0 (and useDOF) it
/// starts at a uniform point of the disk of radius r around the camera position, in the image
/// plane's right/up directions, and goes through the point the pinhole ray reaches at view depth
/// `focalDistance`: surfaces at that depth stay sharp, others blur as through a thin lens.
Ray generateCameraRay(uvec2 pixel, vec2 jitter) {
    Ray ray = generatePrimaryRay(pixel, gFrameDim, jitter);
    CameraData cam = gSceneConstants.camera;
    float apertureRadius = cam.nearFar.w;
    if (gUseDof == 0u || !(apertureRadius > 0.0)) return ray;
    vec3 focus = ray.origin + ray.dir * (cam.nearFar.z / dot(ray.dir, cam.forwardW.xyz));
    SampleGenerator sg = createSampleGenerator(pixel, gFrameIndex, gSeed, 0x1e45u);
    vec2 u = sampleNext2D(sg);
    float radius = apertureRadius * sqrt(u.x);
    float angle = 2.0 * M_PI * u.y;
    ray.origin += radius * (cos(angle) * cam.rightW.xyz + sin(angle) * cam.upW.xyz);
    ray.dir = normalize(focus - ray.origin);
    return ray;
}

#endif
