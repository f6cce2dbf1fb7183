#ifndef VISCACHE_SCENE_PRIMARY_HIT_GLSL
#define VISCACHE_SCENE_PRIMARY_HIT_GLSL
// What a camera ray finds at a pixel, in the two forms the primary-ray passes write:
//   GBufferRT: the shading data itself, one image per channel (PrimaryHit below);
//   VBufferRT: only which triangle was hit and where (the V-buffer), from which a later pass
//              rebuilds the same PrimaryHit from the scene (loadPrimaryHit).
#include "Scene/Materials.glsl"

/// The surface a pixel sees, as the G-buffer channels hold it.
struct PrimaryHit {
    vec3 posW;
    vec3 N;            // shading normal after normal mapping, facing the camera
    vec3 faceNormalW;  // geometric normal, facing the camera
    vec4 baseColor;    // linear rgb, alpha
    vec3 viewW;        // unit vector toward the camera
    float linearZ;     // depth along the camera's forward axis
    float metallic;
    float roughness;
    uint materialIndex;
    vec3 emissive;     // emitted radiance
};

/// Spread angle of one pixel's ray cone (Akenine-Möller et al. 2021 §4): the cone is t · α wide
/// at distance t, which picks each texture's mip level.
float pixelSpreadAngle(uvec2 frameDim) { return atan(2.0 * gSceneConstants.camera.positionW.w / float(frameDim.y)); }

/// The shading data of the surface `s` hit at distance t along the unit `rayDir`.
PrimaryHit evalPrimaryHit(SurfaceHit s, vec3 rayDir, float t, uvec2 frameDim) {
    MaterialSample m = evalMaterial(s, rayDir, t * pixelSpreadAngle(frameDim));
    PrimaryHit p;
    p.posW = s.posW;
    p.N = m.N;
    p.faceNormalW = s.faceNormalW;
    p.baseColor = m.baseColor;
    p.viewW = -rayDir;
    p.linearZ = t * dot(rayDir, gSceneConstants.camera.forwardW.xyz);
    p.metallic = m.metallic;
    p.roughness = m.roughness;
    p.materialIndex = s.materialIndex;
    p.emissive = m.emissive;
    return p;
}

// The V-buffer (VBufferRT's `vbuffer`, RGBA32Uint): our own packing, exact and independent of
// the scene's size (Falcor packs 64 bits whose layout depends on the scene and version):
//   x  instance index + 1 (0: the ray hit nothing)
//   y  primitive index within the instance's mesh (presorted triangle order, HitInfo's)
//   z  barycentric u as float bits, w  barycentric v as float bits
uvec4 packVBuffer(HitInfo hit) {
    return uvec4(hit.instanceIndex + 1u, hit.primitiveIndex, floatBitsToUint(hit.barycentrics));
}

/// False where the texel records no hit (or names an instance the scene does not have).
bool unpackVBuffer(uvec4 texel, out HitInfo hit) {
    hit.instanceIndex = texel.x - 1u;
    hit.primitiveIndex = texel.y;
    hit.barycentrics = uintBitsToFloat(texel.zw);
    hit.t = 0.0;
    return texel.x != 0u && hit.instanceIndex < gSceneConstants.instanceCount;
}

/// Rebuilds the PrimaryHit of a V-buffer texel, as GBufferRT would have written it: the view
/// ray is the one from the camera through the hit point (exact for any sub-pixel jitter).
bool loadPrimaryHit(uvec4 texel, uvec2 frameDim, out PrimaryHit p) {
    HitInfo hit;
    p = PrimaryHit(vec3(0.0), vec3(0.0), vec3(0.0), vec4(0.0), vec3(0.0), 0.0, 0.0, 0.0, 0u, vec3(0.0));
    if (!unpackVBuffer(texel, hit)) return false;
    SurfaceHit s = loadSurfaceHitUnoriented(hit);
    vec3 toHit = s.posW - gSceneConstants.camera.positionW.xyz;
    float t = length(toHit);
    if (!(t > 0.0)) return false;
    vec3 rayDir = toHit / t;
    p = evalPrimaryHit(orientTowardRay(s, rayDir), rayDir, t, frameDim);
    return true;
}

#endif
