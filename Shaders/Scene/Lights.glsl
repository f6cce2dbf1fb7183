#ifndef VISCACHE_SCENE_LIGHTS_GLSL
#define VISCACHE_SCENE_LIGHTS_GLSL
// Sampling the scene's lights from a shading point. Which light types exist is known from the
// scene (SCENE_HAS_* defines from Scene::getDefines()), so absent types cost no code.
#include "Scene/Scene.glsl"

#ifndef SCENE_HAS_POINT_LIGHTS
#define SCENE_HAS_POINT_LIGHTS 0
#endif
#ifndef SCENE_HAS_SPOT_LIGHTS
#define SCENE_HAS_SPOT_LIGHTS 0
#endif
#ifndef SCENE_HAS_DIRECTIONAL_LIGHTS
#define SCENE_HAS_DIRECTIONAL_LIGHTS 0
#endif
#ifndef SCENE_HAS_EMISSIVE_TRIANGLES
#define SCENE_HAS_EMISSIVE_TRIANGLES 0
#endif
#ifndef SCENE_HAS_EMISSIVE_TEXTURES
#define SCENE_HAS_EMISSIVE_TEXTURES 0
#endif

/// A sampled direction toward a light. `Li` is the incident radiance divided by the pdf of
/// the sampled point in solid angle (for delta lights: intensity / distance², irradiance),
/// so the estimate is f·cos·Li·V / p(select).
struct LightSample {
    vec3 dir;        // unit, from the shading point toward the light
    float distance;  // to the sampled point (FLT_MAX for directional lights)
    vec3 Li;
    vec3 normal;     // unit normal of an emitting surface at the sampled point; 0 for punctual lights
    bool valid;
};

uint lightType(LightData light) { return floatBitsToUint(light.p0.w); }

/// glTF KHR_lights_punctual range: the recommended smooth window (1 - (d/range)^4)^2 / d².
float rangeAttenuation(float distance, float range) {
    if (range <= 0.0) return 1.0;
    float r = distance / range;
    float w = clamp(1.0 - r * r * r * r, 0.0, 1.0);
    return w * w;
}

LightSample sampleLight(LightData light, vec3 posW, vec2 u) {
    LightSample ls;
    ls.valid = false;
    ls.Li = vec3(0.0);
    ls.dir = vec3(0.0, 0.0, 1.0);
    ls.distance = 0.0;
    ls.normal = vec3(0.0);
    uint type = lightType(light);
#if SCENE_HAS_POINT_LIGHTS || SCENE_HAS_SPOT_LIGHTS
    if (type == kLightPoint || type == kLightSpot) {
        vec3 toLight = light.p0.xyz - posW;
        float d2 = dot(toLight, toLight);
        if (d2 <= 0.0) return ls;
        ls.distance = sqrt(d2);
        ls.dir = toLight / ls.distance;
        float falloff = rangeAttenuation(ls.distance, light.p1.w);
#if SCENE_HAS_SPOT_LIGHTS
        if (type == kLightSpot) {
            // glTF spot cone: smooth between cos(outer) and cos(inner) of the angle to the axis.
            float cd = dot(-ls.dir, light.p1.xyz);
            float cosOuter = light.p2.w, cosInner = light.radiance.w;
            float t = clamp((cd - cosOuter) / max(cosInner - cosOuter, 1e-4), 0.0, 1.0);
            falloff *= t * t;
        }
#endif
        ls.Li = light.radiance.rgb * falloff / d2;
        ls.valid = falloff > 0.0;
        return ls;
    }
#endif
#if SCENE_HAS_DIRECTIONAL_LIGHTS
    if (type == kLightDirectional) {
        ls.dir = -light.p1.xyz;
        ls.distance = FLT_MAX;
        ls.Li = light.radiance.rgb;
        ls.valid = true;
        return ls;
    }
#endif
#if SCENE_HAS_EMISSIVE_TRIANGLES
    if (type == kLightTriangle) {
        // Uniform point on the triangle (pbrt-v4 SampleUniformTriangle), converted from area
        // to solid angle: pdf_ω = d² / (A·|cos θ_light|).
        float su = sqrt(u.x);
        vec3 b = vec3(1.0 - su, u.y * su, 0.0);
        b.z = 1.0 - b.x - b.y;
        vec3 p = b.x * light.p0.xyz + b.y * light.p1.xyz + b.z * light.p2.xyz;
        vec3 e1 = light.p1.xyz - light.p0.xyz, e2 = light.p2.xyz - light.p0.xyz;
        vec3 c = cross(e1, e2);
        float area = 0.5 * length(c);
        vec3 nL = c / max(2.0 * area, 1e-30);
        vec3 toLight = p - posW;
        float d2 = dot(toLight, toLight);
        if (d2 <= 0.0 || area <= 0.0) return ls;
        ls.distance = sqrt(d2);
        ls.dir = toLight / ls.distance;
        float cosLight = abs(dot(nL, ls.dir)); // emitters are two-sided, like the surfaces
        ls.normal = nL;
        vec3 Le = light.radiance.rgb;
#if SCENE_HAS_EMISSIVE_TEXTURES
        // The texel at the sampled point (level 0): selection used the triangle's mean texel,
        // shading uses what is there, so the estimate stays unbiased.
        if (light.radiance.w != 0.0) {
            uint instance = floatBitsToUint(light.p1.w), primitive = floatBitsToUint(light.p2.w);
            TextureRef ref = gMaterials[gInstances[instance].materialIndex].emissiveTexture;
            Le *= sampleTexture(ref.texture, textureCoordinate(ref, interpolatedTexCoords(instance, primitive, b.yz)), 0.0).rgb;
        }
#endif
        ls.Li = Le * cosLight * area / d2;
        ls.valid = cosLight > 0.0;
        return ls;
    }
#endif
    return ls;
}

#endif
