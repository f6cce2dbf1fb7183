#ifndef VISCACHE_SCENE_TEXTURES_GLSL
#define VISCACHE_SCENE_TEXTURES_GLSL
// Texture sampling from the scene's texel buffer (Source/Scene/SceneTextures.h): every level of
// every texture as RGBA8 in one storage buffer, filtered here. Needs SceneTextures and
// SceneTexels declared (Scene/Scene.glsl does).
//
// Level of detail: callers pass λ (0 = level 0, each +1 halves the resolution). Primary hits
// use ray cones (textureLodRayCone); every other lookup, the alpha test above all, uses level 0,
// so that whether a surface is there does not depend on which ray asks.

/// sRGB decoding (IEC 61966-2-1), per texel before filtering, as a Vulkan sRGB format does.
vec3 srgbToLinear(vec3 c) {
    return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), greaterThan(c, vec3(0.04045)));
}

/// Texel coordinate i wrapped into [0, n) (§3.8.3; Vulkan's address modes).
int wrapTexel(int i, int n, uint mode) {
    if (mode == 1u) return clamp(i, 0, n - 1);
    if (mode == 2u) {
        int k = ((i % (2 * n)) + 2 * n) % (2 * n);
        return k < n ? k : 2 * n - 1 - k;
    }
    return ((i % n) + n) % n;
}

/// A coordinate reduced to one period of its wrap mode before it is scaled to texels, so that
/// huge texture coordinates cannot overflow the integer texel index.
float reduceCoordinate(float u, uint mode) {
    if (mode == 1u) return clamp(u, -1.0, 2.0);
    if (mode == 2u) return u - 2.0 * floor(0.5 * u);
    return u - floor(u);
}

uint levelFirstTexel(TextureData t, uint level, out uint w, out uint h) {
    uint first = t.firstTexel;
    w = t.width;
    h = t.height;
    for (uint l = 0u; l < level; ++l) {
        first += w * h;
        w = max(w >> 1u, 1u);
        h = max(h >> 1u, 1u);
    }
    return first;
}

vec4 fetchTexel(TextureData t, uint first, uint w, uint h, int x, int y) {
    uint ix = uint(wrapTexel(x, int(w), t.wrapS)), iy = uint(wrapTexel(y, int(h), t.wrapT));
    vec4 c = unpackUnorm4x8(gTexels[first + iy * w + ix]);
    if (t.srgb != 0u) c.rgb = srgbToLinear(c.rgb);
    return c;
}

/// One level, nearest or bilinear (texel centres at i + 0.5, as Vulkan samples).
vec4 sampleLevel(TextureData t, uint level, vec2 uv, bool linearFilter) {
    uint w, h;
    uint first = levelFirstTexel(t, level, w, h);
    vec2 p = vec2(reduceCoordinate(uv.x, t.wrapS), reduceCoordinate(uv.y, t.wrapT)) * vec2(w, h);
    if (!linearFilter) return fetchTexel(t, first, w, h, int(floor(p.x)), int(floor(p.y)));
    p -= 0.5;
    vec2 f = p - floor(p);
    int x = int(floor(p.x)), y = int(floor(p.y));
    return mix(mix(fetchTexel(t, first, w, h, x, y), fetchTexel(t, first, w, h, x + 1, y), f.x),
               mix(fetchTexel(t, first, w, h, x, y + 1), fetchTexel(t, first, w, h, x + 1, y + 1), f.x), f.y);
}

/// Texture `index` at uv and level of detail λ, with its sampler's filters: magnification at
/// λ <= 0, else minification within the mip mode (none, nearest level, linear between levels).
vec4 sampleTexture(int index, vec2 uv, float lambda) {
    TextureData t = gTextures[index];
    bool magLinear = (t.filters & 1u) != 0u, minLinear = (t.filters & 2u) != 0u;
    uint mipMode = (t.filters >> 2u) & 3u;
    if (!(lambda > 0.0) || t.levels <= 1u || mipMode == 0u) return sampleLevel(t, 0u, uv, lambda > 0.0 ? minLinear : magLinear);
    float top = float(t.levels - 1u);
    lambda = min(lambda, top);
    if (mipMode == 1u) return sampleLevel(t, uint(floor(lambda + 0.5)), uv, minLinear);
    uint l0 = uint(floor(lambda));
    uint l1 = min(l0 + 1u, t.levels - 1u);
    return mix(sampleLevel(t, l0, uv, minLinear), sampleLevel(t, l1, uv, minLinear), lambda - float(l0));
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
    TextureData t = gTextures[ref.texture];
    vec2 a = vec2(dot(ref.uvRow0.xy, uvA), dot(ref.uvRow1.xy, uvA));
    vec2 b = vec2(dot(ref.uvRow0.xy, uvB), dot(ref.uvRow1.xy, uvB));
    vec2 c = vec2(dot(ref.uvRow0.xy, uvC), dot(ref.uvRow1.xy, uvC));
    vec2 e1 = b - a, e2 = c - a;
    float uvArea = abs(e1.x * e2.y - e1.y * e2.x) * float(t.width) * float(t.height);
    if (!(uvArea > 0.0) || !(worldArea > 0.0) || !(coneWidth > 0.0)) return 0.0;
    return 0.5 * log2(uvArea / worldArea) + log2(coneWidth / max(abs(cosTheta), 1e-4));
}

#endif
