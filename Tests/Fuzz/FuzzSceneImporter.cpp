// libFuzzer target for the glTF importer: arbitrary bytes go through the same path as a
// .gltf or .glb file (format chosen by the magic bytes). A viscache::Exception is the
// importer refusing the input and is the expected outcome for most inputs; a crash, a hang,
// a leak, a sanitizer report or any other exception escaping is a finding.
#include "Core/Log.h"
#include "Scene/SceneImporter.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <vector>

namespace {

/// Checks what SceneData promises its users (SceneData.h), so an import that "succeeds" with
/// inconsistent data is a finding too, not only one that crashes.
void checkSceneInvariants(const viscache::SceneData& scene) {
    auto require = [](bool condition, const char* what) {
        if (!condition) {
            std::fprintf(stderr, "FuzzSceneImporter: imported scene breaks an invariant: %s\n", what);
            std::abort();
        }
    };
    require(!scene.materials.empty(), "at least one material");
    require(!scene.cameras.empty(), "at least one camera");
    for (const viscache::Mesh& mesh : scene.meshes) {
        require(mesh.normals.size() == mesh.positions.size(), "one normal per position");
        require(!mesh.indices.empty() && mesh.indices.size() % 3 == 0, "a non-empty triangle list");
        require(mesh.materialIndex < scene.materials.size(), "material index in range");
        for (uint32_t index : mesh.indices) require(index < mesh.positions.size(), "vertex index in range");
        for (const viscache::vec3& p : mesh.positions)
            require(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z), "finite positions");
        for (const viscache::vec3& n : mesh.normals)
            require(std::abs(glm::length(n) - 1.0f) < 1e-3f, "unit-length normals");
    }
    for (const viscache::MeshInstance& instance : scene.instances)
        require(instance.meshIndex < scene.meshes.size(), "instance mesh index in range");
}

} // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    // Warnings about unmodelled features are expected on almost every input; printing them
    // would cost more time than the import itself.
    viscache::setLogVerbosity(viscache::LogLevel::Error);
    if (!std::filesystem::is_directory(VISCACHE_FUZZ_BASE_DIR)) {
        std::fprintf(stderr, "FuzzSceneImporter: run from the repository root (no %s here)\n", VISCACHE_FUZZ_BASE_DIR);
        std::exit(1);
    }
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::vector<uint8_t> bytes(data, data + size);
    try {
        checkSceneInvariants(viscache::importSceneFromMemory(bytes, "fuzz-input", VISCACHE_FUZZ_BASE_DIR));
    } catch (const viscache::Exception&) {
        // Refused with a message: the importer did its job.
    } catch (const std::exception& e) {
        std::fprintf(stderr, "FuzzSceneImporter: an exception other than viscache::Exception escaped: %s\n", e.what());
        std::abort();
    }
    return 0;
}
