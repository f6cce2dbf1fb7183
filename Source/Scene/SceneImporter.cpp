#include "Scene/SceneImporter.h"
#include "Core/Error.h"
#include "Scene/Gltf1Upgrade.h"
#include "Scene/ImageDecoder.h"
#include "Scene/Tangents.h"
#include "Core/Log.h"

#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <utility>

// Section numbers (§) refer to the glTF 2.0 specification,
// https://registry.khronos.org/glTF/specs/2.0/glTF-2.0.html

namespace viscache {

uint32_t findCamera(const SceneData& scene, const std::string& name) {
    for (size_t i = 0; i < scene.cameras.size(); ++i)
        if (scene.cameras[i].name == name) return static_cast<uint32_t>(i);
    std::string available;
    for (const Camera& camera : scene.cameras) available += concat(available.empty() ? "" : ", ", "'", camera.name, "'");
    throwError(scene.sourcePath, ": no camera named '", name, "'; expected one of ", available.empty() ? "(none)" : available);
}


namespace {

constexpr const char* kLightsPunctual = "KHR_lights_punctual";
constexpr const char* kEmissiveStrength = "KHR_materials_emissive_strength";
constexpr const char* kTextureTransform = "KHR_texture_transform";

/// The extensions this importer understands; every other one is reported and ignored.
bool isSupportedExtension(const std::string& name) {
    return name == kLightsPunctual || name == kEmissiveStrength || name == kTextureTransform;
}

/// Extensions that only change how a surface looks: ignoring them still gives the right
/// geometry and visibility, so the import goes on even when the asset lists them as required.
/// Anything else that is required (mesh compression, quantization…) changes how the data must
/// be read, and §3.12 says a loader that does not support a required extension must not load.
bool onlyAffectsAppearance(const std::string& name) {
    for (const char* prefix : {"KHR_materials_", "KHR_texture_", "EXT_texture_", "MSFT_texture_"})
        if (name.rfind(prefix, 0) == 0) return true;
    return name == "KHR_xmp_json_ld";
}

const char* primitiveModeName(int mode) {
    switch (mode) {
    case TINYGLTF_MODE_POINTS: return "POINTS";
    case TINYGLTF_MODE_LINE: return "LINES";
    case TINYGLTF_MODE_LINE_LOOP: return "LINE_LOOP";
    case TINYGLTF_MODE_LINE_STRIP: return "LINE_STRIP";
    case TINYGLTF_MODE_TRIANGLES: return "TRIANGLES";
    case TINYGLTF_MODE_TRIANGLE_STRIP: return "TRIANGLE_STRIP";
    case TINYGLTF_MODE_TRIANGLE_FAN: return "TRIANGLE_FAN";
    default: return "unknown";
    }
}

const char* accessorTypeName(int type) {
    switch (type) {
    case TINYGLTF_TYPE_SCALAR: return "SCALAR";
    case TINYGLTF_TYPE_VEC2: return "VEC2";
    case TINYGLTF_TYPE_VEC3: return "VEC3";
    case TINYGLTF_TYPE_VEC4: return "VEC4";
    case TINYGLTF_TYPE_MAT2: return "MAT2";
    case TINYGLTF_TYPE_MAT3: return "MAT3";
    case TINYGLTF_TYPE_MAT4: return "MAT4";
    default: return "unknown";
    }
}

const char* componentTypeName(int componentType) {
    switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: return "BYTE";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return "UNSIGNED_BYTE";
    case TINYGLTF_COMPONENT_TYPE_SHORT: return "SHORT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return "UNSIGNED_SHORT";
    case TINYGLTF_COMPONENT_TYPE_INT: return "INT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return "UNSIGNED_INT";
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return "FLOAT";
    case TINYGLTF_COMPONENT_TYPE_DOUBLE: return "DOUBLE";
    default: return "unknown";
    }
}

bool isIndexComponentType(int componentType) {
    return componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
           componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ||
           componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
}

uint32_t readIndexComponent(const uint8_t* bytes, int componentType) {
    switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return bytes[0];
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        uint16_t value;
        std::memcpy(&value, bytes, sizeof(value));
        return value;
    }
    default: {
        uint32_t value;
        std::memcpy(&value, bytes, sizeof(value));
        return value;
    }
    }
}

/// a + b and a * b + c on 64 bits, false on overflow: byte ranges come from untrusted JSON.
bool checkedAdd(uint64_t a, uint64_t b, uint64_t& sum) { return !__builtin_add_overflow(a, b, &sum); }
bool checkedMulAdd(uint64_t a, uint64_t b, uint64_t c, uint64_t& result) {
    uint64_t product;
    return !__builtin_mul_overflow(a, b, &product) && !__builtin_add_overflow(product, c, &result);
}

bool allFinite(const std::vector<double>& values) {
    return std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
}

