#pragma once
#include "Core/ComputeProgram.h"
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace viscache {

/// One frame's command recording: dispatches with per-dispatch descriptor sets and uniform
/// data, barriers, copies and GPU timestamps. begin() ... submit() brackets a frame; the
/// timings of the submitted frame are available after submit().
class RenderContext {
public:
    explicit RenderContext(std::shared_ptr<Device> device);
    ~RenderContext();
    RenderContext(const RenderContext&) = delete;
    RenderContext& operator=(const RenderContext&) = delete;

    void begin();
    /// Ends recording, submits, waits, and reads back the timestamps.
    void submit();
    bool isRecording() const { return mRecording; }

    Device& device() const { return *mDevice; }
    std::shared_ptr<Device> devicePtr() const { return mDevice; }
    VkCommandBuffer cmd() const { return mCmd; }

    /// Dispatches enough workgroups to cover `threads` (Falcor's ComputePass::execute semantics),
    /// followed by a full compute barrier so the next dispatch sees all writes.
    void dispatch(ComputeVars& vars, uvec3 threads);
    void dispatchGroups(ComputeVars& vars, uvec3 groups);
    /// A dispatch whose group counts the GPU wrote: three uints at `offset` in `args` (a buffer
    /// created with VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT), e.g. by a shader that compacted work.
    void dispatchIndirect(ComputeVars& vars, const std::shared_ptr<Buffer>& args, VkDeviceSize offset = 0);
    /// Makes all earlier writes (shader, transfer, AS build) visible to later reads.
    void barrier();
    void clearTexture(const Texture& texture, vec4 value);
    void clearTextureUint(const Texture& texture, uvec4 value);
    void clearBuffer(const Buffer& buffer, uint32_t value = 0);
    void copyTexture(const Texture& src, const Texture& dst);
    void copyBuffer(const Buffer& src, const Buffer& dst, VkDeviceSize size, VkDeviceSize srcOffset = 0,
                    VkDeviceSize dstOffset = 0);

    /// GPU timestamps around a named region; regions may nest.
    void beginTimer(const std::string& name);
    void endTimer(const std::string& name);
    /// (name, milliseconds) of the last submitted frame, in the order the regions began.
    const std::vector<std::pair<std::string, double>>& timings() const { return mTimings; }
    double timing(const std::string& name) const;

private:
    /// The whole first mip and layer of `texture` (in the general layout) cleared to `value`.
    void clearColorImage(const Texture& texture, const VkClearColorValue& value);
    /// Writes vars' descriptor set and binds it with the program's pipeline.
    void bindProgram(ComputeVars& vars);
    /// A set of `layout`, from a pool that holds `samplerDescriptors` combined image samplers
    /// per set (the program's texture arrays).
    VkDescriptorSet allocateSet(VkDescriptorSetLayout layout, uint32_t samplerDescriptors);
    VkDeviceSize writeUniforms(const std::vector<uint8_t>& data);

    std::shared_ptr<Device> mDevice;
    VkCommandBuffer mCmd = VK_NULL_HANDLE;
    VkFence mFence = VK_NULL_HANDLE;
    std::vector<VkDescriptorPool> mPools;
    size_t mPoolIndex = 0;
    uint32_t mSamplersPerSet = 16; ///< combined image samplers per set the newest pool holds
    std::shared_ptr<Buffer> mUniformRing;
    VkDeviceSize mUniformOffset = 0;
    std::vector<std::shared_ptr<Buffer>> mRetiredRings;
    VkQueryPool mQueryPool = VK_NULL_HANDLE;
    uint32_t mQueryCount = 0;
    struct TimerRegion { std::string name; uint32_t beginQuery; uint32_t endQuery; };
    std::vector<TimerRegion> mRegions;
    std::vector<std::pair<std::string, double>> mTimings;
    bool mRecording = false;
    // Keeps resources bound during the frame alive until it completes.
    std::vector<std::shared_ptr<void>> mFrameReferences;
};

/// A program plus its vars (Falcor's ComputePass): create once, bind by name, execute.
class ComputePass {
public:
    static std::shared_ptr<ComputePass> create(std::shared_ptr<Device> device, const std::string& file,
                                               const DefineList& defines = {});
    ComputeVars& vars() { return *mVars; }
    ComputeProgram& program() { return *mProgram; }
    void execute(RenderContext& ctx, uint32_t threadsX, uint32_t threadsY = 1, uint32_t threadsZ = 1) {
        ctx.dispatch(*mVars, uvec3(threadsX, threadsY, threadsZ));
    }
    void executeIndirect(RenderContext& ctx, const std::shared_ptr<Buffer>& args, VkDeviceSize offset = 0) {
        ctx.dispatchIndirect(*mVars, args, offset);
    }

private:
    std::shared_ptr<ComputeProgram> mProgram;
    std::unique_ptr<ComputeVars> mVars;
};

} // namespace viscache
