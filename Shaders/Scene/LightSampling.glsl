#ifndef VISCACHE_SCENE_LIGHT_SAMPLING_GLSL
#define VISCACHE_SCENE_LIGHT_SAMPLING_GLSL
// Choosing one light of the scene's light array (SceneLights) for next-event estimation, from
// the tables Source/Scene/LightCollection.cpp builds (bound by Scene::bindShaderData()).
//   LIGHT_SAMPLER_POWER 0: uniform, pdf = 1/N.
//   LIGHT_SAMPLER_POWER 1: proportional to power, through Walker's alias table (Vose 1991;
//                          sampled as pbrt-v4's AliasTable::Sample), pdf = power / Σ power.
// Either way the returned pdf is the probability the index was drawn with, so f·Li / pdf is
// unbiased; lights of zero power (pdf 0) are never drawn and contribute nothing.
#include "Scene/Scene.glsl"

#ifndef LIGHT_SAMPLER_POWER
#define LIGHT_SAMPLER_POWER 1
#endif

/// Mirrors LightSamplingEntry in Source/Scene/LightCollection.h (std430).
struct LightSamplingEntry {
    float power;            // luminance of the light's flux (see LightCollection.h)
    float powerPdf;         // power / Σ power
    float aliasProbability; // this column keeps its own light when the coin is below this
    uint alias;             // ... and selects this light otherwise
};

layout(std430) readonly buffer SceneLightSampling {
    uint gLightSamplingCount;  // = number of entries in SceneLights
    float gLightTotalPower;    // Σ power
    uint gLightSamplingPad0;
    uint gLightSamplingPad1;
    LightSamplingEntry gLightSampling[];
};

/// Probability that sampleLightIndex() returns `index`.
float lightSelectionPdf(uint index) {
    uint n = gLightSamplingCount;
    if (index >= n) return 0.0;
#if LIGHT_SAMPLER_POWER
    return gLightSampling[index].powerPdf;
#else
    return 1.0 / float(n);
#endif
}

/// u.x picks the alias column, u.y is the coin. With a 24-bit u (Common/Random.glsl) the column
/// is uniform up to N·2^-24 relative, and the coin resolves each column's split to 2^-24.
uint sampleLightIndex(vec2 u, out float pdf) {
    uint n = gLightSamplingCount;
    if (n == 0u) {
        pdf = 0.0;
        return 0u;
    }
    uint index = min(uint(u.x * float(n)), n - 1u);
#if LIGHT_SAMPLER_POWER
    if (u.y >= gLightSampling[index].aliasProbability) index = gLightSampling[index].alias;
    pdf = gLightSampling[index].powerPdf;
#else
    pdf = 1.0 / float(n);
#endif
    return index;
}

/// One number: the fractional part of u·N is the coin (pbrt-v4's AliasTable::Sample). The coin
/// then has 2^24/N levels, so a column's split is realized to N·2^-24; where that matters (many
/// lights, a very uneven table) prefer the vec2 form.
uint sampleLightIndex(float u, out float pdf) {
    uint n = gLightSamplingCount;
    if (n == 0u) {
        pdf = 0.0;
        return 0u;
    }
    float scaled = u * float(n);
    uint index = min(uint(scaled), n - 1u);
#if LIGHT_SAMPLER_POWER
    float coin = min(scaled - float(index), 0.99999994);
    if (coin >= gLightSampling[index].aliasProbability) index = gLightSampling[index].alias;
    pdf = gLightSampling[index].powerPdf;
#else
    pdf = 1.0 / float(n);
#endif
    return index;
}

#endif
