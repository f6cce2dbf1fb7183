// ReSTIRDI's options are declared once, in its option table (ReSTIRDIOptions.h); these tests
// hold everything else that names them to it: the property table of docs/USAGE.md (name, type,
// range and default of every option, main options and ablations in their own tables, no row for
// an option that does not exist), the shaders' ReSTIRDIParams uniform block (the options'
// uniforms come from the table through a define; the block declares only what the pass sets
// each frame), and the visibility rules (each has a shader defining the rule interface).
#include "RenderPasses/ReSTIRDI/ReSTIRDIOptions.h"
#include "RenderPasses/ReSTIRDI/VisibilityRules.h"
#include <gtest/gtest.h>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace viscache::test {
namespace {

std::string readSource(const std::string& relative) {
    std::ifstream in(std::string(VISCACHE_SOURCE_DIR) + "/" + relative);
    EXPECT_TRUE(in) << "cannot read " << relative;
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

std::vector<std::string> linesOf(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
}

/// The rows of docs/USAGE.md's ReSTIRDI property tables: `main` those before the line that
/// starts the ablations' table ("Ablations and baselines"), the rest in `ablations`.
struct UsageRows {
    std::vector<std::string> main, ablations;
};

UsageRows reSTIRDIPropertyRows() {
    UsageRows rows;
    bool inSection = false, inTable = false, ablations = false;
    for (const std::string& line : linesOf(readSource("docs/USAGE.md"))) {
        if (line.rfind("## ", 0) == 0) inSection = line == "## ReSTIRDI";
        if (!inSection) continue;
        if (line.rfind("| property |", 0) == 0) inTable = true;
        else if (line.rfind("|", 0) != 0) inTable = false;
        if (line.find("Ablations and baselines") != std::string::npos) ablations = true;
        if (inTable && line.rfind("| `", 0) == 0) (ablations ? rows.ablations : rows.main).push_back(line);
    }
    return rows;
}

TEST(ReSTIRDIOptions, UsageTablesListEveryOptionWithItsTypeRangeAndDefault) {
    const auto& table = reSTIRDIOptionTable();
    const UsageRows rows = reSTIRDIPropertyRows();
    std::set<std::string> documented;
    for (const auto* group : {&rows.main, &rows.ablations})
        for (const std::string& row : *group) documented.insert(row.substr(3, row.find('`', 3) - 3));
    std::string expected;
    for (const auto& e : table.entries()) {
        const std::string prefix = table.usageRowPrefix(e);
        const bool ablation = e.group == OptionTable<ReSTIRDIOptions>::Group::Ablation;
        bool found = false;
        for (const std::string& row : ablation ? rows.ablations : rows.main) found = found || row.rfind(prefix, 0) == 0;
        EXPECT_TRUE(found) << "docs/USAGE.md, \"ReSTIRDI\": no row starting '" << prefix << "' in the "
                           << (ablation ? "ablations'" : "main") << " property table";
        documented.erase(e.name);
    }
    for (const std::string& name : documented) ADD_FAILURE() << "docs/USAGE.md documents '" << name << "', which ReSTIRDI does not have";
}

/// The member names of the GLSL uniform block `block` in `source`.
std::set<std::string> uniformBlockMembers(const std::string& source, const std::string& block) {
    const size_t start = source.find("uniform " + block + " {");
    EXPECT_NE(start, std::string::npos) << "no uniform block " << block;
    const std::string body = source.substr(start, source.find("};", start) - start);
    std::set<std::string> names;
    const std::regex member(R"(\b(?:uint|int|float|uvec2|vec2|vec4|uvec4)\s+(g\w+)\s*;)");
    for (auto it = std::sregex_iterator(body.begin(), body.end(), member); it != std::sregex_iterator(); ++it) names.insert((*it)[1]);
    return names;
}

TEST(ReSTIRDIOptions, TheParameterBlockDeclaresThePassUniformsAndTheOptionsThroughTheirDefine) {
    const std::string common = readSource("Shaders/RenderPasses/ReSTIRDI/ReSTIRDICommon.glsl");
    const size_t start = common.find("uniform ReSTIRDIParams {");
    ASSERT_NE(start, std::string::npos);
    const std::string block = common.substr(start, common.find("};", start) - start);
    EXPECT_NE(block.find("RESTIRDI_OPTION_UNIFORMS"), std::string::npos) << "the options' uniforms come from the pass's define";
    // What ReSTIRDI::bindStage sets each frame, and NEE++'s grid (its rule's bind): nothing else
    // is declared by hand, so an option never needs an edit of the block.
    const std::set<std::string> perFrame = {"gFrameDim", "gFrameIndex", "gHistoryValid", "gSpatialIteration", "gNeeGridOrigin",
                                            "gNeeGridScale"};
    EXPECT_EQ(uniformBlockMembers(common, "ReSTIRDIParams"), perFrame);
    // The define declares every option's uniform once, with the type the table binds.
    const std::string declared = reSTIRDIOptionTable().uniformDeclarations();
    for (const auto& e : reSTIRDIOptionTable().entries()) {
        if (e.uniform.empty()) continue;
        EXPECT_NE(declared.find(e.uniformType + " " + e.uniform + ";"), std::string::npos) << e.name;
        EXPECT_EQ(perFrame.count(e.uniform), 0u) << e.name << " sets a uniform the pass sets too";
    }
    EXPECT_NE(declared.find("uint gSeed; "), std::string::npos) << declared;
    EXPECT_NE(declared.find("float gSpatialRadius; "), std::string::npos) << declared;
}

TEST(ReSTIRDIOptions, EveryVisibilityRuleHasAShaderThatDefinesTheRuleInterface) {
    std::set<std::string> names;
    for (const VisibilityRule& rule : visibilityRules()) {
        EXPECT_TRUE(names.insert(rule.name).second) << "two rules named " << rule.name;
        const std::string shader = readSource(std::string("Shaders/") + rule.shaderFile);
        ASSERT_FALSE(shader.empty()) << rule.name << ": " << rule.shaderFile;
        // The table rules take the interface from the path they share.
        const bool viaTable = shader.find("#include \"RenderPasses/ReSTIRDI/Visibility/TableRule.glsl\"") != std::string::npos;
        EXPECT_EQ(viaTable, rule.readsTable) << rule.name << ": a rule reads the table exactly when it uses TableRule.glsl";
        for (const char* function : {"float finalVisibility(", "void finalVisibilityKnown("})
            EXPECT_TRUE(viaTable || shader.find(function) != std::string::npos) << rule.name << " defines no " << function;
    }
    EXPECT_EQ(std::string(visibilityRules().front().name), "Full") << "the default rule comes first";
}

TEST(ReSTIRDIOptions, DefaultsRoundTripAndBadValuesNameTheProperty) {
    const auto& table = reSTIRDIOptionTable();
    const Properties defaults = table.write(ReSTIRDIOptions{});
    EXPECT_EQ(table.write(table.parse(defaults)).toJson(), defaults.toJson());
    EXPECT_EQ(defaults.toJson().at("visibility"), "Full");
    try {
        table.parse(Properties(Properties::json{{"spatialRadius", 0.5}}));
        ADD_FAILURE() << "spatialRadius 0.5 accepted";
    } catch (const std::exception& e) {
        EXPECT_STREQ(e.what(), "ReSTIRDI: property 'spatialRadius' must be in [1, 1024], got 0.5");
    }
    try {
        table.parse(Properties(Properties::json{{"mode", "Sometimes"}}));
        ADD_FAILURE() << "mode \"Sometimes\" accepted";
    } catch (const std::exception& e) {
        EXPECT_STREQ(e.what(), "ReSTIRDI: property 'mode' must be one of \"NoResampling\", \"Temporal\", \"Spatial\", \"Spatiotemporal\", "
                               "got \"Sometimes\"");
    }
}

} // namespace
} // namespace viscache::test
