#ifndef VISCACHE_RESTIRDI_SURFACE_DATA_GLSL
#define VISCACHE_RESTIRDI_SURFACE_DATA_GLSL
// The current frame's shading points (GBufferRT channels) and the previous frame's (history
// images the pass keeps, written by FinalShading), both as Surface.
#include "RenderPasses/ReSTIRDI/ReSTIRDICommon.glsl"

layout(rgba32f) uniform readonly image2D gPosW;
layout(rgba32f) uniform readonly image2D gNormW;
layout(rgba32f) uniform readonly image2D gFaceNormalW;
layout(rgba32f) uniform readonly image2D gAlbedo;
layout(rgba32f) uniform readonly image2D gViewW;
#if is_valid_gMtlParams
layout(rgba32f) uniform readonly image2D gMtlParams;
#endif

Surface loadSurface(ivec2 pixel) {
    Surface s;
    vec4 posW = imageLoad(gPosW, pixel);
    s.valid = posW.w != 0.0;
    s.posW = posW.xyz;
    s.N = imageLoad(gNormW, pixel).xyz;
    s.Ng = imageLoad(gFaceNormalW, pixel).xyz;
    s.V = imageLoad(gViewW, pixel).xyz;
    s.mtl.baseColor = imageLoad(gAlbedo, pixel).rgb;
    // Without material parameters: a rough dielectric (as DirectLighting).
    s.mtl.metallic = 0.0;
    s.mtl.roughness = 1.0;
#if is_valid_gMtlParams
    vec4 mp = imageLoad(gMtlParams, pixel);
    s.mtl.metallic = mp.x;
    s.mtl.roughness = mp.y;
#endif
    s.linearZ = s.valid ? linearDepth(s.posW) : 0.0;
    return s;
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
