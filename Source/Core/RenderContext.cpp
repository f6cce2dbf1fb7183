#include "Core/RenderContext.h"
#include "Core/AccelerationStructure.h"
#include "Core/Error.h"
#include <algorithm>
#include <list>

namespace viscache {

namespace {
constexpr uint32_t kMaxTimestampQueries = 512;
constexpr uint32_t kSetsPerPool = 256;
constexpr VkDeviceSize kUniformRingBytes = 1 << 20;
} // namespace

RenderContext::RenderContext(std::shared_ptr<Device> device) : mDevice(std::move(device)) {
    VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    ai.commandPool = mDevice->commandPool();
    ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ai.commandBufferCount = 1;
    checkVk(vkAllocateCommandBuffers(mDevice->vk(), &ai, &mCmd), "vkAllocateCommandBuffers");
    VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    checkVk(vkCreateFence(mDevice->vk(), &fci, nullptr, &mFence), "vkCreateFence");
    VkQueryPoolCreateInfo qci{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    qci.queryType = VK_QUERY_TYPE_TIMESTAMP;
    qci.queryCount = kMaxTimestampQueries;
    checkVk(vkCreateQueryPool(mDevice->vk(), &qci, nullptr, &mQueryPool), "vkCreateQueryPool");
    mUniformRing = Buffer::create(mDevice, kUniformRingBytes, MemoryUsage::Upload);
}

RenderContext::~RenderContext() {
    VkDevice vk = mDevice->vk();
    if (mRecording) {
        vkEndCommandBuffer(mCmd);
        mRecording = false;
    }
    mDevice->waitIdle();
    for (auto pool : mPools) vkDestroyDescriptorPool(vk, pool, nullptr);
    vkDestroyQueryPool(vk, mQueryPool, nullptr);
    vkDestroyFence(vk, mFence, nullptr);
    vkFreeCommandBuffers(vk, mDevice->commandPool(), 1, &mCmd);
}

void RenderContext::begin() {
    if (mRecording) throwError("RenderContext::begin: already recording");
    for (auto pool : mPools) vkResetDescriptorPool(mDevice->vk(), pool, 0);
    mPoolIndex = 0;
    mUniformOffset = 0;
    mRetiredRings.clear();
    mFrameReferences.clear();
    mRegions.clear();
    mQueryCount = 0;
    checkVk(vkResetCommandBuffer(mCmd, 0), "vkResetCommandBuffer");
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    checkVk(vkBeginCommandBuffer(mCmd, &bi), "vkBeginCommandBuffer");
    vkCmdResetQueryPool(mCmd, mQueryPool, 0, kMaxTimestampQueries);
    mRecording = true;
}

void RenderContext::submit() {
    if (!mRecording) throwError("RenderContext::submit: not recording");
    mRecording = false;
    checkVk(vkEndCommandBuffer(mCmd), "vkEndCommandBuffer");
    checkVk(vkResetFences(mDevice->vk(), 1, &mFence), "vkResetFences");
    mDevice->submitCommandBuffer(mCmd, mFence);
    checkVk(vkWaitForFences(mDevice->vk(), 1, &mFence, VK_TRUE, UINT64_MAX), "vkWaitForFences");

    mTimings.clear();
    if (mQueryCount > 0) {
        std::vector<uint64_t> stamps(mQueryCount);
        checkVk(vkGetQueryPoolResults(mDevice->vk(), mQueryPool, 0, mQueryCount, stamps.size() * 8, stamps.data(), 8,
                                      VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT),
                "vkGetQueryPoolResults");
        double nsPerTick = mDevice->timestampPeriodNs();
        for (auto& r : mRegions)
            if (r.endQuery != UINT32_MAX)
                mTimings.emplace_back(r.name, double(stamps[r.endQuery] - stamps[r.beginQuery]) * nsPerTick * 1e-6);
    }
    mFrameReferences.clear();
}

VkDescriptorSet RenderContext::allocateSet(VkDescriptorSetLayout layout, uint32_t samplerDescriptors) {
    // Pools are sized for the largest texture array seen so far; a larger one starts a new pool.
    if (samplerDescriptors > mSamplersPerSet) {
        mSamplersPerSet = std::max(samplerDescriptors, 2 * mSamplersPerSet);
        mPoolIndex = mPools.size();
    }
    for (bool fresh = false;; fresh = false) {
        if (mPoolIndex == mPools.size()) {
            fresh = true;
            VkDescriptorPoolSize sizes[] = {
                {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kSetsPerPool * 16},
                {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, kSetsPerPool},
                {VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, kSetsPerPool * 16},
                {VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR, kSetsPerPool},
                {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, kSetsPerPool * mSamplersPerSet},
            };
            VkDescriptorPoolCreateInfo pci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
            pci.maxSets = kSetsPerPool;
            pci.poolSizeCount = uint32_t(std::size(sizes));
            pci.pPoolSizes = sizes;
            VkDescriptorPool pool;
            checkVk(vkCreateDescriptorPool(mDevice->vk(), &pci, nullptr, &pool), "vkCreateDescriptorPool");
            mPools.push_back(pool);
        }
        VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
        ai.descriptorPool = mPools[mPoolIndex];
        ai.descriptorSetCount = 1;
        ai.pSetLayouts = &layout;
        VkDescriptorSet set;
        VkResult r = vkAllocateDescriptorSets(mDevice->vk(), &ai, &set);
        if (r == VK_SUCCESS) return set;
        if (r != VK_ERROR_OUT_OF_POOL_MEMORY && r != VK_ERROR_FRAGMENTED_POOL) checkVk(r, "vkAllocateDescriptorSets");
        if (fresh) throwError("vkAllocateDescriptorSets: a fresh descriptor pool cannot hold one set (VkResult ", int(r), ")");
        ++mPoolIndex;
    }
}

VkDeviceSize RenderContext::writeUniforms(const std::vector<uint8_t>& data) {
    VkDeviceSize align = std::max<VkDeviceSize>(mDevice->properties().limits.minUniformBufferOffsetAlignment, 16);
    VkDeviceSize offset = (mUniformOffset + align - 1) / align * align;
    if (offset + data.size() > mUniformRing->size()) {
        // Frame used more uniform space than the ring holds: keep the full ring alive until the
        // frame completes and continue in a fresh, larger one.
        mRetiredRings.push_back(mUniformRing);
        mUniformRing = Buffer::create(mDevice, std::max<VkDeviceSize>(mUniformRing->size() * 2, data.size() * 2), MemoryUsage::Upload);
        offset = 0;
    }
    std::memcpy(static_cast<uint8_t*>(mUniformRing->mappedData()) + offset, data.data(), data.size());
    mUniformOffset = offset + data.size();
    return offset;
}

void RenderContext::dispatch(ComputeVars& vars, uvec3 threads) {
    uvec3 wg = vars.program().workgroupSize();
    uvec3 groups = (threads + wg - uvec3(1)) / wg;
    dispatchGroups(vars, groups);
}

void RenderContext::dispatchGroups(ComputeVars& vars, uvec3 groups) {
    if (!mRecording) throwError("RenderContext::dispatch outside begin()/submit()");
    if (groups.x == 0 || groups.y == 0 || groups.z == 0) return;
    bindProgram(vars);
    vkCmdDispatch(mCmd, groups.x, groups.y, groups.z);
    barrier();
}

void RenderContext::dispatchIndirect(ComputeVars& vars, const std::shared_ptr<Buffer>& args, VkDeviceSize offset) {
    if (!mRecording) throwError("RenderContext::dispatchIndirect outside begin()/submit()");
    if (!args || offset % 4 != 0 || offset + 3 * sizeof(uint32_t) > args->size())
        throwError("RenderContext::dispatchIndirect: the arguments need 12 bytes at a 4-byte aligned offset inside the buffer");
    bindProgram(vars);
    mFrameReferences.push_back(args);
    vkCmdDispatchIndirect(mCmd, args->vk(), offset);
    barrier();
}

void RenderContext::bindProgram(ComputeVars& vars) {
    const ComputeProgram& program = vars.program();
    const ProgramReflection& refl = program.reflection();
    uint32_t samplers = 0;
    for (const auto& b : refl.bindings)
        if (b.type == VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER) samplers += b.count;
    VkDescriptorSet set = allocateSet(program.setLayout(), samplers);

    std::vector<VkWriteDescriptorSet> writes;
    std::vector<VkDescriptorBufferInfo> bufferInfos;
    std::vector<VkDescriptorImageInfo> imageInfos;
    std::vector<VkWriteDescriptorSetAccelerationStructureKHR> accelInfos;
    std::vector<VkAccelerationStructureKHR> accelHandles;
    std::list<std::vector<VkDescriptorImageInfo>> samplerInfos;
    bufferInfos.reserve(refl.bindings.size());
    imageInfos.reserve(refl.bindings.size());
    accelInfos.reserve(refl.bindings.size());
    accelHandles.reserve(refl.bindings.size());
    for (const auto& b : refl.bindings) {
        VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        w.dstSet = set;
        w.dstBinding = b.binding;
        w.descriptorCount = 1;
        w.descriptorType = b.type;
        if (b.type == VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER) {
            VkDeviceSize offset = writeUniforms(vars.uniformData());
            bufferInfos.push_back({mUniformRing->vk(), offset, std::max<VkDeviceSize>(vars.uniformData().size(), 16)});
            w.pBufferInfo = &bufferInfos.back();
        } else {
            const auto& res = vars.resourceAt(b);
            if (b.type == VK_DESCRIPTOR_TYPE_STORAGE_BUFFER) {
                if (!res.buffer) throwError(program.name(), ": '", b.name, "' needs a buffer");
                bufferInfos.push_back({res.buffer->vk(), 0, VK_WHOLE_SIZE});
                w.pBufferInfo = &bufferInfos.back();
                mFrameReferences.push_back(res.buffer);
            } else if (b.type == VK_DESCRIPTOR_TYPE_STORAGE_IMAGE) {
                if (!res.texture) throwError(program.name(), ": '", b.name, "' needs a texture");
                imageInfos.push_back({VK_NULL_HANDLE, res.texture->view(), VK_IMAGE_LAYOUT_GENERAL});
                w.pImageInfo = &imageInfos.back();
                mFrameReferences.push_back(res.texture);
            } else if (b.type == VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER) {
                if (res.sampled.size() != b.count) throwError(program.name(), ": '", b.name, "' needs ", b.count, " textures");
                // The infos of one array must be contiguous: reserve() above covers one per
                // binding, so these go to a list of their own.
                samplerInfos.emplace_back();
                for (const auto& t : res.sampled) {
                    samplerInfos.back().push_back({t->sampler(), t->view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL});
                    mFrameReferences.push_back(t);
                }
                w.descriptorCount = b.count;
                w.pImageInfo = samplerInfos.back().data();
            } else if (b.type == VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR) {
                if (!res.tlas) throwError(program.name(), ": '", b.name, "' needs an acceleration structure");
                accelHandles.push_back(res.tlas->vk());
                VkWriteDescriptorSetAccelerationStructureKHR a{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET_ACCELERATION_STRUCTURE_KHR};
                a.accelerationStructureCount = 1;
                a.pAccelerationStructures = &accelHandles.back();
                accelInfos.push_back(a);
                w.pNext = &accelInfos.back();
                mFrameReferences.push_back(res.tlas);
            } else {
                throwError(program.name(), ": '", b.name, "' has a descriptor type this renderer does not bind");
            }
        }
        writes.push_back(w);
    }
    vkUpdateDescriptorSets(mDevice->vk(), uint32_t(writes.size()), writes.data(), 0, nullptr);
    mFrameReferences.push_back(vars.programPtr());
    vkCmdBindPipeline(mCmd, VK_PIPELINE_BIND_POINT_COMPUTE, program.pipeline());
    vkCmdBindDescriptorSets(mCmd, VK_PIPELINE_BIND_POINT_COMPUTE, program.layout(), 0, 1, &set, 0, nullptr);
}

void RenderContext::barrier() {
    if (!mRecording) throwError("RenderContext::barrier outside begin()/submit()");
    VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    mb.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT | VK_ACCESS_ACCELERATION_STRUCTURE_WRITE_BIT_KHR;
    mb.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_READ_BIT |
                       VK_ACCESS_TRANSFER_WRITE_BIT | VK_ACCESS_ACCELERATION_STRUCTURE_READ_BIT_KHR |
                       VK_ACCESS_INDIRECT_COMMAND_READ_BIT;
    VkPipelineStageFlags stages = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT |
                                  VK_PIPELINE_STAGE_ACCELERATION_STRUCTURE_BUILD_BIT_KHR;
    // Indirect dispatch arguments are read at the draw-indirect stage.
    vkCmdPipelineBarrier(mCmd, stages, stages | VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT, 0, 1, &mb, 0, nullptr, 0, nullptr);
}

void RenderContext::clearColorImage(const Texture& texture, const VkClearColorValue& value) {
    VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    vkCmdClearColorImage(mCmd, texture.vk(), VK_IMAGE_LAYOUT_GENERAL, &value, 1, &range);
    barrier();
}

void RenderContext::clearTexture(const Texture& texture, vec4 value) {
    VkClearColorValue c;
    c.float32[0] = value.x; c.float32[1] = value.y; c.float32[2] = value.z; c.float32[3] = value.w;
    clearColorImage(texture, c);
}

void RenderContext::clearTextureUint(const Texture& texture, uvec4 value) {
    VkClearColorValue c;
    c.uint32[0] = value.x; c.uint32[1] = value.y; c.uint32[2] = value.z; c.uint32[3] = value.w;
    clearColorImage(texture, c);
}

void RenderContext::clearBuffer(const Buffer& buffer, uint32_t value) {
    vkCmdFillBuffer(mCmd, buffer.vk(), 0, VK_WHOLE_SIZE, value);
    barrier();
}

void RenderContext::copyTexture(const Texture& src, const Texture& dst) {
    if (src.width() != dst.width() || src.height() != dst.height() || src.format() != dst.format())
        throwError("copyTexture: source ", src.width(), "x", src.height(), " ", toString(src.format()), " and destination ",
                   dst.width(), "x", dst.height(), " ", toString(dst.format()), " differ");
    VkImageCopy region{};
    region.srcSubresource = region.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.extent = {src.width(), src.height(), 1};
    vkCmdCopyImage(mCmd, src.vk(), VK_IMAGE_LAYOUT_GENERAL, dst.vk(), VK_IMAGE_LAYOUT_GENERAL, 1, &region);
    barrier();
}

void RenderContext::copyBuffer(const Buffer& src, const Buffer& dst, VkDeviceSize size, VkDeviceSize srcOffset, VkDeviceSize dstOffset) {
    VkBufferCopy region{srcOffset, dstOffset, size};
    vkCmdCopyBuffer(mCmd, src.vk(), dst.vk(), 1, &region);
    barrier();
}

void RenderContext::beginTimer(const std::string& name) {
    if (mQueryCount + 2 > kMaxTimestampQueries) return; // more regions than queries: untimed
    vkCmdWriteTimestamp(mCmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, mQueryPool, mQueryCount);
    mRegions.push_back({name, mQueryCount, UINT32_MAX});
    ++mQueryCount;
}

void RenderContext::endTimer(const std::string& name) {
    for (auto it = mRegions.rbegin(); it != mRegions.rend(); ++it) {
        if (it->name == name && it->endQuery == UINT32_MAX) {
            if (mQueryCount >= kMaxTimestampQueries) return;
            vkCmdWriteTimestamp(mCmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, mQueryPool, mQueryCount);
            it->endQuery = mQueryCount++;
            return;
        }
    }
    throwError("RenderContext::endTimer('", name, "') without a matching beginTimer");
}

double RenderContext::timing(const std::string& name) const {
    double total = 0;
    for (auto& [n, ms] : mTimings)
        if (n == name) total += ms;
    return total;
}

std::shared_ptr<ComputePass> ComputePass::create(std::shared_ptr<Device> device, const std::string& file, const DefineList& defines) {
    auto pass = std::make_shared<ComputePass>();
    pass->mProgram = ComputeProgram::create(std::move(device), {file, defines});
    pass->mVars = std::make_unique<ComputeVars>(pass->mProgram);
    return pass;
}

} // namespace viscache
