#ifndef VISCACHE_RESTIRDI_SURFACE_DATA_GLSL
#define VISCACHE_RESTIRDI_SURFACE_DATA_GLSL
// The current frame's shading points (GBufferRT's channels or VBufferRT's V-buffer, through
// Scene/ShadingInputs.glsl) and the previous frame's (history images the pass keeps, written by
// FinalShading), both as Surface.
#include "RenderPasses/ReSTIRDI/ReSTIRDICommon.glsl"
#include "Scene/ShadingInputs.glsl"

/// This frame's surface at `pixel`, and its emitted radiance.
Surface loadSurfaceEmitting(ivec2 pixel, out vec3 emissive) {
    PrimaryHit hit;
    Surface s;
    s.valid = loadShadingInputs(pixel, gFrameDim, hit);
    s.posW = hit.posW;
    s.N = hit.N;
    s.Ng = hit.faceNormalW;
    s.V = hit.viewW;
    s.mtl.baseColor = hit.baseColor.rgb;
    s.mtl.metallic = hit.metallic;
    s.mtl.roughness = hit.roughness;
    s.linearZ = s.valid ? linearDepth(s.posW) : 0.0;
    emissive = s.valid ? hit.emissive : vec3(0.0);
    return s;
}

Surface loadSurface(ivec2 pixel) {
    vec3 emissive;
    return loadSurfaceEmitting(pixel, emissive);
}

#ifdef RESTIRDI_SURFACE_HISTORY
// Last frame's shading points: position (w: linear depth in last frame's camera, 0 = none),
// shading normal (w: roughness), geometric normal (w: metallic), view vector, base colour.
layout(rgba32f) uniform image2D gPrevPosW;
layout(rgba32f) uniform image2D gPrevNormW;
layout(rgba32f) uniform image2D gPrevFaceNormW;
layout(rgba32f) uniform image2D gPrevViewW;
layout(rgba32f) uniform image2D gPrevAlbedo;

Surface loadPrevSurface(ivec2 pixel) {
    Surface s;
    vec4 posW = imageLoad(gPrevPosW, pixel);
    vec4 n = imageLoad(gPrevNormW, pixel);
    vec4 ng = imageLoad(gPrevFaceNormW, pixel);
    s.valid = posW.w > 0.0;
    s.posW = posW.xyz;
    s.linearZ = posW.w;
    s.N = n.xyz;
    s.Ng = ng.xyz;
    s.V = imageLoad(gPrevViewW, pixel).xyz;
    s.mtl.baseColor = imageLoad(gPrevAlbedo, pixel).rgb;
    s.mtl.roughness = n.w;
    s.mtl.metallic = ng.w;
    return s;
}

void storePrevSurface(ivec2 pixel, Surface s) {
    imageStore(gPrevPosW, pixel, vec4(s.posW, s.valid ? max(s.linearZ, 1e-30) : 0.0));
    imageStore(gPrevNormW, pixel, vec4(s.N, s.mtl.roughness));
    imageStore(gPrevFaceNormW, pixel, vec4(s.Ng, s.mtl.metallic));
    imageStore(gPrevViewW, pixel, vec4(s.V, 0.0));
    imageStore(gPrevAlbedo, pixel, vec4(s.mtl.baseColor, 0.0));
}
#endif

#endif
