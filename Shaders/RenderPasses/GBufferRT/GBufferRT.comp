#version 460
#extension GL_GOOGLE_include_directive : require
// One primary ray per pixel; writes the G-buffer channels of GBufferRT: our own, and those of
// Falcor's GBufferRT with its names, formats and meanings (texC ... mask).
#include "Scene/PrimaryHit.glsl"
#include "Scene/SceneHistory.glsl"
#include "Common/Random.glsl"
#include "Scene/PrimaryRay.glsl"

layout(rgba32f) uniform writeonly image2D gPosW;
layout(rgba32f) uniform writeonly image2D gNormW;
layout(rgba32f) uniform writeonly image2D gFaceNormalW;
layout(rgba32f) uniform writeonly image2D gAlbedo;
layout(rgba32f) uniform writeonly image2D gViewW;
layout(rg32f) uniform writeonly image2D gLinearZ;
layout(rgba32f) uniform writeonly image2D gMtlParams;
layout(rgba32f) uniform writeonly image2D gEmissive;
layout(rg32f) uniform writeonly image2D gMotionVector;
layout(rg32f) uniform writeonly image2D gTexC;
layout(rgba32f) uniform writeonly image2D gTangentW;
layout(r32f) uniform writeonly image2D gDepth;
layout(rgba16f) uniform writeonly image2D gMotionVectorW;
layout(rgba32f) uniform writeonly image2D gGuideNormalW;
layout(rgba32f) uniform writeonly image2D gDiffOpacity;
layout(rgba32f) uniform writeonly image2D gSpecRough;
layout(r32f) uniform writeonly image2D gDisocclusion;
layout(r32f) uniform writeonly image2D gMask;
layout(rgba32ui) uniform writeonly uimage2D gVBuffer;
layout(rgba16f) uniform writeonly image2D gTexGrads;
layout(rgba32ui) uniform writeonly uimage2D gMaterialData;
layout(rgba16f) uniform writeonly image2D gNormalWRoughnessMaterialID;

// Falcor's LobeType bits of the lobes the glTF BRDF has (Common/BRDF.glsl): Lambert diffuse and
// GGX specular reflection.
const uint kLobesDiffuseAndSpecularReflection = 0x01u | 0x02u;

/// A unit direction on the octahedral map, in [0, 1]^2 (Falcor's ndir_to_oct_unorm).
vec2 octahedralUnorm(vec3 n) {
    vec2 p = n.xy / (abs(n.x) + abs(n.y) + abs(n.z));
    if (n.z < 0.0) p = (1.0 - abs(p.yx)) * vec2(p.x >= 0.0 ? 1.0 : -1.0, p.y >= 0.0 ? 1.0 : -1.0);
    return p * 0.5 + 0.5;
}

// Falcor's linearZ of background: an arbitrary depth far beyond any scene.
const float kBackgroundLinearZ = 1.0e8;

/// Falcor's linearZ slope: how much the view depth changes to the neighbouring pixels' rays on
/// the plane of the hit triangle (the larger of the steps right and down). A plane seen edge-on
/// from a neighbour's ray gets the pixel's own depth, a step as large as a discontinuity.
float linearZSlope(uvec2 pixel, vec2 jitter, vec3 posW, vec3 faceNormalW, float linearZ) {
    vec3 forward = gSceneConstants.camera.forwardW.xyz;
    float slope = 0.0;
    for (int axis = 0; axis < 2; ++axis) {
        Ray neighbour = generatePrimaryRay(pixel, gFrameDim, jitter + (axis == 0 ? vec2(1.0, 0.0) : vec2(0.0, 1.0)));
        float facing = dot(neighbour.dir, faceNormalW);
        if (abs(facing) < 1.0e-6) return linearZ;
        float t = dot(posW - neighbour.origin, faceNormalW) / facing;
        slope = max(slope, abs(t * dot(neighbour.dir, forward) - linearZ));
    }
    return slope;
}

/// Falcor's `disocclusion`: last frame's view depth of the point minus this frame's.
float disocclusion(vec3 prevPosW, float linearZ) {
    return dot(prevPosW - gPrevCamera.positionW.xyz, gPrevCamera.forwardW.xyz) - linearZ;
}

