// The render graph's contract, one behaviour per test: edges, culling, ordering, resources,
// the per-graph dictionary and the pass hooks (Falcor's RenderGraph semantics).
#include "GraphTest.h"
#include "Scene/Scene.h"

namespace viscache::test {
namespace {

const char* kSource = R"({"outputs": ["out"]})";
const char* kFilter = R"({"inputs": ["in"], "outputs": ["out"]})";

::testing::AssertionResult contains(const std::string& text, const std::string& part) {
    if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "'" << text << "' does not contain '" << part << "'";
}

using Names = std::vector<std::string>;

/// The smallest real scene: one triangle, one material, one camera.
std::shared_ptr<Scene> oneTriangleScene(std::shared_ptr<Device> device) {
    SceneData data;
    data.sourcePath = "one-triangle";
    data.materials.push_back(Material{});
    Mesh mesh;
    mesh.name = "triangle[0]";
    mesh.positions = {vec3(0, 0, 0), vec3(1, 0, 0), vec3(0, 1, 0)};
    mesh.normals = {vec3(0, 0, 1), vec3(0, 0, 1), vec3(0, 0, 1)};
    mesh.indices = {0, 1, 2};
    data.meshes.push_back(mesh);
    data.instances.push_back(MeshInstance{});
    data.cameras.push_back(Camera{});
    return Scene::create(std::move(device), std::move(data));
}

// ---- Edges -----------------------------------------------------------------------------------

TEST_F(GraphTest, DataEdgeClosingACycleThrowsNamingTheCycle) {
    channelPass("A", kFilter);
    channelPass("B", kFilter);
    channelPass("C", kFilter);
    graph->addEdge("A.out", "B.in");
    graph->addEdge("B.out", "C.in");
    const std::string message = errorOf([&] { graph->addEdge("C.out", "A.in"); });
    EXPECT_TRUE(contains(message, "TestGraph"));
    EXPECT_TRUE(contains(message, "cycle: C -> A -> B -> C"));
}

TEST_F(GraphTest, ExecutionEdgeClosingACycleThroughDataEdgesThrows) {
    channelPass("A", kSource);
    channelPass("B", kFilter);
    graph->addEdge("A.out", "B.in");
    const std::string message = errorOf([&] { graph->addEdge("B", "A"); });
    EXPECT_TRUE(contains(message, "cycle: B -> A -> B"));
}

TEST_F(GraphTest, EdgeFromAPassToItselfIsACycle) {
    channelPass("A", kFilter);
    EXPECT_TRUE(contains(errorOf([&] { graph->addEdge("A.out", "A.in"); }), "cycle: A -> A"));
    EXPECT_TRUE(contains(errorOf([&] { graph->addEdge("A", "A"); }), "cycle: A -> A"));
}

TEST_F(GraphTest, RejectedCycleEdgeLeavesTheGraphUnchanged) {
    channelPass("A", kFilter);
    channelPass("B", kFilter);
    channelPass("S", kSource);
    graph->addEdge("A.out", "B.in");
    errorOf([&] { graph->addEdge("B.out", "A.in"); });
    EXPECT_NO_THROW(graph->addEdge("S.out", "A.in")); // A.in is still free
}

TEST_F(GraphTest, SecondEdgeIntoOneInputThrowsNamingBothEnds) {
    channelPass("A", kSource);
    channelPass("B", kSource);
    channelPass("C", kFilter);
    graph->addEdge("A.out", "C.in");
    const std::string message = errorOf([&] { graph->addEdge("B.out", "C.in"); });
    EXPECT_TRUE(contains(message, "input 'C.in' already has an edge from 'A.out'"));
}

TEST_F(GraphTest, EdgeNamingAnUnknownPassThrowsNamingIt) {
    channelPass("B", kFilter);
    EXPECT_TRUE(contains(errorOf([&] { graph->addEdge("Missing.out", "B.in"); }), "no pass named 'Missing'"));
}

TEST_F(GraphTest, EdgeNamingAnUnknownFieldThrowsNamingItAndTheChoices) {
    channelPass("A", kSource);
    channelPass("B", kFilter);
    const std::string message = errorOf([&] { graph->addEdge("A.colour", "B.in"); });
    EXPECT_TRUE(contains(message, "pass 'A' has no field 'colour'"));
    EXPECT_TRUE(contains(message, "out (output)"));
}

TEST_F(GraphTest, DataEdgeMustRunFromAnOutputToAnInput) {
    channelPass("A", kFilter);
    channelPass("B", kFilter);
    EXPECT_TRUE(contains(errorOf([&] { graph->addEdge("A.in", "B.in"); }), "'A.in' is an input field"));
    EXPECT_TRUE(contains(errorOf([&] { graph->addEdge("A.out", "B.out"); }), "'B.out' is an output field"));
}

TEST_F(GraphTest, EdgeMixingAFieldAndAPassThrows) {
    channelPass("A", kSource);
    channelPass("B", kFilter);
    EXPECT_TRUE(contains(errorOf([&] { graph->addEdge("A.out", "B"); }), "edge 'A.out' -> 'B'"));
}

TEST_F(GraphTest, MarkOutputRequiresAnOutputField) {
    channelPass("B", kFilter);
    EXPECT_TRUE(contains(errorOf([&] { graph->markOutput("B.in"); }), "'B.in' is an input field, not an output"));
    EXPECT_TRUE(contains(errorOf([&] { graph->markOutput("B.nothing"); }), "no field 'nothing'"));
    EXPECT_TRUE(contains(errorOf([&] { graph->markOutput("B"); }), "\"Pass.field\""));
}

TEST_F(GraphTest, PassNamesAreUnique) {
    channelPass("A", kSource);
    EXPECT_TRUE(contains(errorOf([&] { channelPass("A", kSource); }), "a pass named 'A' already exists"));
}

TEST_F(GraphTest, RemovingAPassRemovesItsEdgesAndOutputs) {
    channelPass("A", kSource);
    channelPass("B", kFilter);
    graph->addEdge("A.out", "B.in");
    graph->markOutput("A.out");
    graph->markOutput("B.out");
    graph->removePass("A");
    EXPECT_EQ(graph->getPassNames(), Names{"B"});
    EXPECT_EQ(graph->getOutputs(), Names{"B.out"});
    EXPECT_TRUE(contains(errorOf([&] { graph->compile(*ctx); }), "input 'B.in' is not connected"));
    channelPass("A", kSource);
    EXPECT_NO_THROW(graph->addEdge("A.out", "B.in")); // the old edge into B.in is gone
}

// ---- Compilation -----------------------------------------------------------------------------

TEST_F(GraphTest, CompileWithoutAMarkedOutputThrows) {
    channelPass("A", kSource);
    const std::string message = errorOf([&] { graph->compile(*ctx); });
    EXPECT_TRUE(contains(message, "RenderGraph 'TestGraph'"));
    EXPECT_TRUE(contains(message, "no output is marked"));
}

TEST_F(GraphTest, UnconnectedRequiredInputFailsCompileNamingPassAndField) {
    channelPass("A", kSource);
    channelPass("B", kFilter);
    graph->markOutput("B.out");
    EXPECT_TRUE(contains(errorOf([&] { graph->compile(*ctx); }), "input 'B.in' is not connected"));
}

TEST_F(GraphTest, OptionalInputLeftUnconnectedIsNotBound) {
    channelPass("B", R"({"optionalInputs": ["extra"], "outputs": ["out"]})");
    graph->markOutput("B.out");
    renderFrame();
    EXPECT_EQ(statistic("B", "executions"), 1);
    EXPECT_EQ(statistic("B", "boundOptionalInputs"), 0);
}

TEST_F(GraphTest, OptionalInputWithAnEdgeIsBound) {
    channelPass("A", kSource);
    channelPass("B", R"({"optionalInputs": ["extra"], "outputs": ["out"]})");
    graph->addEdge("A.out", "B.extra");
    graph->markOutput("B.out");
    renderFrame();
    EXPECT_EQ(statistic("B", "boundOptionalInputs"), 1);
}

TEST_F(GraphTest, PassesThatFeedNoMarkedOutputAreCulled) {
    channelPass("A", kSource);
    channelPass("B", kFilter);
    channelPass("Lonely", kSource);
    channelPass("SideBranch", kFilter);
    graph->addEdge("A.out", "B.in");
    graph->addEdge("A.out", "SideBranch.in");
    graph->markOutput("B.out");
    renderFrame();
    EXPECT_EQ(graph->getExecutionOrder(), (Names{"A", "B"}));
    EXPECT_EQ(statistic("Lonely", "executions"), 0);
    EXPECT_EQ(statistic("SideBranch", "executions"), 0);
}

TEST_F(GraphTest, ProducersRunBeforeConsumersWhateverTheCreationOrder) {
    channelPass("Consumer", kFilter);
    channelPass("Producer", kSource);
    graph->addEdge("Producer.out", "Consumer.in");
    graph->markOutput("Consumer.out");
    graph->compile(*ctx);
    EXPECT_EQ(graph->getExecutionOrder(), (Names{"Producer", "Consumer"}));
}

TEST_F(GraphTest, ExecutionEdgeKeepsAndOrdersAPassThatFeedsNoOutput) {
    channelPass("Shade", kSource);
    channelPass("Prepare", kSource);
    graph->addEdge("Prepare", "Shade");
    graph->markOutput("Shade.out");
    renderFrame();
    EXPECT_EQ(graph->getExecutionOrder(), (Names{"Prepare", "Shade"}));
    EXPECT_EQ(graph->getDictionary().get<Names>("executionLog"), (Names{"Prepare", "Shade"}));
}

TEST_F(GraphTest, IndependentPassesKeepTheirCreationOrder) {
    channelPass("A", kSource);
    channelPass("B", kSource);
    channelPass("C", kSource);
    graph->addEdge("C", "A");
    for (const char* output : {"A.out", "B.out", "C.out"}) graph->markOutput(output);
    graph->compile(*ctx);
    // A waits for C; B is ready first among the rest, so ties resolve by creation order.
    EXPECT_EQ(graph->getExecutionOrder(), (Names{"B", "C", "A"}));
}

TEST_F(GraphTest, MismatchedFormatsAcrossAnEdgeFailCompile) {
    channelPass("A", R"({"outputs": ["out"], "format": "R32Float"})");
    channelPass("B", kFilter);
    graph->addEdge("A.out", "B.in");
    graph->markOutput("B.out");
    const std::string message = errorOf([&] { graph->compile(*ctx); });
    EXPECT_TRUE(contains(message, "edge 'A.out' -> 'B.in'"));
    EXPECT_TRUE(contains(message, toString(ResourceFormat::R32Float)));
    EXPECT_TRUE(contains(message, toString(ResourceFormat::RGBA32Float)));
}

TEST_F(GraphTest, CompileWithoutAFrameSizeThrowsNamingTheField) {
    graph->onResize({0, 0});
    channelPass("A", kSource);
    graph->markOutput("A.out");
    EXPECT_TRUE(contains(errorOf([&] { graph->compile(*ctx); }), "'A.out' takes the frame size"));
}

// ---- Resources -------------------------------------------------------------------------------

TEST_F(GraphTest, AnEdgeHandsTheProducersTextureToTheConsumer) {
    channelPass("A", R"({"outputs": ["out"], "clearValue": 0.5})");
    graph->createPass("Copy", "CopyPass");
    graph->addEdge("A.out", "Copy.src");
    graph->markOutput("Copy.dst");
    renderFrame();
    const std::vector<float> texels = graph->getOutput("Copy.dst")->readRGBA();
    ASSERT_EQ(texels.size(), 8u * 4u * 4u);
    for (float texel : texels) ASSERT_EQ(texel, 0.5f);
}

TEST_F(GraphTest, OutputsTakeTheFrameSize) {
    channelPass("A", kSource);
    graph->markOutput("A.out");
    renderFrame();
    EXPECT_EQ(graph->getOutput("A.out")->width(), 8u);
    EXPECT_EQ(graph->getOutput("A.out")->height(), 4u);
    graph->onResize({16, 2});
    renderFrame();
    EXPECT_EQ(graph->getOutput("A.out")->width(), 16u);
    EXPECT_EQ(graph->getOutput("A.out")->height(), 2u);
}

TEST_F(GraphTest, InputOutputFieldWorksInPlaceOnTheTextureOfItsEdge) {
    channelPass("A", R"({"outputs": ["out"], "clearValue": 0.25})");
    channelPass("B", R"({"inputOutputs": ["io"], "clearValue": 0.75})");
    graph->addEdge("A.out", "B.io");
    graph->markOutput("B.io");
    renderFrame();
    EXPECT_EQ(graph->getOutput("B.io"), graph->getOutput("A.out"));
    EXPECT_EQ(graph->getOutput("B.io")->readRGBA().front(), 0.75f);
}

TEST_F(GraphTest, InternalFieldGetsAFrameSizedTexture) {
    // ChannelPass clears every internal field and throws if one has no texture.
    channelPass("A", R"({"outputs": ["out"], "internals": ["scratch"]})");
    graph->markOutput("A.out");
    EXPECT_NO_THROW(renderFrame());
    EXPECT_EQ(statistic("A", "executions"), 1);
}

TEST_F(GraphTest, GetOutputBeforeCompileThrows) {
    channelPass("A", kSource);
    graph->markOutput("A.out");
    EXPECT_TRUE(contains(errorOf([&] { graph->getOutput("A.out"); }), "not compiled"));
}

// ---- Execution and the dictionary --------------------------------------------------------------

TEST_F(GraphTest, DictionaryPersistsAcrossFrames) {
    channelPass("A", kSource);
    graph->markOutput("A.out");
    for (int frame = 0; frame < 3; ++frame) renderFrame();
    EXPECT_EQ(graph->getDictionary().get<int>("A.frames"), 3);
}

TEST_F(GraphTest, DictionaryIsClearedOnRecompile) {
    channelPass("A", kSource);
    graph->markOutput("A.out");
    renderFrame();
    renderFrame();
    graph->onResize({8, 4});
    renderFrame();
    EXPECT_EQ(statistic("A", "compiles"), 2);
    EXPECT_EQ(graph->getDictionary().get<int>("A.frames"), 1);
}

TEST_F(GraphTest, RecompileRequestedByAPassHappensBeforeTheNextFrame) {
    channelPass("A", R"({"outputs": ["out"], "requestRecompileAtFrame": 1})");
    graph->markOutput("A.out");
    renderFrame(); // frame 0: first compile
    renderFrame(); // frame 1: A asks for a recompile
    EXPECT_EQ(statistic("A", "compiles"), 1);
    renderFrame(); // frame 2: recompiled first
    EXPECT_EQ(statistic("A", "compiles"), 2);
    EXPECT_EQ(graph->getDictionary().get<int>("A.frames"), 1);
}

TEST_F(GraphTest, AnUnchangedGraphIsCompiledOnce) {
    channelPass("A", kSource);
    graph->markOutput("A.out");
    for (int frame = 0; frame < 3; ++frame) renderFrame();
    EXPECT_EQ(statistic("A", "compiles"), 1);
    EXPECT_EQ(graph->getFrameIndex(), 3u);
}

TEST_F(GraphTest, EachPassIsTimedUnderItsName) {
    channelPass("A", kSource);
    channelPass("B", kFilter);
    graph->addEdge("A.out", "B.in");
    graph->markOutput("B.out");
    renderFrame();
    Names timed;
    for (const auto& [name, milliseconds] : ctx->timings()) timed.push_back(name);
    EXPECT_EQ(timed, (Names{"A", "B"}));
}

TEST_F(GraphTest, ExecuteOutsideARecordingThrows) {
    channelPass("A", kSource);
    graph->markOutput("A.out");
    EXPECT_TRUE(contains(errorOf([&] { graph->execute(*ctx); }), "ctx.begin()"));
}

TEST_F(GraphTest, EndFrameReachesTheKeptPassesOnly) {
    channelPass("A", kSource);
    channelPass("Culled", kSource);
    graph->markOutput("A.out");
    renderFrame();
    EXPECT_EQ(statistic("A", "endFrames"), 1);
    EXPECT_EQ(statistic("Culled", "endFrames"), 0);
}

TEST_F(GraphTest, StatisticsAreCollectedByPassNameForKeptPasses) {
    channelPass("A", kSource);
    channelPass("Culled", kSource);
    graph->markOutput("A.out");
    renderFrame();
    const auto statistics = graph->getStatistics();
    ASSERT_EQ(statistics.count("A"), 1u);
    EXPECT_EQ(statistics.at("A").at("executions"), 1);
    EXPECT_EQ(statistics.count("Culled"), 0u);
}

TEST_F(GraphTest, SetSceneReachesEveryPassAndForcesARecompile) {
    channelPass("A", kSource);
    channelPass("Culled", kSource);
    graph->markOutput("A.out");
    renderFrame();
    graph->setScene(*ctx, nullptr);
    renderFrame();
    EXPECT_EQ(statistic("A", "sceneChanges"), 1);
    EXPECT_EQ(statistic("Culled", "sceneChanges"), 1);
    EXPECT_EQ(statistic("A", "compiles"), 2);
}

TEST_F(GraphTest, PassAddedAfterSetSceneReceivesTheSceneAtCompile) {
    graph->setScene(*ctx, oneTriangleScene(device));
    channelPass("A", kSource);
    graph->markOutput("A.out");
    EXPECT_EQ(statistic("A", "sceneChanges"), 0);
    renderFrame();
    EXPECT_EQ(statistic("A", "sceneChanges"), 1);
}

TEST_F(GraphTest, PassTypeThatCannotChangePropertiesInPlaceSaysSoAndPointsToUpdatePass) {
    channelPass("A", kSource);
    const std::string message = errorOf([&] { graph->getPass("A")->setProperties(Properties()); });
    EXPECT_TRUE(contains(message, "pass type 'ChannelPass' cannot change its properties in place; use RenderGraph.updatePass('A', {...})"));
}

TEST_F(GraphTest, UnknownPropertyWarningNamesTheKey) {
    ::testing::internal::CaptureStderr();
    channelPass("A", R"({"outputs": ["out"], "clearValu": 0.5})");
    const std::string logged = ::testing::internal::GetCapturedStderr();
    EXPECT_TRUE(contains(logged, "ChannelPass: unknown property 'clearValu'"));
    EXPECT_FALSE(contains(logged, "'outputs'"));
}

} // namespace
} // namespace viscache::test
