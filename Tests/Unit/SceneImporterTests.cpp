// Specification of the glTF importer: what Scenes/CornellBox.gltf becomes, how hostile files
// are rejected (each message names the file, the JSON path and what was expected), and how
// repairable input is repaired and counted.
#include "Scene/SceneImporter.h"
#include "Scene/NodeAnimator.h"
#include "Core/Error.h"
#include "Support/ScratchDirectory.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#include <stb/stb_image_write.h>

#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <memory>

using namespace viscache;
using nlohmann::json;

namespace {

constexpr int kFloat = 5126, kUnsignedByte = 5121, kUnsignedShort = 5123, kUnsignedInt = 5125;

std::string cornellBoxPath() { return std::string(VISCACHE_SOURCE_DIR) + "/Scenes/CornellBox.gltf"; }

std::string base64(const std::vector<uint8_t>& bytes) {
    static const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (size_t i = 0; i < bytes.size(); i += 3) {
        const uint32_t chunk = uint32_t(bytes[i]) << 16 | (i + 1 < bytes.size() ? uint32_t(bytes[i + 1]) << 8 : 0) |
                               (i + 2 < bytes.size() ? uint32_t(bytes[i + 2]) : 0);
        out += alphabet[chunk >> 18 & 63];
        out += alphabet[chunk >> 12 & 63];
        out += i + 1 < bytes.size() ? alphabet[chunk >> 6 & 63] : '=';
        out += i + 2 < bytes.size() ? alphabet[chunk & 63] : '=';
    }
    return out;
}

/// The running test's own scratch folder for the files it writes (test::ScratchDirectory: unique
/// per process and test). Made at the first call in a test; the previous test's folder is
/// removed then, and the last one when the program exits.
std::filesystem::path testDirectory() {
    static std::unique_ptr<test::ScratchDirectory> scratch;
    static std::string owner;
    const std::string label = test::ScratchDirectory::currentTestLabel();
    if (!scratch || owner != label) {
        scratch.reset();
        scratch = std::make_unique<test::ScratchDirectory>(label);
        owner = label;
    }
    return scratch->path();
}

/// Builds small glTF documents with one binary buffer, written as a data URI, as a .bin
/// beside the .gltf, or as a .glb.
class GltfWriter {
public:
    json doc = {{"asset", {{"version", "2.0"}}}};
    std::vector<uint8_t> bin;

    int addBufferView(const void* data, size_t size, size_t byteStride = 0) {
        while (bin.size() % 4) bin.push_back(0);
        json view = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", size}};
        if (byteStride) view["byteStride"] = byteStride;
        const auto* bytes = static_cast<const uint8_t*>(data);
        bin.insert(bin.end(), bytes, bytes + size);
        doc["bufferViews"].push_back(view);
        return int(doc["bufferViews"].size()) - 1;
    }

    int addAccessor(int view, int componentType, size_t count, const std::string& type, size_t byteOffset = 0) {
        json accessor = {{"bufferView", view}, {"componentType", componentType}, {"count", count}, {"type", type}};
        if (byteOffset) accessor["byteOffset"] = byteOffset;
        doc["accessors"].push_back(accessor);
        return int(doc["accessors"].size()) - 1;
    }

    int addVec3(const std::vector<vec3>& values) {
        return addAccessor(addBufferView(values.data(), values.size() * sizeof(vec3)), kFloat, values.size(), "VEC3");
    }

    template <typename Index>
    int addIndices(const std::vector<Index>& values, int componentType) {
        return addAccessor(addBufferView(values.data(), values.size() * sizeof(Index)), componentType, values.size(), "SCALAR");
    }

    /// Adds a mesh with one primitive and returns the primitive for the test to adjust.
    json& addMesh(int positions, int indices = -1, int normals = -1) {
        json primitive = {{"attributes", {{"POSITION", positions}}}};
        if (indices >= 0) primitive["indices"] = indices;
        if (normals >= 0) primitive["attributes"]["NORMAL"] = normals;
        doc["meshes"].push_back({{"primitives", json::array({primitive})}});
        return doc["meshes"].back()["primitives"][0];
    }

    int addNode(json node) {
        doc["nodes"].push_back(std::move(node));
        const int index = int(doc["nodes"].size()) - 1;
        return index;
    }

    /// One triangle in the z = 0 plane facing +Z, instanced by one root node.
    json& addTriangleScene() {
        const int positions = addVec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
        json& primitive = addMesh(positions, addIndices<uint16_t>({0, 1, 2}, kUnsignedShort));
        setRoots({addNode({{"mesh", int(doc["meshes"].size()) - 1}})});
        return primitive;
    }

    void setRoots(const std::vector<int>& roots) {
        doc["scene"] = 0;
        doc["scenes"] = json::array({{{"nodes", roots}}});
    }

    std::string writeGltf(const std::filesystem::path& dir, const std::string& name) {
        doc["buffers"] = json::array({{{"byteLength", bin.size()},
                                       {"uri", "data:application/octet-stream;base64," + base64(bin)}}});
        return writeText(dir / name, doc.dump());
    }

    /// The buffer goes to `binName` beside the .gltf; `binBytesWritten` < bin.size() truncates it.
    std::string writeGltfWithBin(const std::filesystem::path& dir, const std::string& name, const std::string& binName,
                                 size_t binBytesWritten) {
        doc["buffers"] = json::array({{{"byteLength", bin.size()}, {"uri", binName}}});
        std::ofstream(dir / binName, std::ios::binary).write(reinterpret_cast<const char*>(bin.data()), binBytesWritten);
        return writeText(dir / name, doc.dump());
    }

    /// GLB container (glTF 2.0 §4.4); `binBytesWritten` < bin.size() makes a short BIN chunk.
    std::string writeGlb(const std::filesystem::path& dir, const std::string& name, size_t binBytesWritten) {
        doc["buffers"] = json::array({{{"byteLength", bin.size()}}});
        std::string jsonChunk = doc.dump();
        while (jsonChunk.size() % 4) jsonChunk += ' ';
        std::vector<uint8_t> binChunk(bin.begin(), bin.begin() + binBytesWritten);
        while (binChunk.size() % 4) binChunk.push_back(0);
        std::vector<uint8_t> file;
        auto put32 = [&](uint32_t v) { for (int i = 0; i < 4; ++i) file.push_back(uint8_t(v >> (8 * i))); };
        put32(0x46546C67); // "glTF"
        put32(2);
        put32(uint32_t(12 + 8 + jsonChunk.size() + 8 + binChunk.size()));
        put32(uint32_t(jsonChunk.size()));
        put32(0x4E4F534A); // "JSON"
        file.insert(file.end(), jsonChunk.begin(), jsonChunk.end());
        put32(uint32_t(binChunk.size()));
        put32(0x004E4942); // "BIN\0"
        file.insert(file.end(), binChunk.begin(), binChunk.end());
        const std::filesystem::path path = dir / name;
        std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(file.data()), file.size());
        return path.string();
    }

private:
    static std::string writeText(const std::filesystem::path& path, const std::string& text) {
        std::ofstream(path) << text;
        return path.string();
    }
};

/// The message importScene throws for `path` (a test failure if it does not throw).
std::string importError(const std::string& path) {
    try {
        importScene(path);
    } catch (const Exception& e) {
        return e.what();
    }
    ADD_FAILURE() << "importScene(\"" << path << "\") did not throw";
    return {};
}

void expectContainsAll(const std::string& text, std::initializer_list<std::string> parts) {
    for (const std::string& part : parts)
        EXPECT_NE(text.find(part), std::string::npos) << "expected \"" << part << "\" in: " << text;
}

/// importScene(path) must throw with every one of `parts` in its message.
void expectImportError(const std::string& path, const std::vector<std::string>& parts) {
    const std::string message = importError(path);
    for (const std::string& part : parts)
        EXPECT_NE(message.find(part), std::string::npos) << "expected \"" << part << "\" in: " << message;
}

size_t countWarningsContaining(const SceneData& scene, const std::string& part) {
    size_t count = 0;
    for (const std::string& warning : scene.warnings) count += warning.find(part) != std::string::npos;
    return count;
}

/// The importer's warning for a scene with no light and nothing emissive.
constexpr const char* kNoLightsWarning = "the scene has no lights";

/// The warnings other than kNoLightsWarning (the small scenes written here have no lights).
std::vector<std::string> warningsBesidesNoLights(const SceneData& scene) {
    std::vector<std::string> others;
    for (const std::string& warning : scene.warnings)
        if (warning.find(kNoLightsWarning) == std::string::npos) others.push_back(warning);
    return others;
}

void expectNear(const vec3& actual, const vec3& expected, float tolerance = 1e-5f) {
    EXPECT_NEAR(actual.x, expected.x, tolerance);
    EXPECT_NEAR(actual.y, expected.y, tolerance);
    EXPECT_NEAR(actual.z, expected.z, tolerance);
}

} // namespace

// ---- The default scene ------------------------------------------------------------------------

TEST(SceneImporter, CornellBoxHasRoomBlocksAndCeilingLightMeshes) {
    const SceneData scene = importScene(cornellBoxPath());
    // Room (white, red, green primitives) + one block mesh instanced twice + the ceiling quad.
    EXPECT_EQ(scene.meshes.size(), 5u);
    EXPECT_EQ(scene.instances.size(), 6u);
    EXPECT_EQ(scene.materials.size(), 4u);
    EXPECT_EQ(scene.meshes[0].name, "Room[0]");
    EXPECT_EQ(scene.instances[3].meshIndex, scene.instances[4].meshIndex) << "the two blocks share one mesh";
}

TEST(SceneImporter, CornellBoxImportsCleanly) {
    const SceneData scene = importScene(cornellBoxPath());
    EXPECT_TRUE(scene.warnings.empty()) << scene.warnings.front();
    EXPECT_EQ(scene.droppedDegenerateTriangles, 0u);
    EXPECT_EQ(scene.recomputedNormals, 0u);
    EXPECT_EQ(scene.sourcePath, cornellBoxPath());
}

TEST(SceneImporter, CornellBoxHasFourPointLightsNearTheCeiling) {
    const SceneData scene = importScene(cornellBoxPath());
    ASSERT_EQ(scene.lights.size(), 4u);
    for (const PunctualLight& light : scene.lights) {
        EXPECT_EQ(light.type, LightType::Point);
        EXPECT_GT(light.intensity, 0.0f);
        EXPECT_GT(light.position.y, 1.5f);
        EXPECT_LT(light.position.y, 2.0f);
        EXPECT_LT(std::abs(light.position.x), 1.0f);
        EXPECT_LT(std::abs(light.position.z), 1.0f);
    }
}

TEST(SceneImporter, CornellBoxCeilingQuadIsEmissiveWithStrength) {
    const SceneData scene = importScene(cornellBoxPath());
    const Mesh& quad = scene.meshes.back();
    EXPECT_EQ(quad.name, "CeilingLight[0]");
    expectNear(scene.materials[quad.materialIndex].emissive, vec3(1.0f, 0.85f, 0.7f) * 6.0f);
    expectNear(quad.normals[0], vec3(0, -1, 0));
}

