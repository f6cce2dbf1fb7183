#ifndef VISCACHE_SCENE_TYPES_GLSL
#define VISCACHE_SCENE_TYPES_GLSL
// GPU layouts of the scene buffers (std430). Source/Scene/Scene.cpp writes the same layouts;
// keep the two in step (sizes are asserted there with static_assert).

struct MeshData {
    uint firstIndex;     // into SceneIndices
    uint firstVertex;    // into SceneVertexPositions / SceneVertexNormals
    uint triangleCount;
    uint materialIndex;
};

struct InstanceData {
    mat4 objectToWorld;
    mat4 normalToWorld;  // inverse transpose of objectToWorld
    uint meshIndex;
    uint materialIndex;
    uint pad0, pad1;
};

/// A material's use of a texture: the texture (into gSceneTextures, -1 = none), its TEXCOORD
/// set and KHR_texture_transform's matrix, uv' = (dot(uvRow0.xyz, (u, v, 1)), dot(uvRow1.xyz, …)).
struct TextureRef {
    int texture;
    uint texCoord;
    float scale;         // normalTexture.scale
    uint pad0;
    vec4 uvRow0;
    vec4 uvRow1;
};

const uint kAlphaOpaque = 0u;
const uint kAlphaMask = 1u;
const uint kAlphaBlend = 2u;  // rendered as MASK at alphaCutoff 0.5

struct MaterialData {
    vec4 baseColor;
    vec4 emissive;       // rgb: emitted radiance (factor × strength); a: unused
    float metallic;
    float roughness;
    float alphaCutoff;
    uint alphaMode;
    TextureRef baseColorTexture;         // sRGB
    TextureRef metallicRoughnessTexture; // linear: g roughness, b metallic
    TextureRef emissiveTexture;          // sRGB
    TextureRef normalTexture;            // linear, tangent space
};


const uint kLightPoint = 0u;
const uint kLightSpot = 1u;
const uint kLightDirectional = 2u;
const uint kLightTriangle = 3u;

/// Punctual lights and emissive triangles in one array, so light selection is one index.
struct LightData {
    vec4 p0;        // point/spot: position; triangle: vertex 0; w: type (uintBitsToFloat)
    vec4 p1;        // spot/directional: direction the light travels; triangle: vertex 1; w: range (0 = infinite), triangle: instance (uint bits)
    vec4 p2;        // triangle: vertex 2; w: spot cos(outer), triangle: primitive index (uint bits)
    vec4 radiance;  // rgb: intensity (point/spot, W/sr), irradiance (directional), radiance factor (triangle); w: spot cos(inner), triangle: 1 if an emissive texture scales it
};

struct CameraData {
    vec4 positionW;   // xyz; w: tan(vertical fov / 2)
    vec4 forwardW;
    vec4 rightW;
    vec4 upW;
    vec4 nearFar;     // x: near, y: far, z: focal distance, w: aperture radius (0: pinhole)
};

struct SceneConstantsData {
    CameraData camera;
    uint lightCount;
    uint instanceCount;
    uint emissiveTriangleCount;
    uint punctualLightCount;
    /// The largest absolute coordinate of the geometry as loaded (Scene::positionMagnitude()):
    /// the length every position's float error scales with, so ray offsets are fractions of it.
    float positionMagnitude;
    float pad0, pad1, pad2;
};

#endif
