// Dynamic scenes on the GPU: Scene::update(t) moves animated instances (instance buffer and
// TLAS), lights and the camera to their keyframe-interpolated places, and rays traced with
// ray queries through Scene/Scene.glsl see the moved geometry. A static scene reports nothing.
#include "Scene/Scene.h"
#include "Support/GpuTest.h"

namespace viscache::test {
namespace {

constexpr uint32_t kMover = 0, kLamp = 1, kEye = 2, kGround = 3;

Mesh boxMesh(uint32_t material) {
    Mesh m;
    m.name = "box";
    for (int i = 0; i < 8; ++i) m.positions.emplace_back(i & 1 ? 0.5f : -0.5f, i & 2 ? 0.5f : -0.5f, i & 4 ? 0.5f : -0.5f);
    for (const vec3& p : m.positions) m.normals.push_back(glm::normalize(p));
    m.indices = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
    m.materialIndex = material;
    return m;
}

Mesh quadMesh(uint32_t material) {
    Mesh m;
    m.name = "lamp";
    m.positions = {{-0.25f, 0, -0.25f}, {0.25f, 0, -0.25f}, {0.25f, 0, 0.25f}, {-0.25f, 0, 0.25f}};
    m.normals.assign(4, vec3(0, -1, 0));
    m.indices = {0, 1, 2, 0, 2, 3};
    m.materialIndex = material;
    return m;
}

SceneNode makeNode(const char* name, uint32_t parent, vec3 translation) {
    SceneNode n;
    n.name = name;
    n.parent = parent;
    n.translation = translation;
    return n;
}

/// An occluder box on node "Mover" that slides along +X, x = -5 at t = 0 to x = +5 at t = 2
/// (LINEAR), carrying a child "Lamp" (an emissive quad and a point light, 3 up) and a child
/// "Eye" (a camera 10 back along +Z); a static ground box far below; a second, static camera.
SceneData slidingOccluderScene(bool animated) {
    SceneData data;
    data.sourcePath = animated ? "sliding-occluder" : "static-occluder";
    Material grey;
    grey.baseColor = vec4(0.5f, 0.5f, 0.5f, 1.0f);
    Material glow;
    glow.emissive = vec3(4.0f);
    data.materials = {grey, glow};
    data.meshes = {boxMesh(0), quadMesh(1)};
    data.nodes = {makeNode("Mover", kNoNode, vec3(-5, 0, 0)), makeNode("Lamp", kMover, vec3(0, 3, 0)),
                  makeNode("Eye", kMover, vec3(0, 0, 10)), makeNode("Ground", kNoNode, vec3(0, -10, 0))};
    // World transforms as an importer computes them from the nodes.
    data.instances = {{0, kMover, glm::translate(mat4(1.0f), vec3(-5, 0, 0))},
                      {1, kLamp, glm::translate(mat4(1.0f), vec3(-5, 3, 0))},
                      {0, kGround, glm::translate(mat4(1.0f), vec3(0, -10, 0))}};
    PunctualLight light;
    light.name = "lampLight";
    light.position = vec3(-5, 3, 0);
    light.nodeIndex = kLamp;
    data.lights = {light};
    Camera eye;
    eye.name = "Eye";
    eye.position = vec3(-5, 0, 10);
    eye.target = vec3(-5, 0, 9);
    eye.nodeIndex = kEye;
    Camera overview;
    overview.name = "Overview";
    overview.position = vec3(0, 20, 0.1f);
    data.cameras = {eye, overview};
    if (animated) {
        AnimationChannel slide;
        slide.nodeIndex = kMover;
        slide.path = AnimationPath::Translation;
        slide.times = {0.0f, 2.0f};
        slide.values = {vec4(-5, 0, 0, 0), vec4(5, 0, 0, 0)};
        Animation animation;
        animation.name = "slide";
        animation.channels = {slide};
        data.animations = {animation};
    }
    return data;
}

/// Closest hits of rays traced through the scene's TLAS, with the hit position rebuilt from the
/// instance buffer (loadSurfaceHit), plus the camera position the shaders see.
const char* kProbeShader = R"(#version 460
#include "Scene/Scene.glsl"
layout(local_size_x = 8) in;
layout(std140) uniform ProbeParams { uint gRayCount; };
layout(std430) readonly buffer ProbeRays { vec4 gProbeRays[]; };   // (origin, tMax), (direction, 0)
layout(std430) writeonly buffer ProbeHits { vec4 gProbeHits[]; };  // (posW, instance), w = -1: miss
layout(std430) writeonly buffer ProbeCamera { vec4 gProbeCamera; };
void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i == 0u) gProbeCamera = vec4(gSceneConstants.camera.positionW.xyz, 0.0);
    if (i >= gRayCount) return;
    Ray ray;
    ray.origin = gProbeRays[2u * i].xyz;
    ray.tMax = gProbeRays[2u * i].w;
    ray.dir = gProbeRays[2u * i + 1u].xyz;
    ray.tMin = 0.0;
    HitInfo hit;
    if (traceClosestHit(ray, hit)) {
        SurfaceHit s = loadSurfaceHit(hit, ray.dir);
        gProbeHits[i] = vec4(s.posW, float(hit.instanceIndex));
    } else {
        gProbeHits[i] = vec4(0.0, 0.0, 0.0, -1.0);
    }
}
)";

