// RenderPassReflection: the declared channels of a pass, found by name.
#include "Core/Error.h"
#include "RenderGraph/RenderPassReflection.h"
#include <gtest/gtest.h>

namespace viscache {
namespace {

TEST(RenderPassReflection, FieldsKeepTheirKindAndSettings) {
    RenderPassReflection reflection;
    reflection.addInput("posW", "world position").setOptional();
    reflection.addOutput("color", "shaded color").setFormat(ResourceFormat::RGBA16Float).setSize(4, 2);
    reflection.addInputOutput("accum", "running sum");
    reflection.addInternal("scratch", "temporary");
    ASSERT_EQ(reflection.fields().size(), 4u);

    const auto* posW = reflection.findField("posW");
    ASSERT_NE(posW, nullptr);
    EXPECT_TRUE(posW->isInput());
    EXPECT_FALSE(posW->isOutput());
    EXPECT_TRUE(posW->optional);

    const auto* color = reflection.findField("color");
    ASSERT_NE(color, nullptr);
    EXPECT_EQ(color->format, ResourceFormat::RGBA16Float);
    EXPECT_EQ(color->width, 4u);
    EXPECT_EQ(color->height, 2u);

    const auto* accum = reflection.findField("accum");
    EXPECT_TRUE(accum->isInput() && accum->isOutput());
    const auto* scratch = reflection.findField("scratch");
    EXPECT_FALSE(scratch->isInput() || scratch->isOutput());
}

TEST(RenderPassReflection, UnknownFieldIsNotFound) {
    RenderPassReflection reflection;
    reflection.addOutput("color", "");
    EXPECT_EQ(reflection.findField("colour"), nullptr);
}

TEST(RenderPassReflection, FieldNameDeclaredTwiceThrows) {
    RenderPassReflection reflection;
    reflection.addInput("color", "");
    EXPECT_THROW(reflection.addOutput("color", ""), Exception);
}

TEST(RenderPassReflection, FieldNameWithADotThrows) {
    RenderPassReflection reflection;
    EXPECT_THROW(reflection.addOutput("a.b", ""), Exception);
}

} // namespace
} // namespace viscache
