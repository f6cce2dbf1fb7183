#version 460
#extension GL_GOOGLE_include_directive : require
// One (light, point) sample per thread, for Tests/GPU/LightCollectionTests.cpp: a light index
// drawn by Scene/LightSampling.glsl and, for that light, a one-sample Monte Carlo estimate of
// its flux through a sphere around it (Gauss: every ray the light emits crosses an enclosing
// sphere once, so Φ = ∮ E dA), with E sampled by Scene/Lights.glsl's sampleLight.
//   LIGHT_SAMPLER_POWER  0 | 1: the sampler under test.
//   ONE_RANDOM_NUMBER    0 | 1: sampleLightIndex(vec2) or sampleLightIndex(float).
#include "Scene/Lights.glsl"
#include "Scene/LightSampling.glsl"
#include "Common/Random.glsl"

#ifndef ONE_RANDOM_NUMBER
#define ONE_RANDOM_NUMBER 0
#endif

layout(local_size_x = 64) in;

layout(std140) uniform LightSamplingTestParams {
    uint gSampleCount;
    uint gSeed;
};

struct SampleRecord {
    uint index;
    float pdf;            // what sampleLightIndex returned
    float pdfLookup;      // lightSelectionPdf(index)
    float fluxEstimate;   // luminance; < 0 for directional lights (power by convention only)
};
layout(std430) writeonly buffer Samples { SampleRecord gSamples[]; };

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= gSampleCount) return;
    SampleGenerator sg = createSampleGenerator(uvec2(i, 0u), 0u, gSeed, 0x4c53u);
    SampleRecord r;
#if ONE_RANDOM_NUMBER
    r.index = sampleLightIndex(sampleNext1D(sg), r.pdf);
#else
    r.index = sampleLightIndex(sampleNext2D(sg), r.pdf);
#endif
    r.pdfLookup = lightSelectionPdf(r.index);
    r.fluxEstimate = 0.0;

    LightData light = gLights[r.index];
    uint type = lightType(light);
    vec3 center;
    float radius;
    if (type == kLightTriangle) {
        center = (light.p0.xyz + light.p1.xyz + light.p2.xyz) / 3.0;
        radius = 1.5 * sqrt(max(max(dot(light.p0.xyz - center, light.p0.xyz - center),
                                    dot(light.p1.xyz - center, light.p1.xyz - center)),
                                dot(light.p2.xyz - center, light.p2.xyz - center)));
    } else {
        center = light.p0.xyz;
        // Well inside a glTF range window (its attenuation there is 1 − 2e-8), else 1.
        radius = light.p1.w > 0.0 ? 0.01 * light.p1.w : 1.0;
    }
    if (type == kLightDirectional || radius <= 0.0) {
        r.fluxEstimate = -1.0;
    } else {
        // Uniform point on the sphere (pdf 1 / (4πR²)); the light is inside, on the side of
        // the inward normal of every tangent plane.
        vec2 us = sampleNext2D(sg);
        float z = 1.0 - 2.0 * us.x;
        float s = sqrt(max(0.0, 1.0 - z * z));
        float phi = 2.0 * M_PI * us.y;
        vec3 outward = vec3(s * cos(phi), s * sin(phi), z);
        vec3 x = center + radius * outward;
        LightSample ls = sampleLight(light, x, sampleNext2D(sg));
        if (ls.valid) {
            float cosReceiver = max(dot(-outward, ls.dir), 0.0);
            r.fluxEstimate = 4.0 * M_PI * radius * radius * luminance(ls.Li) * cosReceiver;
        }
    }
    gSamples[i] = r;
}
