#pragma once
// The host-side content of a scene, as the glTF importer produces it and before anything is
// uploaded. Only what the shaders model is kept (see docs/DESIGN.md, "Scenes and shading").
#include "Core/Math.h"
#include <algorithm>
#include <string>
#include <vector>

namespace viscache {

/// The `nodeIndex` of something that belongs to no node (the default camera, scenes built in
/// code without a node hierarchy): it never moves.
constexpr uint32_t kNoNode = ~0u;

/// One decoded glTF image (§3.8.4), 8 bits per channel RGBA, rows top to bottom as in the
/// file (texture coordinate (0, 0) is the first texel, §3.8.4). Whether its values are sRGB or
/// linear is decided by the material slot that uses it (§3.9.2, §3.9.3).
struct Image {
    std::string name;
    uint32_t width = 0;
    uint32_t height = 0;
    std::vector<uint8_t> rgba;    ///< width × height × 4 bytes
};

/// §3.8.3 wrap modes (the glTF enums 10497, 33071, 33648).
enum class TextureWrap : uint32_t { Repeat = 0, ClampToEdge = 1, MirroredRepeat = 2 };
/// How texels are combined within one mip level, and how levels are chosen between.
enum class TextureFilter : uint32_t { Nearest = 0, Linear = 1 };
enum class MipFilter : uint32_t { None = 0, Nearest = 1, Linear = 2 };

/// §3.8.3: a sampler. glTF leaves undefined filters to the implementation: linear, trilinear.
struct Sampler {
    TextureFilter magFilter = TextureFilter::Linear;
    TextureFilter minFilter = TextureFilter::Linear;
    MipFilter mipFilter = MipFilter::Linear;
    TextureWrap wrapS = TextureWrap::Repeat;
    TextureWrap wrapT = TextureWrap::Repeat;
};

/// §3.8.2: an image with a sampler.
struct TextureDesc {
    uint32_t image = 0;           ///< into SceneData::images
    Sampler sampler;
};

/// A material's use of a texture (§3.9.2 textureInfo): which texture, which texture
/// coordinate set, and KHR_texture_transform's uv matrix (identity without it).
struct TextureSlot {
    int32_t texture = -1;         ///< into SceneData::textures; -1 = none
    uint32_t texCoord = 0;        ///< TEXCOORD_n (0 or 1)
    /// uv' = uvTransform × (u, v, 1): KHR_texture_transform's translation × rotation × scale.
    glm::mat3x2 uvTransform{1.0f};
    float scale = 1.0f;           ///< normalTexture.scale (unused elsewhere)
    bool present() const { return texture >= 0; }
};

/// §3.9.4 alphaMode. BLEND is rendered as MASK at alphaCutoff 0.5 (docs/DESIGN.md, "Textures
/// and alpha"): visibility stays binary, which both the shadow rays and the cache assume.
enum class AlphaMode : uint32_t { Opaque = 0, Mask = 1, Blend = 2 };

/// glTF metallic-roughness material: factors and the textures that modulate them (§3.9).
/// Occlusion textures are not used: they approximate the indirect light this renderer does not
/// compute.
struct Material {
    std::string name;
    vec4 baseColor{1.0f};
    float metallic = 1.0f;   ///< glTF default
    float roughness = 1.0f;  ///< glTF default
    vec3 emissive{0.0f};     ///< emissiveFactor × KHR_materials_emissive_strength
    AlphaMode alphaMode = AlphaMode::Opaque;
    float alphaCutoff = 0.5f;
    TextureSlot baseColorTexture;         ///< sRGB; alpha in .a
    TextureSlot metallicRoughnessTexture; ///< linear; roughness in .g, metallic in .b
    TextureSlot emissiveTexture;          ///< sRGB
    TextureSlot normalTexture;            ///< linear, tangent space
    /// True when some rays must look at the texels to know whether the surface is there.
    bool isAlphaTested() const { return alphaMode != AlphaMode::Opaque; }
    /// Whether this material emits: its factor is positive (a texture only scales it down).
    bool emits() const { return emissive.x > 0.0f || emissive.y > 0.0f || emissive.z > 0.0f; }
};

/// One triangle mesh primitive, in its own object space.
struct Mesh {
    std::string name;             ///< "meshName[primitiveIndex]"
    std::vector<vec3> positions;
    std::vector<vec3> normals;    ///< per vertex, unit length (recomputed where missing)
    std::vector<uint32_t> indices;///< 3 per triangle, all < positions.size()
    /// TEXCOORD_0 and TEXCOORD_1: empty, or one per position (a missing set reads (0, 0)).
    std::vector<vec2> texCoords[2];
    /// Per vertex, xyz unit tangent and w = ±1 with bitangent = w · cross(normal, tangent)
    /// (§3.7.2.1). Empty unless the material has a normal texture; then from the file's TANGENT
    /// or generated with MikkTSpace, as §3.7.2.1 asks.
    std::vector<vec4> tangents;
    uint32_t materialIndex = 0;
};

/// A placement of a mesh in the world.
struct MeshInstance {
    uint32_t meshIndex = 0;
    uint32_t nodeIndex = kNoNode; ///< the glTF node it came from (animation targets nodes)
    mat4 transform{1.0f};         ///< object to world
};

enum class LightType : uint32_t { Point = 0, Spot = 1, Directional = 2 };

/// KHR_lights_punctual, in the glTF's photometric units: `intensity` is candela (point,
/// spot) or lux (directional); radiometric conversion happens in the shaders' light code.
struct PunctualLight {
    std::string name;
    LightType type = LightType::Point;
    vec3 color{1.0f};
    float intensity = 1.0f;
    float range = 0.0f;           ///< 0 = infinite
    float innerConeAngle = 0.0f;  ///< spot only, radians
    float outerConeAngle = 0.7853982f;
    vec3 position{0.0f};          ///< world space
    vec3 direction{0.0f, 0.0f, -1.0f}; ///< world space, unit, the light's -Z
    uint32_t nodeIndex = kNoNode; ///< the node that places it (position and -Z follow its animation)
};

struct Camera {
    std::string name;
    vec3 position{0.0f, 0.0f, 5.0f};
    vec3 target{0.0f};
    vec3 up{0.0f, 1.0f, 0.0f};
    float verticalFovRadians = 0.7853982f;
    float nearZ = 0.01f;
    float farZ = 1000.0f;
    uint32_t nodeIndex = kNoNode; ///< the node that places it (§3.10.1: it looks down the node's -Z, +Y up)
};

/// One glTF node (§3.5.2), kept so that world transforms can be re-evaluated when animation
/// changes local transforms. SceneData::nodes is indexed like the glTF `nodes` array.
struct SceneNode {
    std::string name;
    uint32_t parent = kNoNode;    ///< §3.5.3: at most one parent
    /// §3.5.2: a node has either a matrix or TRS; §3.11 forbids animating a matrix node.
    bool hasMatrix = false;
    mat4 matrix{1.0f};            ///< used when hasMatrix
    vec3 translation{0.0f};
    quat rotation{1.0f, 0.0f, 0.0f, 0.0f}; ///< glm order (w, x, y, z); unit length
    vec3 scale{1.0f};

