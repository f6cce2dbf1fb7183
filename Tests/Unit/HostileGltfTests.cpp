// Every file of Tests/Data/gltf/hostile/ against its entry in expected.json: the importer must
// refuse it with a message holding every listed substring (the file name, the JSON path and
// what was expected), or load it with such a warning, or load it into the listed counts.
// Each file is imported twice, from disk and from memory, and both must answer the same.
#include "Core/Error.h"
#include "Scene/SceneImporter.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

using namespace viscache;
using nlohmann::json;

namespace {

const std::filesystem::path& hostileDirectory() {
    static const std::filesystem::path dir = std::filesystem::path(VISCACHE_SOURCE_DIR) / "Tests/Data/gltf/hostile";
    return dir;
}

json readManifest() {
    std::ifstream in(hostileDirectory() / "expected.json");
    if (!in) return json::object();
    return json::parse(in);
}

struct HostileCase {
    std::string file;
    json expectation;
};

void PrintTo(const HostileCase& hostileCase, std::ostream* os) { *os << hostileCase.file; }

std::vector<HostileCase> hostileCases() {
    std::vector<HostileCase> cases;
    const json manifest = readManifest(); // named: items() of a temporary would dangle in the loop
    for (const auto& [file, expectation] : manifest.items()) cases.push_back({file, expectation});
    return cases;
}

std::vector<uint8_t> readBytes(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), {});
}

/// The outcome of one import: the message of the refusal, or the scene.
struct Outcome {
    bool refused = false;
    std::string message;
    SceneData scene;
};

template <typename Import>
Outcome runImport(Import import) {
    Outcome outcome;
    try {
        outcome.scene = import();
    } catch (const Exception& e) {
        outcome.refused = true;
        outcome.message = e.what();
    }
    return outcome;
}

void expectContainsAll(const std::string& text, const json& substrings) {
    for (const json& substring : substrings)
        EXPECT_NE(text.find(substring.get<std::string>()), std::string::npos)
            << "expected \"" << substring.get<std::string>() << "\" in:\n  " << text;
}

void checkOutcome(const Outcome& outcome, const json& expectation) {
    if (expectation.contains("error")) {
        ASSERT_TRUE(outcome.refused) << "the file loaded; expected an error containing " << expectation["error"].dump();
        expectContainsAll(outcome.message, expectation["error"]);
        return;
    }
    ASSERT_FALSE(outcome.refused) << "refused: " << outcome.message;
    if (expectation.contains("warning")) {
        const auto& warnings = outcome.scene.warnings;
        const bool found = std::any_of(warnings.begin(), warnings.end(), [&](const std::string& warning) {
            for (const json& substring : expectation["warning"])
                if (warning.find(substring.get<std::string>()) == std::string::npos) return false;
            return true;
        });
        std::string all;
        for (const std::string& warning : warnings) all += "\n  " + warning;
        EXPECT_TRUE(found) << "no warning contains all of " << expectation["warning"].dump() << "; warnings:" << all;
    }
    if (expectation.contains("loads")) {
        EXPECT_EQ(outcome.scene.meshes.size(), expectation["loads"].value("meshes", size_t(0)));
        EXPECT_EQ(outcome.scene.instances.size(), expectation["loads"].value("instances", size_t(0)));
    }
}

class HostileGltf : public ::testing::TestWithParam<HostileCase> {};

TEST_P(HostileGltf, FromDiskGivesTheExpectedAnswer) {
    const std::filesystem::path path = hostileDirectory() / GetParam().file;
    checkOutcome(runImport([&] { return importScene(path.string()); }), GetParam().expectation);
}

TEST_P(HostileGltf, FromMemoryGivesTheExpectedAnswer) {
    const std::filesystem::path path = hostileDirectory() / GetParam().file;
    const std::vector<uint8_t> bytes = readBytes(path);
    checkOutcome(runImport([&] { return importSceneFromMemory(bytes, GetParam().file, hostileDirectory().string()); }),
                 GetParam().expectation);
}

std::string caseName(const ::testing::TestParamInfo<HostileCase>& info) {
    std::string name = info.param.file;
    std::replace_if(name.begin(), name.end(), [](char c) { return !std::isalnum(static_cast<unsigned char>(c)); }, '_');
    return name;
}

INSTANTIATE_TEST_SUITE_P(Hostile, HostileGltf, ::testing::ValuesIn(hostileCases()), caseName);

TEST(HostileGltfManifest, ListsEveryFileOfTheDirectoryAndNoOther) {
    const json manifest = readManifest();
    ASSERT_GE(manifest.size(), 15u) << "expected.json is missing or nearly empty";
    std::set<std::string> files;
    for (const auto& entry : std::filesystem::directory_iterator(hostileDirectory()))
        if (entry.path().filename() != "expected.json") files.insert(entry.path().filename().string());
    std::set<std::string> listed;
    for (const auto& [file, expectation] : manifest.items()) {
        listed.insert(file);
        EXPECT_TRUE(expectation.contains("error") || expectation.contains("warning") || expectation.contains("loads"))
            << file << ": expected an \"error\", \"warning\" or \"loads\" entry";
        if (expectation.contains("error")) {
            EXPECT_EQ(expectation["error"].at(0), file) << file << ": an error must name the file first";
        }
    }
    EXPECT_EQ(files, listed);
}

} // namespace