TEST(SceneImporter, CornellBoxCameraLooksIntoTheBox) {
    const SceneData scene = importScene(cornellBoxPath());
    ASSERT_EQ(scene.cameras.size(), 1u);
    const Camera& camera = scene.cameras[0];
    expectNear(camera.position, vec3(0.0f, 1.0f, 3.9f));
    expectNear(glm::normalize(camera.target - camera.position), vec3(0, 0, -1));
    expectNear(camera.up, vec3(0, 1, 0));
    EXPECT_NEAR(camera.verticalFovRadians, 0.69f, 1e-6f);
    EXPECT_NEAR(camera.nearZ, 0.01f, 1e-7f);
    EXPECT_NEAR(camera.farZ, 100.0f, 1e-4f);
}

TEST(SceneImporter, CornellBoxTallBlockIsPlacedByTranslationRotationScale) {
    const SceneData scene = importScene(cornellBoxPath());
    const MeshInstance& tall = scene.instances[3];
    const vec3 top = vec3(tall.transform * vec4(0.0f, 0.5f, 0.0f, 1.0f)); // unit block's top centre
    expectNear(top, vec3(-0.35f, 1.2f, -0.3f));
}

// ---- Hostile files: errors ---------------------------------------------------------------------

TEST(SceneImporter, MissingFileIsReportedWithItsName) {
    const std::string message = importError((testDirectory() / "absent.gltf").string());
    expectContainsAll(message, {"absent.gltf", "cannot open"});
}

TEST(SceneImporter, AccessorOverrunningItsBufferViewIsRejected) {
    GltfWriter gltf;
    gltf.addTriangleScene();
    gltf.doc["accessors"][0]["count"] = 100; // 3 vertices stored
    const std::string message = importError(gltf.writeGltf(testDirectory(), "overrun.gltf"));
    expectContainsAll(message, {"overrun.gltf", "accessors[0]", "meshes[0].primitives[0].attributes.POSITION",
                                "bufferViews[0] (byteLength 36)", "expected the accessor to fit"});
}

TEST(SceneImporter, AccessorByteOffsetNear64BitsDoesNotWrapAround) {
    GltfWriter gltf;
    gltf.addTriangleScene();
    gltf.doc["accessors"][0]["byteOffset"] = uint64_t(18446744073709551600ull);
    const std::string message = importError(gltf.writeGltf(testDirectory(), "wrap.gltf"));
    expectContainsAll(message, {"wrap.gltf", "accessors[0]", "expected the accessor to fit"});
}

TEST(SceneImporter, BufferViewOverrunningItsBufferIsRejected) {
    GltfWriter gltf;
    gltf.addTriangleScene();
    gltf.doc["bufferViews"][0]["byteLength"] = 4000;
    const std::string message = importError(gltf.writeGltf(testDirectory(), "view.gltf"));
    expectContainsAll(message, {"view.gltf", "bufferViews[0]", "overruns buffers[0]", "expected the bufferView to fit"});
}

TEST(SceneImporter, ByteStrideSmallerThanTheElementIsRejected) {
    GltfWriter gltf;
    gltf.addTriangleScene();
    gltf.doc["bufferViews"][0]["byteStride"] = 8;
    const std::string message = importError(gltf.writeGltf(testDirectory(), "stride.gltf"));
    expectContainsAll(message, {"stride.gltf", "bufferViews[0]", "byteStride 8", "expected byteStride >= the element size"});
}

TEST(SceneImporter, IndexOutOfRangeIsRejected) {
    GltfWriter gltf;
    const int positions = gltf.addVec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
    gltf.addMesh(positions, gltf.addIndices<uint16_t>({0, 1, 7}, kUnsignedShort));
    gltf.setRoots({gltf.addNode({{"mesh", 0}})});
    const std::string message = importError(gltf.writeGltf(testDirectory(), "index.gltf"));
    expectContainsAll(message, {"index.gltf", "meshes[0].primitives[0].indices", "element 2 of accessors[1] is 7",
                                "expected an index < 3"});
}

TEST(SceneImporter, NaNPositionIsRejected) {
    GltfWriter gltf;
    const float nan = std::nanf("");
    gltf.addMesh(gltf.addVec3({{0, 0, 0}, {nan, 0, 0}, {0, 1, 0}}));
    gltf.setRoots({gltf.addNode({{"mesh", 0}})});
    const std::string message = importError(gltf.writeGltf(testDirectory(), "nan.gltf"));
    expectContainsAll(message, {"nan.gltf", "meshes[0].primitives[0].attributes.POSITION", "element 1 of accessors[0]",
                                "expected finite positions"});
}

TEST(SceneImporter, NodeMatrixOfWrongLengthIsRejected) {
    GltfWriter gltf;
    gltf.addTriangleScene();
    gltf.doc["nodes"][0]["matrix"] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0};
    const std::string message = importError(gltf.writeGltf(testDirectory(), "matrix.gltf"));
    expectContainsAll(message, {"matrix.gltf", "nodes[0].matrix", "expected 16 finite numbers"});
}

TEST(SceneImporter, ZeroQuaternionRotationIsRejected) {
    GltfWriter gltf;
    gltf.addTriangleScene();
    gltf.doc["nodes"][0]["rotation"] = {0, 0, 0, 0};
    const std::string message = importError(gltf.writeGltf(testDirectory(), "rotation.gltf"));
    expectContainsAll(message, {"rotation.gltf", "nodes[0].rotation", "expected a unit quaternion"});
}

TEST(SceneImporter, OverflowingNumberSurfacesTinygltfMessageWithFileName) {
    // JSON has no NaN or Inf literal; an overflowing number is how one would arrive, and the
    // JSON parser refuses it.
    GltfWriter gltf;
    gltf.addTriangleScene();
    const std::string path = gltf.writeGltf(testDirectory(), "inf.gltf");
    std::string text;
    {
        std::ifstream in(path);
        text.assign(std::istreambuf_iterator<char>(in), {});
    }
    text.replace(text.find("{\"mesh\":0}"), 10, "{\"mesh\":0,\"translation\":[1e999,0,0]}");
    std::ofstream(path) << text;
    const std::string message = importError(path);
    expectContainsAll(message, {"inf.gltf", "tinygltf", "1e999"});
}

TEST(SceneImporter, PositionOfWrongComponentTypeIsRejected) {
    GltfWriter gltf;
    const std::vector<uint16_t> quantized = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    gltf.addMesh(gltf.addAccessor(gltf.addBufferView(quantized.data(), 18), kUnsignedShort, 3, "VEC3"));
    gltf.setRoots({gltf.addNode({{"mesh", 0}})});
    const std::string message = importError(gltf.writeGltf(testDirectory(), "quantized.gltf"));
    expectContainsAll(message, {"quantized.gltf", "accessors[0]", "componentType UNSIGNED_SHORT (5123)",
                                "expected FLOAT (5126)", "meshes[0].primitives[0].attributes.POSITION"});
}

TEST(SceneImporter, IndicesOfWrongTypeAreRejected) {
    GltfWriter gltf;
    gltf.addTriangleScene();
    gltf.doc["accessors"][1]["type"] = "VEC3";
    gltf.doc["accessors"][1]["count"] = 1;
    const std::string message = importError(gltf.writeGltf(testDirectory(), "vecindex.gltf"));
    expectContainsAll(message, {"vecindex.gltf", "accessors[1]", "type VEC3; expected SCALAR",
                                "meshes[0].primitives[0].indices"});
}

TEST(SceneImporter, MissingExternalBufferFileIsRejected) {
    GltfWriter gltf;
    gltf.addTriangleScene();
    const std::filesystem::path dir = testDirectory();
    const std::string path = gltf.writeGltfWithBin(dir, "external.gltf", "geometry.bin", gltf.bin.size());
    std::filesystem::remove(dir / "geometry.bin");
    const std::string message = importError(path);
    expectContainsAll(message, {"external.gltf", "buffers[0].uri", "'geometry.bin' not found", "expected a file of byteLength"});
}

TEST(SceneImporter, TruncatedExternalBufferFileIsRejected) {
    GltfWriter gltf;
    gltf.addTriangleScene();
    const std::string path = gltf.writeGltfWithBin(testDirectory(), "short.gltf", "short.bin", 10);
    const std::string message = importError(path);
    expectContainsAll(message, {"short.gltf", "buffers[0].uri", "'short.bin' holds 10 bytes",
                                "expected byteLength 42", "truncated"});
}

TEST(SceneImporter, TruncatedDataUriIsRejected) {
    GltfWriter gltf;
    gltf.addTriangleScene();
    const size_t storedBytes = gltf.bin.size();
    gltf.bin.resize(24); // the URI carries fewer bytes than byteLength says
    const std::string path = gltf.writeGltf(testDirectory(), "datauri.gltf");
    std::string text;
    {
        std::ifstream in(path);
        text.assign(std::istreambuf_iterator<char>(in), {});
    }
    const std::string length = "\"byteLength\":24,\"uri\":\"data:";
    text.replace(text.find(length), length.size(), concat("\"byteLength\":", storedBytes, ",\"uri\":\"data:"));
    std::ofstream(path) << text;
    const std::string message = importError(path);
    expectContainsAll(message, {"datauri.gltf", "buffers[0].uri", "decodes to 24 bytes", "expected byteLength 42"});
}

TEST(SceneImporter, TruncatedGlbBinChunkIsRejected) {
    GltfWriter gltf;
    gltf.addTriangleScene();
    const std::string message = importError(gltf.writeGlb(testDirectory(), "short.glb", 20));
    expectContainsAll(message, {"short.glb", "buffers[0].byteLength", "expected byteLength <= the BIN chunk size"});
}

TEST(SceneImporter, MalformedJsonSurfacesTinygltfMessageWithFileName) {
    const std::filesystem::path path = testDirectory() / "broken.gltf";
    std::ofstream(path) << "{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [";
    const std::string message = importError(path.string());
    expectContainsAll(message, {"broken.gltf", "tinygltf"});
}

TEST(SceneImporter, NodeWithTwoParentsIsRejected) {
    GltfWriter gltf;
    gltf.addTriangleScene();
    const int child = gltf.addNode({{"mesh", 0}});
    gltf.doc["nodes"][0]["children"] = {child};
    const int second = gltf.addNode({{"children", {child}}});
    gltf.setRoots({0, second});
    const std::string message = importError(gltf.writeGltf(testDirectory(), "parents.gltf"));
    expectContainsAll(message, {"parents.gltf", "nodes[2].children[0]", "already a child of nodes[0]",
                                "expected at most one parent"});
}

TEST(SceneImporter, NodeCycleIsRejected) {
    GltfWriter gltf;
    gltf.addTriangleScene();
    gltf.doc["nodes"][0]["children"] = {0};
    const std::string message = importError(gltf.writeGltf(testDirectory(), "cycle.gltf"));
    expectContainsAll(message, {"cycle.gltf", "nodes[0].children[0]", "expected a tree"});
}

