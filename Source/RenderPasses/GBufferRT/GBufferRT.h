#pragma once
#include "RenderPasses/Common/PrimaryRayPass.h"
#include <memory>

namespace viscache {

/// Ray-traced G-buffer (Falcor's GBufferRT): one primary ray per pixel with a ray query in a
/// compute shader, writing the surface the pixel sees. The optional `mvec` output is the
/// screen-space motion (pixels, previous-frame position - current sample position) from the
/// camera and instance transforms of the previous frame, which the pass keeps on the GPU.
///
/// Properties: those of PrimaryRayOptions (RenderPasses/Common/PrimaryRayPass.h): samplePattern
/// "Center" (default) or "Uniform", seed, and Falcor's G-buffer options, warned about where not
/// modelled.
class GBufferRT : public PrimaryRayPass {
public:
    static constexpr const char* kType = "GBufferRT";
    static constexpr const char* kDesc = "Ray-traced G-buffer (position, normals, material, view vector, depth)";

    static std::shared_ptr<GBufferRT> create(std::shared_ptr<Device> device, const Properties& props);
    void setProperties(const Properties& props) override { remakeFrom<GBufferRT>(props); }

private:
    GBufferRT(std::shared_ptr<Device> device, const Properties& props);
};

} // namespace viscache
