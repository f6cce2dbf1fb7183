#include "RenderPasses/RTXDIPass/RTXDIPass.h"
#include "Core/Log.h"
#include "RenderGraph/PluginRegistry.h"
#include "RenderPasses/ReSTIRDI/ReSTIRDIOptions.h"

namespace viscache {

namespace {
using json = Properties::json;

/// A Falcor option that is one of ReSTIRDI's properties under another name (or the same).
struct MappedOption {
    const char* falcor;
    const char* ours;
    json falcorDefault;
};
const MappedOption kMappedOptions[] = {
    {"mode", "mode", "SpatiotemporalResampling"},
    {"localLightCandidateCount", "initialLightSamples", 24},
    {"brdfCandidateCount", "initialBrdfSamples", 1},
    {"testCandidateVisibility", "candidateVisibility", true},
    {"biasCorrection", "biasCorrection", "Basic"},
    {"depthThreshold", "depthThreshold", 0.1},
    {"normalThreshold", "normalThreshold", 0.5},
    {"samplingRadius", "spatialRadius", 30.0},
    {"spatialSampleCount", "spatialSamples", 1},
    {"spatialIterations", "spatialIterations", 5},
    {"maxHistoryLength", "maxHistoryLength", 20},
};

/// Falcor options with no counterpart here, and what happens instead.
struct UnmodelledOption {
    const char* falcor;
    json falcorDefault;
    const char* instead;
};
const UnmodelledOption kUnmodelledOptions[] = {
    {"presampledTileCount", 128, "lights are drawn from the light sampler's table directly, without presampled tiles"},
    {"presampledTileSize", 1024, "lights are drawn from the light sampler's table directly, without presampled tiles"},
    {"storeCompactLightInfo", true, "lights are drawn from the light sampler's table directly, without presampled tiles"},
    {"infiniteLightCandidateCount", 8, "all lights are candidates of one pool of localLightCandidateCount"},
    {"envLightCandidateCount", 8, "all lights are candidates of one pool of localLightCandidateCount (scenes have no environment map)"},
    {"brdfCutoff", 0.0, "BRDF rays are never shortened"},
    {"boilingFilterStrength", 0.0, "no boiling filter runs"},
    {"rayEpsilon", 1.0e-3, "shadow rays leave surfaces by a scale-free offset (pbrt-v4's), not an absolute length"},
    {"enableVisibilityShortcut", false, "no visibility is reused across frames (our ReSTIRDI's visibility \"Reuse\" is the like)"},
    {"enablePermutationSampling", false, "temporal reuse reads the reprojected pixel itself"},
};

/// Our ReSTIRDI options a script may add to Falcor's dict; they pass through unchanged: every
/// option of ReSTIRDI's table that no Falcor option maps to.
std::vector<std::string> ownOptions() {
    std::vector<std::string> own;
    for (const std::string& name : reSTIRDIOptionTable().names()) {
        bool mapped = false;
        for (const MappedOption& o : kMappedOptions) mapped = mapped || name == o.ours;
        if (!mapped) own.push_back(name);
    }
    return own;
}

/// Falcor's RTXDIMode names as ReSTIRDI's modes (ours are accepted too).
std::string toReSTIRDIMode(const json& mode) {
    const std::pair<const char*, const char*> names[] = {{"NoResampling", "NoResampling"},
                                                         {"SpatialResampling", "Spatial"},
                                                         {"TemporalResampling", "Temporal"},
                                                         {"SpatiotemporalResampling", "Spatiotemporal"}};
    if (mode.is_string())
        for (const auto& [falcor, ours] : names)
            if (mode == falcor || mode == ours) return ours;
    throwError(RTXDIPass::kType, ": option 'mode' must be an RTXDIMode (NoResampling, SpatialResampling, TemporalResampling, "
               "SpatiotemporalResampling), got ", mode.dump());
}

/// ReSTIRDI's properties for Falcor's options `options` (every Falcor key present).
Properties toReSTIRDIProperties(const json& options) {
    Properties p;
    for (const MappedOption& o : kMappedOptions) p.set(o.ours, options.at(o.falcor));
    p.set("mode", toReSTIRDIMode(options.at("mode")));
    const json& brdf = options.at("brdfCandidateCount");
    if (brdf.is_number_integer() && brdf.get<int64_t>() > 1) {
        logWarning(RTXDIPass::kType, ": option 'brdfCandidateCount' = ", brdf.dump(), " is not modelled; one BRDF candidate is drawn");
        p.set("initialBrdfSamples", 1);
    }
    for (const std::string& key : ownOptions())
        if (options.contains(key)) p.set(key, options.at(key));
    return p;
}
} // namespace

std::shared_ptr<RTXDIPass> RTXDIPass::create(std::shared_ptr<Device> device, const Properties& props) {
    return std::shared_ptr<RTXDIPass>(new RTXDIPass(std::move(device), props));
}

RTXDIPass::RTXDIPass(std::shared_ptr<Device> device, const Properties& props) : RenderPass(std::move(device)) {
    const json given = props.get<json>("options", json::object());
    props.warnUnknownKeys(kType);
    if (!given.is_object()) throwError(kType, ": property 'options' must be a dict of Falcor's RTXDI options, got ", given.dump());

    // Every Falcor key with its default, then what the script gave; a key set explicitly to an
    // option we do not model is warned about (Properties::noteUnmodelled's rule).
    mOptions = json::object();
    for (const MappedOption& o : kMappedOptions) mOptions[o.falcor] = o.falcorDefault;
    for (const UnmodelledOption& o : kUnmodelledOptions) mOptions[o.falcor] = o.falcorDefault;
    mOptions["useEmissiveTextures"] = false;
    const Properties givenOptions(given);
    for (const UnmodelledOption& o : kUnmodelledOptions) givenOptions.noteUnmodelled(kType, o.falcor, o.falcorDefault, o.instead);
    givenOptions.get<bool>("useEmissiveTextures", false); // modelled as true: textures are always evaluated
    for (const MappedOption& o : kMappedOptions) givenOptions.get<json>(o.falcor, o.falcorDefault);
    for (const std::string& key : ownOptions()) givenOptions.get<json>(key, json());
    for (const std::string& key : givenOptions.unknownKeys())
        logWarning(kType, ": unknown option '", key, "' in 'options' (neither Falcor's RTXDI option nor ours; docs/USAGE.md \"RTXDIPass\")");
    for (const auto& item : given.items())
        if (!givenOptions.unknownKeys().count(item.key())) mOptions[item.key()] = item.value();

    const Properties restir = toReSTIRDIProperties(mOptions);
    try {
        mReSTIRDI = PluginRegistry::instance().createPass("ReSTIRDI", mDevice, restir);
    } catch (const std::exception& e) {
        // ReSTIRDI names its own property; say which Falcor option that is.
        std::string message = e.what();
        for (const MappedOption& o : kMappedOptions)
            if (std::string(o.falcor) != o.ours && message.find(std::string("'") + o.ours + "'") != std::string::npos)
                message += concat(" (Falcor's option '", o.falcor, "')");
        throwError(kType, ": options: ", message);
    }
}

Properties RTXDIPass::getProperties() const {
    Properties p;
    p.set("options", mOptions);
    return p;
}

RenderPassReflection RTXDIPass::reflect(const CompileData& compileData) {
    // ReSTIRDI's channels, less the G-buffer ones: Falcor's pass reads the V-buffer only.
    const RenderPassReflection inner = mReSTIRDI->reflect(compileData);
    RenderPassReflection r;
    for (const auto& f : inner.fields()) {
        if (f.isInput() && f.name != "vbuffer" && f.name != "mvec") continue;
        auto& field = f.isInput() ? r.addInput(f.name, f.description) : r.addOutput(f.name, f.description);
        field.setFormat(f.format).setSize(f.width, f.height).setOptional(f.name == "vbuffer" ? false : f.optional);
    }
    return r;
}

void RTXDIPass::compile(RenderContext& ctx, const CompileData& compileData) { mReSTIRDI->compile(ctx, compileData); }

void RTXDIPass::execute(RenderContext& ctx, const RenderData& renderData) {
    mReSTIRDI->setName(getName()); // its warnings name the pass the script made
    mReSTIRDI->execute(ctx, renderData);
    if (mReSTIRDI->consumeRecompileRequest()) requestRecompile();
}

void RTXDIPass::setScene(RenderContext& ctx, const std::shared_ptr<Scene>& scene) { mReSTIRDI->setScene(ctx, scene); }

void RTXDIPass::endFrame(RenderContext& ctx) { mReSTIRDI->endFrame(ctx); }

PassStatistics RTXDIPass::getStatistics() const { return mReSTIRDI->getStatistics(); }

} // namespace viscache

VISCACHE_REGISTER_PASS(viscache::RTXDIPass)