TEST(SceneImporter, MeshIndexOutOfRangeIsRejected) {
    GltfWriter gltf;
    gltf.addTriangleScene();
    gltf.doc["nodes"][0]["mesh"] = 5;
    const std::string message = importError(gltf.writeGltf(testDirectory(), "mesh.gltf"));
    expectContainsAll(message, {"mesh.gltf", "nodes[0].mesh", "expected a mesh index < 1"});
}

TEST(SceneImporter, UnsupportedRequiredExtensionIsRejected) {
    GltfWriter gltf;
    gltf.addTriangleScene();
    gltf.doc["extensionsUsed"] = {"KHR_draco_mesh_compression"};
    gltf.doc["extensionsRequired"] = {"KHR_draco_mesh_compression"};
    const std::string message = importError(gltf.writeGltf(testDirectory(), "draco.gltf"));
    expectContainsAll(message, {"draco.gltf", "extensionsRequired[0]", "KHR_draco_mesh_compression"});
}

TEST(SceneImporter, OutOfRangeMaterialFactorIsRejected) {
    GltfWriter gltf;
    gltf.addTriangleScene()["material"] = 0;
    gltf.doc["materials"] = json::array({{{"pbrMetallicRoughness", {{"metallicFactor", 1.5}}}}});
    const std::string message = importError(gltf.writeGltf(testDirectory(), "metal.gltf"));
    expectContainsAll(message, {"metal.gltf", "materials[0].pbrMetallicRoughness.metallicFactor", "expected a number in [0, 1]"});
}

// ---- Repairs -----------------------------------------------------------------------------------

TEST(SceneImporter, DegenerateTriangleIsDroppedAndCounted) {
    GltfWriter gltf;
    const int positions = gltf.addVec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}});
    gltf.addMesh(positions, gltf.addIndices<uint16_t>({0, 1, 2, 0, 1, 3, 2, 2, 1}, kUnsignedShort)); // collinear, repeated
    gltf.setRoots({gltf.addNode({{"mesh", 0}})});
    const SceneData scene = importScene(gltf.writeGltf(testDirectory(), "degenerate.gltf"));
    EXPECT_EQ(scene.droppedDegenerateTriangles, 2u);
    ASSERT_EQ(scene.meshes.size(), 1u);
    EXPECT_EQ(scene.meshes[0].indices, (std::vector<uint32_t>{0, 1, 2}));
}

TEST(SceneImporter, SmallButNonDegenerateTriangleIsKeptAtAnyScale) {
    GltfWriter gltf;
    gltf.addMesh(gltf.addVec3({{0, 0, 0}, {1e-4f, 0, 0}, {0, 1e-4f, 0}}));
    gltf.setRoots({gltf.addNode({{"mesh", 0}})});
    const SceneData scene = importScene(gltf.writeGltf(testDirectory(), "tiny.gltf"));
    EXPECT_EQ(scene.droppedDegenerateTriangles, 0u);
    EXPECT_EQ(scene.meshes.size(), 1u);
}

TEST(SceneImporter, MissingNormalsAreRecomputedFromFaces) {
    GltfWriter gltf;
    const int positions = gltf.addVec3({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}});
    gltf.addMesh(positions, gltf.addIndices<uint16_t>({0, 1, 2, 0, 2, 3}, kUnsignedShort));
    gltf.setRoots({gltf.addNode({{"mesh", 0}})});
    const SceneData scene = importScene(gltf.writeGltf(testDirectory(), "nonormals.gltf"));
    EXPECT_EQ(scene.recomputedNormals, 4u);
    ASSERT_EQ(scene.meshes[0].normals.size(), 4u);
    for (const vec3& normal : scene.meshes[0].normals) expectNear(normal, vec3(0, 0, 1));
}

TEST(SceneImporter, RecomputedNormalIsAreaWeighted) {
    GltfWriter gltf;
    // Vertex 0 is shared by a large triangle facing +Z (twice its area: 4) and a small one
    // facing -X (twice its area: 0.01).
    const int positions = gltf.addVec3({{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0, 0.1f, 0}, {0, 0, -0.1f}});
    gltf.addMesh(positions, gltf.addIndices<uint16_t>({0, 1, 2, 0, 3, 4}, kUnsignedShort));
    gltf.setRoots({gltf.addNode({{"mesh", 0}})});
    const SceneData scene = importScene(gltf.writeGltf(testDirectory(), "weighted.gltf"));
    expectNear(scene.meshes[0].normals[0], glm::normalize(vec3(-0.01f, 0.0f, 4.0f)));
}

TEST(SceneImporter, ZeroLengthNormalIsRecomputedAloneAndOthersNormalized) {
    GltfWriter gltf;
    const int positions = gltf.addVec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
    const int normals = gltf.addVec3({{0, 0, 0}, {0, 0, 2}, {0, 0, 1}});
    gltf.addMesh(positions, -1, normals);
    gltf.setRoots({gltf.addNode({{"mesh", 0}})});
    const SceneData scene = importScene(gltf.writeGltf(testDirectory(), "zeronormal.gltf"));
    EXPECT_EQ(scene.recomputedNormals, 1u);
    for (const vec3& normal : scene.meshes[0].normals) expectNear(normal, vec3(0, 0, 1));
}

TEST(SceneImporter, NormalCountDifferentFromPositionCountIsRejected) {
    GltfWriter gltf;
    const int positions = gltf.addVec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
    const int normals = gltf.addVec3({{0, 0, 1}, {0, 0, 1}});
    gltf.addMesh(positions, -1, normals);
    gltf.setRoots({gltf.addNode({{"mesh", 0}})});
    const std::string message = importError(gltf.writeGltf(testDirectory(), "normalcount.gltf"));
    expectContainsAll(message, {"normalcount.gltf", "meshes[0].primitives[0].attributes.NORMAL", "count 2; expected 3"});
}

// ---- Warnings for what is not modelled -------------------------------------------------------

TEST(SceneImporter, NonTrianglePrimitivesAreSkippedWithOneWarning) {
    GltfWriter gltf;
    json& triangles = gltf.addTriangleScene();
    json lines = triangles;
    lines["mode"] = 1;
    gltf.doc["meshes"][0]["primitives"].push_back(lines);
    gltf.doc["meshes"][0]["primitives"].push_back(lines);
    const SceneData scene = importScene(gltf.writeGltf(testDirectory(), "lines.gltf"));
    EXPECT_EQ(scene.meshes.size(), 1u);
    EXPECT_EQ(countWarningsContaining(scene, "primitive mode LINES"), 1u);
    expectContainsAll(scene.warnings.at(0), {"lines.gltf", "2 occurrences", "meshes[0].primitives[1].mode"});
}

TEST(SceneImporter, UnknownUsedExtensionGivesOneWarningNamingIt) {
    GltfWriter gltf;
    gltf.addTriangleScene()["material"] = 0;
    gltf.doc["extensionsUsed"] = {"KHR_materials_clearcoat"};
    gltf.doc["materials"] = json::array({{{"extensions", {{"KHR_materials_clearcoat", {{"clearcoatFactor", 1.0}}}}}}});
    const SceneData scene = importScene(gltf.writeGltf(testDirectory(), "clearcoat.gltf"));
    EXPECT_EQ(countWarningsContaining(scene, "KHR_materials_clearcoat"), 1u);
    EXPECT_EQ(warningsBesidesNoLights(scene).size(), 1u);
}

/// A PNG of `width` × `height` RGBA texels texel(x, y), encoded by stb_image_write.
template <typename TexelFn> std::vector<uint8_t> encodePng(int width, int height, TexelFn texel) {
    std::vector<uint8_t> rgba;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const std::array<uint8_t, 4> c = texel(x, y);
            rgba.insert(rgba.end(), c.begin(), c.end());
        }
    std::vector<uint8_t> png;
    stbi_write_png_to_func([](void* context, void* data, int size) {
        auto* out = static_cast<std::vector<uint8_t>*>(context);
        out->insert(out->end(), static_cast<uint8_t*>(data), static_cast<uint8_t*>(data) + size);
    }, &png, width, height, 4, rgba.data(), width * 4);
    return png;
}

std::string pngDataUri(const std::vector<uint8_t>& png) { return "data:image/png;base64," + base64(png); }

/// A textured quad document: positions, normals, TEXCOORD_0, and one material using image 0.
GltfWriter texturedQuad(const json& material) {
    GltfWriter gltf;
    const int positions = gltf.addVec3({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}});
    const int normals = gltf.addVec3({{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}});
    const std::vector<vec2> uv = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
    const int texCoords = gltf.addAccessor(gltf.addBufferView(uv.data(), uv.size() * sizeof(vec2)), kFloat, uv.size(), "VEC2");
    json& primitive = gltf.addMesh(positions, gltf.addIndices<uint16_t>({0, 1, 2, 0, 2, 3}, kUnsignedShort), normals);
    primitive["attributes"]["TEXCOORD_0"] = texCoords;
    primitive["material"] = 0;
    gltf.setRoots({gltf.addNode({{"mesh", 0}})});
    gltf.doc["materials"] = json::array({material});
    gltf.doc["textures"] = json::array({{{"source", 0}}});
    return gltf;
}

