// Every light type against an independent reference, per pixel, with DirectLighting, ReSTIR DI
// (Spatiotemporal, RayTraced bias correction: the unbiased configuration) and ReSTIR DI +
// VisCache (the shipped cache, fallback off). Each reference is computed on the CPU from the
// scene description alone, never from the shaders' code:
//
//   RectangleLight   a 1×1 emissive rectangle 1.5 above a plane: outgoing radiance by fine
//                    quadrature of BRDF·cos·Le·cos'/d² over the rectangle; the quadrature itself
//                    checked against Lambert's closed-form polygon irradiance (a CPU test below).
//   GrazingTriangle  an emissive triangle 0.1 above the plane, seen edge-on from most of it
//                    (cos' down to ~0.03) and from 0.1 away under it: the same quadrature.
//   SpotCone         a spot light over the plane: I·t²·f·cos/d², t the cone profile written from
//                    the KHR_lights_punctual specification (full inside the inner cone, 0
//                    outside the outer), so the cone's edge and its smooth fall-off are checked.
//   SunAndShadow     a directional light: f·cos·E where the ray toward the sun misses a square
//                    occluder (found analytically), 0 where it hits; pixels within two pixel
//                    footprints of the shadow's edge are left out.
//
// Bounds: a pixel agrees when its mean over independent samples (DirectLighting frames, or
// ReSTIR runs restarted from an empty history) is within 4.5 standard errors of the reference,
// plus 1e-3 of it for float round-off (the deterministic cases have no spread at all); at least
// 99 % of the pixels must agree, and the image mean must agree within 4.5 standard errors (from
// the spread of the samples' image means) plus 1e-3. What they catch: a wrong area-to-solid-
// angle pdf, a lost cos θ at the light (the grazing case weighs it most), a cone profile of the
// wrong shape or width, a sun with the wrong cosine or a shadow displaced by more than two
// pixel footprints, and any of these shared by DirectLighting and ReSTIR, which the
// DirectLighting-referenced convergence tests cannot see.
#include "RenderGraph/RenderGraph.h"
#include "Scene/Scene.h"
#include "Support/BrdfOracle.h"
#include "Support/Convergence.h"
#include "Support/GpuTest.h"
#include "Support/TestScenes.h"
#include <array>
#include <cmath>
#include <functional>
#include <iostream>