    /// §3.5.2: the matrix, or T × R × S.
    mat4 localTransform() const {
        if (hasMatrix) return matrix;
        return glm::translate(mat4(1.0f), translation) * glm::mat4_cast(rotation) * glm::scale(mat4(1.0f), scale);
    }
};

/// The node property an animation channel drives (§3.11 `channel.target.path`; "weights"
/// animates morph targets, which are not modelled).
enum class AnimationPath : uint32_t { Translation = 0, Rotation = 1, Scale = 2 };

/// §3.11 `sampler.interpolation`. CUBICSPLINE is imported as Linear over its value keys (the
/// middle element of each in-tangent, value, out-tangent triplet), with a warning: the curve
/// still passes through every keyframe, only the shape between keyframes differs.
enum class AnimationInterpolation : uint32_t { Linear = 0, Step = 1 };

/// One animated property of one node: a channel with its sampler's keyframes.
struct AnimationChannel {
    uint32_t nodeIndex = 0;
    AnimationPath path = AnimationPath::Translation;
    AnimationInterpolation interpolation = AnimationInterpolation::Linear;
    std::vector<float> times;     ///< seconds; finite, >= 0, strictly increasing, never empty
    /// One per time: xyz for translation and scale; a unit quaternion (x, y, z, w), the glTF
    /// order, for rotation.
    std::vector<vec4> values;
};

/// §3.11: one glTF animation. Its channels target distinct (node, path) pairs.
struct Animation {
    std::string name;
    std::vector<AnimationChannel> channels;
    /// Seconds from 0 to the last keyframe of any channel.
    float duration() const {
        float end = 0.0f;
        for (const AnimationChannel& channel : channels)
            if (!channel.times.empty()) end = std::max(end, channel.times.back());
        return end;
    }
};

/// Everything the importer read, plus what it counted while cleaning the input.
struct SceneData {
    std::string sourcePath;
    std::vector<Material> materials;  ///< never empty (a default material is added)
    std::vector<Image> images;        ///< decoded, those a material uses
    std::vector<TextureDesc> textures;
    std::vector<Mesh> meshes;
    std::vector<MeshInstance> instances;
    std::vector<PunctualLight> lights;
    std::vector<Camera> cameras;      ///< never empty (a default camera framing the bounds is added)
    uint32_t activeCamera = 0;        ///< the camera a Scene starts with (index into cameras)
    /// The glTF node hierarchy (empty for scenes built in code: then nothing is animated).
    std::vector<SceneNode> nodes;
    std::vector<Animation> animations;
    uint32_t droppedDegenerateTriangles = 0;
    uint32_t recomputedNormals = 0;
    std::vector<std::string> warnings; ///< one per unsupported feature
};

} // namespace viscache
