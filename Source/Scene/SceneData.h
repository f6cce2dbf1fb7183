#pragma once
// The host-side content of a scene, as the glTF importer produces it and before anything is
// uploaded. Only what the shaders model is kept (see docs/DESIGN.md, "What the shaders model").
#include "Core/Math.h"
#include <string>
#include <vector>

namespace viscache {

/// glTF metallic-roughness factors (no textures: they are warned about and ignored).
struct Material {
    std::string name;
    vec4 baseColor{1.0f};
    float metallic = 1.0f;   ///< glTF default
    float roughness = 1.0f;  ///< glTF default
    vec3 emissive{0.0f};     ///< emissiveFactor × KHR_materials_emissive_strength
};

/// One triangle mesh primitive, in its own object space.
struct Mesh {
    std::string name;             ///< "meshName[primitiveIndex]"
    std::vector<vec3> positions;
    std::vector<vec3> normals;    ///< per vertex, unit length (recomputed where missing)
    std::vector<uint32_t> indices;///< 3 per triangle, all < positions.size()
    uint32_t materialIndex = 0;
};

/// A placement of a mesh in the world.
struct MeshInstance {
    uint32_t meshIndex = 0;
    uint32_t nodeIndex = 0;       ///< the glTF node it came from (animation targets nodes)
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
    uint32_t nodeIndex = 0;
};

struct Camera {
    std::string name;
    vec3 position{0.0f, 0.0f, 5.0f};
    vec3 target{0.0f};
    vec3 up{0.0f, 1.0f, 0.0f};
    float verticalFovRadians = 0.7853982f;
    float nearZ = 0.01f;
    float farZ = 1000.0f;
    uint32_t nodeIndex = 0;
};

/// Everything the importer read, plus what it counted while cleaning the input.
struct SceneData {
    std::string sourcePath;
    std::vector<Material> materials;  ///< never empty (a default material is added)
    std::vector<Mesh> meshes;
    std::vector<MeshInstance> instances;
    std::vector<PunctualLight> lights;
    std::vector<Camera> cameras;      ///< never empty (a default camera framing the bounds is added)
    uint32_t droppedDegenerateTriangles = 0;
    uint32_t recomputedNormals = 0;
    std::vector<std::string> warnings; ///< one per unsupported feature
};

} // namespace viscache
