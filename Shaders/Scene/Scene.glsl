#ifndef VISCACHE_SCENE_GLSL
#define VISCACHE_SCENE_GLSL
// Scene access for compute shaders: buffers bound by Scene::bindShaderData() (by block name),
// primary rays, closest-hit and visibility queries with GL_EXT_ray_query.
#extension GL_EXT_ray_query : require
#include "Common/Math.glsl"
#include "Scene/SceneTypes.glsl"

layout(std430) readonly buffer SceneConstants { SceneConstantsData gSceneConstants; };
layout(std430) readonly buffer SceneVertexPositions { vec4 gVertexPositions[]; };
layout(std430) readonly buffer SceneVertexNormals { vec4 gVertexNormals[]; };
layout(std430) readonly buffer SceneIndices { uint gSceneIndices[]; };
layout(std430) readonly buffer SceneMeshes { MeshData gMeshes[]; };
layout(std430) readonly buffer SceneInstances { InstanceData gInstances[]; };
layout(std430) readonly buffer SceneMaterials { MaterialData gMaterials[]; };
layout(std430) readonly buffer SceneLights { LightData gLights[]; };
uniform accelerationStructureEXT gScene;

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
};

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

bool traceClosestHit(Ray ray, out HitInfo hit) {
    rayQueryEXT q;
    rayQueryInitializeEXT(q, gScene, gl_RayFlagsOpaqueEXT, 0xff, ray.origin, ray.tMin, ray.dir, ray.tMax);
    while (rayQueryProceedEXT(q)) {}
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
    rayQueryInitializeEXT(q, scene, gl_RayFlagsOpaqueEXT | gl_RayFlagsTerminateOnFirstHitEXT, 0xff, origin, 0.0, dir, tMax);
    while (rayQueryProceedEXT(q)) {}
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
    rayQueryInitializeEXT(q, gScene, gl_RayFlagsOpaqueEXT | gl_RayFlagsTerminateOnFirstHitEXT, 0xff, origin, 0.0, dir, tMax);
    while (rayQueryProceedEXT(q)) {}
    if (rayQueryGetIntersectionTypeEXT(q, true) == gl_RayQueryCommittedIntersectionNoneEXT) return -1.0;
    return rayQueryGetIntersectionTEXT(q, true);
}

SurfaceHit loadSurfaceHit(HitInfo hit, vec3 rayDir) {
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
    s.faceNormalW = normalize(cross(p1 - p0, p2 - p0));
    s.normW = normalize((inst.normalToWorld * vec4(n, 0.0)).xyz);
    if (!isFiniteVec(s.normW)) s.normW = s.faceNormalW;
    // Both normals face the viewer: the renderer treats every surface as two-sided.
    if (dot(s.faceNormalW, rayDir) > 0.0) s.faceNormalW = -s.faceNormalW;
    if (dot(s.normW, s.faceNormalW) < 0.0) s.normW = -s.normW;
    s.materialIndex = inst.materialIndex;
    return s;
}

#endif
