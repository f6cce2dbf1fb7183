#version 460
#extension GL_GOOGLE_include_directive : require
// Copies this frame's camera and instance transforms into SceneHistory after the primary-ray
// pass used them, so the next frame can project its surfaces into this frame (motion vectors).
#include "Scene/SceneHistory.glsl"

layout(local_size_x = 64) in;

layout(std140) uniform SaveSceneHistoryParams {
    uint gInstanceCapacity; // instances the history buffer holds
};

void main() {
    uint i = gl_GlobalInvocationID.x;
    uint count = min(gSceneConstants.instanceCount, gInstanceCapacity);
    if (i == 0u) {
        gPrevCamera = gSceneConstants.camera;
        gPrevInstanceCount = count;
    }
    if (i < count) gPrevObjectToWorld[i] = gInstances[i].objectToWorld;
}