TEST(SceneImporter, TexturesSamplersAndTextureTransformAreImported) {
    GltfWriter gltf = texturedQuad(
        {{"pbrMetallicRoughness",
          {{"baseColorFactor", {0.5, 0.25, 1.0, 1.0}},
           {"baseColorTexture",
            {{"index", 0},
             {"extensions", {{"KHR_texture_transform", {{"offset", {0.5, 0.0}}, {"rotation", 0.3}, {"scale", {2.0, 3.0}}}}}}}}}},
         {"emissiveTexture", {{"index", 0}}},
         {"alphaMode", "MASK"},
         {"alphaCutoff", 0.3}});
    gltf.doc["extensionsUsed"] = {"KHR_texture_transform"};
    gltf.doc["images"] = json::array({{{"uri", pngDataUri(encodePng(3, 2, [](int x, int y) {
                                           return std::array<uint8_t, 4>{uint8_t(10 * x), uint8_t(100 * y), 7, 200};
                                       }))}}});
    gltf.doc["samplers"] = json::array({{{"magFilter", 9728}, {"minFilter", 9986}, {"wrapS", 33071}, {"wrapT", 33648}}});
    gltf.doc["textures"][0]["sampler"] = 0;
    const SceneData scene = importScene(gltf.writeGltf(testDirectory(), "textured.gltf"));
    EXPECT_TRUE(warningsBesidesNoLights(scene).empty()) << warningsBesidesNoLights(scene).front();
    ASSERT_EQ(scene.images.size(), 1u);
    ASSERT_EQ(scene.textures.size(), 1u) << "one texture used by two slots is imported once";
    EXPECT_EQ(scene.images[0].width, 3u);
    EXPECT_EQ(scene.images[0].height, 2u);
    EXPECT_EQ(scene.images[0].rgba[4 * (1 * 3 + 2) + 0], 20); // texel (2, 1): red 10·2
    EXPECT_EQ(scene.images[0].rgba[4 * (1 * 3 + 2) + 1], 100);
    EXPECT_EQ(scene.images[0].rgba[3], 200);
    const Sampler& sampler = scene.textures[0].sampler;
    EXPECT_EQ(sampler.magFilter, TextureFilter::Nearest);
    EXPECT_EQ(sampler.minFilter, TextureFilter::Nearest);
    EXPECT_EQ(sampler.mipFilter, MipFilter::Linear);
    EXPECT_EQ(sampler.wrapS, TextureWrap::ClampToEdge);
    EXPECT_EQ(sampler.wrapT, TextureWrap::MirroredRepeat);
    const Material& m = scene.materials[0];
    EXPECT_EQ(m.alphaMode, AlphaMode::Mask);
    EXPECT_FLOAT_EQ(m.alphaCutoff, 0.3f);
    EXPECT_TRUE(m.baseColorTexture.present());
    EXPECT_TRUE(m.emissiveTexture.present());
    EXPECT_FALSE(m.normalTexture.present());
    // uv (1, 0) → scale (2, 0) → rotate 0.3 counter-clockwise in v-down uv space → offset:
    // (2 cos 0.3 + 0.5, −2 sin 0.3).
    const vec2 moved = m.baseColorTexture.uvTransform * vec3(1.0f, 0.0f, 1.0f);
    EXPECT_NEAR(moved.x, 2.0f * std::cos(0.3f) + 0.5f, 1e-6f);
    EXPECT_NEAR(moved.y, -2.0f * std::sin(0.3f), 1e-6f);
    ASSERT_EQ(scene.meshes[0].texCoords[0].size(), 4u);
    EXPECT_EQ(scene.meshes[0].texCoords[0][1], vec2(1, 1));
    EXPECT_TRUE(scene.meshes[0].texCoords[1].empty());
}

TEST(SceneImporter, NormalTexturesGetMikkTSpaceTangentsWhereTheFileHasNone) {
    GltfWriter gltf = texturedQuad({{"normalTexture", {{"index", 0}, {"scale", 0.5}}}});
    gltf.doc["images"] = json::array({{{"uri", pngDataUri(encodePng(1, 1, [](int, int) {
                                           return std::array<uint8_t, 4>{128, 128, 255, 255};
                                       }))}}});
    const SceneData scene = importScene(gltf.writeGltf(testDirectory(), "normalmapped.gltf"));
    const Mesh& mesh = scene.meshes[0];
    EXPECT_FLOAT_EQ(scene.materials[0].normalTexture.scale, 0.5f);
    ASSERT_EQ(mesh.tangents.size(), mesh.positions.size());
    for (size_t i = 0; i < mesh.tangents.size(); ++i) {
        // u grows with +x; v grows with -y, so the image's up (decreasing v) is +y: the tangent
        // is +x and bitangent = w · cross(n, t) = w · (+y) must be +y, so w = +1.
        expectNear(vec3(mesh.tangents[i]), vec3(1, 0, 0));
        EXPECT_EQ(mesh.tangents[i].w, 1.0f);
    }
}

TEST(SceneImporter, AlphaModesAreReadAndBlendIsRenderedAsMask) {
    GltfWriter gltf = texturedQuad({{"alphaMode", "BLEND"}});
    gltf.doc.erase("textures");
    const SceneData scene = importScene(gltf.writeGltf(testDirectory(), "blend.gltf"));
    EXPECT_EQ(scene.materials[0].alphaMode, AlphaMode::Blend);
    EXPECT_FLOAT_EQ(scene.materials[0].alphaCutoff, 0.5f);
    EXPECT_EQ(countWarningsContaining(scene, "alphaMode BLEND is rendered as MASK"), 1u);
    GltfWriter unknown = texturedQuad({{"alphaMode", "DITHER"}});
    unknown.doc.erase("textures");
    expectImportError(unknown.writeGltf(testDirectory(), "dither.gltf"), {"materials[0].alphaMode", "'DITHER'", "expected OPAQUE, MASK or BLEND"});
}

/// A glTF 1.0 document: one triangle with interleaved position and uv (the stride on the
/// accessors, as 1.0 has it), two materials (a technique whose default gives the diffuse colour,
/// and a KHR_materials_common constant one that emits), a node with two meshes and a child.
struct Gltf1Triangle {
    std::vector<uint8_t> bin;
    json doc;
    Gltf1Triangle() {
        const float vertices[3][5] = {{0, 0, 0, 0, 1}, {1, 0, 0, 1, 1}, {0, 1, 0, 0, 0}};
        const uint16_t indices[3] = {0, 1, 2};
        bin.resize(sizeof(vertices) + sizeof(indices));
        std::memcpy(bin.data(), vertices, sizeof(vertices));
        std::memcpy(bin.data() + sizeof(vertices), indices, sizeof(indices));
        const json primitive = {{"attributes", {{"POSITION", "position"}, {"TEXCOORD_0", "uv"}, {"JOINT", "uv"}}},
                                {"indices", "index"}};
        json a = primitive, b = primitive;
        a["material"] = "shiny";
        b["material"] = "glow";
        doc = {{"asset", {{"version", "1.0"}}},
               {"buffers", {{"data", {{"byteLength", bin.size()}, {"type", "arraybuffer"}}}}},
               {"bufferViews", {{"vertices", {{"buffer", "data"}, {"byteOffset", 0}, {"byteLength", 60}, {"target", 34962}}},
                                {"indices", {{"buffer", "data"}, {"byteOffset", 60}, {"byteLength", 6}, {"target", 34963}}}}},
               {"accessors", {{"position", {{"bufferView", "vertices"}, {"byteOffset", 0}, {"byteStride", 20},
                                            {"componentType", kFloat}, {"count", 3}, {"type", "VEC3"},
                                            {"min", {0, 0, 0}}, {"max", {1, 1, 0}}}},
                              {"uv", {{"bufferView", "vertices"}, {"byteOffset", 12}, {"byteStride", 20},
                                      {"componentType", kFloat}, {"count", 3}, {"type", "VEC2"}}},
                              {"index", {{"bufferView", "indices"}, {"byteOffset", 0}, {"componentType", kUnsignedShort},
                                         {"count", 3}, {"type", "SCALAR"}}}}},
               {"techniques", {{"blinn", {{"parameters", {{"diffuse", {{"type", 35666}, {"value", {0.5, 0.25, 0.125, 1}}}}}}}}}},
               {"materials", {{"shiny", {{"technique", "blinn"}, {"values", {{"shininess", 256}}}}},
                              {"glow", {{"extensions", {{"KHR_materials_common",
                                                         {{"technique", "CONSTANT"}, {"values", {{"emission", {2, 3, 4, 1}}}}}}}}}}}},
               {"meshes", {{"a", {{"primitives", {a}}}}, {"b", {{"primitives", {b}}}}}},
               {"nodes", {{"root", {{"meshes", {"a", "b"}}, {"children", {"child"}}}},
                          {"child", {{"meshes", {"a"}}, {"translation", {0, 0, 5}}}}}},
               {"scenes", {{"main", {{"nodes", {"root"}}}}}},
               {"scene", "main"}};
    }
    std::string writeGltf(const std::filesystem::path& dir, const std::string& name) {
        doc["buffers"]["data"]["uri"] = "data:application/octet-stream;base64," + base64(bin);
        std::ofstream(dir / name) << doc.dump();
        return (dir / name).string();
    }
    /// GLB 1.0 (KHR_binary_glTF): 20-byte header, the JSON content, then the binary body, which
    /// the buffer 'binary_glTF' names.
    std::string writeGlb(const std::filesystem::path& dir, const std::string& name, int64_t lengthError = 0) {
        json glb = doc;
        glb["buffers"] = {{"binary_glTF", {{"byteLength", bin.size()}, {"uri", "data:,"}}}};
        for (auto& [id, view] : glb["bufferViews"].items()) view["buffer"] = "binary_glTF";
        glb["extensionsUsed"] = {"KHR_binary_glTF"};
        const std::string content = glb.dump();
        const uint32_t header[5] = {0x46546C67, 1, uint32_t(20 + content.size() + bin.size() + lengthError),
                                    uint32_t(content.size()), 0};
        std::ofstream file(dir / name, std::ios::binary);
        file.write(reinterpret_cast<const char*>(header), sizeof(header));
        file << content;
        file.write(reinterpret_cast<const char*>(bin.data()), std::streamsize(bin.size()));
        return (dir / name).string();
    }
};

void expectGltf1TriangleScene(const SceneData& scene) {
    ASSERT_EQ(scene.materials.size(), 2u); // IDs in sorted order: glow, shiny
    EXPECT_EQ(scene.materials[0].baseColor, vec4(0, 0, 0, 1));
    EXPECT_EQ(scene.materials[0].emissive, vec3(2, 3, 4));
    EXPECT_EQ(scene.materials[1].baseColor, vec4(0.5f, 0.25f, 0.125f, 1.0f));
    EXPECT_EQ(scene.materials[1].metallic, 0.0f);
    EXPECT_NEAR(scene.materials[1].roughness, std::pow(2.0 / 258.0, 0.25), 1e-6); // Blinn-Phong 256
    ASSERT_EQ(scene.instances.size(), 3u); // the root's two meshes and the child's
    ASSERT_FALSE(scene.meshes.empty());
    for (const MeshInstance& instance : scene.instances) {
        const Mesh& mesh = scene.meshes[instance.meshIndex];
        ASSERT_EQ(mesh.positions.size(), 3u);
        EXPECT_EQ(mesh.positions[1], vec3(1, 0, 0)); // read through the 20-byte stride
        EXPECT_EQ(mesh.positions[2], vec3(0, 1, 0));
        ASSERT_EQ(mesh.texCoords[0].size(), 3u);
        EXPECT_EQ(mesh.texCoords[0][1], vec2(1, 1));
        EXPECT_EQ(mesh.texCoords[0][2], vec2(0, 0));
    }
    size_t moved = 0;
    for (const MeshInstance& instance : scene.instances) moved += instance.transform[3].z == 5.0f;
    EXPECT_EQ(moved, 1u);
    EXPECT_EQ(countWarningsContaining(scene, "glTF 1.0, read as glTF 2.0"), 1u);
}

