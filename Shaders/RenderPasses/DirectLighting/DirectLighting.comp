#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_EXT_shader_atomic_int64 : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
// Next-event estimation: for each of N light samples, pick a light (uniformly or by power,
// LIGHT_SAMPLER_POWER), sample a point on it, and trace one shadow ray.
// L = Le + (1/N) Σ f·cos·Li·V / p(light).
#include "Scene/Lights.glsl"
#include "Scene/LightSampling.glsl"
#include "Common/BRDF.glsl"
#include "Common/Random.glsl"
#include "Scene/ShadingInputs.glsl"

#ifndef is_valid_gShadowRays
#define is_valid_gShadowRays 0
#endif

layout(local_size_x = 8, local_size_y = 8) in;

layout(std140) uniform DirectLightingParams {
    uvec2 gFrameDim;
    uint gFrameIndex;
    uint gSeed;
    uint gSamplesPerPixel;
};

layout(rgba32f) uniform writeonly image2D gColor;
#if is_valid_gShadowRays
layout(r32ui) uniform writeonly uimage2D gShadowRays;
#endif

layout(std430) buffer DirectLightingCounters { uint64_t gShadowRayCount; };

void main() {
    uvec2 pixel = gl_GlobalInvocationID.xy;
    bool inside = all(lessThan(pixel, gFrameDim));
    ivec2 ip = ivec2(pixel);
    uint rays = 0u;
    vec3 L = vec3(0.0);
    PrimaryHit hit;
    if (inside && loadShadingInputs(ip, gFrameDim, hit)) {
        vec3 N = hit.N, Ng = hit.faceNormalW, V = hit.viewW;
        vec4 posW = vec4(hit.posW, 1.0);
        SurfaceMaterial mtl;
        mtl.baseColor = hit.baseColor.rgb;
        mtl.metallic = hit.metallic;
        mtl.roughness = hit.roughness;
        L += hit.emissive;
        uint lightCount = gSceneConstants.lightCount;
        if (lightCount > 0u) {
            SampleGenerator sg = createSampleGenerator(pixel, gFrameIndex, gSeed, 0x4c44u);
            vec3 sum = vec3(0.0);
            for (uint s = 0u; s < gSamplesPerPixel; ++s) {
                float selectionPdf;
                uint index = sampleLightIndex(sampleNext2D(sg), selectionPdf);
                if (selectionPdf <= 0.0) continue;
                LightSample ls = sampleLight(gLights[index], posW.xyz, sampleNext2D(sg));
                if (!ls.valid || dot(ls.dir, Ng) <= 0.0) continue;
                vec3 f = evalBrdfCosine(mtl, N, V, ls.dir);
                if (all(equal(f, vec3(0.0)))) continue;
                ShadowRay ray = shadowRayToward(posW.xyz, Ng, ls.dir, ls.distance, ls.normal);
                ++rays;
                if (traceVisibility(ray.origin, ray.dir, ray.tMax)) sum += f * ls.Li / selectionPdf;
            }
            L += sum / float(gSamplesPerPixel);
        }
    }
    if (inside) {
        imageStore(gColor, ip, vec4(L, 1.0));
#if is_valid_gShadowRays
        imageStore(gShadowRays, ip, uvec4(rays));
#endif
    }
    // One atomic per subgroup: lavapipe's contended atomics on one word are slow (docs/DESIGN.md,
    // "Concurrency and pressure").
    uint subgroupRays = subgroupAdd(rays);
    if (subgroupElect() && subgroupRays > 0u) atomicAdd(gShadowRayCount, uint64_t(subgroupRays));
}