namespace viscache::test {
namespace {

constexpr uvec2 kDims{32, 32};
constexpr float kPi = 3.14159265358979f;
const vec3 kCameraPos(0.0f, 6.0f, 0.01f);
const vec3 kGroundColor(0.7f, 0.7f, 0.7f);
constexpr float kGroundRoughness = 0.8f;

/// The width of one pixel on the ground, seen by the default camera from 6 above at fov 1.2.
float groundFootprint() { return 2.0f * kCameraPos.y * std::tan(0.6f) / float(kDims.y); }

double luminanceOf(vec3 c) { return 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z; }

/// An emitter for the quadrature: a triangle with its emitted radiance (two-sided, as the
/// renderer's emitters are).
struct EmitterTriangle {
    vec3 a, b, c;
    vec3 radiance;
};

/// Outgoing radiance (luminance) at ground point p toward the camera from `emitters`, by the
/// midpoint rule on n² congruent sub-triangles of each: f·cosθ·Le·|cosθ'|/d²·dA summed. `brdf`
/// returns f·cosθ for a direction toward the light.
double quadrature(const std::vector<EmitterTriangle>& emitters, vec3 p, const std::function<vec3(vec3)>& brdf,
                  int n = 128) {
    double sum = 0;
    for (const EmitterTriangle& t : emitters) {
        const vec3 e1 = t.b - t.a, e2 = t.c - t.a;
        const vec3 cross = glm::cross(e1, e2);
        const double area = 0.5 * glm::length(cross);
        const vec3 normal = glm::normalize(cross);
        const double dA = area / double(n * n);
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n - i; ++j) {
                // Upright sub-triangle (i, j) and, where it exists, the inverted one beside it.
                for (int flip = 0; flip < (j < n - i - 1 ? 2 : 1); ++flip) {
                    const float u = flip ? (i + 2.0f / 3.0f) / n : (i + 1.0f / 3.0f) / n;
                    const float v = flip ? (j + 2.0f / 3.0f) / n : (j + 1.0f / 3.0f) / n;
                    const vec3 q = t.a + u * e1 + v * e2;
                    const vec3 toLight = q - p;
                    const float d2 = glm::dot(toLight, toLight);
                    const vec3 w = toLight / std::sqrt(d2);
                    const double cosLight = std::abs(glm::dot(normal, w));
                    sum += luminanceOf(brdf(w) * t.radiance) * cosLight / d2 * dA;
                }
            }
    }
    return sum;
}

/// Lambert's irradiance from a polygon (emitted radiance 1) at p with normal n: ½ Σ Θ_i n·Γ_i.
double polygonIrradiance(const std::vector<vec3>& polygon, vec3 p, vec3 n) {
    double e = 0;
    for (size_t i = 0; i < polygon.size(); ++i) {
        const glm::dvec3 a = glm::normalize(glm::dvec3(polygon[i] - p));
        const glm::dvec3 b = glm::normalize(glm::dvec3(polygon[(i + 1) % polygon.size()] - p));
        const double theta = std::acos(std::clamp(glm::dot(a, b), -1.0, 1.0));
        e += theta * glm::dot(glm::dvec3(n), glm::normalize(glm::cross(a, b)));
    }
    return 0.5 * std::abs(e);
}

/// A pixel's surface as the G-buffer saw it: position, shading normal (toward the camera), and
/// the unit direction toward the camera.
struct PixelSurface {
    vec3 p, n, V;
    /// f·cos of the scenes' one material (every surface uses it) toward the light direction L.
    vec3 brdf(vec3 L) const { return gltfBrdfCosine(kGroundColor, 0.0f, kGroundRoughness, n, V, L); }
};

/// The CPU reference of a pixel (NaN: not compared).
using ReferenceFn = std::function<double(const PixelSurface&)>;

struct LightCase {
    std::string name;
    SceneData data;
    ReferenceFn reference;
    Properties::json directLighting = Properties::json::object(); ///< further DirectLighting properties
};

SceneData groundScene(const std::string& name) {
    SceneData data;
    data.sourcePath = name;
    Material ground;
    ground.baseColor = vec4(kGroundColor, 1.0f);
    ground.metallic = 0.0f;
    ground.roughness = kGroundRoughness;
    data.materials = {ground};
    data.meshes.push_back(quadMesh("ground", vec3(0), vec2(4), 0));
    data.instances.push_back({0, kNoNode, mat4(1)});
    Camera cam;
    cam.position = kCameraPos;
    cam.target = vec3(0);
    cam.up = vec3(0, 0, -1);
    cam.verticalFovRadians = 1.2f;
    data.cameras = {cam};
    return data;
}


/// Adds `emitters` as one emissive mesh (one material per distinct radiance is not needed:
/// all share the first one's radiance).
void addEmitterMesh(SceneData& data, const std::vector<EmitterTriangle>& emitters) {
    Material m;
    m.baseColor = vec4(0, 0, 0, 1);
    m.emissive = emitters.front().radiance;
    data.materials.push_back(m);
    Mesh mesh;
    mesh.name = "emitter";
    for (const EmitterTriangle& t : emitters) {
        const vec3 n = glm::normalize(glm::cross(t.b - t.a, t.c - t.a));
        for (vec3 v : {t.a, t.b, t.c}) {
            mesh.indices.push_back(uint32_t(mesh.positions.size()));
            mesh.positions.push_back(v);
            mesh.normals.push_back(n);
        }
    }
    mesh.materialIndex = uint32_t(data.materials.size() - 1);
    data.meshes.push_back(mesh);
    data.instances.push_back({uint32_t(data.meshes.size() - 1), kNoNode, mat4(1)});
}

std::vector<EmitterTriangle> rectangleEmitter() {
    const vec3 radiance(2.0f, 1.8f, 1.5f);
    const float h = 1.5f;
    const vec3 p00(-0.5f, h, -0.5f), p10(0.5f, h, -0.5f), p11(0.5f, h, 0.5f), p01(-0.5f, h, 0.5f);
    return {{p00, p11, p10, radiance}, {p00, p01, p11, radiance}};
}

std::vector<EmitterTriangle> grazingEmitter() {
    return {{vec3(-0.8f, 0.1f, -0.6f), vec3(0.0f, 0.1f, 0.9f), vec3(0.8f, 0.1f, -0.6f), vec3(3.0f)}};
}

LightCase areaCase(const std::string& name, const std::vector<EmitterTriangle>& emitters) {
    LightCase c{name, groundScene(name), nullptr};
    addEmitterMesh(c.data, emitters);
    c.reference = [emitters](const PixelSurface& s) {
        if (s.p.y > 0.05f) return std::nan(""); // the emitter itself
        return quadrature(emitters, s.p, [&s](vec3 L) { return s.brdf(L); });
    };
    return c;
}

LightCase spotCase() {
    LightCase c{"SpotCone", groundScene("SpotCone"), nullptr};
    PunctualLight spot;
    spot.type = LightType::Spot;
    spot.position = vec3(0.3f, 2.0f, -0.2f);
    spot.direction = glm::normalize(vec3(0.2f, -1.0f, 0.1f));
    spot.intensity = 8.0f;
    spot.color = vec3(1.0f, 0.9f, 0.8f);
    spot.innerConeAngle = 0.25f;
    spot.outerConeAngle = 0.6f;
    c.data.lights = {spot};
    c.reference = [spot](const PixelSurface& s) {
        // KHR_lights_punctual, "Inner and Outer Cone Angles": the recommended smooth fall-off.
        const vec3 toLight = spot.position - s.p;
        const float d2 = glm::dot(toLight, toLight);
        const vec3 L = toLight / std::sqrt(d2);
        const double cd = glm::dot(spot.direction, -L);
        const double scale = 1.0 / std::max(0.001, std::cos(double(spot.innerConeAngle)) - std::cos(double(spot.outerConeAngle)));
        const double offset = -std::cos(double(spot.outerConeAngle)) * scale;
        const double t = std::clamp(cd * scale + offset, 0.0, 1.0);
        return luminanceOf(s.brdf(L) * spot.color) * spot.intensity * t * t / d2;
    };
    return c;
}

LightCase sunCase() {
    LightCase c{"SunAndShadow", groundScene("SunAndShadow"), nullptr};
    PunctualLight sun;
    sun.type = LightType::Directional;
    sun.direction = glm::normalize(vec3(0.6f, -1.0f, 0.35f)); // the direction the light travels
    sun.intensity = 3.0f;
    c.data.lights = {sun};
    // A 1×1 occluder at height 1: its shadow is the square moved by t·(−dir), t = 1/−dir.y.
    const float h = 1.0f, half = 0.5f;
    c.data.meshes.push_back(quadMesh("occluder", vec3(0, h, 0), vec2(half), 0));
    c.data.instances.push_back({1, kNoNode, mat4(1)});
    const float footprint = groundFootprint();
    c.reference = [sun, h, half, footprint](const PixelSurface& s) {
        const vec3 p = s.p;
        if (p.y > 0.5f) return std::nan(""); // the occluder itself
        const vec3 toSun = -sun.direction;
        const float t = (h - p.y) / toSun.y;
        const vec3 hit = p + t * toSun;
        const float edge = std::min(half - std::abs(hit.x), half - std::abs(hit.z)); // > 0 inside
        if (std::abs(edge) < 2.0f * footprint) return std::nan(""); // too near the shadow's edge
        if (edge > 0.0f) return 0.0;
        return luminanceOf(s.brdf(toSun)) * sun.intensity;
    };
    return c;
}

/// The sun case with an alpha-masked occluder (glTF alphaMode MASK, cutoff 0.5): a 2×2 quad at
/// height 1 whose base-colour texture is an 8×8 checker of alpha 0 and 1 (nearest filtering,
/// clamped, no mip levels), so each ground point is lit exactly when the ray toward the sun
/// crosses the occluder's plane in a clear texel or outside it. Camera rays see the ground
/// through the clear texels too. Points whose crossing lies within 0.08 of a texel of a texel
/// edge are left out. It checks that shadow rays, primary rays and the cache's answers all go
/// through the alpha test, with the coverage of the mask.
LightCase alphaMaskedSunCase() {
    LightCase c = sunCase();
    c.name = "AlphaMaskedShadow";
    c.data.sourcePath = c.name;
    const PunctualLight sun = c.data.lights[0];
    constexpr uint32_t kTexels = 8;
    const float h = 1.0f, half = 1.0f;
    auto clear = [](int x, int y) { return ((x + y) & 1) == 0 && !(x == 3 && y == 4); }; // one texel more blocked
    Sampler nearest;
    nearest.magFilter = nearest.minFilter = TextureFilter::Nearest;
    nearest.mipFilter = MipFilter::None;
    nearest.wrapS = nearest.wrapT = TextureWrap::ClampToEdge;
    Material mask;
    mask.baseColor = vec4(kGroundColor, 1.0f);
    mask.metallic = 0.0f;
    mask.roughness = kGroundRoughness;
    mask.alphaMode = AlphaMode::Mask;
    mask.alphaCutoff = 0.5f;
    mask.baseColorTexture.texture = addTexture(
        c.data, makeImage(kTexels, kTexels, [&](uint32_t x, uint32_t y) { return glm::u8vec4(255, 255, 255, clear(int(x), int(y)) ? 0 : 255); }),
        nearest);
    c.data.materials.push_back(mask);
    Mesh occluder = quadMesh("masked occluder", vec3(0, h, 0), vec2(half), uint32_t(c.data.materials.size() - 1));
    occluder.texCoords[0] = quadTexCoords(vec2(0.0f), vec2(1.0f));
    c.data.meshes[1] = occluder;
    c.reference = [sun, h, half, clear](const PixelSurface& s) {
        const vec3 p = s.p;
        if (p.y > 0.5f) return std::nan(""); // the occluder itself
        const vec3 toSun = -sun.direction;
        const vec3 hit = p + (h - p.y) / toSun.y * toSun;
        const vec2 uv = (vec2(hit.x, hit.z) + half) / (2.0f * half) * float(kTexels);
        const bool inside = uv.x > 0.0f && uv.y > 0.0f && uv.x < float(kTexels) && uv.y < float(kTexels);
        const vec2 f = uv - glm::floor(uv);
        if (std::min(std::min(f.x, 1.0f - f.x), std::min(f.y, 1.0f - f.y)) < 0.08f) return std::nan("");
        if (inside && !clear(int(uv.x), int(uv.y))) return 0.0;
        return luminanceOf(s.brdf(toSun)) * sun.intensity;
    };
    return c;
}

/// Independent sample images of one pipeline, kept whole (few and small).
struct Samples {
    std::vector<std::vector<double>> luminance; ///< per sample, per pixel
    size_t nonFinite = 0;
    double lookups = 0, skipped = 0; ///< the cache's, over the kept frames (VisCache pipeline)
    void add(const std::vector<float>& rgba) {
        std::vector<double> y(rgba.size() / 4);
        for (size_t i = 0; i < y.size(); ++i) {
            y[i] = 0.2126 * rgba[4 * i] + 0.7152 * rgba[4 * i + 1] + 0.0722 * rgba[4 * i + 2];
            if (!std::isfinite(y[i])) {
                ++nonFinite;
                y[i] = 0.0;
            }
        }
        luminance.push_back(std::move(y));
    }
};

class ClosedFormLightTest : public GpuTest {
protected:
    /// The G-buffer's surfaces (pixel centres: GBufferRT's default sample pattern); false where
    /// a pixel sees nothing.
    std::vector<std::pair<bool, PixelSurface>> surfaces(const std::shared_ptr<Scene>& scene) {
        auto g = RenderGraph::create(device, "Surfaces");
        g->createPass("GBufferRT", "GBufferRT");
        for (const char* c : {"posW", "normW", "viewW"}) g->markOutput(std::string("GBufferRT.") + c);
        g->onResize(kDims);
        g->setScene(*ctx, scene);
        renderFrame(*ctx, *g);
        const std::vector<float> pos = g->getOutput("GBufferRT.posW")->readRGBA();
        const std::vector<float> nrm = g->getOutput("GBufferRT.normW")->readRGBA();
        const std::vector<float> view = g->getOutput("GBufferRT.viewW")->readRGBA();
        std::vector<std::pair<bool, PixelSurface>> out(pos.size() / 4);
        for (size_t i = 0; i < out.size(); ++i) {
            out[i].first = pos[4 * i + 3] != 0.0f;
            out[i].second = {vec3(pos[4 * i], pos[4 * i + 1], pos[4 * i + 2]),
                             vec3(nrm[4 * i], nrm[4 * i + 1], nrm[4 * i + 2]),
                             vec3(view[4 * i], view[4 * i + 1], view[4 * i + 2])};
        }
        return out;
    }

