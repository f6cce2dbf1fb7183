#ifndef VISCACHE_COMMON_BRDF_GLSL
#define VISCACHE_COMMON_BRDF_GLSL
#include "Common/Math.glsl"

// glTF 2.0 metallic-roughness (spec Appendix B): Lambert diffuse + GGX specular with
// Smith height-correlated visibility and Schlick Fresnel; alpha = roughness^2.

struct SurfaceMaterial {
    vec3 baseColor;
    float metallic;
    float roughness;
};

float ggxD(float NdotH, float alpha2) {
    float d = NdotH * NdotH * (alpha2 - 1.0) + 1.0;
    return alpha2 / (M_PI * d * d);
}

float smithVisibilityHeightCorrelated(float NdotL, float NdotV, float alpha2) {
    float gv = NdotL * sqrt(NdotV * NdotV * (1.0 - alpha2) + alpha2);
    float gl = NdotV * sqrt(NdotL * NdotL * (1.0 - alpha2) + alpha2);
    return 0.5 / max(gv + gl, 1e-12);
}

/// BRDF times the cosine at the light, f(V, L) * max(N·L, 0). Zero below either hemisphere.
vec3 evalBrdfCosine(SurfaceMaterial m, vec3 N, vec3 V, vec3 L) {
    float NdotL = dot(N, L), NdotV = dot(N, V);
    if (NdotL <= 0.0 || NdotV <= 0.0) return vec3(0.0);
    vec3 H = normalize(V + L);
    // Clamped to [0, 1]: rounding can put V·H a little above 1, and pow() of the negative
    // 1 - V·H is undefined in GLSL (NaN on lavapipe), which a Schlick term must never see.
    float NdotH = max(dot(N, H), 0.0), VdotH = clamp(dot(V, H), 0.0, 1.0);
    float roughness = clamp(m.roughness, 0.02, 1.0); // below ~0.02 GGX is a delta the lights cannot hit
    float alpha2 = roughness * roughness * roughness * roughness;
    vec3 f0 = mix(vec3(0.04), m.baseColor, m.metallic);
    vec3 F = f0 + (1.0 - f0) * pow(1.0 - VdotH, 5.0);
    vec3 specular = F * ggxD(NdotH, alpha2) * smithVisibilityHeightCorrelated(NdotL, NdotV, alpha2);
    vec3 diffuse = (1.0 - F) * (1.0 - m.metallic) * m.baseColor * M_1_PI;
    return (diffuse + specular) * NdotL;
}

#endif