void storeMiss(ivec2 ip, Ray ray) {
    imageStore(gPosW, ip, vec4(0.0));
    imageStore(gNormW, ip, vec4(0.0));
    imageStore(gFaceNormalW, ip, vec4(0.0));
    imageStore(gAlbedo, ip, vec4(0.0));
    imageStore(gViewW, ip, vec4(-ray.dir, 0.0));
    imageStore(gLinearZ, ip, vec4(kBackgroundLinearZ, 0.0, 0.0, 0.0));
    imageStore(gMtlParams, ip, vec4(0.0));
    imageStore(gEmissive, ip, vec4(0.0));
    imageStore(gMotionVector, ip, vec4(0.0));
    imageStore(gTexC, ip, vec4(0.0));
    imageStore(gTangentW, ip, vec4(0.0));
    imageStore(gDepth, ip, vec4(1.0)); // the far plane, as a cleared depth buffer
    imageStore(gMotionVectorW, ip, vec4(0.0));
    imageStore(gGuideNormalW, ip, vec4(0.0));
    imageStore(gDiffOpacity, ip, vec4(0.0));
    imageStore(gSpecRough, ip, vec4(0.0));
    imageStore(gDisocclusion, ip, vec4(0.0));
    imageStore(gMask, ip, vec4(0.0));
    imageStore(gVBuffer, ip, uvec4(0u));
    imageStore(gTexGrads, ip, vec4(0.0));
    imageStore(gMaterialData, ip, uvec4(0u));
    imageStore(gNormalWRoughnessMaterialID, ip, vec4(0.0));
}

/// Falcor's channels of a hit: the glTF metallic-roughness split into its diffuse albedo and
/// specular reflectance at normal incidence (Common/BRDF.glsl's f0), opacity 1 as in Falcor.
void storeFalcorChannels(ivec2 ip, HitInfo hit, SurfaceHit s, PrimaryHit p) {
    vec3 prevPosW = previousPosition(hit, p.posW);
    imageStore(gTexC, ip, vec4(s.uv.xy, 0.0, 0.0));
    imageStore(gTangentW, ip, s.tangentW);
    imageStore(gDepth, ip, vec4(ndcDepth(p.linearZ)));
    imageStore(gMotionVectorW, ip, vec4(prevPosW - p.posW, 0.0));
    imageStore(gGuideNormalW, ip, vec4(p.N, 0.0));
    imageStore(gDiffOpacity, ip, vec4(p.baseColor.rgb * (1.0 - p.metallic), 1.0));
    imageStore(gSpecRough, ip, vec4(mix(vec3(0.04), p.baseColor.rgb, p.metallic), p.roughness));
    imageStore(gDisocclusion, ip, vec4(disocclusion(prevPosW, p.linearZ)));
    imageStore(gMask, ip, vec4(1.0));
    imageStore(gVBuffer, ip, packVBuffer(hit));
    // Falcor's default texLOD (Mip0) writes no gradients; the textures here are filtered by ray
    // cones, which have none either.
    imageStore(gTexGrads, ip, vec4(0.0));
    imageStore(gMaterialData, ip, uvec4(p.materialIndex, 0u, 0u, kLobesDiffuseAndSpecularReflection));
    // Falcor writes material ID 0 into this channel.
    imageStore(gNormalWRoughnessMaterialID, ip, vec4(octahedralUnorm(p.N), p.roughness, 0.0));
}

void main() {
    uvec2 pixel = gl_GlobalInvocationID.xy;
    if (any(greaterThanEqual(pixel, gFrameDim))) return;
    ivec2 ip = ivec2(pixel);
    vec2 jitter = primaryRayJitter(pixel);
    Ray ray = generateCameraRay(pixel, jitter);
    HitInfo hit;
    if (!traceClosestHit(ray, hit)) {
        storeMiss(ip, ray);
        return;
    }
    SurfaceHit s = loadSurfaceHit(hit, ray.dir);
    PrimaryHit p = evalPrimaryHit(s, ray.dir, hit.t, gFrameDim);
    imageStore(gPosW, ip, vec4(p.posW, 1.0));
    imageStore(gNormW, ip, vec4(p.N, 0.0));
    imageStore(gFaceNormalW, ip, vec4(p.faceNormalW, 0.0));
    imageStore(gAlbedo, ip, p.baseColor);
    imageStore(gViewW, ip, vec4(p.viewW, 0.0));
    imageStore(gLinearZ, ip, vec4(p.linearZ, linearZSlope(pixel, jitter, p.posW, p.faceNormalW, p.linearZ), 0.0, 0.0));
    imageStore(gMtlParams, ip, vec4(p.metallic, p.roughness, float(p.materialIndex), 0.0));
    imageStore(gEmissive, ip, vec4(p.emissive, 0.0));
    imageStore(gMotionVector, ip, vec4(motionVector(hit, p.posW, vec2(pixel) + jitter, gFrameDim), 0.0, 0.0));
    storeFalcorChannels(ip, hit, s, p);
}
