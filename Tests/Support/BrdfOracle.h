#pragma once
// The glTF 2.0 metallic-roughness BRDF times cos (spec Appendix B), written from the spec as an
// independent oracle of Shaders/Common/BRDF.glsl for the closed-form lighting tests.
#include "Core/Math.h"
#include <algorithm>
#include <cmath>

namespace viscache::test {

inline vec3 gltfBrdfCosine(vec3 baseColor, float metallic, float roughness, vec3 N, vec3 V, vec3 L) {
    constexpr float kPi = 3.14159265358979f;
    float NdotL = glm::dot(N, L), NdotV = glm::dot(N, V);
    if (NdotL <= 0 || NdotV <= 0) return vec3(0);
    vec3 H = glm::normalize(V + L);
    float NdotH = glm::dot(N, H), VdotH = glm::dot(V, H);
    float a2 = std::pow(std::max(roughness, 0.02f), 4.0f);
    float d = NdotH * NdotH * (a2 - 1) + 1;
    float D = a2 / (kPi * d * d);
    float Vis = 0.5f / (NdotL * std::sqrt(NdotV * NdotV * (1 - a2) + a2) + NdotV * std::sqrt(NdotL * NdotL * (1 - a2) + a2));
    vec3 f0 = glm::mix(vec3(0.04f), baseColor, metallic);
    vec3 F = f0 + (vec3(1) - f0) * std::pow(1 - VdotH, 5.0f);
    vec3 diffuse = (vec3(1) - F) * (1 - metallic) * baseColor / kPi;
    return (diffuse + F * D * Vis) * NdotL;
}

} // namespace viscache::test
