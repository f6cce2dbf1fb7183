#version 460
#extension GL_GOOGLE_include_directive : require
// One primary ray per pixel (alpha test included); writes which triangle it hit and where
// (packVBuffer in Scene/PrimaryHit.glsl), motion, view vector, depth and Falcor's hit mask.
#include "Scene/PrimaryHit.glsl"
#include "Scene/SceneHistory.glsl"
#include "Scene/PrimaryRay.glsl"

layout(rgba32ui) uniform writeonly uimage2D gVBuffer;
layout(rg32f) uniform writeonly image2D gMotionVector;
layout(rgba32f) uniform writeonly image2D gViewW;
layout(r32f) uniform writeonly image2D gDepth;
layout(r32f) uniform writeonly image2D gMask;

void main() {
    uvec2 pixel = gl_GlobalInvocationID.xy;
    if (any(greaterThanEqual(pixel, gFrameDim))) return;
    ivec2 ip = ivec2(pixel);
    vec2 jitter = primaryRayJitter(pixel);
    Ray ray = generateCameraRay(pixel, jitter);
    HitInfo hit;
    imageStore(gViewW, ip, vec4(-ray.dir, 0.0));
    if (!traceClosestHit(ray, hit)) {
        imageStore(gVBuffer, ip, uvec4(0u));
        imageStore(gMotionVector, ip, vec4(0.0));
        imageStore(gDepth, ip, vec4(1.0)); // the far plane, as a cleared depth buffer
        imageStore(gMask, ip, vec4(0.0));
        return;
    }
    imageStore(gVBuffer, ip, packVBuffer(hit));
    vec3 posW = loadSurfaceHitUnoriented(hit).posW;
    imageStore(gMotionVector, ip, vec4(motionVector(hit, posW, vec2(pixel) + jitter, gFrameDim), 0.0, 0.0));
    imageStore(gDepth, ip, vec4(ndcDepth(hit.t * dot(ray.dir, gSceneConstants.camera.forwardW.xyz))));
    imageStore(gMask, ip, vec4(1.0));
}
