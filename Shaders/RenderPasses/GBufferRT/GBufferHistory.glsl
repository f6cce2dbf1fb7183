#ifndef VISCACHE_GBUFFERRT_HISTORY_GLSL
#define VISCACHE_GBUFFERRT_HISTORY_GLSL
// What GBufferRT keeps of the previous frame to compute motion vectors: the camera and the
// object-to-world transform of every instance, exactly as the shaders saw them last frame.
#include "Scene/SceneTypes.glsl"

layout(std430) buffer GBufferHistory {
    CameraData gPrevCamera;
    uint gPrevInstanceCount;
    uint gPrevPad0, gPrevPad1, gPrevPad2;
    mat4 gPrevObjectToWorld[];
};

#endif
