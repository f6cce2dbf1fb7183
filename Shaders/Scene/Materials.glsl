#ifndef VISCACHE_SCENE_MATERIALS_GLSL
#define VISCACHE_SCENE_MATERIALS_GLSL
// glTF metallic-roughness materials at a surface hit: factors × textures (§3.9.2), emission
// (§3.9.3) and normal mapping (§3.9.3, normalTexture), with each texture's ray-cone level.
#include "Scene/Scene.glsl"

struct MaterialSample {
    vec4 baseColor;  // linear rgb, alpha
    float metallic;
    float roughness;
    vec3 emissive;   // radiance
    vec3 N;          // shading normal after normal mapping, on the viewer's side of the face
};

float materialTextureLod(TextureRef ref, SurfaceHit s, float coneWidth, float cosTheta) {
    vec2 a = ref.texCoord == 0u ? s.uvA.xy : s.uvA.zw;
    vec2 b = ref.texCoord == 0u ? s.uvB.xy : s.uvB.zw;
    vec2 c = ref.texCoord == 0u ? s.uvC.xy : s.uvC.zw;
    return textureLodRayCone(ref, coneWidth, cosTheta, s.areaW, a, b, c);
}

vec4 sampleMaterialTexture(TextureRef ref, SurfaceHit s, float coneWidth, float cosTheta) {
    return sampleTexture(ref.texture, textureCoordinate(ref, s.uv), materialTextureLod(ref, s, coneWidth, cosTheta));
}

/// The material at `s` seen along `rayDir` by a ray cone `coneWidth` wide at the hit (0: level 0).
MaterialSample evalMaterial(SurfaceHit s, vec3 rayDir, float coneWidth) {
    MaterialData m = gMaterials[s.materialIndex];
    float cosTheta = dot(s.faceNormalW, rayDir);
    MaterialSample r;
    r.baseColor = m.baseColor;
    r.metallic = m.metallic;
    r.roughness = m.roughness;
    r.emissive = m.emissive.rgb;
    r.N = s.normW;
    if (m.baseColorTexture.texture >= 0) r.baseColor *= sampleMaterialTexture(m.baseColorTexture, s, coneWidth, cosTheta);
    if (m.metallicRoughnessTexture.texture >= 0) {
        vec4 mr = sampleMaterialTexture(m.metallicRoughnessTexture, s, coneWidth, cosTheta);
        r.roughness *= mr.g;
        r.metallic *= mr.b;
    }
    if (m.emissiveTexture.texture >= 0 && any(greaterThan(r.emissive, vec3(0.0))))
        r.emissive *= sampleMaterialTexture(m.emissiveTexture, s, coneWidth, cosTheta).rgb;
    if (m.normalTexture.texture >= 0 && s.tangentW.w != 0.0) {
        // §3.9.3: scaledNormal = normalize((texel · 2 − 1) · (scale, scale, 1)) in the frame
        // (T, B = w · cross(N, T), N) of the normal as authored; a surface seen from behind
        // turns the perturbed normal with it.
        vec3 n0 = s.normW * s.normalSign;
        vec3 T = s.tangentW.xyz - n0 * dot(n0, s.tangentW.xyz);
        if (dot(T, T) > 1e-12) {
            T = normalize(T);
            vec3 B = s.tangentW.w * cross(n0, T);
            vec3 t = sampleMaterialTexture(m.normalTexture, s, coneWidth, cosTheta).xyz * 2.0 - 1.0;
            t.xy *= m.normalTexture.scale;
            vec3 n = normalize(t.x * T + t.y * B + t.z * n0) * s.normalSign;
            // A normal map that tilts past the geometric surface would light it from behind.
            if (isFiniteVec(n) && dot(n, s.faceNormalW) > 1e-3) r.N = n;
        }
    }
    return r;
}

#endif