    /// The pass a pipeline's image comes from.
    static std::string lightingPass(const std::string& pipeline) {
        if (pipeline.rfind("DirectLighting", 0) == 0) return "DirectLighting";
        return pipeline == "RTXDIPass" ? "RTXDIPass" : "ReSTIRDI";
    }

    /// Pipelines: "DirectLighting", "ReSTIRDI", "ReSTIRDI+VisCache" on GBufferRT's channels;
    /// "DirectLighting+VBufferRT" and "RTXDIPass" (Falcor's defaults but for RayTraced bias
    /// correction, which the closed form needs in shadow) on VBufferRT's V-buffer.
    std::shared_ptr<RenderGraph> makeGraph(const std::shared_ptr<Scene>& scene, const std::string& pipeline,
                                           const Properties::json& directLighting) {
        auto g = RenderGraph::create(device, "ClosedForm");
        const bool vbuffer = pipeline == "DirectLighting+VBufferRT" || pipeline == "RTXDIPass";
        g->createPass(vbuffer ? "VBufferRT" : "GBufferRT", vbuffer ? "VBufferRT" : "GBufferRT");
        const std::string pass = lightingPass(pipeline);
        if (pass == "DirectLighting") {
            Properties::json props{{"seed", 3}, {"samplesPerPixel", 16}};
            props.update(directLighting);
            g->createPass(pass, pass, Properties(props));
        } else if (pass == "RTXDIPass") {
            g->createPass(pass, pass, Properties(Properties::json{{"options", {{"biasCorrection", "RayTraced"}, {"seed", 9}}}}));
        } else {
            const bool cached = pipeline == "ReSTIRDI+VisCache";
            if (cached)
                g->createPass("VisCache", "VisCache",
                              Properties(Properties::json{{"seed", 5}, {"fallback", false}, {"statistics", true}}));
            g->createPass(pass, pass,
                          Properties(Properties::json{{"mode", "Spatiotemporal"}, {"biasCorrection", "RayTraced"},
                                                      {"visibility", cached ? "VisCache" : "Full"},
                                                      {"cacheSelection", false}, {"seed", 9}}));
            if (cached) g->addEdge("VisCache", pass);
        }
        if (!vbuffer) connectGBuffer(*g, pass, pass == "ReSTIRDI");
        else {
            g->addEdge("VBufferRT.vbuffer", pass + ".vbuffer");
            if (pass != "DirectLighting") g->addEdge("VBufferRT.mvec", pass + ".mvec");
        }
        g->markOutput(pass + ".color");
        g->onResize(kDims);
        g->setScene(*ctx, scene);
        return g;
    }

