#pragma once
// Node animation on the host (glTF 2.0 §3.11): samples animation channels at a time and
// re-evaluates the world transforms of the nodes they move and of those nodes' descendants.
#include "Scene/SceneData.h"
#include <vector>

namespace viscache {

/// The value of `channel` at `timeSeconds` (glTF 2.0 §3.11 and Appendix C). Before the first
/// keyframe the first value holds and after the last the last value holds. Linear rotation is
/// the shortest-path spherical interpolation of the two keyframe quaternions, normalized.
vec4 sampleAnimationChannel(const AnimationChannel& channel, double timeSeconds);

/// Evaluates a scene's node hierarchy under its animations.
///
/// Time loops, as glTF viewers play animations (the Khronos glTF Sample Viewer, three.js with
/// LoopRepeat): each animation is sampled at `t mod its own duration` (§3.11 leaves playback
/// to the application), so an animation that ends on its first key loops seamlessly whatever
/// the others do. duration() is the longest animation's; with commensurate durations the whole
/// scene repeats after their least common multiple. Where several animations drive the same
/// node property, the one listed last wins.
class NodeAnimator {
public:
    NodeAnimator() = default;
    /// Checks every index (parents, channel targets) and that the hierarchy is a forest;
    /// throws naming `sourceName` and the offending node or channel. Starts from the nodes'
    /// own (static) local transforms.
    NodeAnimator(std::vector<SceneNode> nodes, std::vector<Animation> animations, const std::string& sourceName);

    /// True when at least one channel drives a node.
    bool isAnimated() const { return !mAnimatedNodes.empty(); }
    /// Seconds: the last keyframe time of the longest animation.
    double duration() const { return mDuration; }
    /// `timeSeconds` folded into [0, duration) of animations[animation] (0 for an animation
    /// whose keys all lie at t = 0); throws on a non-finite time.
    double loopTime(double timeSeconds, size_t animation) const;

    /// Sets every animated node to its value at `timeSeconds` and recomputes the world
    /// transforms of the nodes whose local transform changed and of their descendants.
    /// Returns whether any world transform changed since the previous call (or construction).
    bool evaluate(double timeSeconds);

    const std::vector<SceneNode>& nodes() const { return mNodes; }
    const mat4& worldTransform(uint32_t node) const { return mWorld[node]; }
    /// Whether the world transform of `node` changed in the last evaluate().
    bool moved(uint32_t node) const { return node < mMoved.size() && mMoved[node]; }
    /// Whether `node` or one of its ancestors is animated (only those can ever move).
    bool canMove(uint32_t node) const { return node < mCanMove.size() && mCanMove[node]; }

private:
    std::vector<SceneNode> mNodes;      ///< current local transforms
    std::vector<SceneNode> mRestNodes;  ///< the static local transforms, for properties no channel drives
    std::vector<Animation> mAnimations;
    std::vector<uint32_t> mOrder;       ///< every node after its parent
    std::vector<uint32_t> mAnimatedNodes;
    std::vector<mat4> mWorld;
    std::vector<bool> mMoved;
    std::vector<bool> mCanMove;
    double mDuration = 0.0;
};

} // namespace viscache
