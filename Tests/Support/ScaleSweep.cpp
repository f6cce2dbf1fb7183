#include "Support/ScaleSweep.h"
#include "Core/Error.h"
#include "RenderGraph/RenderGraph.h"
#include "Scene/Scene.h"
#include "Support/Convergence.h"
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace viscache::test {

SceneData scaledAndMoved(SceneData data, float scale, vec3 offset) {
    if (!data.animations.empty())
        throwError(data.sourcePath, ": animations: expected a static scene (a scaled copy would have to rescale every key)");
    const mat4 m = glm::translate(mat4(1.0f), offset) * glm::scale(mat4(1.0f), vec3(scale));
    auto place = [&](vec3 p) { return scale * p + offset; };
    for (MeshInstance& inst : data.instances) {
        inst.transform = m * inst.transform;
        inst.nodeIndex = kNoNode;
    }
    for (PunctualLight& light : data.lights) {
        light.position = place(light.position);
        light.range *= scale;
        if (light.type != LightType::Directional) light.intensity *= scale * scale;
        light.nodeIndex = kNoNode;
    }
    for (Camera& camera : data.cameras) {
        camera.position = place(camera.position);
        camera.target = place(camera.target);
        camera.nearZ *= scale;
        camera.farZ *= scale;
        camera.nodeIndex = kNoNode;
    }
    data.nodes.clear();
    return data;
}

float sceneSize(const SceneData& data) {
    vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    for (const MeshInstance& inst : data.instances)
        for (const vec3& p : data.meshes.at(inst.meshIndex).positions) {
            const vec3 w = vec3(inst.transform * vec4(p, 1.0f));
            lo = glm::min(lo, w);
            hi = glm::max(hi, w);
        }
    return lo.x <= hi.x ? glm::length(hi - lo) : 0.0f;
}

const char* toString(SweepPipeline p) {
    switch (p) {
    case SweepPipeline::DirectLighting: return "DirectLighting";
    case SweepPipeline::ReSTIRDI: return "ReSTIR DI";
    case SweepPipeline::ReSTIRDIVisCache: return "ReSTIR DI + VisCache";
    }
    return "?";
}

SweepRender renderSweep(const std::shared_ptr<Device>& device, RenderContext& ctx, const SceneData& data,
                        SweepPipeline pipeline, const SweepSettings& settings, uint32_t seed) {
    auto scene = Scene::create(device, data);
    auto g = RenderGraph::create(device, "ScaleSweep");
    g->createPass("GBufferRT", "GBufferRT", Properties(Properties::json{{"seed", seed}}));
    std::string lighting = "ReSTIRDI", rays = "shadowRays";
    if (pipeline == SweepPipeline::DirectLighting) {
        lighting = "DirectLighting";
        g->createPass("DirectLighting", "DirectLighting", Properties(Properties::json{{"seed", seed}}));
    } else {
        const bool cached = pipeline == SweepPipeline::ReSTIRDIVisCache;
        // ReSTIRDI with the candidate test and RayTraced bias correction, its final visibility
        // decided by the cache or (without it) traced every time: the cache's cost against the
        // rays it saves, in the one pipeline where nothing else differs.
        if (cached)
            g->createPass("VisCache", "VisCache",
                          Properties(Properties::json{{"seed", seed}, {"fallback", false}, {"statistics", true}}));
        g->createPass("ReSTIRDI", "ReSTIRDI",
                      Properties(Properties::json{{"biasCorrection", "RayTraced"},
                                                  {"visibility", cached ? "VisCache" : "Full"},
                                                  {"cacheSelection", false},
                                                  {"seed", seed}}));
        if (cached) g->addEdge("VisCache", "ReSTIRDI");
    }
    connectGBuffer(*g, lighting, pipeline != SweepPipeline::DirectLighting);
    g->markOutput(lighting + ".color");
    g->onResize(settings.dims);
    g->setScene(ctx, scene);

    const size_t pixels = size_t(settings.dims.x) * settings.dims.y;
    SweepRender r;
    r.luminance.assign(pixels, 0.0);
    double totalRays = 0;
    for (uint32_t frame = 0; frame < settings.frames; ++frame) {
        renderFrame(ctx, *g);
        const std::vector<float> rgba = g->getOutput(lighting + ".color")->readRGBA();
        for (size_t i = 0; i < pixels; ++i) {
            const double y = 0.2126 * rgba[4 * i] + 0.7152 * rgba[4 * i + 1] + 0.0722 * rgba[4 * i + 2];
            if (!std::isfinite(y)) {
                ++r.nonFinite;
                continue;
            }
            r.luminance[i] += y / settings.frames;
        }
        totalRays += g->getStatistics().at(lighting).at(rays);
    }
    for (double y : r.luminance) r.imageMean += y / double(pixels);
    r.raysPerPixel = totalRays / (double(pixels) * settings.frames);
    if (pipeline == SweepPipeline::ReSTIRDIVisCache) {
        const PassStatistics s = g->getStatistics().at("VisCache");
        const double lookups = s.at("total.lookups"), misses = s.at("total.misses");
        r.hitRate = lookups > 0 ? 1.0 - misses / lookups : 0.0;
        double hits = 0, levelSum = 0;
        for (int level = 0; level < 8; ++level) {
            const double n = s.at("total.hitsLevel" + std::to_string(level));
            hits += n;
            levelSum += level * n;
        }
        r.meanLevel = hits > 0 ? levelSum / hits : 0.0;
    }
    return r;
}

double downsampledRelMSE(const std::vector<double>& a, const std::vector<double>& b, uvec2 dims) {
    constexpr uint32_t kBox = 4;
    double sum = 0;
    size_t count = 0;
    for (uint32_t by = 0; by + kBox <= dims.y; by += kBox)
        for (uint32_t bx = 0; bx + kBox <= dims.x; bx += kBox) {
            double ma = 0, mb = 0;
            for (uint32_t y = by; y < by + kBox; ++y)
                for (uint32_t x = bx; x < bx + kBox; ++x) {
                    ma += a[size_t(y) * dims.x + x] / (kBox * kBox);
                    mb += b[size_t(y) * dims.x + x] / (kBox * kBox);
                }
            sum += (ma - mb) * (ma - mb) / (mb * mb + 0.01);
            ++count;
        }
    return count ? sum / double(count) : 0.0;
}

SweepNoise measureNoise(const std::vector<SweepRender>& seeds, uvec2 dims) {
    if (seeds.size() < 2) throwError("measureNoise: expected renders of at least 2 seeds, got ", seeds.size());
    SweepNoise n;
    auto sd = [&](double SweepRender::*value) {
        double mean = 0, ss = 0;
        for (const SweepRender& r : seeds) mean += r.*value / double(seeds.size());
        for (const SweepRender& r : seeds) ss += (r.*value - mean) * (r.*value - mean);
        return std::sqrt(ss / double(seeds.size() - 1));
    };
    n.meanSD = sd(&SweepRender::imageMean);
    n.hitRateSD = sd(&SweepRender::hitRate);
    n.meanLevelSD = sd(&SweepRender::meanLevel);
    for (size_t i = 0; i + 1 < seeds.size(); ++i)
        n.seedToSeedRelMSE += downsampledRelMSE(seeds[i + 1].luminance, seeds[i].luminance, dims) / double(seeds.size() - 1);
    return n;
}

SweepComparison compareSweep(const SweepRender& copy, const SweepRender& unit, const SweepNoise& noise, uvec2 dims) {
    auto ratio = [](double a, double b) { return b != 0 ? a / b : (a == 0 ? 1.0 : std::numeric_limits<double>::infinity()); };
    SweepComparison c;
    c.meanRatio = ratio(copy.imageMean, unit.imageMean);
    // Two renders, each with the between-seed spread of its image mean.
    const double se = std::sqrt(2.0) * noise.meanSD;
    c.meanDifferenceSE = se > 0 ? std::abs(copy.imageMean - unit.imageMean) / se : (copy.imageMean == unit.imageMean ? 0.0 : 1e30);
    c.relMSE = downsampledRelMSE(copy.luminance, unit.luminance, dims);
    c.relMSERatio = ratio(c.relMSE, noise.seedToSeedRelMSE);
    c.raysRatio = ratio(copy.raysPerPixel, unit.raysPerPixel);
    c.hitRateRatio = ratio(copy.hitRate, unit.hitRate);
    c.meanLevelRatio = ratio(copy.meanLevel, unit.meanLevel);
    return c;
}

std::vector<SweepCopy> ciSweepCopies() {
    return {{"x0.001", 0.001f, 0}, {"x0.01", 0.01f, 0}, {"x0.03", 0.03f, 0},
            {"x100", 100.0f, 0},   {"x1000", 1000.0f, 0}, {"+1e2 sizes", 1.0f, 100.0f}};
}

SweepResult runSweep(const std::shared_ptr<Device>& device, RenderContext& ctx, const SceneData& data,
                     SweepPipeline pipeline, const SweepSettings& settings, const std::vector<SweepCopy>& copies,
                     uint32_t seeds) {
    SweepResult result;
    std::vector<SweepRender> unit;
    for (uint32_t seed = 1; seed <= seeds; ++seed) unit.push_back(renderSweep(device, ctx, data, pipeline, settings, seed));
    result.noise = measureNoise(unit, settings.dims);
    result.unit = unit.front();
    const float size = sceneSize(data);
    // Oblique, so that every coordinate is far from 0 (an axis-aligned move keeps two near it).
    const vec3 direction = glm::normalize(vec3(1.0f, 0.6f, -0.8f));
    for (const SweepCopy& copy : copies) {
        SweepRow row;
        row.copy = copy;
        try {
            const SceneData moved = scaledAndMoved(data, copy.scale, direction * (copy.sceneSizes * size * copy.scale));
            row.render = renderSweep(device, ctx, moved, pipeline, settings, 1);
            row.comparison = compareSweep(row.render, result.unit, result.noise, settings.dims);
        } catch (const Exception& e) {
            row.error = e.what(); // e.g. a light whose power overflows: refused, as a user would see it
        }
        result.rows.push_back(row);
    }
    return result;
}

std::string sweepTableHeader() {
    return "| pipeline | copy | mean / mean(x1) | mean diff (SE) | relMSE | relMSE / seed-to-seed | rays/px ratio | "
           "hit rate (ratio) | mean level (ratio) |\n|---|---|---:|---:|---:|---:|---:|---:|---:|";
}

std::string formatSweepRow(SweepPipeline pipeline, const SweepRow& row) {
    if (!row.error.empty()) return std::string("| ") + toString(pipeline) + " | " + row.copy.label + " | refused: " + row.error + " | | | | | | |";
    char line[512];
    const SweepComparison& c = row.comparison;
    std::string cache = "- | -";
    if (pipeline == SweepPipeline::ReSTIRDIVisCache) {
        char buffer[128];
        std::snprintf(buffer, sizeof(buffer), "%.3f (%.3f) | %.2f (%.3f)", row.render.hitRate, c.hitRateRatio,
                      row.render.meanLevel, c.meanLevelRatio);
        cache = buffer;
    }
    std::snprintf(line, sizeof(line), "| %s | %s | %.4f | %.2f | %.3g | %.2f | %.4f | %s |", toString(pipeline),
                  row.copy.label.c_str(), c.meanRatio, c.meanDifferenceSE, c.relMSE, c.relMSERatio, c.raysRatio,
                  cache.c_str());
    return line;
}

} // namespace viscache::test
