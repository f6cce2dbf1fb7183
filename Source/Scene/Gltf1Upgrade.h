#pragma once
// glTF 1.0 read as glTF 2.0.
//
// glTF 1.0 (2015) keys every top-level collection by ID instead of index, keeps the vertex
// stride on the accessor, and describes materials as GLSL techniques. Files in it are still
// shipped (Debian's assimp-testmodels has a folder of them, CesiumMilkTruck among them), so the
// importer rewrites such a file into the glTF 2.0 document it means and then reads that like
// any other. Only what a renderer of this kind can use survives: geometry, node hierarchy,
// cameras, textures and samplers. A technique's shaders are never run; its material becomes a
// metallic-roughness material from the values a technique conventionally names (diffuse,
// emission, shininess), which is what the glTF 1.0→2.0 converters of the glTF ecosystem do.
// What is dropped (animations, skins, KHR_materials_common lights, transparency) is reported.
#include <cstdint>
#include <string>
#include <vector>

namespace viscache {

/// True for a glTF 1.0 input: a GLB with header version 1, or JSON whose asset.version is 1.x
/// (a string or, as collada2gltf wrote it, the number 1), or JSON without a 2.x version whose
/// top-level collections are objects keyed by ID. `json` is the JSON text (a GLB's content).
bool isGltf1(const std::vector<uint8_t>& bytes, bool binary, const std::string& json);

struct Gltf1Upgrade {
    /// The glTF 2.0 input: JSON text, or a GLB 2.0 container whose BIN chunk is the 1.0 GLB's
    /// binary body (the buffer 'binary_glTF' of KHR_binary_glTF, now buffers[0]).
    std::vector<uint8_t> bytes;
    bool binary = false;
    std::string json;                ///< the glTF 2.0 JSON text (inside `bytes`)
    std::vector<std::string> notes;  ///< what the 2.0 document does not carry, one line each
};

/// Rewrites a glTF 1.0 input as glTF 2.0. Throws viscache::Exception naming `path`, the 1.0
/// field (e.g. `meshes["body"].primitives[0].material`) and what was expected when the 1.0
/// document is malformed: a wrong type, a reference to an ID that does not exist, an accessor
/// that reaches past its buffer view.
Gltf1Upgrade upgradeGltf1(const std::vector<uint8_t>& bytes, bool binary, const std::string& json,
                          const std::string& path);

} // namespace viscache