bool isFinite(const vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

std::string formatNumbers(const std::vector<double>& values) {
    std::string text = "[";
    for (size_t i = 0; i < values.size(); ++i) text += concat(i ? ", " : "", values[i]);
    return text + "]";
}

/// tinygltf embeds whole data URIs in some messages; a line of an error stays readable.
std::vector<std::string> splitMessageLines(const std::string& text) {
    constexpr size_t kMaxLineLength = 240;
    std::vector<std::string> lines;
    std::istringstream stream(text);
    for (std::string line; std::getline(stream, line);) {
        if (line.empty()) continue;
        if (line.size() > kMaxLineLength) line = line.substr(0, kMaxLineLength) + "…";
        lines.push_back(line);
    }
    return lines;
}

std::string percentDecode(const std::string& uri) {
    std::string decoded;
    for (size_t i = 0; i < uri.size(); ++i) {
        if (uri[i] == '%' && i + 2 < uri.size() && std::isxdigit(uri[i + 1]) && std::isxdigit(uri[i + 2])) {
            decoded += static_cast<char>(std::stoi(uri.substr(i + 1, 2), nullptr, 16));
            i += 2;
        } else {
            decoded += uri[i];
        }
    }
    return decoded;
}

/// Collects the glTF features that are not modelled so that each is reported once, with how
/// often it occurs and where it first appears, instead of once per occurrence.
class UnmodelledFeatures {
public:
    void note(const std::string& key, const std::string& description, const std::string& firstPath) {
        auto [it, inserted] = mIndexByKey.emplace(key, mEntries.size());
        if (inserted) mEntries.push_back({description, firstPath, 0});
        ++mEntries[it->second].count;
    }

    std::vector<std::string> messages(const std::string& file) const {
        std::vector<std::string> result;
        for (const Entry& entry : mEntries)
            result.push_back(concat(file, ": ", entry.description, " (", entry.count,
                                    entry.count == 1 ? " occurrence" : " occurrences", ", first at ",
                                    entry.firstPath, ")"));
        return result;
    }

private:
    struct Entry {
        std::string description;
        std::string firstPath;
        uint32_t count;
    };
    std::vector<Entry> mEntries;
    std::map<std::string, size_t> mIndexByKey;
};

/// Where an accessor's elements live once every reference has been bounds-checked.
struct AccessorLayout {
    const uint8_t* data = nullptr; ///< nullptr: no bufferView, the elements are zeros (§3.6.2.1)
    uint64_t stride = 0;
    uint64_t count = 0;
    uint64_t elementSize = 0;
    int componentType = 0;
};

/// What a reference to an accessor requires of it.
struct AccessorExpectation {
    int type;                       ///< TINYGLTF_TYPE_*
    std::vector<int> componentTypes; ///< any of these
};

/// One import: the parsed model, the file name for messages and the SceneData being filled.
/// One member function per glTF concept, so a later feature (animation, more camera choice)
/// is a new function beside the others.
class GltfImporter {
public:
    /// `path` names the input in every message; without `bytes` the file at `path` is read,
    /// with them `path` is only a name. External buffer files resolve relative to `baseDir`.
    GltfImporter(std::string path, std::string baseDir, const std::vector<uint8_t>* bytes = nullptr,
                 const ImportOptions& options = {})
        : mPath(std::move(path)), mBaseDir(std::move(baseDir)), mBytes(bytes), mOptions(options) {}

    SceneData run() {
        mScene.sourcePath = mPath;
        loadModel();
        checkAssetVersion();
        checkExtensions();
        noteUnmodelledModelFeatures();
        importMaterials();
        importSceneGraph();
        importAnimations();
        addDefaultMaterialIfEmpty();
        finishCameras();
        reportWarnings();
        warnIfNothingEmits();
        return std::move(mScene);
    }

private:
    template <typename... Args>
    [[noreturn]] void fail(const std::string& jsonPath, const Args&... what) const {
        if (mUpgradedFromGltf1)
            throwError(mPath, ": ", jsonPath, ": ", what..., " (in the glTF 2.0 form of this glTF 1.0 file, which numbers "
                       "each collection's IDs in sorted order)");
        throwError(mPath, ": ", jsonPath, ": ", what...);
    }

    // ---- File ---------------------------------------------------------------------------------

    std::vector<uint8_t> readFileBytes() const {
        std::ifstream file(mPath, std::ios::binary | std::ios::ate);
        if (!file) throwError(mPath, ": cannot open the file; expected a readable .gltf or .glb file");
        const std::streamsize size = file.tellg();
        if (size <= 0) throwError(mPath, ": the file is empty; expected glTF 2.0 JSON or a GLB container");
        // tinygltf takes the length as 32 bits (and GLB's own length field is 32 bits, §4.4.2).
        if (static_cast<uint64_t>(size) >= (uint64_t(1) << 32))
            throwError(mPath, ": the file is ", size, " bytes; expected less than 4 GiB");
        std::vector<uint8_t> bytes(static_cast<size_t>(size));
        file.seekg(0);
        if (!file.read(reinterpret_cast<char*>(bytes.data()), size))
            throwError(mPath, ": reading ", size, " bytes failed");
        return bytes;
    }

    static bool isGlb(const std::vector<uint8_t>& bytes) {
        return bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0; // §4.4.2 magic
    }

    /// tinygltf hands over each image's encoded bytes (read from a file, a data URI or a buffer
    /// view). They are kept as they came and decoded only when a material uses the image
    /// (decodeImage, which checks the header before it allocates), so an unused image costs no
    /// decoding and every decoding error can name the field that led to the image.
    static bool keepEncodedImage(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                                 const unsigned char* bytes, int size, void*) {
        image->image.assign(bytes, bytes + std::max(size, 0));
        image->width = image->height = -1; // encoded, not decoded
        return true;
    }

    /// Where `target` (a file path) leads when that is outside the folder `baseDir`; empty while
    /// it stays inside. Decided lexically (after resolving `.` and `..`), so the answer does not
    /// depend on the working directory or on where the checkout lies; only where a component
    /// inside the folder is a symbolic link are the real locations compared, so a link inside
    /// the folder to a file elsewhere is outside too.
    static std::string outsideFolder(const std::string& baseDir, const std::filesystem::path& target) {
        namespace fs = std::filesystem;
        const fs::path base = (baseDir.empty() ? fs::path(".") : fs::path(baseDir)).lexically_normal();
        const fs::path joined = target.lexically_normal();
        const fs::path relative = joined.lexically_relative(base);
        if (relative.empty() || *relative.begin() == "..") return joined.string();
        std::error_code ec;
        fs::path prefix = base;
        for (const fs::path& component : relative) {
            prefix /= component;
            if (!fs::is_symlink(fs::symlink_status(prefix, ec))) continue;
            const fs::path real = fs::weakly_canonical(joined, ec);
            const fs::path realRelative = real.lexically_relative(fs::weakly_canonical(base, ec));
            if (realRelative.empty() || *realRelative.begin() == "..") return real.string();
            break;
        }
        return {};
    }

    /// §3.6.1.1 and §3.7.2.2 allow relative URIs: every external buffer and image file must stay
    /// inside the scene's folder unless the options allow more (ImportOptions).
    void checkExternalFilesStayInFolder(const std::string& json) const {
        if (mOptions.allowFilesOutsideSceneFolder) return;
        const nlohmann::json root = nlohmann::json::parse(json, nullptr, /*allow_exceptions*/ false);
        if (root.is_discarded()) return; // tinygltf reports the syntax error
        for (const char* array : {"buffers", "images"}) {
            if (!root.contains(array) || !root[array].is_array()) continue;
            for (size_t i = 0; i < root[array].size(); ++i) {
                const nlohmann::json& element = root[array][i];
                if (!element.is_object() || !element.contains("uri") || !element["uri"].is_string()) continue;
                const std::string uri = element["uri"].get<std::string>();
                if (uri.rfind("data:", 0) == 0) continue;
                const std::filesystem::path folder = mBaseDir.empty() ? std::filesystem::path(".") : std::filesystem::path(mBaseDir);
                const std::string outside = outsideFolder(mBaseDir, folder / percentDecode(uri));
                if (!outside.empty())
                    fail(concat(array, "[", i, "].uri"), "'", uri.size() > 200 ? uri.substr(0, 200) + "…" : uri, "' leads to '", outside,
                         "', outside the scene's folder '", mBaseDir.empty() ? "." : mBaseDir,
                         "'; expected a data URI or a file inside that folder (mogwai --allow-outside-files permits others)");
            }
        }
    }

    /// tinygltf's own reader takes a directory or a device for a file and sizes its buffer by
    /// seeking to the end (2^63 - 1 bytes for a directory): only regular files are read.
    static bool readRegularFile(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
        // The JSON was checked before tinygltf ran; this catches any path tinygltf builds itself.
        const GltfImporter* importer = static_cast<const GltfImporter*>(user);
        if (importer && !importer->mOptions.allowFilesOutsideSceneFolder && !outsideFolder(importer->mBaseDir, path).empty()) {
            if (err) *err += concat("'", path, "' is outside the scene's folder\n");
            return false;
        }
        std::error_code ec;
        if (!std::filesystem::is_regular_file(path, ec)) {
            if (err) *err += concat("'", path, "' is not a regular file\n");
            return false;
        }
        const uint64_t size = std::filesystem::file_size(path, ec);
        if (ec || size >= (uint64_t(1) << 32)) {
            if (err) *err += concat("'", path, "' is ", size, " bytes; expected less than 4 GiB\n");
            return false;
        }
        out->resize(size);
        std::ifstream file(path, std::ios::binary);
        if (!file || (size > 0 && !file.read(reinterpret_cast<char*>(out->data()), static_cast<std::streamsize>(size)))) {
            if (err) *err += concat("reading '", path, "' failed\n");
            return false;
        }
        return true;
    }

    /// The JSON text: the whole input, or a GLB's JSON chunk (empty when the GLB header does
    /// not frame one), with the BIN chunk's size where there is one (§4.4.3).
    static std::string jsonDocument(const std::vector<uint8_t>& bytes, bool binary, uint64_t* binChunkSize = nullptr) {
        if (!binary) return std::string(bytes.begin(), bytes.end());
        if (bytes.size() < 20) return {};
        uint32_t jsonLength = 0;
        std::memcpy(&jsonLength, bytes.data() + 12, 4);
        if (uint64_t(20) + jsonLength > bytes.size()) return {};
        const uint64_t binHeader = uint64_t(20) + jsonLength;
        if (binChunkSize && binHeader + 8 <= bytes.size()) {
            uint32_t binLength = 0;
            std::memcpy(&binLength, bytes.data() + binHeader, 4);
            *binChunkSize = std::min<uint64_t>(binLength, bytes.size() - binHeader - 8);
        }
        return std::string(reinterpret_cast<const char*>(bytes.data() + 20), jsonLength);
    }

    /// A 2.x file whose collections are objects keyed by name mixes the two versions: tinygltf
    /// would say only that the field has the wrong type.
    void checkCollectionsAreArrays(const std::string& json) const {
        const nlohmann::json root = nlohmann::json::parse(json, nullptr, /*allow_exceptions*/ false);
        if (root.is_discarded() || !root.is_object()) return;
        for (const char* array : {"accessors", "bufferViews", "buffers", "meshes", "nodes", "materials"})
            if (root.contains(array) && root[array].is_object())
                fail(array, "an object keyed by name, as glTF 1.0 has it, in a file whose asset.version is 2.x; "
                            "expected an array");
    }

    /// tinygltf converts `extras` and `extensions` to its Value type by recursion, one stack
    /// frame per level, so a document nested deeper than any real asset is refused before it
    /// runs (100 000 nested arrays overflow the stack).
    void checkJsonNesting(const std::string& json) const {
        constexpr int kMaxJsonNesting = 128;
        int depth = 0;
        bool inString = false;
        for (size_t i = 0; i < json.size(); ++i) {
            const char c = json[i];
            if (inString) {
                if (c == '\\') ++i;
                else if (c == '"') inString = false;
            } else if (c == '"') {
                inString = true;
            } else if (c == '[' || c == '{') {
                if (++depth > kMaxJsonNesting)
                    throwError(mPath, ": JSON nesting deeper than ", kMaxJsonNesting, " levels at byte ", i,
                               "; expected at most ", kMaxJsonNesting, " nested arrays and objects");
            } else if ((c == ']' || c == '}') && depth > 0) {
                --depth;
            }
        }
    }

    /// tinygltf reads these optional fields as 0 when they are negative or fractional, which
    /// would silently read the wrong bytes; §5.1 and §5.11 require integers >= 0.
    void checkByteFieldsAreUnsigned(const std::string& json) const {
        const nlohmann::json root = nlohmann::json::parse(json, nullptr, /*allow_exceptions*/ false);
        if (root.is_discarded() || !root.is_object()) return;
        const std::pair<const char*, std::vector<const char*>> fieldsByArray[] = {
            {"accessors", {"byteOffset"}}, {"bufferViews", {"byteOffset", "byteStride"}}};
        for (const auto& [array, fields] : fieldsByArray) {
            const auto it = root.find(array);
            if (it == root.end() || !it->is_array()) continue;
            for (size_t i = 0; i < it->size(); ++i) {
                const nlohmann::json& element = (*it)[i];
                if (!element.is_object()) continue;
                for (const char* field : fields)
                    if (element.contains(field) && !element[field].is_number_unsigned())
                        fail(concat(array, "[", i, "].", field), element[field].dump(), "; expected an integer >= 0");
            }
        }
    }

    void loadModel() {
        std::vector<uint8_t> fileBytes;
        if (!mBytes) fileBytes = readFileBytes();
        const std::vector<uint8_t>& bytes = mBytes ? *mBytes : fileBytes;
        // The same words as readFileBytes(): `mPath` names the input either way.
        if (bytes.empty()) throwError(mPath, ": the file is empty; expected glTF 2.0 JSON or a GLB container");
        if (uint64_t(bytes.size()) >= (uint64_t(1) << 32))
            throwError(mPath, ": the file is ", bytes.size(), " bytes; expected less than 4 GiB");
        const std::string& baseDir = mBaseDir;
        const bool fileIsBinary = isGlb(bytes);
        std::string json = jsonDocument(bytes, fileIsBinary);
        checkJsonNesting(json);
        // glTF 1.0 is rewritten as the 2.0 document it means (Gltf1Upgrade.h) and read as that.
        Gltf1Upgrade upgrade;
        if (isGltf1(bytes, fileIsBinary, json)) {
            upgrade = upgradeGltf1(bytes, fileIsBinary, json, mPath);
            mUpgradedFromGltf1 = true;
            for (const std::string& note : upgrade.notes) addWarning(note);
            json = upgrade.json;
        } else {
            checkCollectionsAreArrays(json);
        }
        const std::vector<uint8_t>& input = upgrade.bytes.empty() ? bytes : upgrade.bytes;
        const bool binary = upgrade.bytes.empty() ? fileIsBinary : upgrade.binary;
        checkExternalFilesStayInFolder(json);
        tinygltf::TinyGLTF loader;
        loader.SetImageLoader(&GltfImporter::keepEncodedImage, nullptr);
        loader.SetFsCallbacks({&tinygltf::FileExists, &tinygltf::ExpandFilePath, &GltfImporter::readRegularFile,
                               &tinygltf::WriteWholeFile, this});
        std::string error, warning;
        const bool loaded =
            binary ? loader.LoadBinaryFromMemory(&mModel, &error, &warning, input.data(),
                                                 static_cast<unsigned>(input.size()), baseDir)
                   : loader.LoadASCIIFromString(&mModel, &error, &warning,
                                                reinterpret_cast<const char*>(input.data()),
                                                static_cast<unsigned>(input.size()), baseDir);
        for (const std::string& line : splitMessageLines(warning)) addWarning(concat(mPath, ": tinygltf: ", line));
        if (loaded && error.empty()) {
            checkByteFieldsAreUnsigned(json);
            return;
        }

        const std::vector<std::string> lines = splitMessageLines(error);
        std::string tinygltfText;
        for (const std::string& line : lines) tinygltfText += (tinygltfText.empty() ? "" : " | ") + line;
        if (tinygltfText.empty()) tinygltfText = "no message";
        // tinygltf's buffer messages name neither the buffer nor the JSON path; find them.
        const std::string diagnosis = diagnoseBuffers(input, binary, baseDir);
        if (!diagnosis.empty()) throwError(mPath, ": ", diagnosis, " (tinygltf: ", tinygltfText, ")");
        throwError(mPath, ": tinygltf could not load the file: ", tinygltfText);
    }

    /// Re-reads the JSON after tinygltf failed and looks for the buffer that made it fail:
    /// a missing or wrongly sized external file, a data URI of the wrong length, or a GLB
    /// whose BIN chunk is shorter than buffers[0].byteLength (§3.6.1, §4.4.3.3).
    std::string diagnoseBuffers(const std::vector<uint8_t>& bytes, bool binary, const std::string& baseDir) const {
        uint64_t binChunkSize = 0;
        const std::string jsonText = jsonDocument(bytes, binary, &binChunkSize);
        const nlohmann::json root = nlohmann::json::parse(jsonText, nullptr, /*allow_exceptions*/ false);
        if (root.is_discarded() || !root.contains("buffers") || !root["buffers"].is_array()) return {};

        const nlohmann::json& buffers = root["buffers"];
        for (size_t i = 0; i < buffers.size(); ++i) {
            const nlohmann::json& buffer = buffers[i];
            const std::string path = concat("buffers[", i, "]");
            if (!buffer.is_object() || !buffer.contains("byteLength") || !buffer["byteLength"].is_number_unsigned())
                return concat(path, ".byteLength: missing or not a non-negative integer; expected the buffer size in bytes");
            const uint64_t byteLength = buffer["byteLength"].get<uint64_t>();
            const bool hasUri = buffer.contains("uri") && buffer["uri"].is_string();
            if (!hasUri) {
                if (!binary || i != 0)
                    return concat(path, ".uri: missing; expected a data URI or a file name (only buffers[0] of a .glb may omit it, §4.4.3.3)");
                if (byteLength > binChunkSize)
                    return concat(path, ".byteLength: ", byteLength, " bytes, but the GLB BIN chunk holds ", binChunkSize,
                                  "; expected byteLength <= the BIN chunk size (truncated file?)");
                continue;
            }
            const std::string uri = buffer["uri"].get<std::string>();
            if (uri.rfind("data:", 0) == 0) {
                const size_t comma = uri.find(',');
                if (comma == std::string::npos || comma < 12 || uri.compare(comma - 7, 7, ";base64") != 0)
                    return concat(path, ".uri: a data URI that is not base64; expected 'data:application/octet-stream;base64,…'");
                const std::string mime = uri.substr(5, comma - 12);
                if (mime != "application/octet-stream" && mime != "application/gltf-buffer")
                    return concat(path, ".uri: data URI media type '", mime,
                                  "'; expected application/octet-stream or application/gltf-buffer");
                const size_t badCharacter = uri.find_first_not_of(
                    "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/=", comma + 1);
                if (badCharacter != std::string::npos)
                    return concat(path, ".uri: character ", badCharacter - comma - 1,
                                  " of the base64 data is not base64; expected only A-Z, a-z, 0-9, '+', '/' and '=' padding");
                uint64_t encoded = uri.size() - comma - 1;
                uint64_t padding = 0;
                while (encoded > 0 && uri[comma + encoded - padding] == '=' && padding < 2) ++padding;
                const uint64_t decoded = encoded / 4 * 3 - padding;
                if (decoded != byteLength)
                    return concat(path, ".uri: the data URI decodes to ", decoded, " bytes; expected byteLength ", byteLength);
                continue;
            }
            const std::string fileName = percentDecode(uri);
            const std::filesystem::path filePath = std::filesystem::path(baseDir) / fileName;
            std::error_code ec;
            if (!std::filesystem::is_regular_file(filePath, ec))
                return concat(path, ".uri: file '", fileName, "' not found (looked for '", filePath.string(),
                              "'); expected a file of byteLength ", byteLength, " bytes");
            const uint64_t fileSize = std::filesystem::file_size(filePath, ec);
            if (fileSize != byteLength)
                return concat(path, ".uri: file '", fileName, "' holds ", fileSize, " bytes; expected byteLength ",
                              byteLength, fileSize < byteLength ? " (truncated file?)" : "");
        }
        return {};
    }

    // ---- Asset and extensions -----------------------------------------------------------------

    void checkAssetVersion() const {
        // §3.2: the major version must match; a newer minor version is readable.
        if (mModel.asset.version.rfind("2.", 0) != 0)
            fail("asset.version", "'", mModel.asset.version, "'; expected 2.x");
    }

    void checkExtensions() {
        for (size_t i = 0; i < mModel.extensionsRequired.size(); ++i) {
            const std::string& name = mModel.extensionsRequired[i];
            if (!isSupportedExtension(name) && !onlyAffectsAppearance(name))
                fail(concat("extensionsRequired[", i, "]"), "'", name,
                     "' is required to read this asset but is not supported; expected only ", kLightsPunctual, ", ",
                     kEmissiveStrength, " or appearance-only extensions");
        }
        for (size_t i = 0; i < mModel.extensionsUsed.size(); ++i)
            noteExtension(mModel.extensionsUsed[i], concat("extensionsUsed[", i, "]"));
        noteExtensions(mModel.extensions, "extensions");
    }

    void noteExtension(const std::string& name, const std::string& path) {
        if (!isSupportedExtension(name))
            mFeatures.note("extension:" + name, concat("extension ", name, " is not modelled; ignored"), path);
    }

    void noteExtensions(const tinygltf::ExtensionMap& extensions, const std::string& ownerPath) {
        for (const auto& [name, value] : extensions) noteExtension(name, concat(ownerPath, ".extensions.", name));
    }

    void noteUnmodelledModelFeatures() {
        if (!mModel.skins.empty())
            mFeatures.note("skins", "skins are not modelled; skinned meshes keep their bind pose", "skins[0]");
    }

    void reportWarnings() {
        for (const std::string& message : mFeatures.messages(mPath)) addWarning(message);
    }

    /// A scene with neither a punctual light nor an emissive material on any placed mesh
    /// renders black (only its emission would show, and it has none): say so, naming the file,
    /// rather than leave the user to wonder about the renderer.
    void warnIfNothingEmits() {
        if (!mScene.lights.empty()) return;
        for (const MeshInstance& instance : mScene.instances) {
            const uint32_t material = mScene.meshes[instance.meshIndex].materialIndex;
            if (material < mScene.materials.size() && glm::any(glm::greaterThan(mScene.materials[material].emissive, vec3(0.0f))))
                return;
        }
        addWarning(concat(mPath, ": the scene has no lights (no KHR_lights_punctual light and no emissive material on any "
                                 "mesh); it renders black"));
    }

    void addWarning(const std::string& message) {
        logWarning(message);
        mScene.warnings.push_back(message);
    }

    // ---- Materials (§3.9) ---------------------------------------------------------------------

    void importMaterials() {
        for (size_t i = 0; i < mModel.materials.size(); ++i)
            mScene.materials.push_back(importMaterial(mModel.materials[i], concat("materials[", i, "]")));
    }

    Material importMaterial(const tinygltf::Material& source, const std::string& path) {
        Material material;
        material.name = source.name.empty() ? path : source.name;
        const tinygltf::PbrMetallicRoughness& pbr = source.pbrMetallicRoughness;
        const std::string pbrPath = path + ".pbrMetallicRoughness";

        if (pbr.baseColorFactor.size() != 4 || !allFinite(pbr.baseColorFactor) ||
            std::any_of(pbr.baseColorFactor.begin(), pbr.baseColorFactor.end(), [](double v) { return v < 0 || v > 1; }))
            fail(pbrPath + ".baseColorFactor", formatNumbers(pbr.baseColorFactor), "; expected 4 numbers in [0, 1]");
        material.baseColor = vec4(pbr.baseColorFactor[0], pbr.baseColorFactor[1], pbr.baseColorFactor[2], pbr.baseColorFactor[3]);
        material.metallic = unitFactor(pbr.metallicFactor, pbrPath + ".metallicFactor");
        material.roughness = unitFactor(pbr.roughnessFactor, pbrPath + ".roughnessFactor");

        const std::vector<double>& emissive = source.emissiveFactor.empty() ? std::vector<double>{0, 0, 0} : source.emissiveFactor;
        if (emissive.size() != 3 || !allFinite(emissive) ||
            std::any_of(emissive.begin(), emissive.end(), [](double v) { return v < 0 || v > 1; }))
            fail(path + ".emissiveFactor", formatNumbers(emissive), "; expected 3 numbers in [0, 1]");
        material.emissive = vec3(emissive[0], emissive[1], emissive[2]) * emissiveStrength(source, path);

        material.baseColorTexture = importTextureSlot(pbr.baseColorTexture, pbrPath + ".baseColorTexture");
        material.metallicRoughnessTexture = importTextureSlot(pbr.metallicRoughnessTexture, pbrPath + ".metallicRoughnessTexture");
        material.emissiveTexture = importTextureSlot(source.emissiveTexture, path + ".emissiveTexture");
        material.normalTexture = importTextureSlot(source.normalTexture, path + ".normalTexture");
        if (material.normalTexture.present()) {
            if (!std::isfinite(source.normalTexture.scale))
                fail(path + ".normalTexture.scale", source.normalTexture.scale, "; expected a finite number");
            material.normalTexture.scale = static_cast<float>(source.normalTexture.scale);
        }
        if (source.occlusionTexture.index >= 0)
            mFeatures.note("occlusionTexture", "occlusion textures are not used (they stand in for indirect light, which is not rendered)",
                           path + ".occlusionTexture");
        importAlpha(source, path, material);
        noteExtensions(source.extensions, path);
        return material;
    }

    /// §3.9.4: MASK keeps the surface where alpha >= alphaCutoff. BLEND is rendered as MASK at
    /// 0.5 with a warning: visibility stays binary (docs/DESIGN.md, "Textures and alpha").
    void importAlpha(const tinygltf::Material& source, const std::string& path, Material& material) {
        if (source.alphaMode == "OPAQUE") return;
        if (source.alphaMode == "MASK") {
            if (!std::isfinite(source.alphaCutoff) || source.alphaCutoff < 0)
                fail(path + ".alphaCutoff", source.alphaCutoff, "; expected a number >= 0");
            material.alphaMode = AlphaMode::Mask;
            material.alphaCutoff = static_cast<float>(source.alphaCutoff);
            return;
        }
        if (source.alphaMode == "BLEND") {
            mFeatures.note("alphaBlend", "alphaMode BLEND is rendered as MASK with alphaCutoff 0.5 (binary visibility)",
                           path + ".alphaMode");
            material.alphaMode = AlphaMode::Blend;
            material.alphaCutoff = 0.5f;
            return;
        }
        fail(path + ".alphaMode", "'", source.alphaMode, "'; expected OPAQUE, MASK or BLEND (§3.9.4)");
    }

    // ---- Textures, samplers and images (§3.8) -------------------------------------------------

    /// A material's textureInfo: the texture (imported on first use), its TEXCOORD set and
    /// KHR_texture_transform. Sets past TEXCOORD_1 are not modelled: the slot is dropped with a
    /// warning, so the factor alone applies.
    template <typename Info> TextureSlot importTextureSlot(const Info& info, const std::string& path) {
        TextureSlot slot;
        if (info.index < 0) return slot;
        if (static_cast<size_t>(info.index) >= mModel.textures.size())
            fail(path + ".index", info.index, "; expected a texture index < ", mModel.textures.size());
        int texCoord = info.texCoord;
        const auto transform = info.extensions.find(kTextureTransform);
        if (transform != info.extensions.end()) {
            const std::string transformPath = concat(path, ".extensions.", kTextureTransform);
            slot.uvTransform = uvTransform(transform->second, transformPath);
            if (transform->second.Has("texCoord")) {
                const tinygltf::Value& value = transform->second.Get("texCoord");
                if (!value.IsInt()) fail(transformPath + ".texCoord", "not an integer; expected a TEXCOORD set index");
                texCoord = value.GetNumberAsInt();
            }
        }
        if (texCoord < 0) fail(path + ".texCoord", texCoord, "; expected an integer >= 0");
        if (texCoord > 1) {
            mFeatures.note("texCoord2", "texture coordinate sets past TEXCOORD_1 are not modelled; the texture is not used",
                           path + ".texCoord");
            return slot;
        }
        slot.texCoord = static_cast<uint32_t>(texCoord);
        slot.texture = static_cast<int32_t>(textureIndexFor(info.index, path));
        return slot;
    }

    /// KHR_texture_transform: translation × rotation × scale.
    glm::mat3x2 uvTransform(const tinygltf::Value& extension, const std::string& path) const {
        if (!extension.IsObject()) fail(path, "not an object; expected offset, rotation and scale");
        auto pair = [&](const char* name, vec2 fallback) {
            if (!extension.Has(name)) return fallback;
            const tinygltf::Value& value = extension.Get(name);
            if (!value.IsArray() || value.ArrayLen() != 2 || !value.Get(0).IsNumber() || !value.Get(1).IsNumber())
                fail(path + "." + name, "expected an array of 2 numbers");
            const vec2 result(value.Get(0).GetNumberAsDouble(), value.Get(1).GetNumberAsDouble());
            if (!std::isfinite(result.x) || !std::isfinite(result.y)) fail(path + "." + name, "expected finite numbers");
            return result;
        };
        const vec2 offset = pair("offset", vec2(0.0f));
        const vec2 scale = pair("scale", vec2(1.0f));
        float rotation = 0.0f;
        if (extension.Has("rotation")) {
            const tinygltf::Value& value = extension.Get("rotation");
            if (!value.IsNumber() || !std::isfinite(value.GetNumberAsDouble()))
                fail(path + ".rotation", "expected a finite number of radians");
            rotation = static_cast<float>(value.GetNumberAsDouble());
        }
        const glm::mat3 translationMatrix(1, 0, 0, 0, 1, 0, offset.x, offset.y, 1);
        // Counter-clockwise in uv space, whose v axis points down (the extension's text; the
        // first GLSL listing had the transpose, KhronosGroup/glTF#1563): column-major
        // (cos, −sin), (sin, cos). TextureTransformTest's arrow then points at its green marker.
        const glm::mat3 rotationMatrix(std::cos(rotation), -std::sin(rotation), 0, std::sin(rotation), std::cos(rotation), 0, 0, 0, 1);
        const glm::mat3 scaleMatrix(scale.x, 0, 0, 0, scale.y, 0, 0, 0, 1);
        const glm::mat3 m = translationMatrix * rotationMatrix * scaleMatrix;
        return glm::mat3x2(vec2(m[0]), vec2(m[1]), vec2(m[2]));
    }

    /// The SceneData texture of glTF texture `gltfIndex`, imported (with its image) on first use.
    uint32_t textureIndexFor(int gltfIndex, const std::string& refPath) {
        const auto known = mTextureIndex.find(gltfIndex);
        if (known != mTextureIndex.end()) return known->second;
        const tinygltf::Texture& source = mModel.textures[gltfIndex];
        const std::string path = concat("textures[", gltfIndex, "]");
        if (source.source < 0 || static_cast<size_t>(source.source) >= mModel.images.size())
            fail(path + ".source", source.source, "; expected an image index < ", mModel.images.size(), " (", path, " is ", refPath,
                 "; a texture without a PNG or JPEG source needs an extension that is not modelled)");
        TextureDesc texture;
        texture.image = imageIndexFor(source.source, path);
        if (source.sampler >= 0) {
            if (static_cast<size_t>(source.sampler) >= mModel.samplers.size())
                fail(path + ".sampler", source.sampler, "; expected a sampler index < ", mModel.samplers.size());
            texture.sampler = importSampler(mModel.samplers[source.sampler], concat("samplers[", source.sampler, "]"));
        }
        noteExtensions(source.extensions, path);
        const uint32_t index = static_cast<uint32_t>(mScene.textures.size());
        mScene.textures.push_back(texture);
        mTextureIndex[gltfIndex] = index;
        return index;
    }

    Sampler importSampler(const tinygltf::Sampler& source, const std::string& path) const {
        Sampler sampler;
        switch (source.magFilter) {
        case -1: break;
        case TINYGLTF_TEXTURE_FILTER_NEAREST: sampler.magFilter = TextureFilter::Nearest; break;
        case TINYGLTF_TEXTURE_FILTER_LINEAR: sampler.magFilter = TextureFilter::Linear; break;
        default: fail(path + ".magFilter", source.magFilter, "; expected 9728 (NEAREST) or 9729 (LINEAR)");
        }
        switch (source.minFilter) {
        case -1: break;
        case TINYGLTF_TEXTURE_FILTER_NEAREST: sampler.minFilter = TextureFilter::Nearest; sampler.mipFilter = MipFilter::None; break;
        case TINYGLTF_TEXTURE_FILTER_LINEAR: sampler.minFilter = TextureFilter::Linear; sampler.mipFilter = MipFilter::None; break;
        case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_NEAREST: sampler.minFilter = TextureFilter::Nearest; sampler.mipFilter = MipFilter::Nearest; break;
        case TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_NEAREST: sampler.minFilter = TextureFilter::Linear; sampler.mipFilter = MipFilter::Nearest; break;
        case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_LINEAR: sampler.minFilter = TextureFilter::Nearest; sampler.mipFilter = MipFilter::Linear; break;
        case TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR: sampler.minFilter = TextureFilter::Linear; sampler.mipFilter = MipFilter::Linear; break;
        default: fail(path + ".minFilter", source.minFilter, "; expected one of 9728, 9729, 9984, 9985, 9986, 9987 (§3.8.3)");
        }
        sampler.wrapS = wrapMode(source.wrapS, path + ".wrapS");
        sampler.wrapT = wrapMode(source.wrapT, path + ".wrapT");
        return sampler;
    }

    TextureWrap wrapMode(int value, const std::string& path) const {
        switch (value) {
        case TINYGLTF_TEXTURE_WRAP_REPEAT: return TextureWrap::Repeat;
        case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE: return TextureWrap::ClampToEdge;
        case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT: return TextureWrap::MirroredRepeat;
        default: fail(path, value, "; expected 10497 (REPEAT), 33071 (CLAMP_TO_EDGE) or 33648 (MIRRORED_REPEAT)");
        }
    }

    /// The SceneData image of glTF image `gltfIndex`, decoded on first use.
    uint32_t imageIndexFor(int gltfIndex, const std::string& refPath) {
        const auto known = mImageIndex.find(gltfIndex);
        if (known != mImageIndex.end()) return known->second;
        const tinygltf::Image& source = mModel.images[gltfIndex];
        const std::string path = concat("images[", gltfIndex, "]");
        if (source.image.empty()) {
            const std::string from = !source.uri.empty() ? concat("uri '", source.uri.size() > 200 ? source.uri.substr(0, 200) + "…" : source.uri, "'")
                                     : source.bufferView >= 0 ? concat("bufferViews[", source.bufferView, "]")
                                                              : std::string("no uri and no bufferView");
            fail(path, "no image data (", from, "; ", refPath, " uses it); expected a readable PNG or JPEG file, data URI or buffer view");
        }
        Image image = decodeImage(source.image.data(), source.image.size(), concat(mPath, ": ", path), mOptions.imageLimits);
        image.name = source.name.empty() ? path : source.name;
        const uint32_t index = static_cast<uint32_t>(mScene.images.size());
        mScene.images.push_back(std::move(image));
        mImageIndex[gltfIndex] = index;
        return index;
    }

    float unitFactor(double value, const std::string& path) const {
        if (!std::isfinite(value) || value < 0 || value > 1) fail(path, value, "; expected a number in [0, 1]");
        return static_cast<float>(value);
    }

    /// KHR_materials_emissive_strength scales emissiveFactor past the core spec's [0, 1].
    float emissiveStrength(const tinygltf::Material& source, const std::string& path) const {
        const auto it = source.extensions.find(kEmissiveStrength);
        if (it == source.extensions.end() || !it->second.Has("emissiveStrength")) return 1.0f;
        const std::string strengthPath = concat(path, ".extensions.", kEmissiveStrength, ".emissiveStrength");
        const tinygltf::Value& value = it->second.Get("emissiveStrength");
        if (!value.IsNumber()) fail(strengthPath, "not a number; expected a number >= 0");
        const double strength = value.GetNumberAsDouble();
        if (!std::isfinite(strength) || strength < 0) fail(strengthPath, strength, "; expected a finite number >= 0");
        return static_cast<float>(strength);
    }

    /// §3.7.2.1: a primitive without a material uses the default material (all factors at
    /// their defaults), appended once when first needed.
    uint32_t materialIndexFor(int gltfMaterial, const std::string& path) {
        if (gltfMaterial >= 0) {
            if (static_cast<size_t>(gltfMaterial) >= mModel.materials.size())
                fail(path, gltfMaterial, "; expected a material index < ", mModel.materials.size());
            return static_cast<uint32_t>(gltfMaterial);
        }
        if (mDefaultMaterialIndex < 0) {
            mDefaultMaterialIndex = static_cast<int>(mScene.materials.size());
            Material material;
            material.name = "default";
            mScene.materials.push_back(material);
        }
        return static_cast<uint32_t>(mDefaultMaterialIndex);
    }

    void addDefaultMaterialIfEmpty() {
        if (mScene.materials.empty()) materialIndexFor(-1, "");
    }

    // ---- Scene graph (§3.5) -------------------------------------------------------------------

    void importSceneGraph() {
        const std::vector<int> parents = findParents();
        // Every node is kept (indexed like the glTF's), so animation can re-evaluate world
        // transforms; nodes outside the imported scene keep identity transforms and move nothing.
        mScene.nodes.resize(mModel.nodes.size());
        for (size_t i = 0; i < mModel.nodes.size(); ++i) {
            mScene.nodes[i].name = mModel.nodes[i].name.empty() ? concat("nodes[", i, "]") : mModel.nodes[i].name;
            mScene.nodes[i].parent = parents[i] < 0 ? kNoNode : static_cast<uint32_t>(parents[i]);
        }
        struct Pending {
            int node;
            glm::dmat4 parentWorld;
        };
        std::vector<Pending> stack;
        const std::vector<std::pair<int, std::string>> roots = selectRootNodes(parents);
        for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.push_back({it->first, glm::dmat4(1.0)});

        // An explicit stack, not recursion: a hostile file may nest nodes deeply.
        std::vector<bool> visited(mModel.nodes.size(), false);
        while (!stack.empty()) {
            const Pending pending = stack.back();
            stack.pop_back();
            const std::string path = concat("nodes[", pending.node, "]");
            if (visited[pending.node]) fail(path, "reached twice; expected a node hierarchy without cycles (§3.5.3)");
            visited[pending.node] = true;

            const tinygltf::Node& node = mModel.nodes[pending.node];
            const glm::dmat4 world = pending.parentWorld * nodeLocalTransform(node, path);
            keepLocalTransform(node, mScene.nodes[pending.node]);
            importNodeContent(pending.node, world, path);
            for (auto child = node.children.rbegin(); child != node.children.rend(); ++child)
                stack.push_back({*child, world});
        }
    }

    /// §3.5.3: nodes form disjoint strict trees, so each node has at most one parent.
    std::vector<int> findParents() const {
        std::vector<int> parents(mModel.nodes.size(), -1);
        for (size_t i = 0; i < mModel.nodes.size(); ++i) {
            const std::vector<int>& children = mModel.nodes[i].children;
            for (size_t k = 0; k < children.size(); ++k) {
                const std::string path = concat("nodes[", i, "].children[", k, "]");
                const int child = children[k];
                if (child < 0 || static_cast<size_t>(child) >= mModel.nodes.size())
                    fail(path, child, "; expected a node index < ", mModel.nodes.size());
                if (static_cast<size_t>(child) == i) fail(path, "nodes[", i, "] is its own child; expected a tree (§3.5.3)");
                if (parents[child] >= 0)
                    fail(path, "nodes[", child, "] is already a child of nodes[", parents[child],
                         "]; expected at most one parent per node (§3.5.3)");
                parents[child] = static_cast<int>(i);
            }
        }
        // With one parent per node, a cycle is a loop of parent links; it has no root, so no
        // traversal reaches it and it must be looked for here. Walks stop at nodes known to
        // lead to a root, so every node is visited a bounded number of times.
        enum : uint8_t { kUnknown, kOnWalk, kReachesRoot };
        std::vector<uint8_t> state(parents.size(), kUnknown);
        for (size_t start = 0; start < parents.size(); ++start) {
            int node = static_cast<int>(start);
            while (node >= 0 && state[node] == kUnknown) {
                state[node] = kOnWalk;
                node = parents[node];
            }
            if (node >= 0 && state[node] == kOnWalk)
                fail(concat("nodes[", node, "]"), "is its own ancestor (through nodes[", parents[node],
                     "]); expected a tree (§3.5.3)");
            for (node = static_cast<int>(start); node >= 0 && state[node] == kOnWalk; node = parents[node])
                state[node] = kReachesRoot;
        }
        return parents;
    }

    /// §3.5.1: the scene named by `scene`; without it scenes[0]; without scenes, every root node.
    std::vector<std::pair<int, std::string>> selectRootNodes(const std::vector<int>& parents) const {
        std::vector<std::pair<int, std::string>> roots;
        int sceneIndex = mModel.defaultScene;
        if (sceneIndex >= 0 && mModel.scenes.empty())
            fail("scene", sceneIndex, "; the file has no scenes (no \"scenes\" array), so there is no scene to "
                 "select; expected \"scene\" only beside a non-empty \"scenes\" array (§3.5.1)");
        if (sceneIndex >= 0 && static_cast<size_t>(sceneIndex) >= mModel.scenes.size())
            fail("scene", sceneIndex, "; expected a scene index < ", mModel.scenes.size());
        if (sceneIndex < 0 && !mModel.scenes.empty()) sceneIndex = 0;

        if (sceneIndex < 0) {
            for (size_t i = 0; i < parents.size(); ++i)
                if (parents[i] < 0) roots.emplace_back(static_cast<int>(i), concat("nodes[", i, "]"));
            return roots;
        }
        const std::vector<int>& nodes = mModel.scenes[sceneIndex].nodes;
        for (size_t k = 0; k < nodes.size(); ++k) {
            const std::string path = concat("scenes[", sceneIndex, "].nodes[", k, "]");
            const int node = nodes[k];
            if (node < 0 || static_cast<size_t>(node) >= mModel.nodes.size())
                fail(path, node, "; expected a node index < ", mModel.nodes.size());
            if (parents[node] >= 0)
                fail(path, "nodes[", node, "] is a child of nodes[", parents[node], "]; expected a root node (§3.5.2)");
            roots.emplace_back(node, path);
        }
        return roots;
    }

    /// §3.5.2: either a column-major matrix or translation × rotation × scale.
    glm::dmat4 nodeLocalTransform(const tinygltf::Node& node, const std::string& path) const {
        if (!node.matrix.empty()) {
            if (node.matrix.size() != 16 || !allFinite(node.matrix))
                fail(path + ".matrix", formatNumbers(node.matrix), "; expected 16 finite numbers (column-major)");
            return glm::make_mat4(node.matrix.data());
        }
        glm::dmat4 transform(1.0);
        if (!node.translation.empty()) {
            if (node.translation.size() != 3 || !allFinite(node.translation))
                fail(path + ".translation", formatNumbers(node.translation), "; expected 3 finite numbers");
            transform = glm::translate(transform, glm::dvec3(node.translation[0], node.translation[1], node.translation[2]));
        }
        if (!node.rotation.empty()) {
            const std::vector<double>& r = node.rotation;
            if (r.size() != 4 || !allFinite(r))
                fail(path + ".rotation", formatNumbers(r), "; expected a finite unit quaternion [x, y, z, w]");
            glm::dquat q(r[3], r[0], r[1], r[2]); // glTF stores x, y, z, w
            const double length = glm::length(q);
            if (length < 1e-12) fail(path + ".rotation", formatNumbers(r), "; expected a unit quaternion, got length 0");
            transform *= glm::mat4_cast(q / length);
        }
        if (!node.scale.empty()) {
            if (node.scale.size() != 3 || !allFinite(node.scale))
                fail(path + ".scale", formatNumbers(node.scale), "; expected 3 finite numbers");
            transform = glm::scale(transform, glm::dvec3(node.scale[0], node.scale[1], node.scale[2]));
        }
        return transform;
    }

    /// The node's local transform as nodeLocalTransform() validated it, kept in SceneData.
    static void keepLocalTransform(const tinygltf::Node& node, SceneNode& kept) {
        if (!node.matrix.empty()) {
            kept.hasMatrix = true;
            kept.matrix = mat4(glm::make_mat4(node.matrix.data()));
            return;
        }
        if (!node.translation.empty()) kept.translation = vec3(node.translation[0], node.translation[1], node.translation[2]);
        if (!node.rotation.empty()) {
            const std::vector<double>& r = node.rotation;
            const glm::dquat q(r[3], r[0], r[1], r[2]);
            kept.rotation = quat(q / glm::length(q));
        }
        if (!node.scale.empty()) kept.scale = vec3(node.scale[0], node.scale[1], node.scale[2]);
    }

    void importNodeContent(int nodeIndex, const glm::dmat4& world, const std::string& path) {
        const tinygltf::Node& node = mModel.nodes[nodeIndex];
        if (node.skin >= 0)
            mFeatures.note("skins", "skins are not modelled; skinned meshes keep their bind pose", path + ".skin");
        if (!node.weights.empty())
            mFeatures.note("morphTargets", "morph targets are not modelled; the base geometry is used", path + ".weights");
        noteExtensions(node.extensions, path);
        if (node.mesh >= 0) importMeshInstances(nodeIndex, world, path);
        if (node.camera >= 0) importCamera(nodeIndex, world, path);
        if (node.extensions.count(kLightsPunctual)) importLight(nodeIndex, world, path);
    }

    // ---- Meshes (§3.7) ------------------------------------------------------------------------

    void importMeshInstances(int nodeIndex, const glm::dmat4& world, const std::string& nodePath) {
        const int meshIndex = mModel.nodes[nodeIndex].mesh;
        if (static_cast<size_t>(meshIndex) >= mModel.meshes.size())
            fail(nodePath + ".mesh", meshIndex, "; expected a mesh index < ", mModel.meshes.size());
        for (uint32_t sceneMesh : importMesh(meshIndex)) {
            MeshInstance instance;
            instance.meshIndex = sceneMesh;
            instance.nodeIndex = static_cast<uint32_t>(nodeIndex);
            instance.transform = mat4(world);
            mScene.instances.push_back(instance);
        }
    }

    /// A glTF mesh is read once however many nodes instance it; each of its triangle
    /// primitives becomes one SceneData mesh.
    const std::vector<uint32_t>& importMesh(int meshIndex) {
        auto [it, inserted] = mMeshesByGltfMesh.try_emplace(meshIndex);
        if (!inserted) return it->second;
        const tinygltf::Mesh& source = mModel.meshes[meshIndex];
        const std::string path = concat("meshes[", meshIndex, "]");
        noteExtensions(source.extensions, path);
        for (size_t p = 0; p < source.primitives.size(); ++p) {
            Mesh mesh;
            mesh.name = concat(source.name.empty() ? path : source.name, "[", p, "]");
            if (importPrimitive(source.primitives[p], concat(path, ".primitives[", p, "]"), mesh)) {
                it->second.push_back(static_cast<uint32_t>(mScene.meshes.size()));
                mScene.meshes.push_back(std::move(mesh));
            }
        }
        return it->second;
    }

    /// Returns false (after noting why) for a primitive that yields no triangles.
    bool importPrimitive(const tinygltf::Primitive& primitive, const std::string& path, Mesh& mesh) {
        const int mode = primitive.mode < 0 ? TINYGLTF_MODE_TRIANGLES : primitive.mode;
        if (mode < TINYGLTF_MODE_POINTS || mode > TINYGLTF_MODE_TRIANGLE_FAN)
            fail(path + ".mode", mode, "; expected a primitive mode in 0..6 (§3.7.2.1)");
        if (mode < TINYGLTF_MODE_TRIANGLES) {
            mFeatures.note(concat("mode", mode), concat("primitive mode ", primitiveModeName(mode), " is not modelled; skipped"),
                           path + ".mode");
            return false;
        }
        if (!primitive.targets.empty())
            mFeatures.note("morphTargets", "morph targets are not modelled; the base geometry is used", path + ".targets");
        noteExtensions(primitive.extensions, path);
        for (const auto& [semantic, accessor] : primitive.attributes)
            if (semantic.rfind("COLOR_", 0) == 0)
                mFeatures.note("vertexColors", "vertex colors are not modelled; ignored", path + ".attributes." + semantic);

        const auto positionIt = primitive.attributes.find("POSITION");
        if (positionIt == primitive.attributes.end()) {
            // §3.7.2.1: without positions a client should skip the primitive.
            mFeatures.note("noPosition", "primitives without POSITION are skipped", path + ".attributes");
            return false;
        }
        const std::string positionPath = path + ".attributes.POSITION";
        mesh.positions = readVec3Accessor(positionIt->second, positionPath);
        for (size_t i = 0; i < mesh.positions.size(); ++i)
            if (!isFinite(mesh.positions[i]))
                fail(positionPath, "element ", i, " of accessors[", positionIt->second, "] is (", mesh.positions[i].x, ", ",
                     mesh.positions[i].y, ", ", mesh.positions[i].z, "); expected finite positions");

        std::vector<uint32_t> vertexIndices;
        if (primitive.indices >= 0) {
            vertexIndices = readIndexAccessor(primitive.indices, path + ".indices");
            checkIndexRange(vertexIndices, mesh.positions.size(), primitive.indices, path + ".indices");
        } else {
            vertexIndices.resize(mesh.positions.size());
            for (size_t i = 0; i < vertexIndices.size(); ++i) vertexIndices[i] = static_cast<uint32_t>(i);
        }
        mesh.indices = triangleList(vertexIndices, mode, primitive.indices >= 0 ? path + ".indices" : positionPath);

        std::vector<bool> normalIsValid(mesh.positions.size(), false);
        const auto normalIt = primitive.attributes.find("NORMAL");
        if (normalIt != primitive.attributes.end()) {
            const std::string normalPath = path + ".attributes.NORMAL";
            mesh.normals = readVec3Accessor(normalIt->second, normalPath);
            if (mesh.normals.size() != mesh.positions.size())
                fail(normalPath, "accessors[", normalIt->second, "] has count ", mesh.normals.size(), "; expected ",
                     mesh.positions.size(), " (the POSITION count, §3.7.2.1)");
            for (size_t i = 0; i < mesh.normals.size(); ++i) {
                const float length = glm::length(mesh.normals[i]);
                normalIsValid[i] = isFinite(mesh.normals[i]) && std::isfinite(length) && length > 0.0f;
                if (normalIsValid[i]) mesh.normals[i] /= length;
            }
        } else {
            mesh.normals.assign(mesh.positions.size(), vec3(0.0f));
        }

        for (uint32_t set = 0; set < 2; ++set) readTexCoords(primitive, set, path, mesh);
        const Material* material = primitive.material >= 0 && static_cast<size_t>(primitive.material) < mScene.materials.size()
                                       ? &mScene.materials[primitive.material] : nullptr;
        const bool normalMapped = material && material->normalTexture.present();
        if (normalMapped) readTangents(primitive, path, mesh);

        dropDegenerateTriangles(mesh);
        recomputeInvalidNormals(mesh, normalIsValid);
        if (mesh.indices.empty()) {
            mFeatures.note("noTriangles", "primitives whose triangles are all degenerate are skipped", path);
            return false;
        }
        if (material) checkTexCoordsFor(*material, mesh, path);
        if (normalMapped && mesh.tangents.empty() && !mesh.texCoords[material->normalTexture.texCoord].empty())
            generateTangents(mesh, material->normalTexture.texCoord);
        mesh.materialIndex = materialIndexFor(primitive.material, path + ".material");
        return true;
    }

    /// TEXCOORD_n (§3.7.2.1): VEC2 of FLOAT or of normalized unsigned bytes or shorts.
    void readTexCoords(const tinygltf::Primitive& primitive, uint32_t set, const std::string& path, Mesh& mesh) {
        const auto it = primitive.attributes.find(concat("TEXCOORD_", set));
        if (it == primitive.attributes.end()) return;
        const std::string attributePath = concat(path, ".attributes.TEXCOORD_", set);
        const std::vector<float> uv = readFloatElements(
            it->second, attributePath,
            {TINYGLTF_TYPE_VEC2, {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT}});
        if (uv.size() != mesh.positions.size() * 2)
            fail(attributePath, "accessors[", it->second, "] has count ", uv.size() / 2, "; expected ", mesh.positions.size(),
                 " (the POSITION count, §3.7.2.1)");
        std::vector<vec2>& out = mesh.texCoords[set];
        out.resize(mesh.positions.size());
        for (size_t i = 0; i < out.size(); ++i) {
            out[i] = vec2(uv[2 * i], uv[2 * i + 1]);
            if (!std::isfinite(out[i].x) || !std::isfinite(out[i].y))
                fail(attributePath, "element ", i, " of accessors[", it->second, "] is (", out[i].x, ", ", out[i].y,
                     "); expected finite texture coordinates");
        }
    }

    /// TANGENT (§3.7.2.1): VEC4 of FLOAT, xyz unit length, w = ±1. A tangent that is not usable
    /// (zero, not finite) becomes zero: no normal mapping at that vertex.
    void readTangents(const tinygltf::Primitive& primitive, const std::string& path, Mesh& mesh) {
        const auto it = primitive.attributes.find("TANGENT");
        if (it == primitive.attributes.end()) return;
        const std::string attributePath = path + ".attributes.TANGENT";
        const std::vector<float> t = readFloatElements(it->second, attributePath, {TINYGLTF_TYPE_VEC4, {TINYGLTF_COMPONENT_TYPE_FLOAT}});
        if (t.size() != mesh.positions.size() * 4)
            fail(attributePath, "accessors[", it->second, "] has count ", t.size() / 4, "; expected ", mesh.positions.size(),
                 " (the POSITION count, §3.7.2.1)");
        mesh.tangents.resize(mesh.positions.size());
        for (size_t i = 0; i < mesh.tangents.size(); ++i) {
            const vec3 xyz(t[4 * i], t[4 * i + 1], t[4 * i + 2]);
            const float length = glm::length(xyz);
            const bool usable = isFinite(xyz) && std::isfinite(length) && length > 0.0f && std::isfinite(t[4 * i + 3]);
            mesh.tangents[i] = usable ? vec4(xyz / length, t[4 * i + 3] < 0.0f ? -1.0f : 1.0f) : vec4(0.0f);
        }
    }

    /// A texture whose TEXCOORD set the primitive lacks reads coordinate (0, 0) everywhere (and
    /// a normal texture is then not applied): said once per primitive and set.
    void checkTexCoordsFor(const Material& material, const Mesh& mesh, const std::string& path) {
        for (const TextureSlot* slot : {&material.baseColorTexture, &material.metallicRoughnessTexture, &material.emissiveTexture,
                                        &material.normalTexture})
            if (slot->present() && mesh.texCoords[slot->texCoord].empty())
                mFeatures.note(concat("missingTexCoord", slot->texCoord),
                               concat("a textured material on a primitive without TEXCOORD_", slot->texCoord,
                                      " reads texture coordinate (0, 0) (normal textures are not applied)"),
                               path + ".attributes");
    }

    void checkIndexRange(const std::vector<uint32_t>& indices, size_t vertexCount, int accessorIndex,
                         const std::string& path) const {
        for (size_t i = 0; i < indices.size(); ++i)
            if (indices[i] >= vertexCount)
                fail(path, "element ", i, " of accessors[", accessorIndex, "] is ", indices[i],
                     "; expected an index < ", vertexCount, " (the POSITION count)");
    }

    /// §3.7.2.1 defines strips and fans through triangle lists; they are converted so that
    /// everything downstream sees lists only.
    std::vector<uint32_t> triangleList(const std::vector<uint32_t>& v, int mode, const std::string& path) const {
        if (mode == TINYGLTF_MODE_TRIANGLES) {
            if (v.size() % 3 != 0) fail(path, "count ", v.size(), "; expected a multiple of 3 for TRIANGLES (§3.7.2.1)");
            return v;
        }
        if (v.size() < 3) fail(path, "count ", v.size(), "; expected at least 3 for ", primitiveModeName(mode));
        std::vector<uint32_t> list;
        list.reserve((v.size() - 2) * 3);
        for (size_t i = 0; i + 2 < v.size(); ++i) {
            if (mode == TINYGLTF_MODE_TRIANGLE_STRIP)
                list.insert(list.end(), {v[i], v[i + 1 + i % 2], v[i + 2 - i % 2]});
            else
                list.insert(list.end(), {v[i + 1], v[i + 2], v[0]});
        }
        return list;
    }

    /// A zero-area triangle has no normal and no surface for a ray to hit; it is dropped.
    /// The test is relative to the edge lengths (sine of the angle between two edges), so the
    /// same triangle is kept or dropped whatever the scene's scale.
    void dropDegenerateTriangles(Mesh& mesh) {
        constexpr float kMinSine = 1e-7f;
        std::vector<uint32_t> kept;
        kept.reserve(mesh.indices.size());
        for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
            const vec3& a = mesh.positions[mesh.indices[t]];
            const vec3 e0 = mesh.positions[mesh.indices[t + 1]] - a;
            const vec3 e1 = mesh.positions[mesh.indices[t + 2]] - a;
            const float crossLength = glm::length(glm::cross(e0, e1));
            if (crossLength <= kMinSine * glm::length(e0) * glm::length(e1)) {
                ++mScene.droppedDegenerateTriangles;
                continue;
            }
            kept.insert(kept.end(), mesh.indices.begin() + t, mesh.indices.begin() + t + 3);
        }
        mesh.indices = std::move(kept);
    }

    /// Missing or zero-length normals become the area-weighted average of the adjacent face
    /// normals (the unnormalized cross product already carries twice the area).
    void recomputeInvalidNormals(Mesh& mesh, const std::vector<bool>& normalIsValid) {
        const size_t invalidCount = std::count(normalIsValid.begin(), normalIsValid.end(), false);
        if (invalidCount == 0) return;
        std::vector<vec3> accumulated(mesh.positions.size(), vec3(0.0f));
        for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
            const uint32_t i0 = mesh.indices[t], i1 = mesh.indices[t + 1], i2 = mesh.indices[t + 2];
            const vec3 faceNormal = glm::cross(mesh.positions[i1] - mesh.positions[i0], mesh.positions[i2] - mesh.positions[i0]);
            for (uint32_t i : {i0, i1, i2}) accumulated[i] += faceNormal;
        }
        for (size_t i = 0; i < mesh.positions.size(); ++i) {
            if (normalIsValid[i]) continue;
            const float length = glm::length(accumulated[i]);
            // A vertex no triangle uses still gets a unit normal: SceneData promises unit length.
            mesh.normals[i] = length > 0.0f && std::isfinite(length) ? accumulated[i] / length : vec3(0.0f, 0.0f, 1.0f);
        }
        mScene.recomputedNormals += static_cast<uint32_t>(invalidCount);
    }

    // ---- Accessors (§3.6) ---------------------------------------------------------------------

    /// Checks the accessor at `accessorIndex` against what `refPath` needs and every byte range
    /// it implies (accessor → bufferView → buffer) and says where its elements are.
    AccessorLayout locateAccessor(int accessorIndex, const std::string& refPath, const AccessorExpectation& expected) const {
        if (accessorIndex < 0 || static_cast<size_t>(accessorIndex) >= mModel.accessors.size())
            fail(refPath, accessorIndex, "; expected an accessor index < ", mModel.accessors.size());
        const tinygltf::Accessor& accessor = mModel.accessors[accessorIndex];
        const std::string path = concat("accessors[", accessorIndex, "]");
        const std::string usedAs = concat(" (", path, " is ", refPath, ")");

        std::string allowed;
        for (int componentType : expected.componentTypes)
            allowed += concat(allowed.empty() ? "" : " or ", componentTypeName(componentType), " (", componentType, ")");
        if (accessor.type != expected.type)
            fail(path, "type ", accessorTypeName(accessor.type), "; expected ", accessorTypeName(expected.type), usedAs);
        if (std::find(expected.componentTypes.begin(), expected.componentTypes.end(), accessor.componentType) ==
            expected.componentTypes.end())
            fail(path, "componentType ", componentTypeName(accessor.componentType), " (", accessor.componentType,
                 "); expected ", allowed, usedAs);
        if (accessor.count == 0) fail(path, "count 0; expected at least 1 (§5.1)", usedAs);
        // Vertex and index numbers are stored as 32 bits downstream.
        if (accessor.count > std::numeric_limits<uint32_t>::max())
            fail(path, "count ", accessor.count, "; expected at most ", std::numeric_limits<uint32_t>::max(), usedAs);

        AccessorLayout layout;
        layout.count = accessor.count;
        layout.componentType = accessor.componentType;
        layout.elementSize = uint64_t(tinygltf::GetComponentSizeInBytes(accessor.componentType)) *
                             uint64_t(tinygltf::GetNumComponentsInType(accessor.type));
        layout.stride = layout.elementSize;
        if (accessor.bufferView < 0) {
            if (!accessor.sparse.isSparse && accessor.byteOffset != 0)
                fail(path, "byteOffset ", accessor.byteOffset, " without a bufferView; expected no byteOffset", usedAs);
            // §3.6.2.1: elements without a bufferView are zeros. They cost memory that no byte
            // of the file backs, so a few bytes of JSON could ask for tens of GiB: the zeros
            // of one import are bounded.
            uint64_t total = 0;
            if (!checkedAdd(mZeroFilledElements, layout.count, total) || total > kMaxZeroFilledElements)
                fail(path, "count ", layout.count, " with no bufferView (zero-filled) brings this file's zero-filled elements to ",
                     total, "; expected at most ", kMaxZeroFilledElements, usedAs);
            mZeroFilledElements = total;
            return layout;
        }
        const std::string viewPath = concat("bufferViews[", accessor.bufferView, "]");
        const uint8_t* viewData = bufferViewData(accessor.bufferView, path + ".bufferView", usedAs);
        const tinygltf::BufferView& view = mModel.bufferViews[accessor.bufferView];
        if (view.byteStride != 0) {
            if (view.byteStride < layout.elementSize)
                fail(viewPath, "byteStride ", view.byteStride, " is smaller than the ", layout.elementSize,
                     "-byte elements of ", path, "; expected byteStride >= the element size (§3.6.2.4)", usedAs);
            layout.stride = view.byteStride;
        }
        uint64_t end = 0;
        if (!checkedMulAdd(layout.stride, layout.count - 1, layout.elementSize, end) ||
            !checkedAdd(end, accessor.byteOffset, end) || end > view.byteLength)
            fail(path, "byteOffset ", accessor.byteOffset, " + byteStride ", layout.stride, " × (count ", layout.count,
                 " − 1) + element size ", layout.elementSize, " overruns ", viewPath, " (byteLength ", view.byteLength,
                 "); expected the accessor to fit in its bufferView (§3.6.2.4)", usedAs);
        layout.data = viewData + accessor.byteOffset;
        return layout;
    }

    /// Checks bufferView → buffer and returns the view's first byte.
    const uint8_t* bufferViewData(int viewIndex, const std::string& refPath, const std::string& usedAs) const {
        if (viewIndex < 0 || static_cast<size_t>(viewIndex) >= mModel.bufferViews.size())
            fail(refPath, viewIndex, "; expected a bufferView index < ", mModel.bufferViews.size(), usedAs);
        const tinygltf::BufferView& view = mModel.bufferViews[viewIndex];
        const std::string viewPath = concat("bufferViews[", viewIndex, "]");
        if (view.buffer < 0 || static_cast<size_t>(view.buffer) >= mModel.buffers.size())
            fail(viewPath + ".buffer", view.buffer, "; expected a buffer index < ", mModel.buffers.size(), usedAs);
        const tinygltf::Buffer& buffer = mModel.buffers[view.buffer];
        uint64_t end = 0;
        if (!checkedAdd(view.byteOffset, view.byteLength, end) || end > buffer.data.size())
            fail(viewPath, "byteOffset ", view.byteOffset, " + byteLength ", view.byteLength, " overruns buffers[",
                 view.buffer, "] (", buffer.data.size(), " bytes); expected the bufferView to fit in its buffer", usedAs);
        return buffer.data.data() + view.byteOffset;
    }

    /// §3.6.2.3: a sparse accessor replaces `sparse.count` elements of its dense (or zero)
    /// base; `write(elementIndex, bytes)` receives each replacement.
    template <typename Write>
    void applySparse(int accessorIndex, const AccessorLayout& layout, const std::string& usedAs, Write write) const {
        const tinygltf::Accessor& accessor = mModel.accessors[accessorIndex];
        if (!accessor.sparse.isSparse) return;
        const auto& sparse = accessor.sparse;
        const std::string path = concat("accessors[", accessorIndex, "].sparse");
        if (sparse.count < 1 || static_cast<uint64_t>(sparse.count) > layout.count)
            fail(path + ".count", sparse.count, "; expected 1..", layout.count, " (the accessor count)", usedAs);
        if (!isIndexComponentType(sparse.indices.componentType))
            fail(path + ".indices.componentType", sparse.indices.componentType,
                 "; expected UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT", usedAs);
        const uint64_t indexSize = tinygltf::GetComponentSizeInBytes(sparse.indices.componentType);
        const uint8_t* indices = sparseRange(sparse.indices.bufferView, sparse.indices.byteOffset, indexSize,
                                             sparse.count, path + ".indices", usedAs);
        const uint8_t* values = sparseRange(sparse.values.bufferView, sparse.values.byteOffset, layout.elementSize,
                                            sparse.count, path + ".values", usedAs);
        int64_t previous = -1;
        for (int64_t i = 0; i < sparse.count; ++i) {
            const uint32_t target = readIndexComponent(indices + i * indexSize, sparse.indices.componentType);
            if (target >= layout.count || static_cast<int64_t>(target) <= previous)
                fail(path + ".indices", "element ", i, " is ", target, "; expected strictly increasing indices < ",
                     layout.count, " (§3.6.2.3)", usedAs);
            previous = target;
            write(target, values + i * layout.elementSize);
        }
    }

    const uint8_t* sparseRange(int viewIndex, int64_t byteOffset, uint64_t elementSize, int64_t count,
                               const std::string& path, const std::string& usedAs) const {
        const uint8_t* data = bufferViewData(viewIndex, path + ".bufferView", usedAs);
        uint64_t end = 0;
        if (byteOffset < 0 || !checkedMulAdd(elementSize, uint64_t(count), uint64_t(byteOffset), end) ||
            end > mModel.bufferViews[viewIndex].byteLength)
            fail(path, "byteOffset ", byteOffset, " + ", count, " × ", elementSize, " bytes overruns bufferViews[",
                 viewIndex, "] (byteLength ", mModel.bufferViews[viewIndex].byteLength,
                 "); expected the sparse data to fit in its bufferView", usedAs);
        return data + byteOffset;
    }

    /// POSITION and NORMAL: VEC3 of FLOAT (§3.7.2.1, the core spec allows nothing else).
    std::vector<vec3> readVec3Accessor(int accessorIndex, const std::string& refPath) const {
        const AccessorLayout layout =
            locateAccessor(accessorIndex, refPath, {TINYGLTF_TYPE_VEC3, {TINYGLTF_COMPONENT_TYPE_FLOAT}});
        std::vector<vec3> values(layout.count, vec3(0.0f));
        if (layout.data)
            for (uint64_t i = 0; i < layout.count; ++i) std::memcpy(&values[i], layout.data + i * layout.stride, sizeof(vec3));
        applySparse(accessorIndex, layout, concat(" (accessors[", accessorIndex, "] is ", refPath, ")"),
                    [&](uint64_t i, const uint8_t* bytes) { std::memcpy(&values[i], bytes, sizeof(vec3)); });
        return values;
    }

    /// Indices: SCALAR of unsigned byte, short or int (§3.7.2.1).
    std::vector<uint32_t> readIndexAccessor(int accessorIndex, const std::string& refPath) const {
        const AccessorLayout layout = locateAccessor(
            accessorIndex, refPath,
            {TINYGLTF_TYPE_SCALAR,
             {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT}});
        std::vector<uint32_t> values(layout.count, 0u);
        if (layout.data)
            for (uint64_t i = 0; i < layout.count; ++i)
                values[i] = readIndexComponent(layout.data + i * layout.stride, layout.componentType);
        applySparse(accessorIndex, layout, concat(" (accessors[", accessorIndex, "] is ", refPath, ")"),
                    [&](uint64_t i, const uint8_t* bytes) { values[i] = readIndexComponent(bytes, layout.componentType); });
        return values;
    }

    // ---- Animations (§3.11) -------------------------------------------------------------------

    void importAnimations() {
        for (size_t a = 0; a < mModel.animations.size(); ++a) {
            Animation animation = importAnimation(a);
            if (!animation.channels.empty()) mScene.animations.push_back(std::move(animation));
        }
    }

    Animation importAnimation(size_t animationIndex) {
        const tinygltf::Animation& source = mModel.animations[animationIndex];
        const std::string path = concat("animations[", animationIndex, "]");
        Animation animation;
        animation.name = source.name.empty() ? path : source.name;
        // The animation schema requires at least one channel and one sampler.
        if (source.channels.empty()) fail(path + ".channels", "empty; expected at least one channel (§3.11)");
        if (source.samplers.empty()) fail(path + ".samplers", "empty; expected at least one sampler (§3.11)");
        std::map<std::pair<int, std::string>, size_t> channelByTarget;
        for (size_t c = 0; c < source.channels.size(); ++c) {
            const tinygltf::AnimationChannel& channel = source.channels[c];
            const std::string channelPath = concat(path, ".channels[", c, "]");
            if (channel.sampler < 0 || static_cast<size_t>(channel.sampler) >= source.samplers.size())
                fail(channelPath + ".sampler", channel.sampler, "; expected a sampler index < ", source.samplers.size(),
                     " (", path, ".samplers)");
            if (channel.target_node < 0) {
                // §3.11: without target.node an extension names what is animated.
                mFeatures.note("animationNoNode", "animation channels without target.node are not modelled; ignored",
                               channelPath + ".target");
                continue;
            }
            if (static_cast<size_t>(channel.target_node) >= mModel.nodes.size())
                fail(channelPath + ".target.node", channel.target_node, "; expected a node index < ", mModel.nodes.size());
            AnimationPath targetPath;
            if (channel.target_path == "translation") targetPath = AnimationPath::Translation;
            else if (channel.target_path == "rotation") targetPath = AnimationPath::Rotation;
            else if (channel.target_path == "scale") targetPath = AnimationPath::Scale;
            else if (channel.target_path == "weights") {
                mFeatures.note("morphTargets", "morph targets are not modelled; the base geometry is used",
                               channelPath + ".target.path");
                continue;
            } else {
                mFeatures.note("animationPath:" + channel.target_path,
                               concat("animation target path '", channel.target_path, "' is not modelled; ignored"),
                               channelPath + ".target.path");
                continue;
            }
            if (!mModel.nodes[channel.target_node].matrix.empty())
                fail(channelPath + ".target.node", "nodes[", channel.target_node,
                     "] has a matrix; expected an animated node to use translation/rotation/scale (§3.11)");
            const auto [previous, isNew] = channelByTarget.emplace(std::make_pair(channel.target_node, channel.target_path), c);
            if (!isNew)
                fail(channelPath + ".target", "nodes[", channel.target_node, "].", channel.target_path, " is already animated by ",
                     path, ".channels[", previous->second, "]; expected each node and path at most once per animation (§3.11)");
            AnimationChannel imported = importSampler(animationIndex, channel.sampler, targetPath);
            imported.nodeIndex = static_cast<uint32_t>(channel.target_node);
            animation.channels.push_back(std::move(imported));
        }
        return animation;
    }

    /// Reads the keyframes of `animations[a].samplers[s]` as `path` needs them.
    AnimationChannel importSampler(size_t animationIndex, int samplerIndex, AnimationPath path) {
        const tinygltf::AnimationSampler& sampler = mModel.animations[animationIndex].samplers[samplerIndex];
        const std::string samplerPath = concat("animations[", animationIndex, "].samplers[", samplerIndex, "]");
        AnimationChannel channel;
        channel.path = path;
        bool cubicSpline = false;
        if (sampler.interpolation == "LINEAR") channel.interpolation = AnimationInterpolation::Linear;
        else if (sampler.interpolation == "STEP") channel.interpolation = AnimationInterpolation::Step;
        else if (sampler.interpolation == "CUBICSPLINE") {
            cubicSpline = true;
            channel.interpolation = AnimationInterpolation::Linear;
            mFeatures.note("cubicSpline",
                           "CUBICSPLINE interpolation is not modelled; its keyframe values are interpolated linearly "
                           "(the tangents are ignored)",
                           samplerPath + ".interpolation");
        } else {
            fail(samplerPath + ".interpolation", "'", sampler.interpolation, "'; expected LINEAR, STEP or CUBICSPLINE");
        }

        // §3.11: input is a SCALAR float accessor of times in seconds, time[0] >= 0, strictly increasing.
        const std::string inputPath = samplerPath + ".input";
        const std::vector<float> times =
            readFloatElements(sampler.input, inputPath, {TINYGLTF_TYPE_SCALAR, {TINYGLTF_COMPONENT_TYPE_FLOAT}});
        for (size_t k = 0; k < times.size(); ++k) {
            if (!std::isfinite(times[k]) || times[k] < 0.0f)
                fail(inputPath, "element ", k, " of accessors[", sampler.input, "] is ", times[k],
                     "; expected finite times >= 0 seconds (§3.11)");
            if (k > 0 && !(times[k] > times[k - 1]))
                fail(inputPath, "element ", k, " of accessors[", sampler.input, "] is ", times[k], ", not after element ",
                     k - 1, " (", times[k - 1], "); expected strictly increasing times (§3.11)");
        }

        // §3.11, "Animation Samplers" table: translation and scale are VEC3 float; rotation is
        // VEC4 float or a normalized signed/unsigned byte or short.
        const std::string outputPath = samplerPath + ".output";
        const bool rotation = path == AnimationPath::Rotation;
        const AccessorExpectation expected =
            rotation ? AccessorExpectation{TINYGLTF_TYPE_VEC4,
                                           {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE,
                                            TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_SHORT,
                                            TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT}}
                     : AccessorExpectation{TINYGLTF_TYPE_VEC3, {TINYGLTF_COMPONENT_TYPE_FLOAT}};
        const std::vector<float> components = readFloatElements(sampler.output, outputPath, expected);
        const size_t width = rotation ? 4 : 3;
        const size_t count = components.size() / width;
        // CUBICSPLINE stores in-tangent, value, out-tangent per keyframe (§3.11).
        const size_t perKey = cubicSpline ? 3 : 1;
        if (count != perKey * times.size())
            fail(outputPath, "accessors[", sampler.output, "] has count ", count, "; expected ", perKey * times.size(), " (",
                 cubicSpline ? "3 × " : "", "the count ", times.size(), " of the input accessors[", sampler.input,
                 "], §3.11)");
        channel.times = times;
        channel.values.reserve(times.size());
        for (size_t k = 0; k < times.size(); ++k) {
            const size_t element = k * perKey + (cubicSpline ? 1 : 0);
            const float* c = components.data() + element * width;
            vec4 value(c[0], c[1], c[2], rotation ? c[3] : 0.0f);
            if (!std::isfinite(value.x) || !std::isfinite(value.y) || !std::isfinite(value.z) || !std::isfinite(value.w))
                fail(outputPath, "element ", element, " of accessors[", sampler.output, "] is not finite; expected finite ",
                     rotation ? "quaternions" : "vectors");
            if (rotation) {
                const float length = glm::length(value);
                if (!(length > 1e-6f))
                    fail(outputPath, "element ", element, " of accessors[", sampler.output, "] has length ", length,
                         "; expected a unit quaternion [x, y, z, w]");
                value /= length; // quantized and hand-written quaternions are only nearly unit length
            }
            channel.values.push_back(value);
        }
        return channel;
    }

    /// §3.11: normalized integers map to [-1, 1] (signed, max(c / (2^(n-1) - 1), -1)) or
    /// [0, 1] (unsigned, c / (2^n - 1)).
    static float readFloatComponent(const uint8_t* bytes, int componentType) {
        switch (componentType) {
        case TINYGLTF_COMPONENT_TYPE_BYTE: {
            int8_t value;
            std::memcpy(&value, bytes, 1);
            return std::max(value / 127.0f, -1.0f);
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return bytes[0] / 255.0f;
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
            int16_t value;
            std::memcpy(&value, bytes, 2);
            return std::max(value / 32767.0f, -1.0f);
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            uint16_t value;
            std::memcpy(&value, bytes, 2);
            return value / 65535.0f;
        }
        default: {
            float value;
            std::memcpy(&value, bytes, 4);
            return value;
        }
        }
    }

    /// Every component of every element of an accessor as float (with its stride, sparse
    /// substitution and, for integer types, normalization, which must be declared).
    std::vector<float> readFloatElements(int accessorIndex, const std::string& refPath,
                                         const AccessorExpectation& expected) const {
        const AccessorLayout layout = locateAccessor(accessorIndex, refPath, expected);
        const tinygltf::Accessor& accessor = mModel.accessors[accessorIndex];
        const std::string usedAs = concat(" (accessors[", accessorIndex, "] is ", refPath, ")");
        if (layout.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT && !accessor.normalized)
            fail(concat("accessors[", accessorIndex, "].normalized"), "false with componentType ",
                 componentTypeName(layout.componentType), "; expected normalized: true for integer components here (§3.7.2.1, §3.11)",
                 usedAs);
        const size_t width = static_cast<size_t>(tinygltf::GetNumComponentsInType(accessor.type));
        const size_t componentSize = static_cast<size_t>(tinygltf::GetComponentSizeInBytes(layout.componentType));
        std::vector<float> values(layout.count * width, 0.0f);
        auto readElement = [&](uint64_t i, const uint8_t* bytes) {
            for (size_t c = 0; c < width; ++c)
                values[i * width + c] = readFloatComponent(bytes + c * componentSize, layout.componentType);
        };
        if (layout.data)
            for (uint64_t i = 0; i < layout.count; ++i) readElement(i, layout.data + i * layout.stride);
        applySparse(accessorIndex, layout, usedAs, readElement);
        return values;
    }

    // ---- Lights (KHR_lights_punctual) ---------------------------------------------------------

    void importLight(int nodeIndex, const glm::dmat4& world, const std::string& nodePath) {
        const std::string refPath = concat(nodePath, ".extensions.", kLightsPunctual, ".light");
        const tinygltf::Value& extension = mModel.nodes[nodeIndex].extensions.at(kLightsPunctual);
        if (!extension.IsObject() || !extension.Has("light") || !extension.Get("light").IsInt())
            fail(refPath, "missing or not an integer; expected a light index");
        const int lightIndex = extension.Get("light").GetNumberAsInt();
        if (lightIndex < 0 || static_cast<size_t>(lightIndex) >= mModel.lights.size())
            fail(refPath, lightIndex, "; expected a light index < ", mModel.lights.size(), " (extensions.",
                 kLightsPunctual, ".lights)");
        const tinygltf::Light& source = mModel.lights[lightIndex];
        const std::string path = concat("extensions.", kLightsPunctual, ".lights[", lightIndex, "]");

        PunctualLight light;
        light.name = source.name.empty() ? path : source.name;
        light.nodeIndex = static_cast<uint32_t>(nodeIndex);
        if (source.type == "point") light.type = LightType::Point;
        else if (source.type == "spot") light.type = LightType::Spot;
        else if (source.type == "directional") light.type = LightType::Directional;
        else fail(path + ".type", "'", source.type, "'; expected point, spot or directional");

        if (!source.color.empty()) {
            if (source.color.size() != 3 || !allFinite(source.color) ||
                std::any_of(source.color.begin(), source.color.end(), [](double v) { return v < 0; }))
                fail(path + ".color", formatNumbers(source.color), "; expected 3 finite numbers >= 0");
            light.color = vec3(source.color[0], source.color[1], source.color[2]);
        }
        if (!std::isfinite(source.intensity) || source.intensity < 0)
            fail(path + ".intensity", source.intensity, "; expected a finite number >= 0");
        light.intensity = static_cast<float>(source.intensity);
        if (!std::isfinite(source.range) || source.range < 0)
            fail(path + ".range", source.range, "; expected a finite number > 0, or none for infinite");
        light.range = static_cast<float>(source.range);
        if (light.type == LightType::Spot) {
            const double inner = source.spot.innerConeAngle, outer = source.spot.outerConeAngle;
            if (!(inner >= 0 && inner < outer && outer <= glm::half_pi<double>()))
                fail(path + ".spot", "innerConeAngle ", inner, ", outerConeAngle ", outer,
                     "; expected 0 <= innerConeAngle < outerConeAngle <= π/2");
            light.innerConeAngle = static_cast<float>(inner);
            light.outerConeAngle = static_cast<float>(outer);
        }

        light.position = vec3(world[3]);
        const glm::dvec3 direction = glm::dmat3(world) * glm::dvec3(0.0, 0.0, -1.0); // the light's -Z
        const double length = glm::length(direction);
        if (length > 1e-12) light.direction = vec3(direction / length);
        else if (light.type != LightType::Point)
            fail(nodePath, "its world transform collapses the light's -Z axis; expected a non-zero scale");
        mScene.lights.push_back(light);
    }

    // ---- Cameras (§3.10) ----------------------------------------------------------------------

    void importCamera(int nodeIndex, const glm::dmat4& world, const std::string& nodePath) {
        const int cameraIndex = mModel.nodes[nodeIndex].camera;
        if (static_cast<size_t>(cameraIndex) >= mModel.cameras.size())
            fail(nodePath + ".camera", cameraIndex, "; expected a camera index < ", mModel.cameras.size());
        const tinygltf::Camera& source = mModel.cameras[cameraIndex];
        const std::string path = concat("cameras[", cameraIndex, "]");
        if (source.type != "perspective") {
            mFeatures.note("orthographic", "only perspective cameras are modelled; others are ignored", path + ".type");
            return;
        }
        const tinygltf::PerspectiveCamera& perspective = source.perspective;
        if (!(perspective.yfov > 0 && perspective.yfov < glm::pi<double>()))
            fail(path + ".perspective.yfov", perspective.yfov, "; expected radians in (0, π)");
        if (!(perspective.znear > 0 && std::isfinite(perspective.znear)))
            fail(path + ".perspective.znear", perspective.znear, "; expected a finite number > 0");
        if (perspective.zfar != 0 && !(perspective.zfar > perspective.znear && std::isfinite(perspective.zfar)))
            fail(path + ".perspective.zfar", perspective.zfar, "; expected a finite number > znear (",
                 perspective.znear, "), or none for infinite");

        // §3.10.1: the camera looks down its local -Z with +Y up.
        const glm::dvec3 forward = glm::dmat3(world) * glm::dvec3(0.0, 0.0, -1.0);
        const glm::dvec3 up = glm::dmat3(world) * glm::dvec3(0.0, 1.0, 0.0);
        if (glm::length(forward) < 1e-12 || glm::length(up) < 1e-12 ||
            glm::length(glm::cross(forward, up)) < 1e-12 * glm::length(forward) * glm::length(up))
            fail(nodePath, "its world transform collapses the camera's axes; expected a non-degenerate transform");

        Camera camera;
        camera.name = source.name.empty() ? path : source.name;
        camera.nodeIndex = static_cast<uint32_t>(nodeIndex);
        camera.position = vec3(world[3]);
        camera.target = vec3(glm::dvec3(world[3]) + glm::normalize(forward));
        camera.up = vec3(glm::normalize(up));
        camera.verticalFovRadians = static_cast<float>(perspective.yfov);
        camera.nearZ = static_cast<float>(perspective.znear);
        camera.farZ = static_cast<float>(perspective.zfar); // 0 (infinite) is resolved in finishCameras()
        mScene.cameras.push_back(camera);
    }

    struct Bounds {
        vec3 lower{std::numeric_limits<float>::max()};
        vec3 upper{-std::numeric_limits<float>::max()};
        bool empty() const { return lower.x > upper.x; }
        vec3 center() const { return empty() ? vec3(0.0f) : 0.5f * (lower + upper); }
        float radius() const { return empty() ? 1.0f : std::max(0.5f * glm::length(upper - lower), 1e-6f); }
    };

    Bounds worldBounds() const {
        Bounds bounds;
        for (const MeshInstance& instance : mScene.instances)
            for (const vec3& p : mScene.meshes[instance.meshIndex].positions) {
                const vec3 world = vec3(instance.transform * vec4(p, 1.0f));
                bounds.lower = glm::min(bounds.lower, world);
                bounds.upper = glm::max(bounds.upper, world);
            }
        return bounds;
    }

    /// Without a camera, one looks down -Z at the bounds so their bounding sphere fits the
    /// vertical field of view; an infinite zfar becomes a finite one past the far side of the
    /// scene. Both depend only on the bounds, so a scaled scene gets a scaled camera.
    void finishCameras() {
        const Bounds bounds = worldBounds();
        const vec3 center = bounds.center();
        const float radius = bounds.radius();
        if (mScene.cameras.empty()) {
            Camera camera;
            camera.name = "default";
            const float distance = radius / std::sin(0.5f * camera.verticalFovRadians);
            camera.position = center + vec3(0.0f, 0.0f, distance);
            camera.target = center;
            camera.up = vec3(0.0f, 1.0f, 0.0f);
            camera.nearZ = 1e-3f * distance;
            camera.farZ = 2.0f * (distance + radius);
            mScene.cameras.push_back(camera);
            return;
        }
        for (Camera& camera : mScene.cameras)
            if (camera.farZ == 0.0f)
                camera.farZ = std::max(2.0f * (glm::length(camera.position - center) + radius), 2.0f * camera.nearZ);
    }

    std::string mPath;
    std::string mBaseDir;
    const std::vector<uint8_t>* mBytes; ///< the input when it is not read from mPath
    bool mUpgradedFromGltf1 = false;    ///< the file is glTF 1.0: JSON paths are those of its 2.0 form
    ImportOptions mOptions;
    tinygltf::Model mModel;
    SceneData mScene;
    UnmodelledFeatures mFeatures;
    std::map<int, std::vector<uint32_t>> mMeshesByGltfMesh;
    int mDefaultMaterialIndex = -1;
    std::map<int, uint32_t> mTextureIndex; ///< glTF texture → SceneData::textures
    std::map<int, uint32_t> mImageIndex;   ///< glTF image → SceneData::images
    /// Elements of accessors without a bufferView read so far; mutable because the accessor
    /// readers are otherwise pure queries of the model.
    mutable uint64_t mZeroFilledElements = 0;
    static constexpr uint64_t kMaxZeroFilledElements = uint64_t(1) << 24;
};

} // namespace

SceneData importScene(const std::string& path, const ImportOptions& options) {
    SceneData scene = GltfImporter(path, std::filesystem::path(path).parent_path().string(), nullptr, options).run();
    if (!options.cameraName.empty()) scene.activeCamera = findCamera(scene, options.cameraName);
    return scene;
}

SceneData importScene(const std::string& path) { return importScene(path, ImportOptions{}); }

SceneData importSceneFromMemory(const std::vector<uint8_t>& bytes, const std::string& virtualName,
                                const std::string& baseDir, const ImportOptions& options) {
    return GltfImporter(virtualName, baseDir, &bytes, options).run();
}

} // namespace viscache
