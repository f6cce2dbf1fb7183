#pragma once
#include "Core/AccelerationStructure.h"
#include "Core/ComputeProgram.h"
#include "Scene/LightCollection.h"
#include "Scene/NodeAnimator.h"
#include "Scene/SceneData.h"
#include "Scene/SceneImporter.h"
#include <memory>
#include <string>

namespace viscache {

class SceneTextures;

/// What changed in a scene since the last update (passes react: a cache must learn that
/// geometry moved).
struct SceneUpdateFlags {
    bool geometryMoved = false;
    bool lightsChanged = false;
    bool cameraMoved = false;
    bool any() const { return geometryMoved || lightsChanged || cameraMoved; }
};

/// A loaded scene on the GPU: geometry buffers with triangles in BVH presort order, one BLAS
/// per mesh, a TLAS over the instances, materials, lights and the active camera.
/// Shaders include "Scene/Scene.glsl" and the pass calls bindShaderData(); getDefines()
/// specializes shaders to what the scene contains.
class Scene {
public:
    /// Imports `path` (see importScene; `options.cameraName` picks the starting camera).
    static std::shared_ptr<Scene> load(std::shared_ptr<Device> device, const std::string& path,
                                       const ImportOptions& options = {});
    /// Uploads `data`. With nodes and animations, the scene starts in its pose at t = 0.
    static std::shared_ptr<Scene> create(std::shared_ptr<Device> device, SceneData data);

    const SceneData& data() const { return mData; }
    const std::string& path() const { return mData.sourcePath; }
    Camera& camera() { return mCamera; }
    const Camera& camera() const { return mCamera; }

    /// Makes the camera named `name` (one of data().cameras) the active one; throws listing
    /// the available names if there is none of that name. The next update() reports cameraMoved.
    void setCamera(const std::string& name);
    /// Index of the active camera in data().cameras.
    uint32_t activeCameraIndex() const { return mActiveCamera; }

    /// Moves the scene to its animation state at `timeSeconds` (looped, see NodeAnimator) and
    /// returns what changed since the previous update: instance transforms and the TLAS
    /// (geometryMoved), punctual lights and emissive triangles (lightsChanged), the active
    /// camera (cameraMoved). A static scene, or an unchanged pose, returns no flags and does
    /// no GPU work. Each call starts a frame: what the scene was before it stays available as
    /// the previous frame (previousTlas(), LightCollection::previousLightBuffer()), so a frame
    /// loop calls it once per frame (the runner does).
    SceneUpdateFlags update(double timeSeconds);
    /// What the latest update() returned (passes executed after the runner's update read it).
    const SceneUpdateFlags& lastUpdateFlags() const { return mLastUpdateFlags; }
    bool isAnimated() const { return mAnimator.isAnimated(); }
    /// The longest animation's duration in seconds (0 for a static scene); each animation
    /// loops on its own duration (see NodeAnimator).
    double animationDuration() const { return mAnimator.duration(); }

    /// Binds gScene (TLAS) and those scene buffers (SceneConstants, SceneVertexPositions, ...,
    /// see Shaders/Scene/Scene.glsl) that the program uses.
    void bindShaderData(ComputeVars& vars) const;
    DefineList getDefines() const;

    std::shared_ptr<TopLevelAS> tlas() const { return mTlas; }
    /// The TLAS as it was before the latest update(): the previous frame's occluders (bound as
    /// gScenePrev). It is tlas() itself when that update moved nothing.
    std::shared_ptr<TopLevelAS> previousTlas() const { return mPreviousTlasIsCurrent ? mTlas : mSpareTlas; }
    uint64_t triangleCount() const { return mTriangleCount; }
    double loadMs() const { return mLoadMs; }
    double blasBuildMs() const { return mBlasBuildMs; }
    /// Radius of the bounding sphere of all instances (world units).
    float sceneRadius() const { return mSceneRadius; }
    /// Axis-aligned bounds of all instances as loaded (world units; a unit box around the
    /// origin for an empty scene).
    vec3 boundsMin() const { return mBoundsMin; }
    vec3 boundsMax() const { return mBoundsMax; }
    /// The largest absolute coordinate of the geometry as loaded. Float positions carry errors
    /// proportional to it, so the shaders' ray offsets (offsetRayOrigin) are fractions of it and
    /// scale with the scene. Instances that animate away later keep the loaded magnitude: far
    /// from the origin the offsets are relative to each coordinate anyway.
    float positionMagnitude() const { return mPositionMagnitude; }
    /// The mean number of triangle bounding boxes a random line through the scene's bounds
    /// crosses (every instance's triangles, as loaded): meanBoxCrossings(), below.
    double boxCrossings() const { return mBoxCrossings; }
    /// Every light with its power and sampling tables (SceneLights, SceneLightSampling).
    std::shared_ptr<LightCollection> lights() const { return mLights; }
    uint32_t lightCount() const { return mLightCount; }
    uint32_t emissiveTriangleCount() const { return mEmissiveTriangleCount; }
    /// GPU textures (one per texture and colour space a material reads) and their texels, mip
    /// levels included.
    uint32_t textureCount() const { return mTextureCount; }
    uint64_t texelCount() const { return mTexelCount; }
    /// Whether some geometry is alpha-tested (non-opaque in the acceleration structure).
    bool hasAlphaTest() const { return mHasAlphaTest; }
    /// Writes the camera into the constants buffer (after camera() was changed).
    void updateCamera();
    /// Falcor's thin lens: camera rays start on a disk of `apertureRadius` around the camera
    /// position and meet at `focalDistance` along the pinhole ray's view depth; a radius of 0
    /// (the default) is the pinhole. Both in scene units, written with the camera.
    void setLens(float focalDistance, float apertureRadius);

private:
    Scene() = default;
    void upload();
    /// Every mesh's vertices and indices in the shared buffers (triangles presorted for
    /// lavapipe's BVH build) and its bottom-level acceleration structure.
    void uploadMeshes();
    /// The instances, the scene's bounds and magnitude, and the top-level acceleration structure.
    void uploadInstances();
    /// The materials' textures as sampled images (SampledTexture), checked against the device's limits.
    void uploadTextures(const SceneTextures& textures);
    /// Copies the animator's world transforms into the instances, lights and cameras of the
    /// nodes that moved (marking the moved instances); returns what that changed.
    SceneUpdateFlags applyNodeTransforms(std::vector<bool>& movedInstances);
    SceneUpdateFlags advanceTo(double timeSeconds);
    /// The instances' TLAS entries; an emissive instance's mask has kInstanceMaskEmitter too.
    std::vector<AccelInstance> accelInstances() const;
    void updateInstances();
    /// Rewrites the punctual light entries of the light buffer (positions and directions).
    /// The light buffer's layout belongs to the light list built in upload(); this mirrors it.
    void updatePunctualLights();
    /// Rewrites the world-space vertices of the emissive triangles of the instances in
    /// `movedInstances` (same layout caveat as updatePunctualLights).
    void updateEmissiveTriangles(const std::vector<bool>& movedInstances);