TEST(SceneImporter, Gltf1FilesAreReadAsTheGltf2DocumentTheyMean) {
    Gltf1Triangle gltf;
    expectGltf1TriangleScene(importScene(gltf.writeGltf(testDirectory(), "v1.gltf")));
    expectGltf1TriangleScene(importScene(gltf.writeGlb(testDirectory(), "v1.glb")));
    // collada2gltf wrote the version as the number 1; older files have no asset at all.
    gltf.doc["asset"] = {{"version", 1}};
    expectGltf1TriangleScene(importScene(gltf.writeGltf(testDirectory(), "v1number.gltf")));
    gltf.doc.erase("asset");
    expectGltf1TriangleScene(importScene(gltf.writeGltf(testDirectory(), "v1noasset.gltf")));
    gltf.doc["animations"] = {{"spin", json::object()}};
    gltf.doc["materials"]["shiny"]["values"]["transparency"] = 0.5;
    const SceneData scene = importScene(gltf.writeGltf(testDirectory(), "v1dropped.gltf"));
    EXPECT_EQ(countWarningsContaining(scene, "glTF 1.0 features not read: animations, transparency (1 materials render opaque)"), 1u);
}

TEST(SceneImporter, MalformedGltf1FilesAreRefusedNamingTheGltf1Field) {
    const std::filesystem::path dir = testDirectory();
    const auto refused = [&](const std::string& name, const std::function<void(json&)>& change,
                             const std::vector<std::string>& parts) {
        Gltf1Triangle gltf;
        change(gltf.doc);
        SCOPED_TRACE(name);
        expectImportError(gltf.writeGltf(dir, name), parts);
    };
    refused("material.gltf", [](json& d) { d["meshes"]["a"]["primitives"][0]["material"] = "nope"; },
            {"material.gltf: meshes[\"a\"].primitives[0].material: 'nope' is not an ID in materials"});
    refused("child.gltf", [](json& d) { d["nodes"]["root"]["children"] = {7}; },
            {"nodes[\"root\"].children[0]: 7; expected the ID (a string) of an entry of nodes"});
    refused("past.gltf", [](json& d) { d["accessors"]["uv"]["count"] = 4; },
            {"accessors[\"uv\"]: bytes 12 to 80 of buffer view 'vertices', which has 60; expected them inside it"});
    refused("stride.gltf", [](json& d) { d["accessors"]["position"]["byteStride"] = 8; },
            {"accessors[\"position\"].byteStride: 8; expected 0 or at least the element size, 12"});
    refused("type.gltf", [](json& d) { d["accessors"]["index"]["type"] = "VEC5"; },
            {"accessors[\"index\"].type: \"VEC5\"; expected SCALAR"});
    refused("scenes.gltf", [](json& d) { d["scenes"] = json::array(); },
            {"scenes: []; expected an object keyed by ID, as glTF 1.0 has it"});
    refused("colour.gltf", [](json& d) { d["materials"]["shiny"]["values"]["diffuse"] = {1, "red"}; },
            {"materials[\"shiny\"].values.diffuse: [1,\"red\"]; expected a texture ID or an RGB(A) array"});
    refused("buffertype.gltf", [](json& d) { d["buffers"]["data"]["type"] = "text"; },
            {"buffers[\"data\"].type: \"text\"; expected \"arraybuffer\""});
    // What the 2.0 importer finds is named in the file's 2.0 form, saying so.
    refused("mode.gltf", [](json& d) { d["meshes"]["b"]["primitives"][0]["mode"] = 9; },
            {"meshes[1].primitives[0].mode", "(in the glTF 2.0 form of this glTF 1.0 file, which numbers each collection's IDs in sorted order)"});
    Gltf1Triangle gltf;
    expectImportError(gltf.writeGlb(dir, "truncated.glb", 33),
                      {"truncated.glb: a glTF 1.0 binary whose header says ", "bytes, but the file has ", "expected the whole file (truncated?)"});
    // A 2.x file with 1.0's keyed collections mixes the versions.
    std::ofstream(dir / "mixed.gltf") << R"({"accessors": {"a": {}}, "asset": {"version": "2.0"}})";
    expectImportError((dir / "mixed.gltf").string(), {"mixed.gltf: accessors: an object keyed by name, as glTF 1.0 has it, "
                                                      "in a file whose asset.version is 2.x; expected an array"});
}

TEST(SceneImporter, HostileImagesAreRefusedNamingTheImage) {
    const json material = {{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}};
    std::vector<uint8_t> png = encodePng(4, 4, [](int x, int y) { return std::array<uint8_t, 4>{uint8_t(x * 60), uint8_t(y * 60), 0, 255}; });
    // A PNG header that claims 100 000 × 3 texels (IHDR width at byte 16, big-endian).
    std::vector<uint8_t> huge = png;
    huge[16] = 0, huge[17] = 0x01, huge[18] = 0x86, huge[19] = 0xa0;
    std::vector<uint8_t> truncated(png.begin(), png.begin() + png.size() / 2);
    const std::vector<uint8_t> text = {'G', 'I', 'F', '8', '9', 'a', 0, 0, 0, 0};
    const std::vector<uint8_t> jpegStart = {0xff, 0xd8, 0xff, 0xe0, 0x00, 0x10, 'J', 'F', 'I', 'F', 0};
    struct Case {
        const char* name;
        std::vector<uint8_t> bytes;
        std::vector<std::string> parts;
    } cases[] = {
        {"huge", huge, {"images[0]", "100000 × 4 texels", "expected each side at most 16384"}},
        {"truncated", truncated, {"images[0]", "png with a chunk 'IDAT' at byte 33", "expected the chunk to fit in the data"}},
        {"gif", text, {"images[0]", "neither the PNG nor the JPEG signature", "image/png or image/jpeg"}},
        {"jpegHeaderOnly", jpegStart, {"images[0]", "jpeg", "expected a valid jpeg file"}},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        GltfWriter gltf = texturedQuad(material);
        gltf.doc["images"] = json::array({{{"uri", pngDataUri(c.bytes)}}});
        expectImportError(gltf.writeGltf(testDirectory(), std::string(c.name) + ".gltf"), c.parts);
    }
    GltfWriter missing = texturedQuad(material);
    missing.doc["images"] = json::array({{{"uri", "absent.png"}}});
    expectImportError(missing.writeGltf(testDirectory(), "missingImage.gltf"), {"images[0]", "absent.png", "no image data"});
}

TEST(SceneImporter, SkinsAndMorphTargetsAreWarnedAboutOnce) {
    GltfWriter gltf;
    json& primitive = gltf.addTriangleScene();
    primitive["targets"] = json::array({{{"POSITION", 0}}});
    gltf.doc["nodes"][0]["skin"] = 0;
    gltf.doc["skins"] = json::array({{{"joints", {0}}, {"inverseBindMatrices", 0}}});
    const SceneData scene = importScene(gltf.writeGltf(testDirectory(), "skinned.gltf"));
    EXPECT_EQ(countWarningsContaining(scene, "skins are not modelled"), 1u);
    EXPECT_EQ(countWarningsContaining(scene, "morph targets are not modelled"), 1u);
    EXPECT_EQ(scene.meshes.size(), 1u);
}

// ---- Transforms, formats, defaults --------------------------------------------------------------

TEST(SceneImporter, TrsAndMatrixNodesGiveTheSameWorldTransform) {
    GltfWriter gltf;
    gltf.addTriangleScene();
    const glm::dquat rotation = glm::angleAxis(0.7, glm::normalize(glm::dvec3(1, 2, 3)));
    const glm::dmat4 expected = glm::translate(glm::dmat4(1.0), glm::dvec3(1, -2, 3)) * glm::mat4_cast(rotation) *
                                glm::scale(glm::dmat4(1.0), glm::dvec3(2, 0.5, 1.5));
    gltf.doc["nodes"][0]["translation"] = {1, -2, 3};
    gltf.doc["nodes"][0]["rotation"] = {rotation.x, rotation.y, rotation.z, rotation.w};
    gltf.doc["nodes"][0]["scale"] = {2, 0.5, 1.5};
    json matrixNode = {{"mesh", 0}, {"matrix", json::array()}};
    for (int column = 0; column < 4; ++column)
        for (int row = 0; row < 4; ++row) matrixNode["matrix"].push_back(expected[column][row]);
    gltf.setRoots({0, gltf.addNode(matrixNode)});
    const SceneData scene = importScene(gltf.writeGltf(testDirectory(), "trs.gltf"));
    ASSERT_EQ(scene.instances.size(), 2u);
    EXPECT_EQ(scene.meshes.size(), 1u) << "both nodes instance one mesh";
    for (int column = 0; column < 4; ++column)
        for (int row = 0; row < 4; ++row) {
            EXPECT_NEAR(scene.instances[0].transform[column][row], float(expected[column][row]), 1e-5f);
            EXPECT_NEAR(scene.instances[1].transform[column][row], float(expected[column][row]), 1e-5f);
        }
}

TEST(SceneImporter, ChildTransformIsComposedWithItsParent) {
    GltfWriter gltf;
    gltf.addTriangleScene();
    gltf.doc["nodes"][0].erase("mesh");
    gltf.doc["nodes"][0]["translation"] = {10, 0, 0};
    gltf.doc["nodes"][0]["scale"] = {2, 2, 2};
    gltf.doc["nodes"][0]["children"] = {gltf.addNode({{"mesh", 0}, {"translation", {0, 1, 0}}})};
    const SceneData scene = importScene(gltf.writeGltf(testDirectory(), "child.gltf"));
    ASSERT_EQ(scene.instances.size(), 1u);
    EXPECT_EQ(scene.instances[0].nodeIndex, 1u);
    expectNear(vec3(scene.instances[0].transform * vec4(0, 0, 0, 1)), vec3(10, 2, 0));
}

TEST(SceneImporter, GlbWithEmbeddedBinChunkLoads) {
    GltfWriter gltf;
    gltf.addTriangleScene();
    const SceneData scene = importScene(gltf.writeGlb(testDirectory(), "triangle.glb", gltf.bin.size()));
    ASSERT_EQ(scene.meshes.size(), 1u);
    EXPECT_EQ(scene.meshes[0].indices, (std::vector<uint32_t>{0, 1, 2}));
    expectNear(scene.meshes[0].positions[1], vec3(1, 0, 0));
}

TEST(SceneImporter, ExternalBufferFileLoads) {
    GltfWriter gltf;
    gltf.addTriangleScene();
    const SceneData scene =
        importScene(gltf.writeGltfWithBin(testDirectory(), "external.gltf", "geometry.bin", gltf.bin.size()));
    EXPECT_EQ(scene.meshes.size(), 1u);
}

TEST(SceneImporter, ByteAndIntIndicesAreRead) {
    GltfWriter gltf;
    const int positions = gltf.addVec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}});
    gltf.addMesh(positions, gltf.addIndices<uint8_t>({0, 1, 2}, kUnsignedByte));
    gltf.addMesh(positions, gltf.addIndices<uint32_t>({1, 3, 2}, kUnsignedInt));
    gltf.setRoots({gltf.addNode({{"mesh", 0}}), gltf.addNode({{"mesh", 1}})});
    const SceneData scene = importScene(gltf.writeGltf(testDirectory(), "indices.gltf"));
    ASSERT_EQ(scene.meshes.size(), 2u);
    EXPECT_EQ(scene.meshes[0].indices, (std::vector<uint32_t>{0, 1, 2}));
    EXPECT_EQ(scene.meshes[1].indices, (std::vector<uint32_t>{1, 3, 2}));
}

