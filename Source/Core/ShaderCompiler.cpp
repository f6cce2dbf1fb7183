#include "Core/ShaderCompiler.h"
#include "Core/Error.h"
#include "Core/Log.h"
#include <glslang/Public/ResourceLimits.h>
#include <glslang/Public/ShaderLang.h>
#include <glslang/SPIRV/GlslangToSpv.h>
#include <nlohmann/json.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <regex>
#include <sstream>
#include <unistd.h>

namespace fs = std::filesystem;

namespace viscache {

const ProgramReflection::Binding* ProgramReflection::findBinding(const std::string& name) const {
    for (auto& b : bindings)
        if (b.name == name) return &b;
    return nullptr;
}

const ProgramReflection::UniformMember* ProgramReflection::findUniform(const std::string& name) const {
    for (auto& u : uniforms)
        if (u.name == name) return &u;
    return nullptr;
}

namespace {

// Bump when the compile options or the reflection format change, so old cache entries die.
constexpr const char* kCacheVersion = "viscache-spirv-4";

std::once_flag gGlslangInit;

bool readFile(const fs::path& path, std::string& out) {
    std::ifstream f(path, std::ios::binary);
    if (!f) return false;
    std::ostringstream ss;
    ss << f.rdbuf();
    out = ss.str();
    return true;
}

uint64_t fnv1a64(const std::string& text, uint64_t h = 1469598103934665603ull) {
    for (unsigned char c : text) {
        h ^= c;
        h *= 1099511628211ull;
    }
    return h;
}

/// Resolves `#include "X"` first relative to the including file, then against the shader root,
/// and keeps every file's text so errors can quote the offending line. An include whose name is
/// one of the program's defines opens the file that define's value names (relative to the shader
/// root): GLSL does not expand macros in #include, and this lets a pass choose a file, e.g. the
/// visibility rule ReSTIRDI's final shading includes as "RESTIRDI_VISIBILITY_RULE_FILE".
class FileIncluder : public glslang::TShader::Includer {
public:
    FileIncluder(fs::path root, const DefineList& defines) : mRoot(std::move(root)), mDefines(defines) {}

    IncludeResult* includeLocal(const char* headerName, const char* includerName, size_t depth) override {
        if (auto named = mDefines.find(headerName); named != mDefines.end()) return tryOpen(fs::path(named->second).lexically_normal());
        fs::path includer = fs::path(includerName).parent_path();
        for (const fs::path& candidate : {includer / headerName, fs::path(headerName)}) {
            if (IncludeResult* r = tryOpen(candidate.lexically_normal())) return r;
        }
        return nullptr;
    }
    IncludeResult* includeSystem(const char* headerName, const char* includerName, size_t depth) override {
        return tryOpen(fs::path(headerName).lexically_normal());
    }
    void releaseInclude(IncludeResult* result) override {
        if (!result) return;
        delete static_cast<std::string*>(result->userData);
        delete result;
    }

