#ifndef VISCACHE_SCENE_GLSL
#define VISCACHE_SCENE_GLSL
// Scene access for compute shaders: buffers bound by Scene::bindShaderData() (by block name),
// primary rays, closest-hit and visibility queries with GL_EXT_ray_query.
#extension GL_EXT_ray_query : require
#include "Common/Math.glsl"
#include "Scene/SceneTypes.glsl"
#include "Scene/InstanceMask.glsl"

layout(std430) readonly buffer SceneConstants { SceneConstantsData gSceneConstants; };
layout(std430) readonly buffer SceneVertexPositions { vec4 gVertexPositions[]; };
layout(std430) readonly buffer SceneVertexNormals { vec4 gVertexNormals[]; };
layout(std430) readonly buffer SceneIndices { uint gSceneIndices[]; };
layout(std430) readonly buffer SceneMeshes { MeshData gMeshes[]; };
layout(std430) readonly buffer SceneInstances { InstanceData gInstances[]; };
layout(std430) readonly buffer SceneMaterials { MaterialData gMaterials[]; };
layout(std430) readonly buffer SceneLights { LightData gLights[]; };
layout(std430) readonly buffer SceneVertexTexCoords { vec4 gVertexTexCoords[]; }; // xy: TEXCOORD_0, zw: TEXCOORD_1
layout(std430) readonly buffer SceneVertexTangents { vec4 gVertexTangents[]; };   // xyz, w = ±1; zero: none
uniform accelerationStructureEXT gScene;

#include "Scene/Textures.glsl"

#ifndef SCENE_HAS_ALPHA_TEST
#define SCENE_HAS_ALPHA_TEST 0
#endif
// Alpha-tested geometry is built without VK_GEOMETRY_OPAQUE_BIT (Scene::upload), so a ray query
// reports its triangles as candidates; every other triangle stays on the opaque fast path. A
// scene without alpha-tested materials compiles the opaque flag back in.
#if SCENE_HAS_ALPHA_TEST
const uint kSceneRayFlags = gl_RayFlagsNoneEXT;
#else
const uint kSceneRayFlags = gl_RayFlagsOpaqueEXT;
#endif

#ifdef SCENE_PREVIOUS_FRAME
// The scene as the previous frame saw it (Scene::previousTlas(), previousLightBuffer()): where a
// pass re-evaluates last frame's samples at last frame's shading points, as ReSTIR's temporal
// MIS weights must, the occluders and lights must be those of last frame too. Both are the
// current ones when nothing moved in the latest Scene::update().
layout(std430) readonly buffer ScenePrevLights { LightData gPrevLights[]; };
uniform accelerationStructureEXT gScenePrev;
#endif

struct Ray {
    vec3 origin;
    vec3 dir;
    float tMin;
    float tMax;
};

struct HitInfo {
    uint instanceIndex;
    uint primitiveIndex;   // in the mesh's presorted triangle order
    vec2 barycentrics;
    float t;
};

struct SurfaceHit {
    vec3 posW;
    vec3 normW;        // interpolated shading normal, facing the incoming ray's side
    vec3 faceNormalW;  // geometric normal, facing the incoming ray's side
    uint materialIndex;
    vec4 uv;           // xy: TEXCOORD_0, zw: TEXCOORD_1 at the hit
    vec4 tangentW;     // world tangent (xyz, unit) and handedness (w) for normal mapping; zero: none
    float normalSign;  // -1 where normW was turned to face the ray (normal maps follow the turn)
    float areaW;       // the triangle's world area (ray-cone texture level of detail)
    vec4 uvA, uvB, uvC;// the vertices' texture coordinates (both sets)
};

