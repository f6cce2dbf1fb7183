// Properties: a JSON object read with defaults; keys nobody read are reported by name.
#include "Core/Log.h"
#include "RenderGraph/Properties.h"
#include <gtest/gtest.h>

namespace viscache {
namespace {

using json = Properties::json;

TEST(Properties, MissingKeyYieldsTheDefault) {
    Properties props(json::parse(R"({"a": 2})"));
    EXPECT_EQ(props.get<int>("a", 7), 2);
    EXPECT_EQ(props.get<int>("b", 7), 7);
}

TEST(Properties, KeysNeverReadAreUnknown) {
    Properties props(json::parse(R"({"known": 1, "typo": 2})"));
    props.get<int>("known", 0);
    EXPECT_EQ(props.unknownKeys(), std::set<std::string>{"typo"});
}

TEST(Properties, WarnUnknownKeysNamesTheOwnerAndEachKey) {
    Properties props(json::parse(R"({"known": 1, "first": 2, "second": 3})"));
    props.get<int>("known", 0);
    ::testing::internal::CaptureStderr();
    props.warnUnknownKeys("MyPass");
    const std::string logged = ::testing::internal::GetCapturedStderr();
    EXPECT_NE(logged.find("MyPass: unknown property 'first'"), std::string::npos) << logged;
    EXPECT_NE(logged.find("MyPass: unknown property 'second'"), std::string::npos) << logged;
    EXPECT_EQ(logged.find("'known'"), std::string::npos) << logged;
}

TEST(Properties, AllKeysReadMeansNoWarning) {
    Properties props(json::parse(R"({"known": 1})"));
    props.get<int>("known", 0);
    ::testing::internal::CaptureStderr();
    props.warnUnknownKeys("MyPass");
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

TEST(Properties, ValueOfTheWrongTypeNamesTheKey) {
    Properties props(json::parse(R"({"count": "three"})"));
    try {
        props.get<int>("count", 0);
        FAIL() << "expected an exception";
    } catch (const Exception& e) {
        EXPECT_NE(std::string(e.what()).find("property 'count': expected an integer"), std::string::npos) << e.what();
    }
}

TEST(Properties, OnlyAJsonObjectIsAccepted) {
    EXPECT_THROW(Properties(json::parse("[1, 2]")), Exception);
    EXPECT_THROW(Properties(json(3)), Exception);
}

TEST(Properties, RoundTripsThroughJson) {
    Properties props;
    props.set("samplePattern", std::string("Stratified"));
    props.set("count", 4);
    EXPECT_EQ(props.toJson().dump(), R"({"samplePattern":"Stratified","count":4})");
}

} // namespace
} // namespace viscache
