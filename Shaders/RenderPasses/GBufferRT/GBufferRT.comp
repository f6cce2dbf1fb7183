#version 460
#extension GL_GOOGLE_include_directive : require
// One primary ray per pixel; writes the G-buffer channels of GBufferRT.
#include "Scene/PrimaryHit.glsl"
#include "Scene/SceneHistory.glsl"
#include "Common/Random.glsl"
#include "Scene/PrimaryRay.glsl"

layout(rgba32f) uniform writeonly image2D gPosW;
layout(rgba32f) uniform writeonly image2D gNormW;
layout(rgba32f) uniform writeonly image2D gFaceNormalW;
layout(rgba32f) uniform writeonly image2D gAlbedo;
layout(rgba32f) uniform writeonly image2D gViewW;
layout(r32f) uniform writeonly image2D gLinearZ;
layout(rgba32f) uniform writeonly image2D gMtlParams;
layout(rgba32f) uniform writeonly image2D gEmissive;
layout(rg32f) uniform writeonly image2D gMotionVector;

void main() {
    uvec2 pixel = gl_GlobalInvocationID.xy;
    if (any(greaterThanEqual(pixel, gFrameDim))) return;
    ivec2 ip = ivec2(pixel);
    vec2 jitter = primaryRayJitter(pixel);
    Ray ray = generatePrimaryRay(pixel, gFrameDim, jitter);
    HitInfo hit;
    if (!traceClosestHit(ray, hit)) {
        imageStore(gPosW, ip, vec4(0.0));
        imageStore(gNormW, ip, vec4(0.0));
        imageStore(gFaceNormalW, ip, vec4(0.0));
        imageStore(gAlbedo, ip, vec4(0.0));
        imageStore(gViewW, ip, vec4(-ray.dir, 0.0));
        imageStore(gLinearZ, ip, vec4(0.0));
        imageStore(gMtlParams, ip, vec4(0.0));
        imageStore(gEmissive, ip, vec4(0.0));
        imageStore(gMotionVector, ip, vec4(0.0));
        return;
    }
    SurfaceHit s = loadSurfaceHit(hit, ray.dir);
    PrimaryHit p = evalPrimaryHit(s, ray.dir, hit.t, gFrameDim);
    imageStore(gPosW, ip, vec4(p.posW, 1.0));
    imageStore(gNormW, ip, vec4(p.N, 0.0));
    imageStore(gFaceNormalW, ip, vec4(p.faceNormalW, 0.0));
    imageStore(gAlbedo, ip, p.baseColor);
    imageStore(gViewW, ip, vec4(p.viewW, 0.0));
    imageStore(gLinearZ, ip, vec4(p.linearZ));
    imageStore(gMtlParams, ip, vec4(p.metallic, p.roughness, float(p.materialIndex), 0.0));
    imageStore(gEmissive, ip, vec4(p.emissive, 0.0));
    imageStore(gMotionVector, ip, vec4(motionVector(hit, p.posW, vec2(pixel) + jitter, gFrameDim), 0.0, 0.0));
}