    /// DirectLighting: 64 independent frames of 16 light samples. ReSTIR: 32 independent runs of 4 frames (setting
    /// the scene again discards the reservoirs and the cache), the last frame of each kept.
    Samples render(const std::shared_ptr<Scene>& scene, const std::string& pipeline, const Properties::json& directLighting) {
        auto g = makeGraph(scene, pipeline, directLighting);
        const std::string output = lightingPass(pipeline) + ".color";
        Samples s;
        if (lightingPass(pipeline) == "DirectLighting") {
            for (int i = 0; i < 64; ++i) {
                renderFrame(*ctx, *g);
                s.add(g->getOutput(output)->readRGBA());
            }
            return s;
        }
        for (int run = 0; run < 32; ++run) {
            g->setScene(*ctx, scene);
            for (int f = 0; f < 4; ++f) renderFrame(*ctx, *g);
            s.add(g->getOutput(output)->readRGBA());
            if (pipeline == "ReSTIRDI+VisCache") {
                const PassStatistics stats = g->getStatistics().at("VisCache");
                s.lookups += stats.at("lookups");
                s.skipped += stats.at("skipped");
            }
        }
        return s;
    }

    void check(const LightCase& c, std::vector<std::string> pipelines = {"DirectLighting", "ReSTIRDI", "ReSTIRDI+VisCache"}) {
        auto scene = Scene::create(device, c.data);
        const auto pixels = surfaces(scene);
        std::vector<double> reference(pixels.size(), std::nan(""));
        size_t compared = 0;
        for (size_t i = 0; i < reference.size(); ++i) {
            if (!pixels[i].first) continue;
            reference[i] = c.reference(pixels[i].second);
            if (!std::isnan(reference[i])) ++compared;
        }
        ASSERT_GT(compared, reference.size() / 2) << c.name << ": too few pixels to compare";
        for (const std::string& pipeline : pipelines) {
            SCOPED_TRACE(std::string(c.name) + " " + pipeline);
            const Samples s = render(scene, pipeline, c.directLighting);
            EXPECT_EQ(s.nonFinite, 0u);
            const double n = double(s.luminance.size());
            size_t agreeing = 0;
            double worst = 0;
            std::vector<double> imageMeans(s.luminance.size(), 0.0);
            double referenceMean = 0;
            for (size_t i = 0; i < reference.size(); ++i) {
                if (std::isnan(reference[i])) continue;
                double sum = 0, sumSq = 0;
                for (size_t k = 0; k < s.luminance.size(); ++k) {
                    const double y = s.luminance[k][i];
                    sum += y;
                    sumSq += y * y;
                    imageMeans[k] += y / double(compared);
                }
                referenceMean += reference[i] / double(compared);
                const double mean = sum / n;
                const double se = std::sqrt(std::max(0.0, (sumSq - n * mean * mean) / (n - 1)) / n);
                const double z = std::abs(mean - reference[i]) / (kAgreementSigmas * se + 1e-3 * reference[i] + 1e-7);
                worst = std::max(worst, z);
                agreeing += z <= 1.0 ? 1 : 0;
            }
            double m = 0, ss = 0;
            for (double v : imageMeans) m += v / n;
            for (double v : imageMeans) ss += (v - m) * (v - m);
            const double meanSE = std::sqrt(ss / (n - 1) / n);
            const double fraction = double(agreeing) / double(compared);
            std::cout << c.name << " " << pipeline << ": " << 100.0 * fraction << "% of " << compared
                      << " pixels agree (worst at " << worst << " of its bound); image mean " << m << " vs closed form "
                      << referenceMean << " (" << (m - referenceMean) / referenceMean * 100.0 << "% +- "
                      << meanSE / referenceMean * 100.0 << "% 1 SE)";
            if (s.lookups > 0) std::cout << "; the cache skipped " << 100.0 * s.skipped / s.lookups << "% of the final rays";
            std::cout << "\n";
            EXPECT_GE(fraction, kMinAgreeingFraction);
            // The cache must be what is tested: by each run's last frame it skips most final rays.
            if (pipeline == "ReSTIRDI+VisCache") EXPECT_GT(s.skipped, 0.3 * s.lookups);
            EXPECT_LE(std::abs(m - referenceMean), kAgreementSigmas * meanSE + 1e-3 * referenceMean);
        }
    }
};

TEST(ClosedFormQuadratureTest, MatchesLambertsPolygonIrradiance) {
    // The quadrature of the area cases, with a Lambertian f = 1/π, against ½ Σ Θ_i n·Γ_i / π.
    for (const auto& emitters : {rectangleEmitter(), grazingEmitter()}) {
        std::vector<vec3> polygon;
        if (emitters.size() == 2) polygon = {emitters[0].a, emitters[0].c, emitters[0].b, emitters[1].b};
        else polygon = {emitters[0].a, emitters[0].b, emitters[0].c};
        std::vector<EmitterTriangle> white = emitters;
        for (EmitterTriangle& t : white) t.radiance = vec3(1.0f);
        for (vec3 p : {vec3(0, 0, 0), vec3(0.3f, 0, -0.2f), vec3(2.5f, 0, 1.0f), vec3(-3.5f, 0, -3.5f), vec3(0.9f, 0, 0.9f)}) {
            const double lambert = polygonIrradiance(polygon, p, vec3(0, 1, 0)) / kPi;
            const double q = quadrature(white, p, [](vec3 L) { return vec3(std::max(L.y, 0.0f) / kPi); }, 192);
            EXPECT_NEAR(q, lambert, 2e-3 * lambert) << "at (" << p.x << ", " << p.z << ")";
        }
    }
}

TEST_F(ClosedFormLightTest, RectangleLight) { check(areaCase("RectangleLight", rectangleEmitter())); }
TEST_F(ClosedFormLightTest, GrazingTriangle) { check(areaCase("GrazingTriangle", grazingEmitter())); }
TEST_F(ClosedFormLightTest, SpotCone) { check(spotCase()); }
TEST_F(ClosedFormLightTest, SunAndShadow) { check(sunCase()); }
// The V-buffer's alpha test is the G-buffer's: the camera sees the ground through the mask's
// clear texels in both, and the lighting passes rebuild the same surfaces from it.
TEST_F(ClosedFormLightTest, AlphaMaskedShadow) {
    check(alphaMaskedSunCase(), {"DirectLighting", "ReSTIRDI", "ReSTIRDI+VisCache", "DirectLighting+VBufferRT", "RTXDIPass"});
}

// ---- Hard cases (docs/ROBUSTNESS.md, "Numerical hard cases") --------------------------------------

/// f·cos·I/d² of a point light at `light` seen from s (no occlusion).
double pointLightRadiance(const PixelSurface& s, vec3 light, float intensity) {
    const vec3 toLight = light - s.p;
    const float d2 = glm::dot(toLight, toLight);
    return luminanceOf(s.brdf(toLight / std::sqrt(d2))) * intensity / d2;
}

/// Whether the segment a -> b meets the axis-aligned box [lo, hi] (slab test).
bool segmentHitsBox(vec3 a, vec3 b, vec3 lo, vec3 hi) {
    const vec3 d = b - a;
    float t0 = 0.0f, t1 = 1.0f;
    for (int i = 0; i < 3; ++i) {
        if (std::abs(d[i]) < 1e-12f) {
            if (a[i] < lo[i] || a[i] > hi[i]) return false;
            continue;
        }
        float ta = (lo[i] - a[i]) / d[i], tb = (hi[i] - a[i]) / d[i];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
        if (t0 > t1) return false;
    }
    return true;
}

// An emitter standing on its receiver: the ground meets the light along a line, where d -> 0.
// Pixels within 0.15 of the contact are not compared (the quadrature's 1/d² loses accuracy
// there); every pixel must still be finite.
LightCase touchingCase() {
    const vec3 radiance(2.0f);
    const vec3 a(-0.8f, 0.0f, 0.0f), b(0.8f, 0.0f, 0.0f), c(0.8f, 1.0f, 0.0f), d(-0.8f, 1.0f, 0.0f);
    const std::vector<EmitterTriangle> emitters = {{a, b, c, radiance}, {a, c, d, radiance}};
    LightCase lc = areaCase("LightTouchingReceiver", emitters);
    const ReferenceFn quad = lc.reference;
    lc.reference = [quad](const PixelSurface& s) {
        if (std::abs(s.p.z) < 0.15f && std::abs(s.p.x) < 0.95f) return std::nan("");
        return quad(s);
    };
    return lc;
}

// Two point lights 10^8 apart in intensity: power sampling all but never picks the dim one, and
// the estimate must still be finite and the sum of both closed forms.
LightCase dynamicRangeCase() {
    LightCase c{"DynamicRange1e8", groundScene("DynamicRange1e8"), nullptr};
    PunctualLight bright, dim;
    bright.position = vec3(-1.0f, 3.0f, 0.0f);
    bright.intensity = 1e4f;
    dim.position = vec3(1.0f, 1.0f, 0.5f);
    dim.intensity = 1e-4f;
    c.data.lights = {bright, dim};
    c.reference = [bright, dim](const PixelSurface& s) {
        return pointLightRadiance(s, bright.position, bright.intensity) + pointLightRadiance(s, dim.position, dim.intensity);
    };
    return c;
}

// An emissive triangle of zero area beside a rectangle light, sampled uniformly (the zero-area
// light is picked as often as the others): it must contribute nothing, never NaN (its pdf 1/A).
LightCase zeroAreaEmitterCase() {
    std::vector<EmitterTriangle> emitters = rectangleEmitter();
    LightCase c = areaCase("ZeroAreaEmitter", emitters);
    const vec3 p(0.2f, 1.5f, 0.1f);
    emitters.push_back({p, p + vec3(0.3f, 0, 0), p + vec3(0.6f, 0, 0), emitters.front().radiance}); // collinear
    c.data = groundScene("ZeroAreaEmitter");
    addEmitterMesh(c.data, emitters);
    c.directLighting = {{"lightSampler", "Uniform"}};
    return c;
}

const vec3 kBoxCenter(0.0f, 1.0f, 0.0f), kBoxHalf(0.5f);

/// The ground with a closed box (kBoxCenter, kBoxHalf) floating over it, lit by `lights`.
LightCase boxCase(const std::string& name, std::vector<PunctualLight> lights) {
    LightCase c{name, groundScene(name), nullptr};
    c.data.meshes.push_back(boxMesh("box", kBoxCenter, kBoxHalf, 0));
    c.data.instances.push_back({1, kNoNode, mat4(1)});
    c.data.lights = std::move(lights);
    return c;
}

// A point light shut in a closed box floating over the ground, and one outside: the ground
// sees only the outside light, where the box does not shadow it (pixels within two footprints
// of the shadow's edge are left out); the box's faces turned away from the outside light are
// dark, the inside light never leaking.
LightCase lightInsideBoxCase() {
    PunctualLight inside, outside;
    inside.position = kBoxCenter;
    inside.intensity = 5.0f;
    outside.position = vec3(1.5f, 3.0f, 1.0f);
    outside.intensity = 10.0f;
    LightCase c = boxCase("LightInsideClosedBox", {inside, outside});
    const float margin = 2.0f * groundFootprint();
    c.reference = [outside, margin](const PixelSurface& s) {
        if (s.p.y > 0.05f) // the box's outside: lit only where it faces the outside light
            return glm::dot(s.n, outside.position - s.p) > 0.0f ? std::nan("") : 0.0;
        const bool inner = segmentHitsBox(s.p, outside.position, kBoxCenter - kBoxHalf + margin, kBoxCenter + kBoxHalf - margin);
        const bool outer = segmentHitsBox(s.p, outside.position, kBoxCenter - kBoxHalf - margin, kBoxCenter + kBoxHalf + margin);
        if (inner != outer) return std::nan("");
        return outer ? 0.0 : pointLightRadiance(s, outside.position, outside.intensity);
    };
    return c;
}

// The camera inside a closed box with a point light: every pixel sees an inner wall, lit with
// no occluder between (the box is convex): f·cos·I/d² with the G-buffer's normal.
LightCase cameraInsideBoxCase() {
    PunctualLight light;
    light.position = vec3(0.1f, 1.2f, -0.1f);
    light.intensity = 1.0f;
    LightCase c = boxCase("CameraInsideClosedBox", {light});
    Camera cam;
    cam.position = vec3(0.05f, 0.9f, 0.3f);
    cam.target = vec3(-0.2f, 1.0f, -0.5f);
    cam.verticalFovRadians = 1.4f;
    cam.nearZ = 1e-3f;
    c.data.cameras = {cam};
    c.reference = [light](const PixelSurface& s) { return pointLightRadiance(s, light.position, light.intensity); };
    return c;
}

// A layer of 9,216 sub-pixel triangles (each 1/96 wide: several per pixel footprint) over the
// ground, with degenerate (collinear) triangles mixed in, under a point light: every ground
// pixel's shadow ray is decided exactly by a CPU ray-triangle test of all of them (pixels whose
// ray passes within 1e-4 of a triangle's edge are left out).
LightCase subpixelTrianglesCase() {
    LightCase c{"SubpixelTriangles", groundScene("SubpixelTriangles"), nullptr};
    Mesh layer;
    layer.name = "layer";
    layer.materialIndex = 0;
    std::vector<std::array<vec3, 3>> triangles;
    constexpr int kGrid = 96;
    const float h = 1.0f, cell = 2.0f / kGrid;
    for (int i = 0; i < kGrid; ++i)
        for (int j = 0; j < kGrid; ++j) {
            const vec3 o(-1.0f + i * cell, h, -1.0f + j * cell);
            if ((i * 7 + j * 3) % 5 == 0) {
                triangles.push_back({o, o + vec3(0.5f * cell, 0, 0), o + vec3(cell, 0, 0)}); // degenerate
            } else {
                triangles.push_back({o, o + vec3(0.8f * cell, 0, 0.1f * cell), o + vec3(0.2f * cell, 0, 0.7f * cell)});
            }
        }
    for (const auto& t : triangles)
        for (const vec3& v : t) {
            layer.indices.push_back(uint32_t(layer.positions.size()));
            layer.positions.push_back(v);
            layer.normals.push_back(vec3(0, 1, 0));
        }
    c.data.meshes.push_back(layer);
    c.data.instances.push_back({1, kNoNode, mat4(1)});
    PunctualLight light;
    light.position = vec3(0.3f, 3.0f, 0.2f);
    light.intensity = 10.0f;
    c.data.lights = {light};
    c.reference = [triangles, light, h](const PixelSurface& s) {
        if (s.p.y > 0.5f) return std::nan(""); // the layer itself
        const vec3 toLight = light.position - s.p;
        const vec3 x = s.p + toLight * ((h - s.p.y) / toLight.y); // where the ray crosses the layer
        bool blocked = false;
        for (const auto& t : triangles) {
            // 2D point-in-triangle in the layer's plane, with the edge distance for the margin.
            float minEdge = 1e30f;
            bool inside = true;
            const float area = (t[1].x - t[0].x) * (t[2].z - t[0].z) - (t[2].x - t[0].x) * (t[1].z - t[0].z);
            if (area == 0.0f) continue; // degenerate: blocks nothing
            for (int e = 0; e < 3; ++e) {
                const vec3 a = t[e], b = t[(e + 1) % 3];
                const vec2 edge(b.x - a.x, b.z - a.z), rel(x.x - a.x, x.z - a.z);
                const float cross = (edge.x * rel.y - edge.y * rel.x) * (area > 0 ? 1.0f : -1.0f);
                minEdge = std::min(minEdge, std::abs(cross) / glm::length(edge));
                inside = inside && cross >= 0.0f;
            }
            if (minEdge < 1e-4f) return std::nan("");
            blocked = blocked || inside;
        }
        return blocked ? 0.0 : pointLightRadiance(s, light.position, light.intensity);
    };
    return c;
}

TEST_F(ClosedFormLightTest, LightTouchingReceiver) { check(touchingCase()); }
TEST_F(ClosedFormLightTest, DynamicRange1e8) { check(dynamicRangeCase()); }
TEST_F(ClosedFormLightTest, ZeroAreaEmitter) { check(zeroAreaEmitterCase()); }
TEST_F(ClosedFormLightTest, LightInsideClosedBox) { check(lightInsideBoxCase()); }
TEST_F(ClosedFormLightTest, CameraInsideClosedBox) { check(cameraInsideBoxCase()); }
TEST_F(ClosedFormLightTest, SubpixelAndDegenerateTriangles) { check(subpixelTrianglesCase()); }

} // namespace
} // namespace viscache::test
