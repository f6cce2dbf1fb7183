#pragma once
#include "Core/ComputeProgram.h"
#include "VisCache/VisCacheTable.h"
#include <functional>
#include <vector>

namespace viscache {

class Scene;
struct ReSTIRDIOptions;
template <typename Options> class OptionTable;

/// One way of deciding the visibility of ReSTIR DI's selected sample in the final shading (the
/// pass's `visibility` property), as RTXDI separates its resampling from the application's
/// visibility bridge. Its shader side is one file in Shaders/RenderPasses/ReSTIRDI/Visibility/,
/// which the final shading includes (Shaders/RenderPasses/ReSTIRDI/Visibility/FinalVisibility.glsl says what it defines). A new
/// rule is an entry here, its shader file, its row in docs/USAGE.md and its test; a knob only
/// that rule reads is declared with it (`declareOptions`), beside the rule's other entries.
struct VisibilityRule {
    const char* name;      ///< the `visibility` property's value
    const char* shaderFile; ///< its file, from Shaders/ (the include RESTIRDI_VISIBILITY_RULE_FILE opens it)
    bool readsTable;       ///< decides from the VisCache pass's table (traced as "Full" without one)
    bool cacheEstimator;   ///< the cache's own estimator: the one cachedCandidateVisibility may gate candidate tests with
    bool writesReservoirs; ///< stores into the final reservoirs, next frame's history
    /// Throws, naming the property, unless the VisCache pass's table is one the rule can read.
    std::function<void(const VisCacheBinding&)> checkTable;
    /// Sets the uniforms only this rule reads.
    std::function<void(ComputeVars&, const Scene&)> bind;
    /// Adds the options only this rule reads to ReSTIRDI's option table (their members are the
    /// "rule knobs" of ReSTIRDIOptions); the table calls it for every rule, in rule order.
    void (*declareOptions)(OptionTable<ReSTIRDIOptions>&) = nullptr;
};

/// Every rule, the default ("Full") first; the `visibility` option holds an index into it.
const std::vector<VisibilityRule>& visibilityRules();

} // namespace viscache