struct Ray {
    vec3 origin, dir;
};

/// The probe shaders' ProbeRays layout: (origin, tMax = 100), (unit direction, 0) per ray.
std::shared_ptr<Buffer> probeRayBuffer(const std::shared_ptr<Device>& device, const std::vector<Ray>& rays) {
    std::vector<vec4> packed;
    for (const Ray& r : rays) {
        packed.emplace_back(r.origin, 100.0f);
        packed.emplace_back(glm::normalize(r.dir), 0.0f);
    }
    return Buffer::createFrom(device, packed);
}

class SceneAnimationTest : public GpuTest {
protected:
    struct Probe {
        std::vector<vec4> hits;
        vec3 cameraPosition;
    };

    Probe trace(const Scene& scene, const std::vector<Ray>& rays) {
        if (!program) program = ComputeProgram::createFromSource(device, kProbeShader, "SceneAnimationProbe.comp", scene.getDefines());
        auto rayBuffer = probeRayBuffer(device, rays);
        auto hitBuffer = Buffer::create(device, rays.size() * sizeof(vec4));
        auto cameraBuffer = Buffer::create(device, sizeof(vec4));
        ComputeVars vars(program);
        scene.bindShaderData(vars);
        vars.setBuffer("ProbeRays", rayBuffer);
        vars.setBuffer("ProbeHits", hitBuffer);
        vars.setBuffer("ProbeCamera", cameraBuffer);
        vars.set("gRayCount", uint32_t(rays.size()));
        ctx->begin();
        ctx->dispatch(vars, uvec3(uint32_t(rays.size()), 1, 1));
        ctx->submit();
        return {hitBuffer->read<vec4>(rays.size()), vec3(cameraBuffer->read<vec4>(1)[0])};
    }

    /// A ray down -Z through (x, 0), from z = +20.
    static Ray alongMinusZ(float x) { return {vec3(x, 0.0f, 20.0f), vec3(0, 0, -1)}; }

    std::shared_ptr<ComputeProgram> program;
};

void expectNear(const vec3& actual, const vec3& expected, float tolerance = 1e-4f) {
    EXPECT_NEAR(actual.x, expected.x, tolerance);
    EXPECT_NEAR(actual.y, expected.y, tolerance);
    EXPECT_NEAR(actual.z, expected.z, tolerance);
}

TEST_F(SceneAnimationTest, MovedOccluderIsHitAtItsInterpolatedPlaceAndMissedWhereItWas) {
    auto scene = Scene::create(device, slidingOccluderScene(true));
    ASSERT_TRUE(scene->isAnimated());
    EXPECT_DOUBLE_EQ(scene->animationDuration(), 2.0);

    // t0 = 0: the box is at x = -5; a ray through x = 0 passes it.
    EXPECT_FALSE(scene->update(0.0).any()) << "t = 0 is the pose the scene was created in";
    Probe atT0 = trace(*scene, {alongMinusZ(0.0f), alongMinusZ(-5.0f)});
    EXPECT_EQ(atT0.hits[0].w, -1.0f) << "the box has not arrived at x = 0 yet";
    EXPECT_EQ(atT0.hits[1].w, 0.0f) << "the box is still at x = -5";
    expectNear(vec3(atT0.hits[1]), vec3(-5, 0, 0.5f));

    // t1 = 1.25: LINEAR puts the box at x = -5 + 10 · 1.25 / 2 = 1.25.
    const SceneUpdateFlags flags = scene->update(1.25);
    EXPECT_TRUE(flags.geometryMoved);
    EXPECT_TRUE(flags.lightsChanged) << "the lamp (point light and emissive quad) rides on the box";
    EXPECT_TRUE(flags.cameraMoved) << "the active camera rides on the box";
    expectNear(vec3(scene->data().instances[0].transform[3]), vec3(1.25f, 0, 0));
    Probe atT1 = trace(*scene, {alongMinusZ(1.25f), alongMinusZ(-5.0f), alongMinusZ(1.25f + 0.45f), alongMinusZ(1.25f + 0.55f),
                                {vec3(1.25f, 10, 0), vec3(0, -1, 0)}});
    EXPECT_EQ(atT1.hits[0].w, 0.0f) << "the ray through the new place hits the box (instance 0)";
    expectNear(vec3(atT1.hits[0]), vec3(1.25f, 0, 0.5f)); // the box's +Z face, rebuilt from the instance buffer
    EXPECT_EQ(atT1.hits[1].w, -1.0f) << "the old place is empty";
    EXPECT_EQ(atT1.hits[2].w, 0.0f) << "inside the box's edge";
    EXPECT_EQ(atT1.hits[3].w, -1.0f) << "outside the box's edge";
    EXPECT_EQ(atT1.hits[4].w, 1.0f) << "the child lamp moved with its parent (a ray from above meets it first)";
    expectNear(vec3(atT1.hits[4]), vec3(1.25f, 3, 0));

    // The ground box never moves.
    Probe ground = trace(*scene, {{vec3(0, -5, 0), vec3(0, -1, 0)}});
    EXPECT_EQ(ground.hits[0].w, 2.0f);
    expectNear(vec3(ground.hits[0]), vec3(0, -9.5f, 0));

    // Lights and camera followed their nodes.
    expectNear(scene->data().lights[0].position, vec3(1.25f, 3, 0));
    expectNear(vec3(scene->data().instances[1].transform[3]), vec3(1.25f, 3, 0));
    expectNear(scene->camera().position, vec3(1.25f, 0, 10));
    expectNear(glm::normalize(scene->camera().target - scene->camera().position), vec3(0, 0, -1));
    expectNear(atT1.cameraPosition, vec3(1.25f, 0, 10)); // the shaders see the moved camera
}

