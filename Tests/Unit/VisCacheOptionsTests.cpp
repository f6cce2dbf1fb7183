// The VisCache pass's options table (VisCacheOptions.h) against docs/USAGE.md, "VisCache", whose
// two property tables (the main options, then the ablations and baselines) must hold a row per
// option with exactly the table's name, type and default; and parsing and writing the
// properties: a round trip keeps every value and getProperties()'s order, and the refusals keep
// the messages scripts match (Tests/Python/test_faults.py).
#include "RenderPasses/VisCache/VisCacheOptions.h"
#include <gtest/gtest.h>
#include <algorithm>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <string>
#include <vector>

namespace viscache {
namespace {

using Group = OptionTable<VisCacheOptions>::Group;

/// The rows of the property tables in USAGE.md's VisCache section, by group: those before the
/// line "Ablations and baselines: ..." are Main, those after it Ablation.
std::map<Group, std::vector<std::string>> usageRows() {
    std::ifstream in(std::string(VISCACHE_SOURCE_DIR) + "/docs/USAGE.md");
    EXPECT_TRUE(in) << "docs/USAGE.md";
    std::map<Group, std::vector<std::string>> rows;
    bool inSection = false, inTable = false;
    Group group = Group::Main;
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("## ", 0) == 0) inSection = line == "## VisCache";
        if (!inSection) continue;
        if (line.rfind("Ablations and baselines", 0) == 0) group = Group::Ablation;
        if (line == "| property | type, unit, range | default | meaning |") inTable = true;
        else if (line.rfind("|", 0) != 0) inTable = false;
        else if (inTable && line.rfind("| `", 0) == 0) rows[group].push_back(line);
    }
    return rows;
}

std::string rowName(const std::string& row) { return row.substr(3, row.find('`', 3) - 3); }

TEST(VisCacheOptions, EveryOptionHasItsRowInTheRightTableOfUsage) {
    const auto& table = visCacheOptionTable();
    auto rows = usageRows();
    ASSERT_FALSE(rows[Group::Main].empty()) << "no property table in docs/USAGE.md, \"VisCache\"";
    ASSERT_FALSE(rows[Group::Ablation].empty()) << "no table after \"Ablations and baselines\"";
    for (const auto& e : table.entries()) {
        const std::string prefix = table.usageRowPrefix(e) + " ";
        const Group other = e.group == Group::Main ? Group::Ablation : Group::Main;
        int found = 0;
        for (const std::string& row : rows[e.group]) found += row.rfind(prefix, 0) == 0;
        EXPECT_EQ(found, 1) << "docs/USAGE.md, \"VisCache\", "
                            << (e.group == Group::Main ? "the main table" : "the table of ablations and baselines")
                            << ", needs one row beginning\n" << prefix;
        for (const std::string& row : rows[other])
            EXPECT_NE(rowName(row), e.name) << "'" << e.name << "' is in the wrong table of docs/USAGE.md: " << row;
    }
}

TEST(VisCacheOptions, UsageHasNoRowForAPropertyThePassDoesNotHave) {
    const std::vector<std::string> names = visCacheOptionTable().names();
    for (const auto& [group, rows] : usageRows())
        for (const std::string& row : rows)
            EXPECT_TRUE(std::find(names.begin(), names.end(), rowName(row)) != names.end()) << "stale row in docs/USAGE.md: " << row;
}

/// Every property, none at its default (floats exact in binary, so they compare equal).
Properties::json nonDefaults() {
    return Properties::json{{"levels", 6},
                            {"cellPixels", 8.0},
                            {"varThreshold", 0.125},
                            {"pMin", 0.25},
                            {"fireflyBudget", 2.5},
                            {"muMin", 0.125},
                            {"trustThreshold", 8},
                            {"maxHistory", 512},
                            {"refineVariance", 0.0625},
                            {"dirResolution", 16},
                            {"normalResolution", 2},
                            {"distanceBinsPerOctave", 3},
                            {"maxMonotoneBins", 7},
                            {"jitter", true},
                            {"distanceLod", false},
                            {"varianceGatedWrites", false},
                            {"subgroupCombining", false},
                            {"eviction", false},
                            {"distanceMonotonicity", true},
                            {"fixedProbability", true},
                            {"decayPeriod", 16},
                            {"capacity", 65536},
                            {"keyMode", "PosPos"},
                            {"seed", 7},
                            {"statistics", true},
                            {"fallback", false},
                            {"fallbackTriangles", 100},
                            {"fallbackBoxCrossings", 12.5}};
}

