#include "Scene/NodeAnimator.h"
#include "Core/Error.h"

#include <algorithm>
#include <cmath>

// Section numbers (§) refer to the glTF 2.0 specification,
// https://registry.khronos.org/glTF/specs/2.0/glTF-2.0.html

namespace viscache {
namespace {

/// Appendix C: spherical linear interpolation along the shorter arc. q and −q are the same
/// rotation; taking the one on the near side of the 4D sphere keeps the rotation from
/// swinging the long way round. Computed in double: keyframes a few degrees apart would
/// otherwise lose most of their bits in acos.
vec4 slerpShortestPath(const vec4& from, const vec4& to, double u) {
    glm::dvec4 a(from), b(to);
    double cosine = glm::dot(a, b);
    if (cosine < 0.0) {
        b = -b;
        cosine = -cosine;
    }
    glm::dvec4 result;
    if (cosine > 1.0 - 1e-9) {
        result = glm::mix(a, b, u); // nearly equal: sin(θ) → 0, the chord is the arc
    } else {
        const double angle = std::acos(cosine);
        const double sine = std::sin(angle);
        result = (std::sin((1.0 - u) * angle) / sine) * a + (std::sin(u * angle) / sine) * b;
    }
    return vec4(glm::normalize(result));
}

quat toQuat(const vec4& xyzw) { return quat(xyzw.w, xyzw.x, xyzw.y, xyzw.z); }

bool sameLocalTransform(const SceneNode& a, const SceneNode& b) {
    return a.translation == b.translation && a.rotation == b.rotation && a.scale == b.scale;
}

} // namespace

vec4 sampleAnimationChannel(const AnimationChannel& channel, double timeSeconds) {
    const std::vector<float>& times = channel.times;
    if (times.empty() || channel.values.size() != times.size())
        throwError("sampleAnimationChannel: ", times.size(), " times and ", channel.values.size(),
                   " values; expected as many values as times, at least one");
    if (!(timeSeconds > times.front())) return channel.values.front();
    if (timeSeconds >= times.back()) return channel.values.back();
    // The keyframe interval [times[k], times[k + 1]) holding the time.
    const size_t k = size_t(std::upper_bound(times.begin(), times.end(), timeSeconds) - times.begin()) - 1;
    if (channel.interpolation == AnimationInterpolation::Step) return channel.values[k];
    const double u = (timeSeconds - times[k]) / (double(times[k + 1]) - double(times[k]));
    if (channel.path == AnimationPath::Rotation) return slerpShortestPath(channel.values[k], channel.values[k + 1], u);
    return vec4(glm::mix(glm::dvec4(channel.values[k]), glm::dvec4(channel.values[k + 1]), u));
}

NodeAnimator::NodeAnimator(std::vector<SceneNode> nodes, std::vector<Animation> animations, const std::string& sourceName)
    : mNodes(std::move(nodes)), mAnimations(std::move(animations)) {
    const size_t count = mNodes.size();
    for (size_t i = 0; i < count; ++i)
        if (mNodes[i].parent != kNoNode && mNodes[i].parent >= count)
            throwError(sourceName, ": nodes[", i, "].parent is ", mNodes[i].parent, "; expected a node index < ", count);

    // Parents before children: each node's depth from walking up, bounded by the node count
    // (a longer walk means a cycle, which §3.5.3 rules out).
    std::vector<uint32_t> depth(count, 0);
    for (size_t i = 0; i < count; ++i) {
        uint32_t steps = 0;
        for (uint32_t n = mNodes[i].parent; n != kNoNode; n = mNodes[n].parent)
            if (++steps > count) throwError(sourceName, ": nodes[", i, "] is its own ancestor; expected a node hierarchy without cycles (§3.5.3)");
        depth[i] = steps;
    }
    mOrder.resize(count);
    for (size_t i = 0; i < count; ++i) mOrder[i] = uint32_t(i);
    std::stable_sort(mOrder.begin(), mOrder.end(), [&](uint32_t a, uint32_t b) { return depth[a] < depth[b]; });

    std::vector<bool> animated(count, false);
    for (size_t a = 0; a < mAnimations.size(); ++a) {
        for (size_t c = 0; c < mAnimations[a].channels.size(); ++c) {
            const AnimationChannel& channel = mAnimations[a].channels[c];
            const std::string path = concat("animations[", a, "].channels[", c, "]");
            if (channel.nodeIndex >= count)
                throwError(sourceName, ": ", path, ".target.node is ", channel.nodeIndex, "; expected a node index < ", count);
            if (mNodes[channel.nodeIndex].hasMatrix)
                throwError(sourceName, ": ", path, ".target.node: nodes[", channel.nodeIndex,
                           "] has a matrix; expected an animated node to use translation/rotation/scale (§3.11)");
            if (channel.times.empty() || channel.values.size() != channel.times.size())
                throwError(sourceName, ": ", path, ": ", channel.times.size(), " keyframe times and ", channel.values.size(),
                           " values; expected as many values as times, at least one");
            if (!animated[channel.nodeIndex]) mAnimatedNodes.push_back(channel.nodeIndex);
            animated[channel.nodeIndex] = true;
        }
        mDuration = std::max(mDuration, double(mAnimations[a].duration()));
    }
    std::sort(mAnimatedNodes.begin(), mAnimatedNodes.end());

    mRestNodes = mNodes;
    mWorld.assign(count, mat4(1.0f));
    mMoved.assign(count, false);
    mCanMove.assign(count, false);
    for (uint32_t n : mOrder) {
        const uint32_t parent = mNodes[n].parent;
        mWorld[n] = parent == kNoNode ? mNodes[n].localTransform() : mWorld[parent] * mNodes[n].localTransform();
        mCanMove[n] = animated[n] || (parent != kNoNode && mCanMove[parent]);
    }
}

double NodeAnimator::loopTime(double timeSeconds, size_t animation) const {
    if (!std::isfinite(timeSeconds)) throwError("NodeAnimator: time ", timeSeconds, "; expected a finite number of seconds");
    const double duration = mAnimations.at(animation).duration();
    if (duration <= 0.0) return 0.0; // every keyframe at t = 0: a constant pose
    const double t = std::fmod(timeSeconds, duration);
    return t < 0.0 ? t + duration : t;
}

bool NodeAnimator::evaluate(double timeSeconds) {
    std::fill(mMoved.begin(), mMoved.end(), false);
    if (!isAnimated()) return false;

    // Properties no channel drives keep their static value (§3.11: a channel targets one path).
    std::vector<SceneNode> next;
    next.reserve(mAnimatedNodes.size());
    for (uint32_t n : mAnimatedNodes) next.push_back(mRestNodes[n]);
    auto slot = [&](uint32_t node) -> SceneNode& {
        return next[size_t(std::lower_bound(mAnimatedNodes.begin(), mAnimatedNodes.end(), node) - mAnimatedNodes.begin())];
    };
    for (size_t a = 0; a < mAnimations.size(); ++a) {
        const double t = loopTime(timeSeconds, a);
        for (const AnimationChannel& channel : mAnimations[a].channels) {
            const vec4 value = sampleAnimationChannel(channel, t);
            SceneNode& node = slot(channel.nodeIndex);
            switch (channel.path) {
            case AnimationPath::Translation: node.translation = vec3(value); break;
            case AnimationPath::Rotation: node.rotation = toQuat(value); break;
            case AnimationPath::Scale: node.scale = vec3(value); break;
            }
        }
    }

    bool anyMoved = false;
    for (size_t i = 0; i < mAnimatedNodes.size(); ++i) {
        SceneNode& node = mNodes[mAnimatedNodes[i]];
        if (sameLocalTransform(node, next[i])) continue;
        node.translation = next[i].translation;
        node.rotation = next[i].rotation;
        node.scale = next[i].scale;
        mMoved[mAnimatedNodes[i]] = true;
        anyMoved = true;
    }
    if (!anyMoved) return false;
    for (uint32_t n : mOrder) {
        if (!mCanMove[n]) continue;
        const uint32_t parent = mNodes[n].parent;
        const bool parentMoved = parent != kNoNode && mMoved[parent];
        if (!mMoved[n] && !parentMoved) continue;
        mMoved[n] = true;
        mWorld[n] = parent == kNoNode ? mNodes[n].localTransform() : mWorld[parent] * mNodes[n].localTransform();
    }
    return true;
}

} // namespace viscache
