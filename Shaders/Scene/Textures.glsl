#ifndef VISCACHE_SCENE_TEXTURES_GLSL
#define VISCACHE_SCENE_TEXTURES_GLSL
// The scene's textures (Source/Scene/SceneTextures.h): one array of combined image samplers,
// each texture with its glTF sampler's filters and wrap modes and, for base colour and emissive,
// an sRGB format the texture unit decodes before filtering. The index differs between the
// invocations of a subgroup (each hits its own material), hence nonuniformEXT: descriptor
// indexing (shaderSampledImageArrayNonUniformIndexing), a required device feature.
//
// Level of detail: callers pass λ (0 = level 0, each +1 halves the resolution). Primary hits
// use ray cones (textureLodRayCone); every other lookup, the alpha test above all, uses level 0,
// so that whether a surface is there does not depend on which ray asks.
#extension GL_EXT_nonuniform_qualifier : require

#ifndef SCENE_TEXTURE_COUNT
#define SCENE_TEXTURE_COUNT 0
#endif
#if SCENE_TEXTURE_COUNT > 0
uniform sampler2D gSceneTextures[SCENE_TEXTURE_COUNT];
#endif

/// Texture `index` at uv and level of detail λ: magnification at λ <= 0, else minification
/// within the sampler's mip mode (none, nearest level, linear between levels).
vec4 sampleTexture(int index, vec2 uv, float lambda) {
#if SCENE_TEXTURE_COUNT > 0
    return textureLod(gSceneTextures[nonuniformEXT(index)], uv, max(lambda, 0.0));
#else
    return vec4(1.0); // no material has a texture, so no caller gets here
#endif
}

/// The texture coordinate a TextureRef reads, from both sets of a vertex mix.
vec2 textureCoordinate(TextureRef ref, vec4 uvSets) {
    vec3 uv1 = vec3(ref.texCoord == 0u ? uvSets.xy : uvSets.zw, 1.0);
    return vec2(dot(ref.uvRow0.xyz, uv1), dot(ref.uvRow1.xyz, uv1));
}

/// Ray-cone level of detail (Akenine-Möller et al. 2021, "Improved Shader and Texture Level of
/// Detail Using Ray Cones", Eq. 34): λ = Δ + log2(w / |n·d|), Δ = ½ log2(texels · uvArea / area),
/// with the cone's width w at the hit, the triangle's world area and its area in this
/// reference's (transformed) uv space.
float textureLodRayCone(TextureRef ref, float coneWidth, float cosTheta, float worldArea, vec2 uvA, vec2 uvB, vec2 uvC) {
#if SCENE_TEXTURE_COUNT > 0
    ivec2 size = textureSize(gSceneTextures[nonuniformEXT(ref.texture)], 0);
#else
    ivec2 size = ivec2(1);
#endif
    vec2 a = vec2(dot(ref.uvRow0.xy, uvA), dot(ref.uvRow1.xy, uvA));
    vec2 b = vec2(dot(ref.uvRow0.xy, uvB), dot(ref.uvRow1.xy, uvB));
    vec2 c = vec2(dot(ref.uvRow0.xy, uvC), dot(ref.uvRow1.xy, uvC));
    vec2 e1 = b - a, e2 = c - a;
    float uvArea = abs(e1.x * e2.y - e1.y * e2.x) * float(size.x) * float(size.y);
    if (!(uvArea > 0.0) || !(worldArea > 0.0) || !(coneWidth > 0.0)) return 0.0;
    return 0.5 * log2(uvArea / worldArea) + log2(coneWidth / max(abs(cosTheta), 1e-4));
}

#endif