TEST(SceneImporter, InterleavedAttributesHonourByteStride) {
    GltfWriter gltf;
    // position, normal, position, normal, ... in one bufferView with a 24-byte stride.
    const std::vector<vec3> interleaved = {{0, 0, 0}, {0, 0, 1}, {1, 0, 0}, {0, 0, 1}, {0, 1, 0}, {0, 0, 1}};
    const int view = gltf.addBufferView(interleaved.data(), interleaved.size() * sizeof(vec3), 24);
    const int positions = gltf.addAccessor(view, kFloat, 3, "VEC3");
    const int normals = gltf.addAccessor(view, kFloat, 3, "VEC3", 12);
    gltf.addMesh(positions, -1, normals);
    gltf.setRoots({gltf.addNode({{"mesh", 0}})});
    const SceneData scene = importScene(gltf.writeGltf(testDirectory(), "interleaved.gltf"));
    expectNear(scene.meshes[0].positions[2], vec3(0, 1, 0));
    expectNear(scene.meshes[0].normals[2], vec3(0, 0, 1));
    EXPECT_EQ(scene.recomputedNormals, 0u);
    EXPECT_EQ(scene.meshes[0].indices, (std::vector<uint32_t>{0, 1, 2})) << "non-indexed: one vertex per corner";
}

TEST(SceneImporter, TriangleStripBecomesATriangleList) {
    GltfWriter gltf;
    gltf.addMesh(gltf.addVec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}))["mode"] = 5;
    gltf.setRoots({gltf.addNode({{"mesh", 0}})});
    const SceneData scene = importScene(gltf.writeGltf(testDirectory(), "strip.gltf"));
    // §3.7.2.1: odd triangles swap their last two vertices to keep the winding.
    EXPECT_EQ(scene.meshes[0].indices, (std::vector<uint32_t>{0, 1, 2, 1, 3, 2}));
}

TEST(SceneImporter, SparseAccessorReplacesItsElements) {
    GltfWriter gltf;
    json& primitive = gltf.addTriangleScene();
    const std::vector<uint8_t> sparseIndex = {2};
    const std::vector<vec3> sparseValue = {{0, 5, 0}};
    const int indexView = gltf.addBufferView(sparseIndex.data(), 1);
    const int valueView = gltf.addBufferView(sparseValue.data(), sizeof(vec3));
    gltf.doc["accessors"][int(primitive["attributes"]["POSITION"])]["sparse"] = {
        {"count", 1},
        {"indices", {{"bufferView", indexView}, {"componentType", kUnsignedByte}}},
        {"values", {{"bufferView", valueView}}}};
    const SceneData scene = importScene(gltf.writeGltf(testDirectory(), "sparse.gltf"));
    expectNear(scene.meshes[0].positions[2], vec3(0, 5, 0));
    expectNear(scene.meshes[0].positions[1], vec3(1, 0, 0));
}

TEST(SceneImporter, DefaultMaterialIsAddedWhenThereIsNone) {
    GltfWriter gltf;
    gltf.addTriangleScene();
    const SceneData scene = importScene(gltf.writeGltf(testDirectory(), "nomaterial.gltf"));
    ASSERT_EQ(scene.materials.size(), 1u);
    EXPECT_EQ(scene.meshes[0].materialIndex, 0u);
    EXPECT_EQ(scene.materials[0].metallic, 1.0f) << "glTF's default material (§3.9.6)";
}

TEST(SceneImporter, DefaultCameraFramesTheSceneBounds) {
    GltfWriter gltf;
    gltf.addTriangleScene();
    gltf.doc["nodes"][0]["scale"] = {100, 100, 100}; // bounds: [0, 100]² at z = 0
    const SceneData scene = importScene(gltf.writeGltf(testDirectory(), "nocamera.gltf"));
    ASSERT_EQ(scene.cameras.size(), 1u);
    const Camera& camera = scene.cameras[0];
    expectNear(camera.target, vec3(50, 50, 0), 1e-3f);
    const float radius = 50.0f * std::sqrt(2.0f);
    EXPECT_NEAR(glm::length(camera.position - camera.target), radius / std::sin(0.5f * camera.verticalFovRadians), 1e-2f);
    EXPECT_GT(camera.farZ, glm::length(camera.position - camera.target) + radius);
    EXPECT_GT(camera.nearZ, 0.0f);
}

TEST(SceneImporter, EmissiveStrengthScalesEmissiveFactor) {
    GltfWriter gltf;
    gltf.addTriangleScene()["material"] = 0;
    gltf.doc["materials"] = json::array(
        {{{"emissiveFactor", {1.0, 0.5, 0.25}}, {"extensions", {{"KHR_materials_emissive_strength", {{"emissiveStrength", 8.0}}}}}}});
    gltf.doc["extensionsUsed"] = {"KHR_materials_emissive_strength"};
    const SceneData scene = importScene(gltf.writeGltf(testDirectory(), "strength.gltf"));
    expectNear(scene.materials[0].emissive, vec3(8.0f, 4.0f, 2.0f));
    EXPECT_TRUE(scene.warnings.empty());
}

