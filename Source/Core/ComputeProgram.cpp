#include "Core/ComputeProgram.h"
#include "Core/AccelerationStructure.h"
#include "Core/Error.h"
#include <cstring>

namespace viscache {

std::shared_ptr<ComputeProgram> ComputeProgram::create(std::shared_ptr<Device> device, const ProgramDesc& desc) {
    CompiledShader compiled = device->shaderCompiler().compileCompute(desc.file, desc.defines);
    std::shared_ptr<ComputeProgram> program(new ComputeProgram());
    program->init(std::move(device), std::move(compiled), desc.file);
    return program;
}

std::shared_ptr<ComputeProgram> ComputeProgram::createFromSource(std::shared_ptr<Device> device, const std::string& source,
                                                                 const std::string& virtualName, const DefineList& defines) {
    CompiledShader compiled = device->shaderCompiler().compileComputeSource(source, virtualName, defines);
    std::shared_ptr<ComputeProgram> program(new ComputeProgram());
    program->init(std::move(device), std::move(compiled), virtualName);
    return program;
}

void ComputeProgram::init(std::shared_ptr<Device> device, CompiledShader compiled, std::string name) {
    mDevice = std::move(device);
    mName = std::move(name);
    mReflection = std::move(compiled.reflection);
    VkDevice vk = mDevice->vk();

    VkShaderModuleCreateInfo smci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    smci.codeSize = compiled.spirv.size() * 4;
    smci.pCode = compiled.spirv.data();
    checkVk(vkCreateShaderModule(vk, &smci, nullptr, &mModule), "vkCreateShaderModule");

    std::vector<VkDescriptorSetLayoutBinding> bindings;
    for (auto& b : mReflection.bindings) {
        VkDescriptorSetLayoutBinding lb{};
        lb.binding = b.binding;
        lb.descriptorType = b.type;
        lb.descriptorCount = b.count;
        lb.stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
        bindings.push_back(lb);
    }
    VkDescriptorSetLayoutCreateInfo dlci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    dlci.bindingCount = uint32_t(bindings.size());
    dlci.pBindings = bindings.data();
    checkVk(vkCreateDescriptorSetLayout(vk, &dlci, nullptr, &mSetLayout), "vkCreateDescriptorSetLayout");

    VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    plci.setLayoutCount = 1;
    plci.pSetLayouts = &mSetLayout;
    checkVk(vkCreatePipelineLayout(vk, &plci, nullptr, &mLayout), "vkCreatePipelineLayout");

    VkComputePipelineCreateInfo cpci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    cpci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
    cpci.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    cpci.stage.module = mModule;
    cpci.stage.pName = "main";
    cpci.layout = mLayout;
    VkResult r = vkCreateComputePipelines(vk, VK_NULL_HANDLE, 1, &cpci, nullptr, &mPipeline);
    if (r != VK_SUCCESS) throwError(mName, ": vkCreateComputePipelines failed (VkResult ", int(r), ")");
}

ComputeProgram::~ComputeProgram() {
    if (!mDevice) return;
    VkDevice vk = mDevice->vk();
    if (mPipeline) vkDestroyPipeline(vk, mPipeline, nullptr);
    if (mLayout) vkDestroyPipelineLayout(vk, mLayout, nullptr);
    if (mSetLayout) vkDestroyDescriptorSetLayout(vk, mSetLayout, nullptr);
    if (mModule) vkDestroyShaderModule(vk, mModule, nullptr);
}

ComputeVars::ComputeVars(std::shared_ptr<ComputeProgram> program) : mProgram(std::move(program)) {
    mUniformData.assign(mProgram->reflection().uniformBlockSize, 0);
}

const ProgramReflection::Binding& ComputeVars::findBinding(const std::string& name, const char* kind) const {
    const auto* b = mProgram->reflection().findBinding(name);
    if (!b) throwError(mProgram->name(), ": no ", kind, " variable named '", name, "'");
    return *b;
}

void ComputeVars::setBuffer(const std::string& name, std::shared_ptr<Buffer> buffer) {
    const auto& b = findBinding(name, "buffer");
    if (b.type != VK_DESCRIPTOR_TYPE_STORAGE_BUFFER) throwError(mProgram->name(), ": '", name, "' is not a buffer block");
    mResources[b.binding] = {std::move(buffer), nullptr, nullptr, {}};
}

void ComputeVars::setTexture(const std::string& name, std::shared_ptr<Texture> texture) {
    const auto& b = findBinding(name, "image");
    if (b.type != VK_DESCRIPTOR_TYPE_STORAGE_IMAGE) throwError(mProgram->name(), ": '", name, "' is not a storage image");
    mResources[b.binding] = {nullptr, std::move(texture), nullptr, {}};
}

void ComputeVars::setSampledTextures(const std::string& name, std::vector<std::shared_ptr<SampledTexture>> textures) {
    const auto& b = findBinding(name, "sampler-array");
    if (b.type != VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER) throwError(mProgram->name(), ": '", name, "' is not a sampler2D array");
    if (textures.size() != b.count)
        throwError(mProgram->name(), ": '", name, "' holds ", b.count, " textures in the shader, ", textures.size(), " given");
    for (const auto& t : textures)
        if (!t) throwError(mProgram->name(), ": '", name, "' given a null texture");
    BoundResource resource;
    resource.sampled = std::move(textures);
    mResources[b.binding] = std::move(resource);
}

void ComputeVars::setAccelerationStructure(const std::string& name, std::shared_ptr<TopLevelAS> tlas) {
    const auto& b = findBinding(name, "acceleration-structure");
    if (b.type != VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR)
        throwError(mProgram->name(), ": '", name, "' is not an accelerationStructureEXT");
    mResources[b.binding] = {nullptr, nullptr, std::move(tlas), {}};
}

void ComputeVars::setRaw(const std::string& name, const void* data, size_t size) {
    const auto* u = mProgram->reflection().findUniform(name);
    if (!u) throwError(mProgram->name(), ": no uniform named '", name, "'");
    if (u->size != size)
        throwError(mProgram->name(), ": uniform '", name, "' is ", u->size, " bytes in the shader, ", size, " bytes given");
    std::memcpy(mUniformData.data() + u->offset, data, size);
}

bool ComputeVars::hasVariable(const std::string& name) const {
    return mProgram->reflection().findBinding(name) || mProgram->reflection().findUniform(name);
}

const ComputeVars::BoundResource& ComputeVars::resourceAt(const ProgramReflection::Binding& binding) const {
    auto it = mResources.find(binding.binding);
    if (it == mResources.end()) throwError(mProgram->name(), ": shader variable '", binding.name, "' is not bound");
    return it->second;
}

} // namespace viscache
