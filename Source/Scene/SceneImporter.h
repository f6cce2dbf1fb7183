#pragma once
// glTF 2.0 import: turns a .gltf (buffers embedded as data URIs or beside it) or a .glb into
// the host-side SceneData, keeping only what the shaders model (see SceneData.h).
#include "Scene/ImageDecoder.h"
#include "Scene/SceneData.h"
#include <cstdint>
#include <string>
#include <vector>

namespace viscache {

/// Choices an importer caller makes about a file's content.
struct ImportOptions {
    /// The camera to start with (SceneData::activeCamera): the name of a perspective camera
    /// of the file (cameras[i].name, or "cameras[i]" for an unnamed one). Empty: the first
    /// perspective camera met in the scene's node order.
    std::string cameraName;
    /// External files (`buffers[i].uri`, `images[i].uri` that are not data URIs) must resolve
    /// inside the scene file's folder: an absolute path, a `..` or a symbolic link that leaves
    /// it is refused, naming the field, so that a scene cannot make the renderer read any file
    /// on the machine. True lets them point anywhere (mogwai --allow-outside-files).
    bool allowFilesOutsideSceneFolder = false;
    /// The largest image a material may use (decodeImage refuses bigger ones, naming the image).
    ImageLimits imageLimits;
};

/// importScene(path) with `options` applied; an unknown camera name throws, listing the
/// cameras the file has.
SceneData importScene(const std::string& path, const ImportOptions& options);

/// Index of the camera called `name` in scene.cameras (the first of that name); throws naming
/// scene.sourcePath and listing the available camera names otherwise.
uint32_t findCamera(const SceneData& scene, const std::string& name);

/// Reads the glTF 2.0 file at `path` (.gltf or .glb; the format is detected from the file's
/// magic bytes, not its extension) and returns its default scene (glTF 2.0 §3.5.1: `scene`,
/// else scenes[0], else every root node).
///
/// Invalid input throws viscache::Exception whose message names the file, the JSON path of
/// the offending object (e.g. `meshes[3].primitives[0].attributes.POSITION`, `accessors[2]`)
/// and what was expected. Repairable input is repaired and counted (degenerate triangles
/// dropped, missing normals recomputed). Every glTF feature that is not modelled is reported
/// once, through logWarning and in SceneData::warnings, and otherwise ignored.
SceneData importScene(const std::string& path);

/// The same import and validation over bytes already in memory (a .gltf or .glb image):
/// `virtualName` stands for the file name in every message, and external buffer files
/// (`buffers[i].uri` that is not a data URI) are read relative to `baseDir`, and must stay in it
/// unless `options` allows otherwise.
SceneData importSceneFromMemory(const std::vector<uint8_t>& bytes, const std::string& virtualName,
                                const std::string& baseDir, const ImportOptions& options = {});

} // namespace viscache