TEST(VisCacheOptions, PropertiesRoundTripInGetPropertiesOrder) {
    const auto& table = visCacheOptionTable();
    const Properties in(nonDefaults());
    const VisCacheOptions o = table.parse(in);
    o.validate();
    EXPECT_EQ(table.write(o).toJson(), in.toJson());
    EXPECT_EQ(table.write(table.parse(table.write(o))).toJson(), in.toJson());
    EXPECT_EQ(o.flags, shader::kFlagJitter | shader::kFlagMonotonicity | shader::kFlagFixedProbability);
    EXPECT_EQ(o.keyMode, shader::kModePosPos);
    EXPECT_EQ(o.maxCasRetries, VisCacheConfig{}.maxCasRetries) << "not a property";
    EXPECT_TRUE(in.unknownKeys().empty()) << "parse() reads every property";

    // Defaults come back in the order getProperties() has always reported them.
    const Properties::json defaults = table.write(VisCacheOptions{}).toJson();
    std::vector<std::string> keys;
    for (auto it = defaults.begin(); it != defaults.end(); ++it) keys.push_back(it.key());
    EXPECT_EQ(keys, (std::vector<std::string>{"levels", "cellPixels", "varThreshold", "pMin", "fireflyBudget", "muMin",
                                              "trustThreshold", "maxHistory", "refineVariance", "dirResolution",
                                              "normalResolution", "distanceBinsPerOctave", "maxMonotoneBins", "jitter",
                                              "distanceLod", "varianceGatedWrites", "subgroupCombining", "eviction",
                                              "distanceMonotonicity", "fixedProbability", "decayPeriod", "capacity", "keyMode",
                                              "seed", "statistics", "fallback", "fallbackTriangles",
                                              "fallbackBoxCrossings"}));
    EXPECT_EQ(table.parse(Properties()).flags, shader::kDefaultFlags);
    EXPECT_EQ(defaults.at("keyMode"), "PosNormDirDist");
}

TEST(VisCacheOptions, OneFlagPropertySetsOrClearsOnlyItsBit) {
    const auto& table = visCacheOptionTable();
    EXPECT_EQ(table.parse(Properties(Properties::json{{"jitter", true}})).flags, shader::kDefaultFlags | shader::kFlagJitter);
    EXPECT_EQ(table.parse(Properties(Properties::json{{"eviction", false}})).flags, shader::kDefaultFlags & ~shader::kFlagEviction);
}

std::string refusal(const Properties::json& props) {
    try {
        visCacheOptionTable().parse(Properties(props)).validate();
    } catch (const Exception& e) {
        return e.what();
    }
    return "(accepted)";
}

// The numbers' ranges are checked by VisCacheOptions::validate(), not by the table, so the range
// each row states ("1–8", "(0, 1]", "≥ 0") is held to it here: its bounds are accepted, what
// lies just outside is refused naming the property.
TEST(VisCacheOptions, TheRangesUsageStatesAreTheRangesValidateChecks) {
    const std::regex closed("(-?[0-9.]+)–([0-9.]+)"), leftOpen("\\((-?[0-9.]+), ([0-9.]+)\\]"), atLeast("≥ (-?[0-9.]+)");
    // trustThreshold must not exceed maxHistory: room for both at their bounds.
    const Properties::json base{{"trustThreshold", 1}, {"maxHistory", 65535}};
    int checked = 0;
    for (const auto& e : visCacheOptionTable().entries()) {
        const bool integer = e.typeText.rfind("integer", 0) == 0;
        if (!integer && e.typeText.rfind("number", 0) != 0) continue;
        std::smatch m;
        std::optional<double> lo, hi;
        bool openLo = false;
        if (std::regex_search(e.typeText, m, leftOpen)) lo = std::stod(m[1]), hi = std::stod(m[2]), openLo = true;
        else if (std::regex_search(e.typeText, m, closed)) lo = std::stod(m[1]), hi = std::stod(m[2]);
        else if (std::regex_search(e.typeText, m, atLeast)) lo = std::stod(m[1]);
        else continue;
        const double step = integer ? 1.0 : 1e-3;
        auto with = [&](double v) {
            Properties::json props = base;
            props[e.name] = integer ? Properties::json(int64_t(v)) : Properties::json(v);
            return refusal(props);
        };
        const std::string names = "'" + e.name + "'";
        if (openLo) {
            EXPECT_NE(with(*lo).find(names), std::string::npos) << e.name << " = " << *lo << ": " << with(*lo);
        } else {
            EXPECT_EQ(with(*lo), "(accepted)") << e.name << " = " << *lo;
            if (!(integer && *lo == 0.0)) { // below 0 an unsigned property is refused as no such integer
                EXPECT_NE(with(*lo - step).find(names), std::string::npos) << e.name << " = " << *lo - step << ": " << with(*lo - step);
            }
        }
        if (hi) {
            EXPECT_EQ(with(*hi), "(accepted)") << e.name << " = " << *hi;
            EXPECT_NE(with(*hi + step).find(names), std::string::npos) << e.name << " = " << *hi + step << ": " << with(*hi + step);
        }
        ++checked;
    }
    EXPECT_EQ(checked, 14) << "every ranged number of the table";
}

TEST(VisCacheOptions, RefusalsKeepTheirMessages) {
    EXPECT_EQ(refusal({{"levels", 9}}), "VisCache: 'levels' must be in [1, 8], got 9");
    EXPECT_EQ(refusal({{"trustThreshold", 600}, {"maxHistory", 512}}),
              "VisCache: 'trustThreshold' (600) must not exceed 'maxHistory' (512)");
    EXPECT_EQ(refusal({{"keyMode", "Foo"}}), "VisCache: property 'keyMode' must be \"PosNormDirDist\" or \"PosPos\", got \"Foo\"");
    EXPECT_EQ(refusal({{"fallbackBoxCrossings", -1.0}}), "VisCache: property 'fallbackBoxCrossings' must be a number >= 0, got -1");
    EXPECT_EQ(refusal({{"keyMode", 2}}), "property 'keyMode': expected a string, got 2");
    EXPECT_EQ(refusal({{"jitter", 1}}), "property 'jitter': expected a boolean, got 1");
}

} // namespace
} // namespace viscache