/// Visibility of segments in this frame's and in the previous frame's scene (gScene,
/// gScenePrev), and light 0's position in both light arrays (SceneLights, ScenePrevLights).
const char* kPreviousFrameProbeShader = R"(#version 460
#define SCENE_PREVIOUS_FRAME
#include "Scene/Scene.glsl"
layout(local_size_x = 8) in;
layout(std140) uniform ProbeParams { uint gRayCount; };
layout(std430) readonly buffer ProbeRays { vec4 gProbeRays[]; };  // (origin, tMax), (direction, 0)
layout(std430) writeonly buffer ProbeVisibility { vec4 gProbeVisibility[]; }; // x: now, y: previous frame
layout(std430) writeonly buffer ProbeLights { vec4 gProbeLights[2]; };   // light 0: now, previous frame
void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i == 0u) {
        gProbeLights[0] = gLights[0].p0;
        gProbeLights[1] = gPrevLights[0].p0;
    }
    if (i >= gRayCount) return;
    vec3 origin = gProbeRays[2u * i].xyz, dir = gProbeRays[2u * i + 1u].xyz;
    float tMax = gProbeRays[2u * i].w;
    gProbeVisibility[i] = vec4(traceVisibility(origin, dir, tMax) ? 1.0 : 0.0,
                               traceVisibilityPrev(origin, dir, tMax) ? 1.0 : 0.0, 0.0, 0.0);
}
)";

