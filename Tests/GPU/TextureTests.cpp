// Textures against closed forms: the texel a pixel must show (sRGB decoding, the three wrap
// modes, KHR_texture_transform, metallic-roughness and emissive channels), the mip level a ray
// cone picks, and the emissive-texture means by which light selection weighs triangles. Every
// expected value is computed here from the texture's definition (glTF §3.8, IEC 61966-2-1 for
// sRGB, the extension's matrix), not by the renderer's code.
#include "RenderGraph/RenderGraph.h"
#include "Scene/LightCollection.h"
#include "Scene/Scene.h"
#include "Support/Convergence.h"
#include "Support/GpuTest.h"
#include "Support/TestScenes.h"
#include <cmath>

namespace viscache::test {
namespace {

constexpr uvec2 kDims{32, 32};
constexpr float kHalf = 2.0f;    // the textured quad's half extent (it fills the view)

double srgbDecoded(uint8_t byte) {
    const double c = byte / 255.0;
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

/// The texel coordinate a wrap mode maps t (in texels) to, for n texels.
int wrapped(double t, int n, TextureWrap mode) {
    const int i = int(std::floor(t));
    if (mode == TextureWrap::ClampToEdge) return std::clamp(i, 0, n - 1);
    if (mode == TextureWrap::MirroredRepeat) {
        const int period = ((i % (2 * n)) + 2 * n) % (2 * n);
        return period < n ? period : 2 * n - 1 - period;
    }
    return ((i % n) + n) % n;
}

Sampler nearestSampler(TextureWrap s, TextureWrap t) {
    Sampler sampler;
    sampler.magFilter = sampler.minFilter = TextureFilter::Nearest;
    sampler.mipFilter = MipFilter::None;
    sampler.wrapS = s;
    sampler.wrapT = t;
    return sampler;
}

/// A quad at y = 0 seen from straight above, filling the 32 × 32 view; its texture coordinates
/// run from uv0 to uv1 across it (u with x, v with z).
SceneData texturedQuadScene(const Material& material, vec2 uv0, vec2 uv1) {
    SceneData data;
    data.sourcePath = "texturedQuad";
    data.materials = {material};
    Mesh quad = quadMesh("quad", vec3(0.0f), vec2(kHalf), 0);
    quad.texCoords[0] = quadTexCoords(uv0, uv1);
    data.meshes = {quad};
    data.instances = {{0, kNoNode, mat4(1.0f)}};
    Camera camera;
    camera.position = vec3(0.0f, 3.0f, 0.0f);
    camera.target = vec3(0.0f);
    camera.up = vec3(0.0f, 0.0f, -1.0f);
    camera.verticalFovRadians = 1.0f;
    data.cameras = {camera};
    PunctualLight sun;
    sun.type = LightType::Directional;
    sun.direction = vec3(0.0f, -1.0f, 0.0f);
    data.lights = {sun};
    return data;
}

class TextureTest : public GpuTest {
protected:
    struct GBuffer {
        std::vector<float> posW, albedo, mtlParams, emissive;
    };

    GBuffer render(const SceneData& data) {
        auto scene = Scene::create(device, data);
        auto g = RenderGraph::create(device, "Textures");
        g->createPass("GBufferRT", "GBufferRT");
        for (const char* c : {"posW", "albedo", "mtlParams", "emissive"}) g->markOutput(std::string("GBufferRT.") + c);
        g->onResize(kDims);
        g->setScene(*ctx, scene);
        renderFrame(*ctx, *g);
        return {g->getOutput("GBufferRT.posW")->readRGBA(), g->getOutput("GBufferRT.albedo")->readRGBA(),
                g->getOutput("GBufferRT.mtlParams")->readRGBA(), g->getOutput("GBufferRT.emissive")->readRGBA()};
    }

    /// The quad's (u, v) at pixel i (from its G-buffer position), in texels of an n × n texture.
    static vec2 texelCoordinate(const GBuffer& b, size_t i, vec2 uv0, vec2 uv1, int n) {
        const vec2 xz(b.posW[4 * i], b.posW[4 * i + 2]);
        const vec2 uv = uv0 + (xz + kHalf) / (2.0f * kHalf) * (uv1 - uv0);
        return uv * float(n);
    }

    /// Whether t (in texels) is so near a texel edge that float round-off may pick either side.
    static bool nearEdge(vec2 t) {
        const vec2 f = t - glm::floor(t);
        return std::min(std::min(f.x, 1.0f - f.x), std::min(f.y, 1.0f - f.y)) < 0.02f;
    }
};

TEST_F(TextureTest, CheckerTexelsDecodeSrgbAndWrap) {
    constexpr int n = 4;
    auto byteAt = [](int x, int y, int channel) { return uint8_t((17 * (x + n * y) + 90 * channel) % 256); };
    const Image image = makeImage(n, n, [&](uint32_t x, uint32_t y) {
        return glm::u8vec4(byteAt(int(x), int(y), 0), byteAt(int(x), int(y), 1), byteAt(int(x), int(y), 2), 255);
    });
    struct Case {
        TextureWrap s, t;
        vec2 uv0, uv1;
    };
    const Case cases[] = {{TextureWrap::Repeat, TextureWrap::Repeat, vec2(0.0f), vec2(1.0f)},
                          {TextureWrap::Repeat, TextureWrap::MirroredRepeat, vec2(-1.3f, -1.6f), vec2(2.1f, 2.4f)},
                          {TextureWrap::ClampToEdge, TextureWrap::Repeat, vec2(-0.7f, -2.2f), vec2(1.6f, 1.3f)},
                          {TextureWrap::MirroredRepeat, TextureWrap::ClampToEdge, vec2(-2.3f, -0.4f), vec2(1.2f, 1.45f)}};
    for (const Case& c : cases) {
        SCOPED_TRACE(testing::Message() << "wrap " << int(c.s) << "/" << int(c.t));
        SceneData data;
        Material m;
        m.baseColor = vec4(0.9f, 0.8f, 0.7f, 1.0f);
        m.metallic = 0.5f;
        m.roughness = 0.8f;
        m.emissive = vec3(2.0f);
        data = texturedQuadScene(m, c.uv0, c.uv1);
        const int32_t texture = addTexture(data, image, nearestSampler(c.s, c.t));
        Material& material = data.materials[0];
        material.baseColorTexture.texture = texture;
        material.metallicRoughnessTexture.texture = texture;
        material.emissiveTexture.texture = texture;
        const GBuffer b = render(data);
        size_t compared = 0, wrong = 0;
        for (size_t i = 0; i < kDims.x * kDims.y; ++i) {
            if (b.posW[4 * i + 3] == 0.0f) continue;
            const vec2 t = texelCoordinate(b, i, c.uv0, c.uv1, n);
            if (nearEdge(t)) continue;
            const int x = wrapped(t.x, n, c.s), y = wrapped(t.y, n, c.t);
            ++compared;
            bool ok = true;
            for (int k = 0; k < 3; ++k) {
                // Colour channels are sRGB (§3.9.2); metallic-roughness are linear (§3.9.2).
                ok &= std::abs(b.albedo[4 * i + k] - m.baseColor[k] * srgbDecoded(byteAt(x, y, k))) < 1e-5;
                ok &= std::abs(b.emissive[4 * i + k] - 2.0 * srgbDecoded(byteAt(x, y, k))) < 2e-5;
            }
            ok &= std::abs(b.mtlParams[4 * i] - m.metallic * byteAt(x, y, 2) / 255.0) < 1e-5;    // metallic: blue
            ok &= std::abs(b.mtlParams[4 * i + 1] - m.roughness * byteAt(x, y, 1) / 255.0) < 1e-5; // roughness: green
            if (!ok && wrong++ < 3)
                ADD_FAILURE() << "pixel " << i << " texel (" << x << ", " << y << "): albedo " << b.albedo[4 * i] << " expected "
                              << m.baseColor[0] * srgbDecoded(byteAt(x, y, 0));
        }
        EXPECT_GT(compared, kDims.x * kDims.y / 2);
        EXPECT_EQ(wrong, 0u) << " of " << compared;
    }
}

TEST_F(TextureTest, TextureTransformFollowsTheExtensionsMatrix) {
    // KHR_texture_transform: uv' = T(offset) · R(rotation) · S(scale) · uv, R counter-clockwise in
    // uv space, where v points down (KhronosGroup/glTF#1563): columns (cos, −sin), (sin, cos).
    constexpr int n = 4;
    const vec2 offset(0.3f, -0.2f), scale(1.7f, 0.8f);
    const float rotation = 0.4f;
    const Image image = makeImage(n, n, [](uint32_t x, uint32_t y) { return glm::u8vec4(uint8_t(60 * x), uint8_t(60 * y), 0, 255); });
    Material m;
    SceneData data = texturedQuadScene(m, vec2(0.0f), vec2(1.0f));
    Material& material = data.materials[0];
    material.baseColorTexture.texture = addTexture(data, image, nearestSampler(TextureWrap::Repeat, TextureWrap::Repeat));
    const glm::mat3 matrix = glm::mat3(1, 0, 0, 0, 1, 0, offset.x, offset.y, 1) *
                             glm::mat3(std::cos(rotation), -std::sin(rotation), 0, std::sin(rotation), std::cos(rotation), 0, 0, 0, 1) *
                             glm::mat3(scale.x, 0, 0, 0, scale.y, 0, 0, 0, 1);
    material.baseColorTexture.uvTransform = glm::mat3x2(vec2(matrix[0]), vec2(matrix[1]), vec2(matrix[2]));
    const GBuffer b = render(data);
    size_t compared = 0, wrong = 0;
    for (size_t i = 0; i < kDims.x * kDims.y; ++i) {
        const vec2 uv = texelCoordinate(b, i, vec2(0.0f), vec2(1.0f), 1);
        const vec2 t = vec2(matrix * vec3(uv, 1.0f)) * float(n);
        if (nearEdge(t)) continue;
        const int x = wrapped(t.x, n, TextureWrap::Repeat), y = wrapped(t.y, n, TextureWrap::Repeat);
        ++compared;
        if (std::abs(b.albedo[4 * i] - srgbDecoded(uint8_t(60 * x))) > 1e-5 || std::abs(b.albedo[4 * i + 1] - srgbDecoded(uint8_t(60 * y))) > 1e-5)
            ++wrong;
    }
    EXPECT_GT(compared, kDims.x * kDims.y / 2);
    EXPECT_EQ(wrong, 0u) << " of " << compared;
}

TEST_F(TextureTest, RayConesPickTheAveragedLevelOfAFineChecker) {
    // A 256² black-and-white checker over a quad that spans 32 pixels: each pixel covers about
    // 8 × 8 texels, so the ray cone's level (≈ 3) is an average of both colours, 0.5 in linear
    // light. Without mip levels the same pixels show single texels, 0 or 1.
    const Image checker = makeImage(256, 256, [](uint32_t x, uint32_t y) {
        const uint8_t v = ((x + y) & 1) ? 255 : 0;
        return glm::u8vec4(v, v, v, 255);
    });
    for (const MipFilter mips : {MipFilter::Linear, MipFilter::None}) {
        SCOPED_TRACE(mips == MipFilter::Linear ? "trilinear" : "no mips");
        Material m;
        SceneData data = texturedQuadScene(m, vec2(0.0f), vec2(1.0f));
        Sampler sampler;
        sampler.mipFilter = mips;
        sampler.minFilter = mips == MipFilter::None ? TextureFilter::Nearest : TextureFilter::Linear;
        data.materials[0].baseColorTexture.texture = addTexture(data, checker, sampler);
        const GBuffer b = render(data);
        size_t grey = 0, pure = 0, total = 0;
        for (size_t i = 0; i < kDims.x * kDims.y; ++i) {
            if (b.posW[4 * i + 3] == 0.0f) continue;
            ++total;
            const float a = b.albedo[4 * i];
            grey += std::abs(a - 0.5f) < 0.05f ? 1 : 0;
            pure += (a < 1e-6f || a > 1.0f - 1e-6f) ? 1 : 0;
        }
        if (mips == MipFilter::Linear) EXPECT_EQ(grey, total);
        else EXPECT_EQ(pure, total);
    }
}

TEST_F(TextureTest, NormalTexturesTiltTheShadingNormalInTheTangentFrame) {
    // §3.9.3: n = normalize(T·x·s + B·y·s + N·z) with (x, y, z) = texel · 2 − 1, B = w·cross(N, T).
    // The quad's normal is +y and its tangent +x (w = +1, so B = −z; w = −1 mirrors B to +z).
    const glm::u8vec4 texel(200, 90, 220, 255);
    const vec3 t = vec3(texel) / 255.0f * 2.0f - 1.0f;
    for (const float w : {1.0f, -1.0f})
        for (const float scale : {1.0f, 0.4f}) {
            SCOPED_TRACE(testing::Message() << "w " << w << ", scale " << scale);
            SceneData data = texturedQuadScene(Material{}, vec2(0.0f), vec2(1.0f));
            Material& m = data.materials[0];
            m.normalTexture.texture = addTexture(data, makeImage(2, 2, [&](uint32_t, uint32_t) { return texel; }),
                                                 nearestSampler(TextureWrap::Repeat, TextureWrap::Repeat));
            m.normalTexture.scale = scale;
            data.meshes[0].tangents.assign(4, vec4(1.0f, 0.0f, 0.0f, w));
            auto scene = Scene::create(device, data);
            auto g = RenderGraph::create(device, "NormalMap");
            g->createPass("GBufferRT", "GBufferRT");
            g->markOutput("GBufferRT.normW");
            g->markOutput("GBufferRT.faceNormalW");
            g->onResize(kDims);
            g->setScene(*ctx, scene);
            renderFrame(*ctx, *g);
            const std::vector<float> n = g->getOutput("GBufferRT.normW")->readRGBA();
            const std::vector<float> face = g->getOutput("GBufferRT.faceNormalW")->readRGBA();
            const vec3 T(1, 0, 0), N(0, 1, 0), B = w * glm::cross(N, T);
            const vec3 expected = glm::normalize(T * t.x * scale + B * t.y * scale + N * t.z);
            size_t wrong = 0;
            for (size_t i = 0; i < kDims.x * kDims.y; ++i) {
                EXPECT_NEAR(face[4 * i + 1], 1.0f, 1e-6f) << "the geometric normal is untouched";
                if (glm::length(vec3(n[4 * i], n[4 * i + 1], n[4 * i + 2]) - expected) > 1e-4f) ++wrong;
            }
            EXPECT_EQ(wrong, 0u) << "expected (" << expected.x << ", " << expected.y << ", " << expected.z << ")";
        }
}

TEST(EmissiveTextureTest, LightSelectionUsesEachTrianglesTexelMean) {
    // A quad whose emissive texture is 2 × 1 texels, black left, sRGB 1 right: quadMesh's
    // triangles (0, 2, 1) and (0, 3, 2) lie under v <= u and v >= u, so 3/4 and 1/4 of them
    // are in the bright half. A second quad with an all-black texture emits nothing: power 0.
    SceneData data = texturedQuadScene(Material{}, vec2(0.0f), vec2(1.0f));
    Material& lamp = data.materials[0];
    lamp.emissive = vec3(4.0f);
    Sampler sampler = nearestSampler(TextureWrap::ClampToEdge, TextureWrap::ClampToEdge);
    lamp.emissiveTexture.texture =
        addTexture(data, makeImage(2, 1, [](uint32_t x, uint32_t) { return glm::u8vec4(x ? 255 : 0, x ? 255 : 0, x ? 255 : 0, 255); }), sampler);
    Material dark = lamp;
    dark.emissiveTexture.texture = addTexture(data, makeImage(2, 2, [](uint32_t, uint32_t) { return glm::u8vec4(0, 0, 0, 255); }), sampler);
    data.materials.push_back(dark);
    Mesh second = data.meshes[0];
    second.materialIndex = 1;
    data.meshes.push_back(second);
    data.instances.push_back({1, kNoNode, glm::translate(mat4(1.0f), vec3(0.0f, 1.0f, 0.0f))});
    auto lights = LightCollection::create(data);
    ASSERT_EQ(lights->emissiveTriangleCount(), 4u);
    EXPECT_TRUE(lights->hasEmissiveTextures());
    const uint32_t first = lights->punctualLightCount();
    // The mean is measured on a grid of at least 32 × 32 points (averageOverTriangle): within 1/32.
    EXPECT_NEAR(lights->emissiveTextureMean(0).x, 0.75f, 1.0f / 32.0f);
    EXPECT_NEAR(lights->emissiveTextureMean(1).x, 0.25f, 1.0f / 32.0f);
    const double area = 2.0 * kHalf * kHalf; // each triangle
    EXPECT_NEAR(lights->power(first), 2.0 * M_PI * area * 4.0 * lights->emissiveTextureMean(0).x, 1e-3 * lights->power(first));
    for (uint32_t k = 2; k < 4; ++k) {
        EXPECT_EQ(lights->power(first + k), 0.0f) << "a black-textured triangle is not a light";
        EXPECT_EQ(lights->pdf(LightSamplerType::Power, first + k), 0.0f);
    }
}

} // namespace
} // namespace viscache::test
