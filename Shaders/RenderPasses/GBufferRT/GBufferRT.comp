#version 460
#extension GL_GOOGLE_include_directive : require
// One primary ray per pixel; writes the G-buffer channels of GBufferRT.
#include "Scene/Scene.glsl"
#include "Common/Random.glsl"

layout(local_size_x = 8, local_size_y = 8) in;

layout(std140) uniform GBufferParams {
    uvec2 gFrameDim;
    uint gFrameIndex;
    uint gSeed;
    uint gJitter;
};

layout(rgba32f) uniform writeonly image2D gPosW;
layout(rgba32f) uniform writeonly image2D gNormW;
layout(rgba32f) uniform writeonly image2D gFaceNormalW;
layout(rgba32f) uniform writeonly image2D gAlbedo;
layout(rgba32f) uniform writeonly image2D gViewW;
layout(r32f) uniform writeonly image2D gLinearZ;
layout(rgba32f) uniform writeonly image2D gMtlParams;
layout(rgba32f) uniform writeonly image2D gEmissive;

void main() {
    uvec2 pixel = gl_GlobalInvocationID.xy;
    if (any(greaterThanEqual(pixel, gFrameDim))) return;
    ivec2 ip = ivec2(pixel);
    vec2 jitter = vec2(0.5);
    if (gJitter != 0u) {
        SampleGenerator sg = createSampleGenerator(pixel, gFrameIndex, gSeed, 0x6b75u);
        jitter = sampleNext2D(sg);
    }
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
        return;
    }
    SurfaceHit s = loadSurfaceHit(hit, ray.dir);
    MaterialData m = gMaterials[s.materialIndex];
    imageStore(gPosW, ip, vec4(s.posW, 1.0));
    imageStore(gNormW, ip, vec4(s.normW, 0.0));
    imageStore(gFaceNormalW, ip, vec4(s.faceNormalW, 0.0));
    imageStore(gAlbedo, ip, m.baseColor);
    imageStore(gViewW, ip, vec4(-ray.dir, 0.0));
    imageStore(gLinearZ, ip, vec4(hit.t * dot(ray.dir, gSceneConstants.camera.forwardW.xyz)));
    imageStore(gMtlParams, ip, vec4(m.metallic, m.roughness, float(s.materialIndex), 0.0));
    imageStore(gEmissive, ip, vec4(m.emissive.rgb, 0.0));
}