/// Both texture coordinate sets at barycentrics b of triangle `primitiveIndex` of instance's mesh.
vec4 interpolatedTexCoords(uint instanceIndex, uint primitiveIndex, vec2 barycentrics) {
    MeshData mesh = gMeshes[gInstances[instanceIndex].meshIndex];
    uint base = mesh.firstIndex + 3u * primitiveIndex;
    vec3 b = vec3(1.0 - barycentrics.x - barycentrics.y, barycentrics.x, barycentrics.y);
    return b.x * gVertexTexCoords[gSceneIndices[base] + mesh.firstVertex] +
           b.y * gVertexTexCoords[gSceneIndices[base + 1u] + mesh.firstVertex] +
           b.z * gVertexTexCoords[gSceneIndices[base + 2u] + mesh.firstVertex];
}

/// §3.9.4: alpha = baseColorFactor.a × baseColorTexture.a; the surface is there where
/// alpha >= alphaCutoff. Level 0 of the texture, whatever ray asks (Textures.glsl).
bool alphaTestPasses(uint instanceIndex, uint primitiveIndex, vec2 barycentrics) {
    MaterialData m = gMaterials[gInstances[instanceIndex].materialIndex];
    if (m.alphaMode == kAlphaOpaque) return true;
    float alpha = m.baseColor.a;
    if (m.baseColorTexture.texture >= 0)
        alpha *= sampleTexture(m.baseColorTexture.texture,
                               textureCoordinate(m.baseColorTexture, interpolatedTexCoords(instanceIndex, primitiveIndex, barycentrics)),
                               0.0).a;
    return alpha >= m.alphaCutoff;
}

/// Runs a ray query to its end, confirming the candidate triangles of alpha-tested geometry
/// that pass the alpha test (opaque triangles never become candidates). The one traversal loop
/// every trace helper below, and so every pass, goes through.
void proceedWithAlphaTest(rayQueryEXT q) {
#if SCENE_HAS_ALPHA_TEST
    while (rayQueryProceedEXT(q)) {
        if (rayQueryGetIntersectionTypeEXT(q, false) != gl_RayQueryCandidateIntersectionTriangleEXT) continue;
        if (alphaTestPasses(uint(rayQueryGetIntersectionInstanceCustomIndexEXT(q, false)),
                            uint(rayQueryGetIntersectionPrimitiveIndexEXT(q, false)),
                            rayQueryGetIntersectionBarycentricsEXT(q, false)))
            rayQueryConfirmIntersectionEXT(q);
    }
#else
    while (rayQueryProceedEXT(q)) {}
#endif
}

/// A pinhole camera ray through `pixel` + `jitter` (jitter in [0,1)^2; 0.5 = pixel centre).
Ray generatePrimaryRay(uvec2 pixel, uvec2 frameDim, vec2 jitter) {
    CameraData cam = gSceneConstants.camera;
    vec2 ndc = (vec2(pixel) + jitter) / vec2(frameDim) * 2.0 - 1.0;
    float tanHalfFovY = cam.positionW.w;
    float aspect = float(frameDim.x) / float(frameDim.y);
    vec3 dir = cam.forwardW.xyz + ndc.x * tanHalfFovY * aspect * cam.rightW.xyz - ndc.y * tanHalfFovY * cam.upW.xyz;
    Ray ray;
    ray.origin = cam.positionW.xyz;
    ray.dir = normalize(dir);
    ray.tMin = 0.0;
    ray.tMax = FLT_MAX;
    return ray;
}

/// The closest hit among the instances whose TLAS mask shares a bit with `mask`
/// (InstanceMask.glsl; 0xff: every instance).
bool traceClosestHitMasked(Ray ray, uint mask, out HitInfo hit) {
    rayQueryEXT q;
    rayQueryInitializeEXT(q, gScene, kSceneRayFlags, mask, ray.origin, ray.tMin, ray.dir, ray.tMax);
    proceedWithAlphaTest(q);
    hit.instanceIndex = 0u;
    hit.primitiveIndex = 0u;
    hit.barycentrics = vec2(0.0);
    hit.t = ray.tMax;
    if (rayQueryGetIntersectionTypeEXT(q, true) != gl_RayQueryCommittedIntersectionTriangleEXT) return false;
    hit.instanceIndex = uint(rayQueryGetIntersectionInstanceCustomIndexEXT(q, true));
    hit.primitiveIndex = uint(rayQueryGetIntersectionPrimitiveIndexEXT(q, true));
    hit.barycentrics = rayQueryGetIntersectionBarycentricsEXT(q, true);
    hit.t = rayQueryGetIntersectionTEXT(q, true);
    return true;
}

