#version 460
// One binary visibility query per thread: the GPU side of the ray-query oracle tests and the
// ray-query benchmark. Rays use the layout of packShadowRays (Tests/Support/RandomScene.h).
#extension GL_EXT_ray_query : require
layout(local_size_x = 64) in;

layout(std140) uniform ShadowRayParams { uint gRayCount; };
layout(std430) readonly buffer Rays { vec4 gRays[]; };     // (origin, tMax), (direction, 0)
layout(std430) writeonly buffer Occluded { uint gOccluded[]; };
uniform accelerationStructureEXT gScene;

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= gRayCount) return;
    vec4 originTMax = gRays[2u * i];
    vec3 dir = gRays[2u * i + 1u].xyz;
    rayQueryEXT q;
    // Any hit answers a visibility query, so traversal may stop at the first one.
    rayQueryInitializeEXT(q, gScene, gl_RayFlagsTerminateOnFirstHitEXT | gl_RayFlagsOpaqueEXT, 0xff,
                          originTMax.xyz, 0.0, dir, originTMax.w);
    while (rayQueryProceedEXT(q)) {}
    gOccluded[i] = rayQueryGetIntersectionTypeEXT(q, true) == gl_RayQueryCommittedIntersectionNoneEXT ? 0u : 1u;
}