    std::shared_ptr<Device> mDevice;
    SceneData mData;
    Camera mCamera;
    uint32_t mActiveCamera = 0;
    float mFocalDistance = 10000.0f; ///< Falcor's defaults: in focus far away, no aperture
    float mApertureRadius = 0.0f;
    bool mCameraSwitched = false; ///< setCamera() since the last update()
    SceneUpdateFlags mLastUpdateFlags;
    NodeAnimator mAnimator;
    std::vector<std::shared_ptr<BottomLevelAS>> mBlas;
    std::shared_ptr<TopLevelAS> mTlas;
    /// The other of two TLASes: after a move it holds the pose before it (they swap; the BLASes
    /// are shared). Built at the first move.
    std::shared_ptr<TopLevelAS> mSpareTlas;
    bool mPreviousTlasIsCurrent = true;
    std::shared_ptr<Buffer> mVertexBuffer;   ///< vec4 position
    std::shared_ptr<Buffer> mNormalBuffer;   ///< vec4 normal
    std::shared_ptr<Buffer> mTexCoordBuffer; ///< vec4: TEXCOORD_0, TEXCOORD_1
    std::shared_ptr<Buffer> mTangentBuffer;  ///< vec4 tangent, w = handedness (zero: none)
    /// Per (texture, colour space), the gSceneTextures array (Shaders/Scene/Textures.glsl).
    std::vector<std::shared_ptr<SampledTexture>> mSampledTextures;
    std::shared_ptr<Buffer> mIndexBuffer;    ///< uint, presorted per mesh
    std::shared_ptr<Buffer> mMeshBuffer;     ///< per mesh: offsets
    std::shared_ptr<Buffer> mInstanceBuffer; ///< per instance: transforms, mesh, material
    std::shared_ptr<Buffer> mMaterialBuffer;
    std::shared_ptr<LightCollection> mLights;
    std::vector<bool> mEmitterInstance; ///< per instance: it holds emissive triangles (its TLAS mask)
    std::shared_ptr<Buffer> mConstantsBuffer; ///< host visible: camera and counts
    uint32_t mLightCount = 0;
    uint32_t mEmissiveTriangleCount = 0;
    uint64_t mTriangleCount = 0;
    uint32_t mTextureCount = 0;
    uint64_t mTexelCount = 0;
    bool mHasAlphaTest = false;
    double mLoadMs = 0, mBlasBuildMs = 0;
    float mSceneRadius = 1.0f;
    vec3 mBoundsMin{-1.0f};
    vec3 mBoundsMax{1.0f};
    float mPositionMagnitude = 1.0f;
    double mBoxCrossings = 0.0;
};

/// The mean number of triangle bounding boxes a uniformly random line through the scene's
/// bounds crosses, Σ area(box_t) / area(box_scene), over every instance's triangles: by the
/// Cauchy-Crofton formula a random line that meets a convex body B meets a convex body b inside
/// it with probability area(b) / area(B). Whatever the BVH, a ray spanning the scene tests at
/// least the triangles whose boxes it crosses, so this measures the part of a ray's cost that
/// grows where triangles overlap (long thin bars across the scene, foliage) rather than with
/// their number. Deterministic, from the geometry alone: the VisCache fallback decides by it.
double meanBoxCrossings(const SceneData& data);

} // namespace viscache
