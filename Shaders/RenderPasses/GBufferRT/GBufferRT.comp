#version 460
#extension GL_GOOGLE_include_directive : require
// One primary ray per pixel; writes the G-buffer channels of GBufferRT.
#include "Scene/Materials.glsl"
#include "Common/Random.glsl"
#include "RenderPasses/GBufferRT/GBufferHistory.glsl"

layout(local_size_x = 8, local_size_y = 8) in;

layout(std140) uniform GBufferParams {
    uvec2 gFrameDim;
    uint gFrameIndex;
    uint gSeed;
    uint gJitter;
};

layout(rgba32f) uniform writeonly image2D gPosW;
layout(rgba32f) uniform writeonly image2D gNormW;
layout(rgba32f) uniform writeonly image2D gFaceNormalW;
layout(rgba32f) uniform writeonly image2D gAlbedo;
layout(rgba32f) uniform writeonly image2D gViewW;
layout(r32f) uniform writeonly image2D gLinearZ;
layout(rgba32f) uniform writeonly image2D gMtlParams;
layout(rgba32f) uniform writeonly image2D gEmissive;
layout(rg32f) uniform writeonly image2D gMotionVector;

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

/// Screen-space motion from this frame to the previous one, in pixels: previous-frame screen
/// position of the surface point minus the current sample position. Exactly 0 where neither
/// the camera nor the instance moved (float round-off would otherwise leave ~1e-4 px).
vec2 motionVector(HitInfo hit, vec3 posW, vec2 samplePos) {
    uint instance = hit.instanceIndex;
    bool instanceKnown = instance < gPrevInstanceCount;
    mat4 prevTransform = instanceKnown ? gPrevObjectToWorld[instance] : gInstances[instance].objectToWorld;
    bool instanceStatic = prevTransform == gInstances[instance].objectToWorld;
    if (instanceStatic && sameCamera(gPrevCamera, gSceneConstants.camera)) return vec2(0.0);
    vec3 prevPosW = instanceStatic ? posW : (prevTransform * vec4(objectSpacePosition(hit), 1.0)).xyz;
    vec2 prevScreen;
    if (!projectToScreen(gPrevCamera, prevPosW, vec2(gFrameDim), prevScreen)) return vec2(kOffscreenMotion);
    return prevScreen - samplePos;
}

void main() {
    uvec2 pixel = gl_GlobalInvocationID.xy;
    if (any(greaterThanEqual(pixel, gFrameDim))) return;
    ivec2 ip = ivec2(pixel);
    vec2 jitter = vec2(0.5);
    if (gJitter != 0u) {
        SampleGenerator sg = createSampleGenerator(pixel, gFrameIndex, gSeed, 0x6b75u);
        jitter = sampleNext2D(sg);
    }
    Ray ray = generatePrimaryRay(pixel, gFrameDim, jitter);
    HitInfo hit;
    if (!traceClosestHit(ray, hit)) {
        imageStore(gPosW, ip, vec4(0.0));
        imageStore(gNormW, ip, vec4(0.0));
        imageStore(gFaceNormalW, ip, vec4(0.0));
        imageStore(gAlbedo, ip, vec4(0.0));
        imageStore(gViewW, ip, vec4(-ray.dir, 0.0));
        imageStore(gLinearZ, ip, vec4(0.0));
        imageStore(gMtlParams, ip, vec4(0.0));
        imageStore(gEmissive, ip, vec4(0.0));
        imageStore(gMotionVector, ip, vec4(0.0));
        return;
    }
    SurfaceHit s = loadSurfaceHit(hit, ray.dir);
    // The pixel's ray cone (Akenine-Möller et al. 2021 §4): spread angle of one pixel, width
    // t · α at the hit; it picks each texture's mip level.
    float spreadAngle = atan(2.0 * gSceneConstants.camera.positionW.w / float(gFrameDim.y));
    MaterialSample m = evalMaterial(s, ray.dir, hit.t * spreadAngle);
    imageStore(gPosW, ip, vec4(s.posW, 1.0));
    imageStore(gNormW, ip, vec4(m.N, 0.0));
    imageStore(gFaceNormalW, ip, vec4(s.faceNormalW, 0.0));
    imageStore(gAlbedo, ip, m.baseColor);
    imageStore(gViewW, ip, vec4(-ray.dir, 0.0));
    imageStore(gLinearZ, ip, vec4(hit.t * dot(ray.dir, gSceneConstants.camera.forwardW.xyz)));
    imageStore(gMtlParams, ip, vec4(m.metallic, m.roughness, float(s.materialIndex), 0.0));
    imageStore(gEmissive, ip, vec4(m.emissive, 0.0));
    imageStore(gMotionVector, ip, vec4(motionVector(hit, s.posW, vec2(pixel) + jitter), 0.0, 0.0));
}