    const std::map<std::string, std::string>& files() const { return mFiles; }
    void addFile(const std::string& name, const std::string& text) { mFiles[name] = text; }

private:
    IncludeResult* tryOpen(const fs::path& relative) {
        std::string text;
        if (!readFile(mRoot / relative, text)) return nullptr;
        std::string name = relative.generic_string();
        mFiles[name] = text;
        auto* storage = new std::string(std::move(text));
        return new IncludeResult(name, storage->data(), storage->size(), storage);
    }
    fs::path mRoot;
    const DefineList& mDefines;
    std::map<std::string, std::string> mFiles;
};

/// Rewrites glslang's "ERROR: file:line: message" lines as "path:line: error: message" and
/// quotes the source line beneath each.
std::string formatLog(const std::string& log, const FileIncluder& includer, const std::string& root) {
    static const std::regex kLine(R"(^(ERROR|WARNING): ([^:]+):(\d+): (.*)$)");
    std::istringstream in(log);
    std::ostringstream out;
    std::string line;
    while (std::getline(in, line)) {
        std::smatch m;
        if (!std::regex_match(line, m, kLine)) {
            if (!line.empty() && line.find("compilation terminated") == std::string::npos &&
                line.find("compilation errors") == std::string::npos)
                out << line << "\n";
            continue;
        }
        std::string file = m[2], severity = m[1] == "ERROR" ? "error" : "warning";
        int lineNo = std::stoi(m[3]);
        out << (root.empty() ? "" : root + "/") << file << ":" << lineNo << ": " << severity << ": " << m[4].str() << "\n";
        auto it = includer.files().find(file);
        if (it != includer.files().end()) {
            std::istringstream src(it->second);
            std::string srcLine;
            for (int i = 1; std::getline(src, srcLine); ++i)
                if (i == lineNo) { out << "    " << srcLine << "\n"; break; }
        }
    }
    return out.str();
}

VkDescriptorType descriptorTypeOf(const glslang::TType* type) {
    if (!type) return VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    if (type->getBasicType() == glslang::EbtAccStruct) return VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR;
    if (type->getBasicType() == glslang::EbtSampler) {
        const glslang::TSampler& s = type->getSampler();
        if (s.isImage()) return VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
        if (s.isCombined()) return VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
        return VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE;
    }
    return VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
}

nlohmann::json reflectionToJson(const ProgramReflection& r) {
    nlohmann::json j;
    for (auto& b : r.bindings) j["bindings"].push_back({b.name, b.binding, int(b.type), b.count});
    for (auto& u : r.uniforms) j["uniforms"].push_back({u.name, u.offset, u.size});
    j["uniformBlockBinding"] = r.uniformBlockBinding;
    j["uniformBlockSize"] = r.uniformBlockSize;
    j["workgroupSize"] = {r.workgroupSize[0], r.workgroupSize[1], r.workgroupSize[2]};
    return j;
}

ProgramReflection reflectionFromJson(const nlohmann::json& j) {
    ProgramReflection r;
    if (j.contains("bindings"))
        for (auto& b : j["bindings"])
            r.bindings.push_back({b[0].get<std::string>(), b[1].get<uint32_t>(), VkDescriptorType(b[2].get<int>()), b.at(3).get<uint32_t>()});
    if (j.contains("uniforms"))
        for (auto& u : j["uniforms"]) r.uniforms.push_back({u[0].get<std::string>(), u[1].get<uint32_t>(), u[2].get<uint32_t>()});
    r.uniformBlockBinding = j.at("uniformBlockBinding");
    r.uniformBlockSize = j.at("uniformBlockSize");
    for (int i = 0; i < 3; ++i) r.workgroupSize[i] = j.at("workgroupSize")[i];
    return r;
}

/// Byte size of a std140 uniform member from its GL type enum (scalars, vectors, matrices).
uint32_t uniformSize(int glType, const glslang::TType* type) {
    if (!type) return 0;
    uint32_t scalar = (type->getBasicType() == glslang::EbtDouble || type->getBasicType() == glslang::EbtInt64 ||
                       type->getBasicType() == glslang::EbtUint64) ? 8 : 4;
    uint32_t count = 1;
    if (type->isMatrix()) count = type->getMatrixCols() * 4; // std140 pads columns to vec4
    else if (type->isVector()) count = type->getVectorSize();
    if (type->isArray() && type->getArraySizes()->getNumDims() > 0) {
        // Arrays of scalars/vectors in std140 have a 16-byte stride per element.
        uint32_t n = type->getOuterArraySize();
        return n * 16 * (type->isMatrix() ? type->getMatrixCols() : 1);
    }
    if (type->isMatrix()) return type->getMatrixCols() * 16;
    return scalar * count;
}

/// The reflection of a linked program: workgroup size, storage and uniform blocks, the uniform
/// block's members and the opaque bindings (samplers, images, acceleration structures).
ProgramReflection reflectProgram(glslang::TProgram& program, const std::string& virtualName) {
    ProgramReflection r;
    for (int i = 0; i < 3; ++i) r.workgroupSize[i] = program.getLocalSize(i);
    for (int i = 0; i < program.getNumBufferBlocks(); ++i) {
        const auto& b = program.getBufferBlock(i);
        r.bindings.push_back({b.name, uint32_t(b.getBinding()), VK_DESCRIPTOR_TYPE_STORAGE_BUFFER});
    }
    int uniformBlockIndex = -1;
    for (int i = 0; i < program.getNumUniformBlocks(); ++i) {
        const auto& b = program.getUniformBlock(i);
        if (uniformBlockIndex >= 0)
            throwError(virtualName, ": more than one uniform block (", r.uniforms.empty() ? "" : "", b.name,
                       "); put all uniforms of a program in one std140 block");
        uniformBlockIndex = i;
        r.uniformBlockBinding = b.getBinding();
        r.uniformBlockSize = uint32_t(b.size);
        r.bindings.push_back({b.name, uint32_t(b.getBinding()), VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER});
    }
    for (int i = 0; i < program.getNumUniformVariables(); ++i) {
        const auto& u = program.getUniform(i);
        const glslang::TType* type = u.getType();
        if (u.index >= 0) { // a member of the uniform block
            r.uniforms.push_back({u.name, uint32_t(u.offset), uniformSize(u.glDefineType, type)});
        } else if (u.getBinding() >= 0) {
            // An array of samplers is one binding of as many descriptors; its reflected name
            // may carry the first element's "[0]".
            std::string name = u.name;
            if (name.size() > 3 && name.compare(name.size() - 3, 3, "[0]") == 0) name.resize(name.size() - 3);
            uint32_t count = 1;
            if (type && type->isArray()) {
                if (type->isUnsizedArray()) throwError(virtualName, ": '", name, "' is an unsized array; give it a size (a define)");
                count = uint32_t(type->getCumulativeArraySize());
            }
            r.bindings.push_back({name, uint32_t(u.getBinding()), descriptorTypeOf(type), count});
        }
    }
    return r;
}

/// A cached program, if both its files are there and readable; a corrupt entry is ignored
/// (warned about) and compiled again.
std::optional<CompiledShader> readCachedShader(const fs::path& spvPath, const fs::path& jsonPath) {
    std::string spvBytes, jsonText;
    if (!(readFile(spvPath, spvBytes) && readFile(jsonPath, jsonText) && spvBytes.size() % 4 == 0 && !spvBytes.empty()))
        return std::nullopt;
    try {
        CompiledShader cached;
        cached.reflection = reflectionFromJson(nlohmann::json::parse(jsonText));
        cached.spirv.resize(spvBytes.size() / 4);
        std::memcpy(cached.spirv.data(), spvBytes.data(), spvBytes.size());
        cached.fromCache = true;
        return cached;
    } catch (const std::exception& e) {
        logWarning("ignoring corrupt shader cache entry ", jsonPath.string(), ": ", e.what());
        return std::nullopt;
    }
}

/// Writes a program to the cache through unique temporaries renamed into place: concurrent
/// test processes may fill the same cache. Failing to write only costs a later compile.
void writeCachedShader(const std::string& cacheDir, const fs::path& spvPath, const fs::path& jsonPath, const CompiledShader& out) {
    std::error_code ec;
    fs::create_directories(cacheDir, ec);
    std::string suffix = ".tmp-" + std::to_string(::getpid());
    {
        std::ofstream f(spvPath.string() + suffix, std::ios::binary);
        f.write(reinterpret_cast<const char*>(out.spirv.data()), std::streamsize(out.spirv.size() * 4));
    }
    {
        std::ofstream f(jsonPath.string() + suffix);
        f << reflectionToJson(out.reflection).dump();
    }
    fs::rename(jsonPath.string() + suffix, jsonPath, ec);
    if (!ec) fs::rename(spvPath.string() + suffix, spvPath, ec);
    if (ec) logDebug("shader cache not written (", cacheDir, "): ", ec.message());
}

} // namespace

ShaderCompiler::ShaderCompiler(std::string shaderDir, std::string cacheDir)
    : mShaderDir(std::move(shaderDir)), mCacheDir(std::move(cacheDir)) {
    std::call_once(gGlslangInit, [] { glslang::InitializeProcess(); });
}

ShaderCompiler::~ShaderCompiler() = default;

CompiledShader ShaderCompiler::compileCompute(const std::string& file, const DefineList& defines) {
    std::string text;
    if (!readFile(fs::path(mShaderDir) / file, text))
        throwError("shader file not found: ", (fs::path(mShaderDir) / file).string());
    return compileComputeSource(text, file, defines);
}

CompiledShader ShaderCompiler::compileComputeSource(const std::string& source, const std::string& virtualName,
                                                    const DefineList& defines) {
    std::lock_guard<std::mutex> lock(mMutex);
    std::string preamble = "#extension GL_GOOGLE_include_directive : enable\n";
    for (auto& [name, value] : defines) preamble += "#define " + name + " " + value + "\n";

    FileIncluder includer(mShaderDir, defines);
    includer.addFile(virtualName, source);
    const char* sources[] = {source.c_str()};
    const char* names[] = {virtualName.c_str()};
    const auto messages = EShMessages(EShMsgSpvRules | EShMsgVulkanRules);
    const TBuiltInResource* resources = GetDefaultResources();

    auto makeShader = [&]() {
        auto shader = std::make_unique<glslang::TShader>(EShLangCompute);
        shader->setStringsWithLengthsAndNames(sources, nullptr, names, 1);
        shader->setPreamble(preamble.c_str());
        shader->setEnvInput(glslang::EShSourceGlsl, EShLangCompute, glslang::EShClientVulkan, 100);
        shader->setEnvClient(glslang::EShClientVulkan, glslang::EShTargetVulkan_1_2);
        shader->setEnvTarget(glslang::EShTargetSpv, glslang::EShTargetSpv_1_5);
        shader->setAutoMapBindings(true);
        shader->setAutoMapLocations(true);
        return shader;
    };

    // The preprocessed text contains every included file and every define: its hash is the
    // cache key, so editing any header invalidates exactly the programs that include it.
    std::string preprocessed;
    {
        auto shader = makeShader();
        if (!shader->preprocess(resources, 460, ENoProfile, false, false, messages, &preprocessed, includer))
            throwError("shader preprocessing failed:\n", formatLog(shader->getInfoLog(), includer, mShaderDir));
    }
    uint64_t key = fnv1a64(preprocessed, fnv1a64(std::string(kCacheVersion) + preamble));
    char keyText[17];
    std::snprintf(keyText, sizeof(keyText), "%016llx", static_cast<unsigned long long>(key));
    fs::path spvPath = mCacheDir.empty() ? fs::path() : fs::path(mCacheDir) / (std::string(keyText) + ".spv");
    fs::path jsonPath = mCacheDir.empty() ? fs::path() : fs::path(mCacheDir) / (std::string(keyText) + ".json");

    if (!mCacheDir.empty()) {
        if (std::optional<CompiledShader> cached = readCachedShader(spvPath, jsonPath)) {
            ++mCacheHits;
            return *cached;
        }
    }
    ++mCacheMisses;

    auto shader = makeShader();
    if (!shader->parse(resources, 460, false, messages, includer))
        throwError("shader compilation failed:\n", formatLog(shader->getInfoLog(), includer, mShaderDir));
    glslang::TProgram program;
    program.addShader(shader.get());
    if (!program.link(messages) || !program.mapIO())
        throwError("shader link failed for ", virtualName, ":\n", formatLog(program.getInfoLog(), includer, mShaderDir));
    program.buildReflection(EShReflectionSeparateBuffers | EShReflectionAllBlockVariables);

    CompiledShader out;
    out.reflection = reflectProgram(program, virtualName);
    glslang::SpvOptions options;
    options.generateDebugInfo = false;
    options.disableOptimizer = false;
    options.validate = false;
    spv::SpvBuildLogger logger;
    glslang::GlslangToSpv(*program.getIntermediate(EShLangCompute), out.spirv, &logger, &options);
    if (out.spirv.empty()) throwError(virtualName, ": SPIR-V generation failed: ", logger.getAllMessages());

    if (!mCacheDir.empty()) writeCachedShader(mCacheDir, spvPath, jsonPath, out);
    return out;
}

} // namespace viscache