bool traceClosestHit(Ray ray, out HitInfo hit) { return traceClosestHitMasked(ray, 0xffu, hit); }

/// offsetRayOrigin at this scene's magnitude: the origin of a ray leaving the surface at p on
/// the side its geometric normal n points to.
vec3 offsetFromSurface(vec3 p, vec3 n) { return offsetRayOrigin(p, n, gSceneConstants.positionMagnitude); }

/// A shadow ray: the segment origin + t·dir, t in [0, tMax].
struct ShadowRay {
    vec3 origin;
    vec3 dir;
    float tMax;
};

/// The shadow ray from surface point p (geometric normal ng, on the light's side) toward the
/// light point at `distance` along the unit `dir` (FLT_MAX: a directional light). Both ends are
/// lifted off their surfaces with the same offset, as pbrt-v4's SpawnRayTo does: the light
/// point along its own normal `lightNormal` (turned toward p; zero for a punctual light, which
/// lies on no surface) and the ray aimed from the lifted origin at the lifted target. No end
/// can then hit its own surface at any scale, distance or angle; shortening the ray by a
/// fraction of its length instead fails wherever that fraction is below the origin's offset
/// (a light close to its receiver, or a small scene).
ShadowRay shadowRayToward(vec3 p, vec3 ng, vec3 dir, float distance, vec3 lightNormal) {
    ShadowRay r;
    r.origin = offsetFromSurface(p, ng);
    r.dir = dir;
    r.tMax = FLT_MAX;
    if (distance == FLT_MAX) return r;
    vec3 target = offsetFromSurface(p + dir * distance, dot(lightNormal, dir) > 0.0 ? -lightNormal : lightNormal);
    vec3 d = target - r.origin;
    float len = length(d);
    // Ends so close that their offsets cross: nothing can lie between them at float precision.
    r.tMax = 0.0;
    if (!(len > 0.0) || dot(d, dir) <= 0.0) return r;
    r.dir = d / len;
    r.tMax = len;
    return r;
}

/// True if nothing in `scene` blocks the segment origin + t·dir, t in (0, tMax). Any hit ends
/// the query: binary visibility needs no closest hit.
bool traceVisibilityIn(accelerationStructureEXT scene, vec3 origin, vec3 dir, float tMax) {
    rayQueryEXT q;
    rayQueryInitializeEXT(q, scene, kSceneRayFlags | gl_RayFlagsTerminateOnFirstHitEXT, 0xff, origin, 0.0, dir, tMax);
    proceedWithAlphaTest(q);
    return rayQueryGetIntersectionTypeEXT(q, true) == gl_RayQueryCommittedIntersectionNoneEXT;
}

/// Visibility in this frame's scene.
bool traceVisibility(vec3 origin, vec3 dir, float tMax) { return traceVisibilityIn(gScene, origin, dir, tMax); }

#ifdef SCENE_PREVIOUS_FRAME
/// Visibility in the previous frame's scene.
bool traceVisibilityPrev(vec3 origin, vec3 dir, float tMax) { return traceVisibilityIn(gScenePrev, origin, dir, tMax); }
#endif

