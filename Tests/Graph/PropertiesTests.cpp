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

/// The message of the viscache::Exception that reading `key` as T throws ("" if none).
template <typename T> std::string numberError(const char* text, const char* key) {
    try {
        Properties(json::parse(text)).get<T>(key, T{});
    } catch (const Exception& e) {
        return e.what();
    }
    return "";
}

TEST(Properties, NumbersOutsideTheTypeAreRefusedNotWrapped) {
    // Each used to be a silent wrap (-1 -> 4294967295), a float infinity, or undefined behaviour
    // (1e30 into an integer).
    EXPECT_EQ(numberError<uint32_t>(R"({"levels": -1})", "levels"),
              "property 'levels': expected an integer in 0..4294967295, got -1");
    EXPECT_EQ(numberError<uint32_t>(R"({"levels": 4294967296})", "levels"),
              "property 'levels': expected an integer in 0..4294967295, got 4294967296");
    EXPECT_EQ(numberError<int64_t>(R"({"spp": 1e30})", "spp"),
              "property 'spp': expected an integer in -9223372036854775808..9223372036854775807, got 1e+30");
    EXPECT_EQ(numberError<int>(R"({"n": 2.5})", "n"), "property 'n': expected an integer in -2147483648..2147483647, got 2.5");
    EXPECT_NE(numberError<float>(R"({"pMin": 1e300})", "pMin").find("property 'pMin': expected a number in"), std::string::npos);
    EXPECT_EQ(numberError<float>(R"({"pMin": true})", "pMin"), "property 'pMin': expected a number, got true");
}

TEST(Properties, NumbersInsideTheTypeAreRead) {
    Properties props(json::parse(R"({"a": 4.0, "b": -9223372036854775808, "c": 18446744073709551615, "d": 0.25})"));
    EXPECT_EQ(props.get<uint32_t>("a", 0), 4u);
    EXPECT_EQ(props.get<int64_t>("b", 0), std::numeric_limits<int64_t>::min());
    EXPECT_EQ(props.get<uint64_t>("c", 0), std::numeric_limits<uint64_t>::max());
    EXPECT_EQ(props.get<float>("d", 0.0f), 0.25f);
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
