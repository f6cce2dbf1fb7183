// Specification of node animation on the host: world transforms follow animated nodes and
// their descendants, only what moved is reported, and time loops over the longest animation.
#include "Scene/NodeAnimator.h"
#include "Core/Error.h"

#include <gtest/gtest.h>

using namespace viscache;

namespace {

AnimationChannel translationChannel(uint32_t node, std::vector<float> times, std::vector<vec3> values) {
    AnimationChannel channel;
    channel.nodeIndex = node;
    channel.path = AnimationPath::Translation;
    channel.times = std::move(times);
    for (const vec3& v : values) channel.values.emplace_back(v, 0.0f);
    return channel;
}

SceneNode node(uint32_t parent, vec3 translation) {
    SceneNode n;
    n.parent = parent;
    n.translation = translation;
    return n;
}

vec3 origin(const NodeAnimator& animator, uint32_t node) { return vec3(animator.worldTransform(node)[3]); }

void expectNear(const vec3& actual, const vec3& expected, float tolerance = 1e-5f) {
    EXPECT_NEAR(actual.x, expected.x, tolerance);
    EXPECT_NEAR(actual.y, expected.y, tolerance);
    EXPECT_NEAR(actual.z, expected.z, tolerance);
}

/// nodes[0] root (animated from x = 0 to x = 4 over 2 s), nodes[1] its child 1 up, nodes[2] a
/// static root.
NodeAnimator parentChildAndBystander() {
    Animation animation;
    animation.channels.push_back(translationChannel(0, {0, 2}, {vec3(0), vec3(4, 0, 0)}));
    return NodeAnimator({node(kNoNode, vec3(0)), node(0, vec3(0, 1, 0)), node(kNoNode, vec3(0, 0, 7))}, {animation}, "test");
}

} // namespace

TEST(NodeAnimator, ChildFollowsItsAnimatedParent) {
    NodeAnimator animator = parentChildAndBystander();
    EXPECT_TRUE(animator.evaluate(1.0));
    expectNear(origin(animator, 0), vec3(2, 0, 0));
    expectNear(origin(animator, 1), vec3(2, 1, 0));
    EXPECT_TRUE(animator.moved(0));
    EXPECT_TRUE(animator.moved(1));
    EXPECT_FALSE(animator.moved(2)) << "a node outside the animated subtree never moves";
    expectNear(origin(animator, 2), vec3(0, 0, 7));
    EXPECT_TRUE(animator.canMove(1));
    EXPECT_FALSE(animator.canMove(2));
}

TEST(NodeAnimator, UnchangedPoseReportsNoMovement) {
    NodeAnimator animator = parentChildAndBystander();
    EXPECT_TRUE(animator.evaluate(0.5));
    EXPECT_FALSE(animator.evaluate(0.5)) << "the same time again (a paused clock) moves nothing";
    EXPECT_FALSE(animator.moved(0));
}

TEST(NodeAnimator, StartsFromTheStaticPoseAndReportsTheFirstAnimatedPose) {
    Animation animation;
    animation.channels.push_back(translationChannel(0, {0, 1}, {vec3(3, 0, 0), vec3(5, 0, 0)}));
    NodeAnimator animator({node(kNoNode, vec3(0))}, {animation}, "test");
    expectNear(origin(animator, 0), vec3(0));
    EXPECT_TRUE(animator.evaluate(0.0));
    expectNear(origin(animator, 0), vec3(3, 0, 0));
}

TEST(NodeAnimator, PropertiesNoChannelDrivesKeepTheirStaticValue) {
    SceneNode n = node(kNoNode, vec3(1, 2, 3));
    n.scale = vec3(2.0f);
    AnimationChannel rotation;
    rotation.nodeIndex = 0;
    rotation.path = AnimationPath::Rotation;
    // 0 → 90° about Y at t = 1, held until the loop restarts at t = 2.
    const vec4 quarterTurn(0, std::sqrt(0.5f), 0, std::sqrt(0.5f));
    rotation.times = {0, 1, 2};
    rotation.values = {vec4(0, 0, 0, 1), quarterTurn, quarterTurn};
    Animation animation;
    animation.channels.push_back(rotation);
    NodeAnimator animator({n}, {animation}, "test");
    animator.evaluate(1.0);
    expectNear(origin(animator, 0), vec3(1, 2, 3));
    // +X turned 90° about +Y is -Z, then scaled by 2.
    expectNear(vec3(animator.worldTransform(0) * vec4(1, 0, 0, 0)), vec3(0, 0, -2));
}

TEST(NodeAnimator, EachAnimationLoopsOverItsOwnDuration) {
    Animation shortOne, longOne;
    shortOne.channels.push_back(translationChannel(0, {0, 1}, {vec3(0), vec3(1, 0, 0)}));
    longOne.channels.push_back(translationChannel(1, {0, 4}, {vec3(0), vec3(0, 8, 0)}));
    NodeAnimator animator({node(kNoNode, vec3(0)), node(kNoNode, vec3(0))}, {shortOne, longOne}, "test");
    EXPECT_DOUBLE_EQ(animator.duration(), 4.0) << "the longest animation's";
    animator.evaluate(3.25);
    expectNear(origin(animator, 0), vec3(0.25f, 0, 0)); // the 1 s animation is in its fourth turn
    expectNear(origin(animator, 1), vec3(0, 6.5f, 0));
    animator.evaluate(4.5); // the 4 s animation restarted half a second ago
    expectNear(origin(animator, 0), vec3(0.5f, 0, 0));
    expectNear(origin(animator, 1), vec3(0, 1, 0));
    EXPECT_NEAR(animator.loopTime(-1.0, 1), 3.0, 1e-12) << "negative times wrap too";
}

TEST(NodeAnimator, StaticHierarchyIsNotAnimatedAndNeverMoves) {
    NodeAnimator animator({node(kNoNode, vec3(1, 0, 0)), node(0, vec3(0, 1, 0))}, {}, "test");
    EXPECT_FALSE(animator.isAnimated());
    EXPECT_EQ(animator.duration(), 0.0);
    EXPECT_FALSE(animator.evaluate(1.0));
    expectNear(origin(animator, 1), vec3(1, 1, 0));
}

TEST(NodeAnimator, CycleInTheHierarchyIsRejected) {
    try {
        NodeAnimator({node(1, vec3(0)), node(0, vec3(0))}, {}, "cycle.gltf");
        FAIL() << "a cycle was accepted";
    } catch (const Exception& e) {
        EXPECT_NE(std::string(e.what()).find("cycle.gltf: nodes[0] is its own ancestor"), std::string::npos) << e.what();
    }
}

TEST(NodeAnimator, ChannelTargetingAMatrixNodeIsRejected) {
    SceneNode n;
    n.hasMatrix = true;
    Animation animation;
    animation.channels.push_back(translationChannel(0, {0}, {vec3(1)}));
    try {
        NodeAnimator({n}, {animation}, "matrix.gltf");
        FAIL() << "a matrix node was animated";
    } catch (const Exception& e) {
        EXPECT_NE(std::string(e.what()).find("animations[0].channels[0].target.node: nodes[0] has a matrix"), std::string::npos)
            << e.what();
    }
}
