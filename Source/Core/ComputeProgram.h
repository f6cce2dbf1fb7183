#pragma once
#include "Core/Buffer.h"
#include "Core/ShaderCompiler.h"
#include "Core/SampledTexture.h"
#include "Core/Texture.h"
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

namespace viscache {

class TopLevelAS;

struct ProgramDesc {
    std::string file;      ///< relative to Shaders/
    DefineList defines;
};

/// A compiled compute pipeline plus its reflection. Descriptor set 0 holds every binding.
class ComputeProgram {
public:
    static std::shared_ptr<ComputeProgram> create(std::shared_ptr<Device> device, const ProgramDesc& desc);
    /// From source text (tests); `virtualName` names it in errors.
    static std::shared_ptr<ComputeProgram> createFromSource(std::shared_ptr<Device> device, const std::string& source,
                                                            const std::string& virtualName, const DefineList& defines = {});
    ~ComputeProgram();

    const ProgramReflection& reflection() const { return mReflection; }
    const std::string& name() const { return mName; }
    VkPipeline pipeline() const { return mPipeline; }
    VkPipelineLayout layout() const { return mLayout; }
    VkDescriptorSetLayout setLayout() const { return mSetLayout; }
    Device& device() const { return *mDevice; }
    uvec3 workgroupSize() const {
        return uvec3(mReflection.workgroupSize[0], mReflection.workgroupSize[1], mReflection.workgroupSize[2]);
    }

private:
    ComputeProgram() = default;
    void init(std::shared_ptr<Device> device, CompiledShader compiled, std::string name);
    std::shared_ptr<Device> mDevice;
    std::string mName;
    ProgramReflection mReflection;
    VkShaderModule mModule = VK_NULL_HANDLE;
    VkDescriptorSetLayout mSetLayout = VK_NULL_HANDLE;
    VkPipelineLayout mLayout = VK_NULL_HANDLE;
    VkPipeline mPipeline = VK_NULL_HANDLE;
};

/// The values bound to one program's variables, by name (Falcor's ProgramVars).
/// Setting a name the program does not have throws naming the variable and the program.
class ComputeVars {
public:
    explicit ComputeVars(std::shared_ptr<ComputeProgram> program);

    void setBuffer(const std::string& name, std::shared_ptr<Buffer> buffer);
    void setTexture(const std::string& name, std::shared_ptr<Texture> texture);
    void setAccelerationStructure(const std::string& name, std::shared_ptr<TopLevelAS> tlas);
    /// A `sampler2D name[N]`: exactly N textures, each with its own sampler.
    void setSampledTextures(const std::string& name, std::vector<std::shared_ptr<SampledTexture>> textures);
    /// A member of the uniform block; the size must match the shader's.
    template <typename T> void set(const std::string& name, const T& value) { setRaw(name, &value, sizeof(T)); }
    void setRaw(const std::string& name, const void* data, size_t size);
    bool hasVariable(const std::string& name) const;

    const ComputeProgram& program() const { return *mProgram; }
    std::shared_ptr<ComputeProgram> programPtr() const { return mProgram; }
    const std::vector<uint8_t>& uniformData() const { return mUniformData; }

    struct BoundResource {
        std::shared_ptr<Buffer> buffer;
        std::shared_ptr<Texture> texture;
        std::shared_ptr<TopLevelAS> tlas;
        std::vector<std::shared_ptr<SampledTexture>> sampled; ///< an array of sampler2D
    };
    /// Resources by binding index; throws naming the first unbound variable.
    const BoundResource& resourceAt(const ProgramReflection::Binding& binding) const;

private:
    const ProgramReflection::Binding& findBinding(const std::string& name, const char* kind) const;
    std::shared_ptr<ComputeProgram> mProgram;
    std::unordered_map<uint32_t, BoundResource> mResources;
    std::vector<uint8_t> mUniformData;
};

} // namespace viscache