TEST_F(SceneAnimationTest, ThePreviousFrameIsTheSceneBeforeTheLatestUpdate) {
    auto scene = Scene::create(device, slidingOccluderScene(true));
    auto probeProgram = ComputeProgram::createFromSource(device, kPreviousFrameProbeShader, "PreviousFrameProbe.comp",
                                                         scene->getDefines());
    // Segments through the box's place at t = 0 (x = -5) and at t = 1.25 (x = 1.25).
    const std::vector<Ray> rays = {alongMinusZ(-5.0f), alongMinusZ(1.25f)};
    struct Seen {
        std::vector<vec4> visibility;
        vec4 lightNow, lightPrevious;
    };
    auto probe = [&]() {
        auto rayBuffer = probeRayBuffer(device, rays);
        auto visibility = Buffer::create(device, rays.size() * sizeof(vec4));
        auto lights = Buffer::create(device, 2 * sizeof(vec4));
        ComputeVars vars(probeProgram);
        scene->bindShaderData(vars);
        vars.setBuffer("ProbeRays", rayBuffer);
        vars.setBuffer("ProbeVisibility", visibility);
        vars.setBuffer("ProbeLights", lights);
        vars.set("gRayCount", uint32_t(rays.size()));
        ctx->begin();
        ctx->dispatch(vars, uvec3(uint32_t(rays.size()), 1, 1));
        ctx->submit();
        std::vector<vec4> l = lights->read<vec4>(2);
        return Seen{visibility->read<vec4>(rays.size()), l[0], l[1]};
    };

    // Before any move the previous frame is the current one.
    EXPECT_EQ(scene->previousTlas(), scene->tlas());
    Seen start = probe();
    EXPECT_EQ(start.visibility[0], vec4(0, 0, 0, 0)) << "the box at x = -5, now and before";
    EXPECT_EQ(start.visibility[1], vec4(1, 1, 0, 0));

    // The move to t = 1.25: now the box is at x = 1.25, in the previous frame still at x = -5,
    // and the lamp riding on it was at x = -5 too.
    ASSERT_TRUE(scene->update(1.25).geometryMoved);
    EXPECT_NE(scene->previousTlas(), scene->tlas());
    Seen moved = probe();
    EXPECT_EQ(moved.visibility[0], vec4(1, 0, 0, 0)) << "x = -5: free now, blocked in the previous frame";
    EXPECT_EQ(moved.visibility[1], vec4(0, 1, 0, 0)) << "x = 1.25: blocked now, free in the previous frame";
    expectNear(vec3(moved.lightNow), vec3(1.25f, 3, 0));
    expectNear(vec3(moved.lightPrevious), vec3(-5, 3, 0));

    // A frame that moves nothing: its previous frame is the pose of t = 1.25, the current one.
    EXPECT_FALSE(scene->update(1.25).any());
    EXPECT_EQ(scene->previousTlas(), scene->tlas());
    Seen paused = probe();
    EXPECT_EQ(paused.visibility[0], vec4(1, 1, 0, 0));
    EXPECT_EQ(paused.visibility[1], vec4(0, 0, 0, 0));
    expectNear(vec3(paused.lightPrevious), vec3(1.25f, 3, 0));

    // Two moves in a row: the previous frame is always the one just before (t = 1.25, then 1.5).
    ASSERT_TRUE(scene->update(1.5).geometryMoved);
    ASSERT_TRUE(scene->update(1.75).geometryMoved);
    Seen twice = probe();
    expectNear(vec3(twice.lightNow), vec3(-5 + 10 * 1.75f / 2, 3, 0));
    expectNear(vec3(twice.lightPrevious), vec3(-5 + 10 * 1.5f / 2, 3, 0));
    EXPECT_EQ(twice.visibility[0], vec4(1, 1, 0, 0)) << "x = -5 is free in both frames";
}

TEST_F(SceneAnimationTest, TimeLoopsOverTheAnimationDuration) {
    auto scene = Scene::create(device, slidingOccluderScene(true));
    scene->update(2.0 + 0.5); // one period later than t = 0.5: x = -2.5
    expectNear(vec3(scene->data().instances[0].transform[3]), vec3(-2.5f, 0, 0));
    Probe probe = trace(*scene, {alongMinusZ(-2.5f)});
    EXPECT_EQ(probe.hits[0].w, 0.0f);
}

TEST_F(SceneAnimationTest, SameTimeTwiceReportsNothingTheSecondTime) {
    auto scene = Scene::create(device, slidingOccluderScene(true));
    EXPECT_TRUE(scene->update(0.75).geometryMoved);
    EXPECT_FALSE(scene->update(0.75).any()) << "a paused clock moves nothing";
}

TEST_F(SceneAnimationTest, StaticSceneReportsNoChanges) {
    auto scene = Scene::create(device, slidingOccluderScene(false));
    EXPECT_FALSE(scene->isAnimated());
    EXPECT_EQ(scene->animationDuration(), 0.0);
    for (double t : {0.0, 0.5, 1.25, 100.0}) EXPECT_FALSE(scene->update(t).any()) << "t = " << t;
    Probe probe = trace(*scene, {alongMinusZ(-5.0f), alongMinusZ(1.25f)});
    EXPECT_EQ(probe.hits[0].w, 0.0f);
    EXPECT_EQ(probe.hits[1].w, -1.0f);
}

TEST_F(SceneAnimationTest, SetCameraSelectsByNameAndUnknownNamesAreListed) {
    auto scene = Scene::create(device, slidingOccluderScene(true));
    EXPECT_EQ(scene->camera().name, "Eye");
    scene->setCamera("Overview");
    EXPECT_EQ(scene->activeCameraIndex(), 1u);
    expectNear(scene->camera().position, vec3(0, 20, 0.1f));
    expectNear(trace(*scene, {alongMinusZ(0.0f)}).cameraPosition, vec3(0, 20, 0.1f));
    const SceneUpdateFlags switched = scene->update(0.0);
    EXPECT_TRUE(switched.cameraMoved) << "switching cameras is reported once";
    EXPECT_FALSE(scene->update(0.0).cameraMoved);
    // The static camera stays put while the scene animates.
    EXPECT_FALSE(scene->update(1.0).cameraMoved);
    expectNear(scene->camera().position, vec3(0, 20, 0.1f));
    try {
        scene->setCamera("Top");
        FAIL() << "an unknown camera was accepted";
    } catch (const Exception& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find("sliding-occluder: no camera named 'Top'; expected one of 'Eye', 'Overview'"), std::string::npos)
            << message;
    }
}

} // namespace
} // namespace viscache::test
