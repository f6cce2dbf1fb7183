#ifndef VISCACHE_SCENE_SHADING_INPUTS_GLSL
#define VISCACHE_SCENE_SHADING_INPUTS_GLSL
// The shading points of a lighting pass (DirectLighting, ReSTIRDI), from whichever its graph
// connects: GBufferRT's channels (posW, normW, faceNormalW, albedo, viewW, optional mtlParams
// and emissive) or VBufferRT's `vbuffer`, rebuilt from the scene (is_valid_gVBuffer). Both give
// the same PrimaryHit; the V-buffer costs a material evaluation per load instead of six images.
#include "Scene/PrimaryHit.glsl"

#ifndef is_valid_gVBuffer
#define is_valid_gVBuffer 0
#endif
#ifndef is_valid_gMtlParams
#define is_valid_gMtlParams 0
#endif
#ifndef is_valid_gEmissive
#define is_valid_gEmissive 0
#endif

#if is_valid_gVBuffer
layout(rgba32ui) uniform readonly uimage2D gVBuffer;

bool loadShadingInputs(ivec2 pixel, uvec2 frameDim, out PrimaryHit p) {
    return loadPrimaryHit(imageLoad(gVBuffer, pixel), frameDim, p);
}
#else
layout(rgba32f) uniform readonly image2D gPosW;
layout(rgba32f) uniform readonly image2D gNormW;
layout(rgba32f) uniform readonly image2D gFaceNormalW;
layout(rgba32f) uniform readonly image2D gAlbedo;
layout(rgba32f) uniform readonly image2D gViewW;
#if is_valid_gMtlParams
layout(rgba32f) uniform readonly image2D gMtlParams;
#endif
#if is_valid_gEmissive
layout(rgba32f) uniform readonly image2D gEmissive;
#endif

/// Without material parameters the surface is a rough dielectric; without emission, dark.
bool loadShadingInputs(ivec2 pixel, uvec2 frameDim, out PrimaryHit p) {
    vec4 posW = imageLoad(gPosW, pixel);
    p.posW = posW.xyz;
    p.N = imageLoad(gNormW, pixel).xyz;
    p.faceNormalW = imageLoad(gFaceNormalW, pixel).xyz;
    p.baseColor = imageLoad(gAlbedo, pixel);
    p.viewW = imageLoad(gViewW, pixel).xyz;
    p.linearZ = dot(p.posW - gSceneConstants.camera.positionW.xyz, gSceneConstants.camera.forwardW.xyz);
    p.metallic = 0.0;
    p.roughness = 1.0;
    p.materialIndex = 0u;
#if is_valid_gMtlParams
    vec4 mp = imageLoad(gMtlParams, pixel);
    p.metallic = mp.x;
    p.roughness = mp.y;
    p.materialIndex = uint(mp.z);
#endif
    p.emissive = vec3(0.0);
#if is_valid_gEmissive
    p.emissive = imageLoad(gEmissive, pixel).rgb;
#endif
    return posW.w != 0.0;
}
#endif

#endif