/// Like traceVisibility, but tells where: the distance of the (any) hit that ended the query,
/// or -1 when nothing blocks the segment. A cache uses it for distance monotonicity: whatever
/// lies beyond that hit in the same direction is occluded too.
float traceOcclusionDistance(vec3 origin, vec3 dir, float tMax) {
    rayQueryEXT q;
    rayQueryInitializeEXT(q, gScene, kSceneRayFlags | gl_RayFlagsTerminateOnFirstHitEXT, 0xff, origin, 0.0, dir, tMax);
    proceedWithAlphaTest(q);
    if (rayQueryGetIntersectionTypeEXT(q, true) == gl_RayQueryCommittedIntersectionNoneEXT) return -1.0;
    return rayQueryGetIntersectionTEXT(q, true);
}

/// The surface at a hit as the mesh stores it: normals not yet turned toward any viewer.
SurfaceHit loadSurfaceHitUnoriented(HitInfo hit) {
    InstanceData inst = gInstances[hit.instanceIndex];
    MeshData mesh = gMeshes[inst.meshIndex];
    uint base = mesh.firstIndex + 3u * hit.primitiveIndex;
    uint i0 = gSceneIndices[base] + mesh.firstVertex;
    uint i1 = gSceneIndices[base + 1u] + mesh.firstVertex;
    uint i2 = gSceneIndices[base + 2u] + mesh.firstVertex;
    vec3 b = vec3(1.0 - hit.barycentrics.x - hit.barycentrics.y, hit.barycentrics.x, hit.barycentrics.y);
    vec3 p0 = (inst.objectToWorld * vec4(gVertexPositions[i0].xyz, 1.0)).xyz;
    vec3 p1 = (inst.objectToWorld * vec4(gVertexPositions[i1].xyz, 1.0)).xyz;
    vec3 p2 = (inst.objectToWorld * vec4(gVertexPositions[i2].xyz, 1.0)).xyz;
    vec3 n = b.x * gVertexNormals[i0].xyz + b.y * gVertexNormals[i1].xyz + b.z * gVertexNormals[i2].xyz;
    SurfaceHit s;
    s.posW = b.x * p0 + b.y * p1 + b.z * p2;
    vec3 c = cross(p1 - p0, p2 - p0);
    s.areaW = 0.5 * length(c);
    s.faceNormalW = normalize(c);
    s.normW = normalize((inst.normalToWorld * vec4(n, 0.0)).xyz);
    if (!isFiniteVec(s.normW)) s.normW = s.faceNormalW;
    s.uvA = gVertexTexCoords[i0];
    s.uvB = gVertexTexCoords[i1];
    s.uvC = gVertexTexCoords[i2];
    s.uv = b.x * s.uvA + b.y * s.uvB + b.z * s.uvC;
    vec4 t = b.x * gVertexTangents[i0] + b.y * gVertexTangents[i1] + b.z * gVertexTangents[i2];
    vec3 tW = mat3(inst.objectToWorld) * t.xyz;
    // A mirroring instance transform turns the frame's handedness.
    float handedness = (t.w < 0.0) != (determinant(mat3(inst.objectToWorld)) < 0.0) ? -1.0 : 1.0;
    s.tangentW = dot(tW, tW) > 0.0 && isFiniteVec(tW) ? vec4(normalize(tW), handedness) : vec4(0.0);
    s.normalSign = 1.0;
    s.materialIndex = inst.materialIndex;
    return s;
}

/// Turns both normals toward the side `rayDir` arrives from: the renderer treats every surface
/// as two-sided.
SurfaceHit orientTowardRay(SurfaceHit s, vec3 rayDir) {
    if (dot(s.faceNormalW, rayDir) > 0.0) s.faceNormalW = -s.faceNormalW;
    if (dot(s.normW, s.faceNormalW) < 0.0) {
        s.normW = -s.normW;
        s.normalSign = -s.normalSign;
    }
    return s;
}

SurfaceHit loadSurfaceHit(HitInfo hit, vec3 rayDir) { return orientTowardRay(loadSurfaceHitUnoriented(hit), rayDir); }

#endif
