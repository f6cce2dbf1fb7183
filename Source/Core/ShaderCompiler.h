#pragma once
#include <vulkan/vulkan.h>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace viscache {

/// Preprocessor defines handed to a program, e.g. {"HAS_POINT_LIGHTS", "1"}.
using DefineList = std::map<std::string, std::string>;

/// What a compute program exposes, found by glslang's reflection so pass code binds by name.
struct ProgramReflection {
    struct Binding {
        std::string name;  ///< the shader variable (block instance or block name for buffers)
        uint32_t binding = 0;
        VkDescriptorType type = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        uint32_t count = 1; ///< descriptors: the size of an array of samplers (e.g. the scene's textures)
    };
    struct UniformMember {
        std::string name;
        uint32_t offset = 0;
        uint32_t size = 0;
    };
    std::vector<Binding> bindings;
    /// Members of the program's one uniform block (std140), if it has one.
    std::vector<UniformMember> uniforms;
    int32_t uniformBlockBinding = -1;
    uint32_t uniformBlockSize = 0;
    uint32_t workgroupSize[3] = {1, 1, 1};

    const Binding* findBinding(const std::string& name) const;
    const UniformMember* findUniform(const std::string& name) const;
};

struct CompiledShader {
    std::vector<uint32_t> spirv;
    ProgramReflection reflection;
    bool fromCache = false;
};

/// GLSL compute shaders compiled at run time with glslang's C++ API.
/// - `#include "X"` resolves against the shader root (and then relative to the including file);
/// - defines are prepended after #version;
/// - bindings are assigned automatically (shaders carry no binding numbers) and found by name;
/// - errors name file:line and quote the source line;
/// - SPIR-V + reflection are cached on disk under a hash of the preprocessed source (which
///   contains every included file and every define), so an edit anywhere invalidates it.
class ShaderCompiler {
public:
    ShaderCompiler(std::string shaderDir, std::string cacheDir);
    ~ShaderCompiler();

    /// `file` is relative to the shader root, e.g. "RenderPasses/GBufferRT/GBufferRT.comp".
    CompiledShader compileCompute(const std::string& file, const DefineList& defines);
    /// Compiles GLSL source text directly (for tests); `virtualName` is used in messages.
    CompiledShader compileComputeSource(const std::string& source, const std::string& virtualName,
                                        const DefineList& defines);

    const std::string& shaderDir() const { return mShaderDir; }
    const std::string& cacheDir() const { return mCacheDir; }
    uint64_t cacheHits() const { return mCacheHits; }
    uint64_t cacheMisses() const { return mCacheMisses; }

private:
    std::string mShaderDir;
    std::string mCacheDir;
    std::mutex mMutex;
    uint64_t mCacheHits = 0;
    uint64_t mCacheMisses = 0;
};

} // namespace viscache
