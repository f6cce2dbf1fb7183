// Runtime GLSL compilation, reflection-driven binding by name, the SPIR-V cache and errors.
#include "Core/ComputeProgram.h"
#include "Core/RenderContext.h"
#include "Support/GpuTest.h"
#include "Support/ScratchDirectory.h"
#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace viscache::test {
namespace {

const char* kFillShader = R"(#version 460
layout(local_size_x = 64) in;
layout(std140) uniform FillParams { uint gCount; uint gScale; vec2 gUnused; };
layout(std430) buffer Output { uint gValues[]; };
void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i < gCount) gValues[i] = i * gScale;
}
)";

class ComputeProgramTest : public GpuTest {};

TEST_F(ComputeProgramTest, DispatchWritesEveryThreadThroughVariablesBoundByName) {
    auto program = ComputeProgram::createFromSource(device, kFillShader, "FillTest.comp");
    EXPECT_EQ(program->workgroupSize(), uvec3(64, 1, 1));
    ComputeVars vars(program);
    const uint32_t count = 1000;
    auto out = Buffer::create(device, count * 4, MemoryUsage::GpuOnly);
    vars.setBuffer("Output", out);
    vars.set("gCount", count);
    vars.set("gScale", 3u);
    ctx->begin();
    ctx->dispatch(vars, uvec3(count, 1, 1));
    ctx->submit();
    auto values = out->read<uint32_t>();
    for (uint32_t i = 0; i < count; ++i) ASSERT_EQ(values[i], i * 3) << "at " << i;
}

TEST_F(ComputeProgramTest, UnknownVariableNamesTheVariableAndTheProgram) {
    auto program = ComputeProgram::createFromSource(device, kFillShader, "FillTest.comp");
    ComputeVars vars(program);
    try {
        vars.set("gCuont", 1u);
        FAIL() << "expected an error";
    } catch (const Exception& e) {
        EXPECT_NE(std::string(e.what()).find("FillTest.comp: no uniform named 'gCuont'"), std::string::npos) << e.what();
    }
    EXPECT_THROW(vars.set("gCount", 1.0), Exception) << "an 8-byte double for a 4-byte uint must be refused";
    EXPECT_THROW(vars.setBuffer("Outptu", nullptr), Exception);
}

TEST_F(ComputeProgramTest, UnboundBufferIsReportedAtDispatch) {
    auto program = ComputeProgram::createFromSource(device, kFillShader, "FillTest.comp");
    ComputeVars vars(program);
    ctx->begin();
    try {
        ctx->dispatch(vars, uvec3(1));
        FAIL() << "expected an error";
    } catch (const Exception& e) {
        EXPECT_NE(std::string(e.what()).find("'Output' is not bound"), std::string::npos) << e.what();
    }
    ctx->submit();
}

TEST_F(ComputeProgramTest, CompileErrorNamesFileAndLineAndQuotesTheSource) {
    const char* broken = "#version 460\nlayout(local_size_x = 1) in;\nvoid main() {\n    float x = undefinedThing;\n}\n";
    try {
        ComputeProgram::createFromSource(device, broken, "Broken.comp");
        FAIL() << "expected a compile error";
    } catch (const Exception& e) {
        std::string msg = e.what();
        EXPECT_NE(msg.find("Broken.comp:4: error:"), std::string::npos) << msg;
        EXPECT_NE(msg.find("undefinedThing"), std::string::npos) << msg;
        EXPECT_NE(msg.find("    float x = undefinedThing;"), std::string::npos) << msg;
    }
}

TEST_F(ComputeProgramTest, ErrorInAnIncludedFileNamesThatFile) {
    namespace fs = std::filesystem;
    ScratchDirectory scratch;
    const fs::path& dir = scratch.path();
    fs::create_directories(dir / "Lib");
    std::ofstream(dir / "Lib" / "Bad.glsl") << "float helper() {\n  return missingSymbol;\n}\n";
    std::ofstream(dir / "Main.comp") << "#version 460\n#include \"Lib/Bad.glsl\"\nlayout(local_size_x = 1) in;\nvoid main() {}\n";
    ShaderCompiler compiler(dir.string(), "");
    try {
        compiler.compileCompute("Main.comp", {});
        FAIL() << "expected a compile error";
    } catch (const Exception& e) {
        std::string msg = e.what();
        EXPECT_NE(msg.find("Lib/Bad.glsl:2: error:"), std::string::npos) << msg;
        EXPECT_NE(msg.find("return missingSymbol;"), std::string::npos) << msg;
    }
}

TEST_F(ComputeProgramTest, SpirvCacheIsHitForSameSourceAndMissedWhenADefineChanges) {
    namespace fs = std::filesystem;
    ScratchDirectory scratch;
    const fs::path cache = scratch.path() / "spirv-cache";
    ShaderCompiler compiler(device->shaderDir(), cache.string());
    auto first = compiler.compileComputeSource(kFillShader, "FillTest.comp", {{"A", "1"}});
    auto second = compiler.compileComputeSource(kFillShader, "FillTest.comp", {{"A", "1"}});
    auto third = compiler.compileComputeSource(kFillShader, "FillTest.comp", {{"A", "2"}});
    EXPECT_FALSE(first.fromCache);
    EXPECT_TRUE(second.fromCache);
    EXPECT_FALSE(third.fromCache);
    EXPECT_EQ(first.spirv, second.spirv);
    ASSERT_NE(second.reflection.findUniform("gScale"), nullptr);
    EXPECT_EQ(second.reflection.findUniform("gScale")->offset, 4u);
}

TEST_F(ComputeProgramTest, DefinesReachTheShader) {
    const char* src = "#version 460\nlayout(local_size_x = 1) in;\nlayout(std430) buffer Output { uint gValue; };\n"
                      "void main() { gValue = VALUE; }\n";
    auto program = ComputeProgram::createFromSource(device, src, "Define.comp", {{"VALUE", "42u"}});
    ComputeVars vars(program);
    auto out = Buffer::create(device, 4);
    vars.setBuffer("Output", out);
    ctx->begin();
    ctx->dispatch(vars, uvec3(1));
    ctx->submit();
    EXPECT_EQ(out->read<uint32_t>()[0], 42u);
}

TEST_F(ComputeProgramTest, TimersReportEveryRegion) {
    auto program = ComputeProgram::createFromSource(device, kFillShader, "FillTest.comp");
    ComputeVars vars(program);
    auto out = Buffer::create(device, 4096 * 4);
    vars.setBuffer("Output", out);
    vars.set("gCount", 4096u);
    vars.set("gScale", 1u);
    ctx->begin();
    ctx->beginTimer("fill");
    ctx->dispatch(vars, uvec3(4096, 1, 1));
    ctx->endTimer("fill");
    ctx->submit();
    ASSERT_EQ(ctx->timings().size(), 1u);
    EXPECT_EQ(ctx->timings()[0].first, "fill");
    EXPECT_GE(ctx->timings()[0].second, 0.0);
}

} // namespace
} // namespace viscache::test