TEST(SceneImporter, SpotAndDirectionalLightsPointAlongTheNodesMinusZ) {
    GltfWriter gltf;
    gltf.addTriangleScene();
    gltf.doc["extensionsUsed"] = {"KHR_lights_punctual"};
    gltf.doc["extensions"]["KHR_lights_punctual"]["lights"] = json::array(
        {{{"type", "spot"}, {"intensity", 30.0}, {"range", 5.0}, {"spot", {{"innerConeAngle", 0.2}, {"outerConeAngle", 0.5}}}},
         {{"type", "directional"}, {"intensity", 3.0}, {"color", {1.0, 0.5, 0.0}}}});
    // Rotating -Z by 90° about +X gives -Y (a light pointing down).
    const double s = std::sqrt(0.5);
    const int spot = gltf.addNode({{"translation", {1, 2, 3}}, {"rotation", {-s, 0, 0, s}},
                                   {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
    const int sun = gltf.addNode({{"rotation", {-s, 0, 0, s}}, {"extensions", {{"KHR_lights_punctual", {{"light", 1}}}}}});
    gltf.setRoots({0, spot, sun});
    const SceneData scene = importScene(gltf.writeGltf(testDirectory(), "lights.gltf"));
    ASSERT_EQ(scene.lights.size(), 2u);
    EXPECT_EQ(scene.lights[0].type, LightType::Spot);
    expectNear(scene.lights[0].position, vec3(1, 2, 3));
    expectNear(scene.lights[0].direction, vec3(0, -1, 0));
    EXPECT_NEAR(scene.lights[0].innerConeAngle, 0.2f, 1e-6f);
    EXPECT_NEAR(scene.lights[0].outerConeAngle, 0.5f, 1e-6f);
    EXPECT_EQ(scene.lights[0].range, 5.0f);
    EXPECT_EQ(scene.lights[1].type, LightType::Directional);
    expectNear(scene.lights[1].direction, vec3(0, -1, 0));
    expectNear(scene.lights[1].color, vec3(1, 0.5f, 0));
    EXPECT_EQ(scene.lights[1].nodeIndex, uint32_t(sun));
}

TEST(SceneImporter, LightIndexOutOfRangeIsRejected) {
    GltfWriter gltf;
    gltf.addTriangleScene();
    gltf.doc["nodes"][0]["extensions"] = {{"KHR_lights_punctual", {{"light", 3}}}};
    const std::string message = importError(gltf.writeGltf(testDirectory(), "light.gltf"));
    expectContainsAll(message, {"light.gltf", "nodes[0].extensions.KHR_lights_punctual.light", "expected a light index < 0"});
}

TEST(SceneImporter, OnlyTheDefaultSceneIsImported) {
    GltfWriter gltf;
    gltf.addTriangleScene();
    const int other = gltf.addNode({{"mesh", 0}, {"translation", {5, 0, 0}}});
    gltf.doc["scenes"].push_back({{"nodes", {other}}});
    gltf.doc["scene"] = 1;
    const SceneData scene = importScene(gltf.writeGltf(testDirectory(), "scenes.gltf"));
    ASSERT_EQ(scene.instances.size(), 1u);
    EXPECT_EQ(scene.instances[0].nodeIndex, uint32_t(other));
}

TEST(SceneImporter, WithoutScenesEveryRootNodeIsImported) {
    GltfWriter gltf;
    gltf.addTriangleScene();
    gltf.doc.erase("scene");
    gltf.doc.erase("scenes");
    gltf.doc["nodes"][0]["children"] = {gltf.addNode({{"mesh", 0}})};
    gltf.addNode({{"mesh", 0}});
    const SceneData scene = importScene(gltf.writeGltf(testDirectory(), "noscenes.gltf"));
    EXPECT_EQ(scene.instances.size(), 3u);
}

// ---- Animations (§3.11) --------------------------------------------------------------------------

namespace {

constexpr int kByte = 5120, kShort = 5122;

int addFloats(GltfWriter& gltf, const std::vector<float>& values, const std::string& type, size_t width) {
    return gltf.addAccessor(gltf.addBufferView(values.data(), values.size() * sizeof(float)), kFloat, values.size() / width, type);
}

/// A triangle on nodes[0] and animations[0] with one sampler driving `path` of nodes[0];
/// returns the animation for the test to adjust.
json& addAnimatedTriangle(GltfWriter& gltf, const std::string& path, const std::vector<float>& times,
                          const std::vector<float>& values, const std::string& interpolation = "LINEAR") {
    gltf.addTriangleScene();
    const size_t width = path == "rotation" ? 4 : 3;
    const int input = addFloats(gltf, times, "SCALAR", 1);
    const int output = addFloats(gltf, values, width == 4 ? "VEC4" : "VEC3", width);
    gltf.doc["animations"].push_back(
        {{"channels", json::array({{{"sampler", 0}, {"target", {{"node", 0}, {"path", path}}}}})},
         {"samplers", json::array({{{"input", input}, {"output", output}, {"interpolation", interpolation}}})}});
    return gltf.doc["animations"].back();
}

vec3 sampleXyz(const AnimationChannel& channel, double t) { return vec3(sampleAnimationChannel(channel, t)); }

/// How far apart two rotations are, in radians (q and -q are the same rotation).
float rotationAngleBetween(const vec4& a, const vec4& b) {
    return 2.0f * std::acos(std::min(1.0f, std::abs(glm::dot(glm::normalize(a), glm::normalize(b)))));
}

vec4 axisAngle(vec3 axis, float angle) {
    const vec3 xyz = glm::normalize(axis) * std::sin(0.5f * angle);
    return vec4(xyz, std::cos(0.5f * angle));
}

} // namespace

TEST(SceneImporter, LinearTranslationHitsKeyframesAndInterpolatesBetween) {
    GltfWriter gltf;
    addAnimatedTriangle(gltf, "translation", {0, 1, 3}, {0, 0, 0, 2, 0, 0, 2, 4, 0});
    const SceneData scene = importScene(gltf.writeGltf(testDirectory(), "linear.gltf"));
    ASSERT_EQ(scene.animations.size(), 1u);
    ASSERT_EQ(scene.animations[0].channels.size(), 1u);
    const AnimationChannel& channel = scene.animations[0].channels[0];
    EXPECT_EQ(channel.nodeIndex, 0u);
    EXPECT_EQ(channel.path, AnimationPath::Translation);
    EXPECT_EQ(scene.animations[0].duration(), 3.0f);
    expectNear(sampleXyz(channel, 0.0), vec3(0, 0, 0));
    expectNear(sampleXyz(channel, 1.0), vec3(2, 0, 0));
    expectNear(sampleXyz(channel, 3.0), vec3(2, 4, 0));
    expectNear(sampleXyz(channel, 0.25), vec3(0.5f, 0, 0));
    expectNear(sampleXyz(channel, 2.5), vec3(2, 3, 0));
    expectNear(sampleXyz(channel, -1.0), vec3(0, 0, 0)); // before the first keyframe the first value holds
    expectNear(sampleXyz(channel, 7.0), vec3(2, 4, 0)); // after the last keyframe the last value holds
    EXPECT_TRUE(warningsBesidesNoLights(scene).empty()) << scene.warnings.front();
}

TEST(SceneImporter, StepHoldsEachKeyframeUntilTheNext) {
    GltfWriter gltf;
    addAnimatedTriangle(gltf, "scale", {0.5f, 1.5f}, {1, 1, 1, 3, 3, 3}, "STEP");
    const SceneData scene = importScene(gltf.writeGltf(testDirectory(), "step.gltf"));
    const AnimationChannel& channel = scene.animations.at(0).channels.at(0);
    EXPECT_EQ(channel.interpolation, AnimationInterpolation::Step);
    expectNear(sampleXyz(channel, 0.5), vec3(1));
    expectNear(sampleXyz(channel, 1.49), vec3(1));
    expectNear(sampleXyz(channel, 1.5), vec3(3));
    expectNear(sampleXyz(channel, 2.0), vec3(3));
}

TEST(SceneImporter, LinearRotationSlerpsAlongTheShortestPath) {
    // The second key is -q for a +90° turn about Y: the same rotation written on the far side
    // of the quaternion sphere. Halfway must be +45°, not the 135° the other way round.
    const vec4 quarterTurn = axisAngle(vec3(0, 1, 0), glm::half_pi<float>());
    GltfWriter gltf;
    addAnimatedTriangle(gltf, "rotation", {0, 2}, {0, 0, 0, 1, -quarterTurn.x, -quarterTurn.y, -quarterTurn.z, -quarterTurn.w});
    const SceneData scene = importScene(gltf.writeGltf(testDirectory(), "slerp.gltf"));
    const AnimationChannel& channel = scene.animations.at(0).channels.at(0);
    const vec4 half = sampleAnimationChannel(channel, 1.0);
    EXPECT_NEAR(glm::length(half), 1.0f, 1e-6f);
    EXPECT_LT(rotationAngleBetween(half, axisAngle(vec3(0, 1, 0), glm::quarter_pi<float>())), 1e-3f);
    // Slerp turns at a constant rate: a quarter of the time, a quarter of the angle.
    EXPECT_LT(rotationAngleBetween(sampleAnimationChannel(channel, 0.5), axisAngle(vec3(0, 1, 0), glm::pi<float>() / 8)), 1e-3f);
    EXPECT_LT(rotationAngleBetween(sampleAnimationChannel(channel, 2.0), quarterTurn), 1e-3f);
}

TEST(SceneImporter, NormalizedShortRotationIsDequantized) {
    GltfWriter gltf;
    addAnimatedTriangle(gltf, "rotation", {0, 1}, {0, 0, 0, 1, 0, 0, 0, 1});
    const std::vector<int16_t> keys = {0, 0, 0, 32767, 0, 23170, 0, 23170}; // identity, 90° about Y
    const int output = gltf.doc["animations"][0]["samplers"][0]["output"];
    gltf.doc["accessors"][output] = {{"bufferView", gltf.addBufferView(keys.data(), keys.size() * 2)},
                                {"componentType", kShort}, {"normalized", true}, {"count", 2}, {"type", "VEC4"}};
    const SceneData scene = importScene(gltf.writeGltf(testDirectory(), "short.gltf"));
    const AnimationChannel& channel = scene.animations.at(0).channels.at(0);
    EXPECT_NEAR(glm::length(channel.values[1]), 1.0f, 1e-6f);
    EXPECT_LT(rotationAngleBetween(channel.values[1], axisAngle(vec3(0, 1, 0), glm::half_pi<float>())), 1e-4f);
}

TEST(SceneImporter, IntegerRotationThatIsNotNormalizedIsRejected) {
    GltfWriter gltf;
    addAnimatedTriangle(gltf, "rotation", {0, 1}, {0, 0, 0, 1, 0, 0, 0, 1});
    const std::vector<int8_t> keys = {0, 0, 0, 127, 0, 0, 0, 127};
    const int output = gltf.doc["animations"][0]["samplers"][0]["output"];
    gltf.doc["accessors"][output] = {{"bufferView", gltf.addBufferView(keys.data(), keys.size())},
                                     {"componentType", kByte}, {"count", 2}, {"type", "VEC4"}};
    const std::string message = importError(gltf.writeGltf(testDirectory(), "bytes.gltf"));
    expectContainsAll(message, {"bytes.gltf", concat("accessors[", output, "].normalized"), "animations[0].samplers[0].output", "normalized: true"});
}

TEST(SceneImporter, AnimationTimesThatDoNotIncreaseAreRejected) {
    GltfWriter gltf;
    addAnimatedTriangle(gltf, "translation", {0, 1, 1}, {0, 0, 0, 1, 0, 0, 2, 0, 0});
    const std::string message = importError(gltf.writeGltf(testDirectory(), "times.gltf"));
    expectContainsAll(message, {"times.gltf", "animations[0].samplers[0].input", "element 2", "strictly increasing"});
}

TEST(SceneImporter, NegativeAndNaNAnimationTimesAreRejected) {
    for (const float bad : {-0.5f, std::nanf("")}) {
        GltfWriter gltf;
        addAnimatedTriangle(gltf, "translation", {bad, 1}, {0, 0, 0, 1, 0, 0});
        const std::string message = importError(gltf.writeGltf(testDirectory(), "badtime.gltf"));
        expectContainsAll(message, {"badtime.gltf", "animations[0].samplers[0].input", "element 0", "expected finite times >= 0"});
    }
}

TEST(SceneImporter, OutputCountDifferentFromInputCountNamesTheSampler) {
    GltfWriter gltf;
    json& animation = addAnimatedTriangle(gltf, "translation", {0, 1}, {0, 0, 0, 1, 0, 0});
    // A second sampler for the scale, with three keys for two times.
    const int scales = addFloats(gltf, {1, 1, 1, 2, 2, 2, 3, 3, 3}, "VEC3", 3);
    animation["samplers"].push_back({{"input", animation["samplers"][0]["input"]}, {"output", scales}});
    animation["channels"].push_back({{"sampler", 1}, {"target", {{"node", 0}, {"path", "scale"}}}});
    const std::string message = importError(gltf.writeGltf(testDirectory(), "count.gltf"));
    expectContainsAll(message, {"count.gltf", "animations[0].samplers[1].output", "count 3", "expected 2"});
}

TEST(SceneImporter, TranslationOutputOfWrongTypeIsRejected) {
    GltfWriter gltf;
    addAnimatedTriangle(gltf, "translation", {0, 1}, {0, 0, 0, 1, 0, 0});
    gltf.doc["animations"][0]["samplers"][0]["output"] = addFloats(gltf, {0, 0, 0, 1, 1, 0, 0, 1}, "VEC4", 4);
    const std::string message = importError(gltf.writeGltf(testDirectory(), "type.gltf"));
    expectContainsAll(message, {"type.gltf", "animations[0].samplers[0].output", "type VEC4; expected VEC3"});
}

TEST(SceneImporter, AnimationSamplerIndexOutOfRangeIsRejected) {
    GltfWriter gltf;
    addAnimatedTriangle(gltf, "translation", {0, 1}, {0, 0, 0, 1, 0, 0})["channels"][0]["sampler"] = 4;
    const std::string message = importError(gltf.writeGltf(testDirectory(), "sampler.gltf"));
    expectContainsAll(message, {"sampler.gltf", "animations[0].channels[0].sampler", "expected a sampler index < 1"});
}

TEST(SceneImporter, AnimationTargetNodeOutOfRangeIsRejected) {
    GltfWriter gltf;
    addAnimatedTriangle(gltf, "translation", {0, 1}, {0, 0, 0, 1, 0, 0})["channels"][0]["target"]["node"] = 9;
    const std::string message = importError(gltf.writeGltf(testDirectory(), "target.gltf"));
    expectContainsAll(message, {"target.gltf", "animations[0].channels[0].target.node", "expected a node index < 1"});
}

TEST(SceneImporter, AnimatingANodeWithAMatrixIsRejected) {
    GltfWriter gltf;
    addAnimatedTriangle(gltf, "translation", {0, 1}, {0, 0, 0, 1, 0, 0});
    gltf.doc["nodes"][0]["matrix"] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    const std::string message = importError(gltf.writeGltf(testDirectory(), "matrix.gltf"));
    expectContainsAll(message, {"matrix.gltf", "animations[0].channels[0].target.node", "has a matrix"});
}

TEST(SceneImporter, AnimatingOneTargetTwiceInOneAnimationIsRejected) {
    GltfWriter gltf;
    json& animation = addAnimatedTriangle(gltf, "translation", {0, 1}, {0, 0, 0, 1, 0, 0});
    animation["channels"].push_back(animation["channels"][0]);
    const std::string message = importError(gltf.writeGltf(testDirectory(), "twice.gltf"));
    expectContainsAll(message, {"twice.gltf", "animations[0].channels[1].target", "already animated by animations[0].channels[0]"});
}

TEST(SceneImporter, UnknownInterpolationIsRejected) {
    GltfWriter gltf;
    addAnimatedTriangle(gltf, "translation", {0, 1}, {0, 0, 0, 1, 0, 0}, "SMOOTH");
    const std::string message = importError(gltf.writeGltf(testDirectory(), "interp.gltf"));
    expectContainsAll(message, {"interp.gltf", "animations[0].samplers[0].interpolation", "'SMOOTH'", "LINEAR, STEP or CUBICSPLINE"});
}

TEST(SceneImporter, CubicSplineWarnsOnceAndInterpolatesItsValueKeysLinearly) {
    GltfWriter gltf;
    // Per key: in-tangent, value, out-tangent (§3.11); the tangents are large so that using one
    // of them as a value would show.
    addAnimatedTriangle(gltf, "translation", {0, 1}, {9, 9, 9, 0, 0, 0, 9, 9, 9, 9, 9, 9, 4, 0, 0, 9, 9, 9}, "CUBICSPLINE");
    const SceneData scene = importScene(gltf.writeGltf(testDirectory(), "cubic.gltf"));
    const AnimationChannel& channel = scene.animations.at(0).channels.at(0);
    EXPECT_EQ(channel.interpolation, AnimationInterpolation::Linear);
    ASSERT_EQ(channel.values.size(), 2u);
    expectNear(sampleXyz(channel, 0.0), vec3(0));
    expectNear(sampleXyz(channel, 0.5), vec3(2, 0, 0));
    expectNear(sampleXyz(channel, 1.0), vec3(4, 0, 0));
    EXPECT_EQ(countWarningsContaining(scene, "CUBICSPLINE"), 1u);
    EXPECT_EQ(countWarningsContaining(scene, "animations[0].samplers[0].interpolation"), 1u);
}

TEST(SceneImporter, CubicSplineOutputMustHoldThreeElementsPerKey) {
    GltfWriter gltf;
    addAnimatedTriangle(gltf, "translation", {0, 1}, {0, 0, 0, 1, 0, 0}, "CUBICSPLINE");
    const std::string message = importError(gltf.writeGltf(testDirectory(), "cubiccount.gltf"));
    expectContainsAll(message, {"cubiccount.gltf", "animations[0].samplers[0].output", "count 2; expected 6", "3 × "});
}

TEST(SceneImporter, MorphWeightChannelsAreWarnedAboutAndSkipped) {
    GltfWriter gltf;
    addAnimatedTriangle(gltf, "weights", {0, 1}, {0, 0, 0, 1, 0, 0});
    const SceneData scene = importScene(gltf.writeGltf(testDirectory(), "weights.gltf"));
    EXPECT_TRUE(scene.animations.empty());
    EXPECT_EQ(countWarningsContaining(scene, "morph targets"), 1u);
    EXPECT_EQ(countWarningsContaining(scene, "animations[0].channels[0].target.path"), 1u);
}

TEST(SceneImporter, NodeHierarchyAndLocalTransformsAreKept) {
    GltfWriter gltf;
    gltf.addTriangleScene();
    const double s = std::sqrt(0.5);
    gltf.doc["nodes"][0]["name"] = "Parent";
    gltf.doc["nodes"][0]["translation"] = {1, 2, 3};
    gltf.doc["nodes"][0]["rotation"] = {0, s, 0, s};
    gltf.doc["nodes"][0]["scale"] = {2, 2, 2};
    const int child = gltf.addNode({{"mesh", 0}, {"matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 5, 0, 0, 1}}});
    gltf.doc["nodes"][0]["children"] = {child};
    const SceneData scene = importScene(gltf.writeGltf(testDirectory(), "nodes.gltf"));
    ASSERT_EQ(scene.nodes.size(), 2u);
    EXPECT_EQ(scene.nodes[0].name, "Parent");
    EXPECT_EQ(scene.nodes[0].parent, kNoNode);
    EXPECT_EQ(scene.nodes[child].parent, 0u);
    expectNear(scene.nodes[0].translation, vec3(1, 2, 3));
    expectNear(scene.nodes[0].scale, vec3(2));
    EXPECT_LT(rotationAngleBetween(vec4(scene.nodes[0].rotation.x, scene.nodes[0].rotation.y, scene.nodes[0].rotation.z,
                                        scene.nodes[0].rotation.w),
                                   axisAngle(vec3(0, 1, 0), glm::half_pi<float>())),
              1e-6f);
    EXPECT_TRUE(scene.nodes[child].hasMatrix);
    // The kept transforms compose to the world transform the importer placed the child with.
    const mat4 world = scene.nodes[0].localTransform() * scene.nodes[child].localTransform();
    ASSERT_EQ(scene.instances.size(), 2u);
    expectNear(vec3(world * vec4(1, 1, 1, 1)), vec3(scene.instances[1].transform * vec4(1, 1, 1, 1)), 1e-5f);
}

// ---- Cameras (§3.10) ----------------------------------------------------------------------------

namespace {

/// A triangle and perspective cameras named `names` ("" for an unnamed one), each on its own node.
std::string writeCameraScene(const std::vector<std::string>& names, const std::string& fileName) {
    GltfWriter gltf;
    gltf.addTriangleScene();
    std::vector<int> roots = {0};
    for (size_t i = 0; i < names.size(); ++i) {
        json camera = {{"type", "perspective"}, {"perspective", {{"yfov", 0.5 + 0.1 * i}, {"znear", 0.1}}}};
        if (!names[i].empty()) camera["name"] = names[i];
        gltf.doc["cameras"].push_back(camera);
        roots.push_back(gltf.addNode({{"camera", int(i)}, {"translation", {0, 0, 5.0 + i}}}));
    }
    gltf.setRoots(roots);
    return gltf.writeGltf(testDirectory(), fileName);
}

} // namespace

TEST(SceneImporter, EveryPerspectiveCameraIsImportedAndTheFirstIsActive) {
    const SceneData scene = importScene(writeCameraScene({"Front", "", "Side"}, "cameras.gltf"));
    ASSERT_EQ(scene.cameras.size(), 3u);
    EXPECT_EQ(scene.cameras[0].name, "Front");
    EXPECT_EQ(scene.cameras[1].name, "cameras[1]");
    EXPECT_EQ(scene.cameras[2].name, "Side");
    EXPECT_EQ(scene.activeCamera, 0u);
    EXPECT_EQ(scene.cameras[2].nodeIndex, 3u);
    expectNear(scene.cameras[2].position, vec3(0, 0, 7));
    EXPECT_TRUE(warningsBesidesNoLights(scene).empty()) << scene.warnings.front();
}

TEST(SceneImporter, CameraIsSelectedByName) {
    ImportOptions options;
    options.cameraName = "Side";
    const SceneData scene = importScene(writeCameraScene({"Front", "", "Side"}, "byname.gltf"), options);
    EXPECT_EQ(scene.activeCamera, 2u);
    EXPECT_NEAR(scene.cameras[scene.activeCamera].verticalFovRadians, 0.7f, 1e-6f);
}

TEST(SceneImporter, UnknownCameraNameListsTheAvailableCameras) {
    const std::string path = writeCameraScene({"Front", "", "Side"}, "unknown.gltf");
    ImportOptions options;
    options.cameraName = "Top";
    std::string message;
    try {
        importScene(path, options);
        ADD_FAILURE() << "an unknown camera name was accepted";
    } catch (const Exception& e) {
        message = e.what();
    }
    expectContainsAll(message, {"unknown.gltf", "no camera named 'Top'", "'Front', 'cameras[1]', 'Side'"});
}

// ---- External files stay in the scene's folder ----------------------------------------------

/// A triangle scene in <scratch>/scene/ whose buffer is `uri`; the buffer's bytes are written to
/// <scratch>/outside.bin (outside the scene's folder) and to <scratch>/scene/inside.bin.
std::string writeSceneWithBufferUri(const std::string& name, const std::string& uri) {
    GltfWriter gltf;
    gltf.addTriangleScene();
    const std::filesystem::path folder = testDirectory() / "scene";
    std::filesystem::create_directories(folder);
    for (const std::filesystem::path& file : {testDirectory() / "outside.bin", folder / "inside.bin"})
        std::ofstream(file, std::ios::binary).write(reinterpret_cast<const char*>(gltf.bin.data()), std::streamsize(gltf.bin.size()));
    gltf.doc["buffers"] = json::array({{{"byteLength", gltf.bin.size()}, {"uri", uri}}});
    std::ofstream(folder / name) << gltf.doc.dump();
    return (folder / name).string();
}

TEST(SceneImporter, BufferUrisThatLeaveTheSceneFolderAreRefused) {
    const std::string outside = (testDirectory() / "outside.bin").string();
    std::filesystem::create_directories(testDirectory() / "scene");
    std::filesystem::create_symlink(outside, testDirectory() / "scene" / "link.bin");
    for (const std::string uri : {std::string("../outside.bin"), outside, std::string("%2E%2E/outside.bin"),
                                  std::string("link.bin"), std::string("./../scene/../outside.bin")}) {
        SCOPED_TRACE(uri);
        const std::string message = importError(writeSceneWithBufferUri("escape.gltf", uri));
        expectContainsAll(message, {"escape.gltf", "buffers[0].uri", "outside the scene's folder", "--allow-outside-files"});
    }
}

TEST(SceneImporter, BufferUrisInsideTheFolderAndOptedInOnesLoad) {
    // A '..' that comes back into the folder stays inside.
    EXPECT_EQ(importScene(writeSceneWithBufferUri("inside.gltf", "../scene/inside.bin")).meshes.size(), 1u);
    ImportOptions options;
    options.allowFilesOutsideSceneFolder = true;
    EXPECT_EQ(importScene(writeSceneWithBufferUri("optin.gltf", "../outside.bin"), options).meshes.size(), 1u);
}

TEST(SceneImporter, ImageUrisThatLeaveTheSceneFolderAreRefused) {
    // Images are not modelled (their file is read, then ignored), and still may not leave the folder.
    GltfWriter gltf;
    gltf.addTriangleScene();
    gltf.doc["images"] = json::array({{{"uri", "../../etc/hostname"}}});
    const std::string message = importError(gltf.writeGltf(testDirectory(), "image.gltf"));
    expectContainsAll(message, {"image.gltf", "images[0].uri", "outside the scene's folder"});
}

TEST(SceneImporter, ASceneWithoutLightsGetsOneWarningNamingTheFile) {
    GltfWriter dark;
    dark.addTriangleScene();
    const SceneData scene = importScene(dark.writeGltf(testDirectory(), "dark.gltf"));
    EXPECT_EQ(countWarningsContaining(scene, kNoLightsWarning), 1u);
    EXPECT_EQ(countWarningsContaining(scene, "dark.gltf"), 1u);

    GltfWriter emissive; // an emissive material on the mesh is a light
    emissive.addTriangleScene()["material"] = 0;
    emissive.doc["materials"] = json::array({{{"emissiveFactor", {1.0, 1.0, 1.0}}}});
    EXPECT_EQ(countWarningsContaining(importScene(emissive.writeGltf(testDirectory(), "emissive.gltf")), kNoLightsWarning), 0u);

    GltfWriter lit; // a KHR_lights_punctual light
    lit.addTriangleScene();
    lit.doc["extensionsUsed"] = {"KHR_lights_punctual"};
    lit.doc["extensions"] = {{"KHR_lights_punctual", {{"lights", json::array({{{"type", "point"}, {"intensity", 1.0}}})}}}};
    lit.doc["nodes"].push_back({{"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
    lit.setRoots({0, 1});
    EXPECT_EQ(countWarningsContaining(importScene(lit.writeGltf(testDirectory(), "lit.gltf")), kNoLightsWarning), 0u);
}
