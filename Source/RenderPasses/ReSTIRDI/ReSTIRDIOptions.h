#pragma once
#include "RenderGraph/OptionTable.h"
#include "Scene/LightCollection.h"
#include "RenderPasses/ReSTIRDI/Constants.glsl"
#include <cstdint>

namespace viscache {

/// ReSTIRDI's options, one member each; their property names, ranges, docs and uniforms are in
/// reSTIRDIOptionTable() (ReSTIRDIOptions.cpp), their full description in docs/USAGE.md,
/// "ReSTIRDI". The enums take their values from the shaders' Constants.glsl.
struct ReSTIRDIOptions {
    enum class Mode : uint32_t { NoResampling, Temporal, Spatial, Spatiotemporal };
    enum class BiasCorrection : uint32_t {
        Off = shader::kBiasCorrectionOff,
        Basic = shader::kBiasCorrectionBasic,
        RayTraced = shader::kBiasCorrectionRayTraced,
        Pairwise = shader::kBiasCorrectionPairwise,
    };
    enum class Visibility : uint32_t {
        Full = RESTIRDI_VISIBILITY_FULL,
        VisCache = RESTIRDI_VISIBILITY_VISCACHE,
        None = RESTIRDI_VISIBILITY_NONE,
        Reuse = RESTIRDI_VISIBILITY_REUSE,
        NeePlusPlus = RESTIRDI_VISIBILITY_NEE_PLUS_PLUS,
    };
    static constexpr uint32_t kMaxSpatialSamples = 32; ///< = kMaxSpatialSamples in SpatialResampling.comp
    static constexpr uint32_t kMaxSpatialIterations = 16;

    Mode mode = Mode::Spatiotemporal;
    LightSamplerType lightSampler = LightSamplerType::Power;
    uint32_t initialLightSamples = 8;
    uint32_t initialBrdfSamples = 1;
    bool candidateVisibility = true;
    bool cachedCandidateVisibility = false;
    bool sameFrameSkip = true;
    BiasCorrection biasCorrection = BiasCorrection::Basic;
    // Real-valued options are doubles so they round-trip through the JSON properties exactly;
    // the shaders read them as floats.
    double maxHistoryLength = 20.0;
    uint32_t spatialSamples = 1;
    uint32_t spatialIterations = 1;
    double spatialRadius = 30.0;
    double depthThreshold = 0.1;
    double normalThreshold = 0.5;
    uint32_t seed = 0;
    Visibility visibility = Visibility::Full;
    uint32_t finalVisibilityMaxAge = 4;
    double finalVisibilityMaxDistance = 16.0;
    bool discardInvisibleSamples = false;
    bool cacheSelection = false;
};

/// The table of ReSTIRDI's options (ReSTIRDIOptions.cpp); RTXDIPass forwards its names.
const OptionTable<ReSTIRDIOptions>& reSTIRDIOptionTable();

} // namespace viscache
