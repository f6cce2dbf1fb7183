#ifndef VISCACHE_SCENE_HISTORY_GLSL
#define VISCACHE_SCENE_HISTORY_GLSL
// What a primary-ray pass (GBufferRT, VBufferRT) keeps of the previous frame to compute motion
// vectors: the camera and the object-to-world transform of every instance, exactly as the
// shaders saw them last frame (SceneHistory in Source/Scene/SceneHistory.h keeps the buffer).
#include "Scene/Scene.glsl"

layout(std430) buffer SceneHistory {
    CameraData gPrevCamera;
    uint gPrevInstanceCount;
    uint gPrevPad0, gPrevPad1, gPrevPad2;
    mat4 gPrevObjectToWorld[];
};

/// Where a motion vector points when the surface was not in front of last frame's camera
/// (finite, far outside any frame: reprojection treats it as a disocclusion).
const float kOffscreenMotion = -1.0e6;

/// Continuous screen position (pixel units, pixel centres at i + 0.5) of a world point seen by
/// `cam`: the inverse of generatePrimaryRay(). False when the point is not in front of it.
bool projectToScreen(CameraData cam, vec3 posW, vec2 frameDim, out vec2 screen) {
    vec3 d = posW - cam.positionW.xyz;
    float z = dot(d, cam.forwardW.xyz);
    screen = vec2(0.0);
    if (!(z > 0.0)) return false;
    float tanHalfFovY = cam.positionW.w;
    float aspect = frameDim.x / frameDim.y;
    vec2 ndc = vec2(dot(d, cam.rightW.xyz) / (z * tanHalfFovY * aspect), -dot(d, cam.upW.xyz) / (z * tanHalfFovY));
    screen = (ndc * 0.5 + 0.5) * frameDim;
    return all(lessThan(abs(screen), vec2(1.0e6)));
}

/// The hit point in the instance's object space (barycentric mix of the untransformed vertices),
/// so last frame's transform can place it where it was.
vec3 objectSpacePosition(HitInfo hit) {
    MeshData mesh = gMeshes[gInstances[hit.instanceIndex].meshIndex];
    uint base = mesh.firstIndex + 3u * hit.primitiveIndex;
    vec3 b = vec3(1.0 - hit.barycentrics.x - hit.barycentrics.y, hit.barycentrics.x, hit.barycentrics.y);
    return b.x * gVertexPositions[gSceneIndices[base] + mesh.firstVertex].xyz +
           b.y * gVertexPositions[gSceneIndices[base + 1u] + mesh.firstVertex].xyz +
           b.z * gVertexPositions[gSceneIndices[base + 2u] + mesh.firstVertex].xyz;
}

bool sameCamera(CameraData a, CameraData b) {
    return a.positionW == b.positionW && a.forwardW == b.forwardW && a.rightW == b.rightW && a.upW == b.upW;
}

/// Whether the hit's instance has the transform it had last frame (a new instance counts as
/// static: it has no previous frame to move from).
bool instanceStatic(HitInfo hit) {
    uint instance = hit.instanceIndex;
    return instance >= gPrevInstanceCount || gPrevObjectToWorld[instance] == gInstances[instance].objectToWorld;
}

/// Where the surface point at `posW` was last frame: `posW` itself on a static instance
/// (exactly, not through a transform round trip).
vec3 previousPosition(HitInfo hit, vec3 posW) {
    if (instanceStatic(hit)) return posW;
    return (gPrevObjectToWorld[hit.instanceIndex] * vec4(objectSpacePosition(hit), 1.0)).xyz;
}

/// Screen-space motion from this frame to the previous one, in pixels: previous-frame screen
/// position of the surface point minus the current sample position. Exactly 0 where neither
/// the camera nor the instance moved (float round-off would otherwise leave ~1e-4 px).
vec2 motionVector(HitInfo hit, vec3 posW, vec2 samplePos, uvec2 frameDim) {
    if (instanceStatic(hit) && sameCamera(gPrevCamera, gSceneConstants.camera)) return vec2(0.0);
    vec3 prevPosW = previousPosition(hit, posW);
    vec2 prevScreen;
    if (!projectToScreen(gPrevCamera, prevPosW, vec2(frameDim), prevScreen)) return vec2(kOffscreenMotion);
    return prevScreen - samplePos;
}

#endif
