#include "Scene/SceneTextures.h"
#include "Core/Error.h"

#include <algorithm>
#include <cmath>

namespace viscache {

float srgbToLinear(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }

namespace {

/// Appends `c` (each channel clamped to [0, 1]) as 8- or 16-bit unsigned normalized channels.
void appendUnorm(std::vector<uint8_t>& out, const vec4& c, bool sixteenBit) {
    for (int k = 0; k < 4; ++k) {
        const float v = std::clamp(c[k], 0.0f, 1.0f);
        if (sixteenBit) {
            const uint16_t q = uint16_t(std::lround(double(v) * 65535.0));
            out.push_back(uint8_t(q & 0xff));
            out.push_back(uint8_t(q >> 8));
        } else {
            out.push_back(uint8_t(std::lround(v * 255.0f)));
        }
    }
}

/// One level of float texels (linear light for sRGB textures), row-major.
struct Level {
    uint32_t width, height;
    std::vector<vec4> texels;
};

/// The next mip level: the mean of each 2 × 2 block (an odd last row or column joins the
/// block before it, so every texel counts with weights that sum to one).
Level halve(const Level& level) {
    Level next{std::max(level.width / 2, 1u), std::max(level.height / 2, 1u), {}};
    next.texels.assign(size_t(next.width) * next.height, vec4(0.0f));
    for (uint32_t y = 0; y < next.height; ++y)
        for (uint32_t x = 0; x < next.width; ++x) {
            const uint32_t x0 = x * 2, x1 = (x == next.width - 1) ? level.width : x * 2 + 2;
            const uint32_t y0 = y * 2, y1 = (y == next.height - 1) ? level.height : y * 2 + 2;
            vec4 sum(0.0f);
            for (uint32_t sy = y0; sy < std::max(y1, y0 + 1) && sy < level.height; ++sy)
                for (uint32_t sx = x0; sx < std::max(x1, x0 + 1) && sx < level.width; ++sx)
                    sum += level.texels[size_t(sy) * level.width + sx];
            const uint32_t count = (std::min(y1, level.height) - std::min(y0, level.height)) *
                                   (std::min(x1, level.width) - std::min(x0, level.width));
            next.texels[size_t(y) * next.width + x] = count > 0 ? sum / float(count) : vec4(0.0f);
        }
    return next;
}

vec4 decodeTexel(const Image& image, size_t index, bool srgb) {
    vec4 c = vec4(image.rgba[index * 4], image.rgba[index * 4 + 1], image.rgba[index * 4 + 2], image.rgba[index * 4 + 3]) / 255.0f;
    if (srgb) c = vec4(srgbToLinear(c.r), srgbToLinear(c.g), srgbToLinear(c.b), c.a);
    return c;
}

} // namespace

int wrapTexel(int i, int n, TextureWrap mode) {
    switch (mode) {
    case TextureWrap::ClampToEdge: return std::clamp(i, 0, n - 1);
    case TextureWrap::MirroredRepeat: {
        const int k = ((i % (2 * n)) + 2 * n) % (2 * n);
        return k < n ? k : 2 * n - 1 - k;
    }
    default: return ((i % n) + n) % n;
    }
}

uint32_t SceneTextures::request(const SceneData& data, uint32_t texture, bool srgb) {
    const auto key = std::make_pair(texture, srgb);
    const auto known = mIndex.find(key);
    if (known != mIndex.end()) return known->second;
    if (texture >= data.textures.size())
        throwError(data.sourcePath, ": texture ", texture, "; expected a texture index < ", data.textures.size());
    const TextureDesc& desc = data.textures[texture];
    if (desc.image >= data.images.size())
        throwError(data.sourcePath, ": texture ", texture, " uses image ", desc.image, "; expected an image index < ", data.images.size());
    const Image& image = data.images[desc.image];
    if (image.width == 0 || image.height == 0 || image.rgba.size() != size_t(image.width) * image.height * 4)
        throwError(data.sourcePath, ": image '", image.name, "' holds ", image.rgba.size(), " bytes for ", image.width, " × ",
                   image.height, " texels; expected width × height × 4");

    TextureLevels entry;
    entry.width = image.width;
    entry.height = image.height;
    entry.sampler = desc.sampler;
    entry.linearized = srgb;
    Level level{image.width, image.height, {}};
    level.texels.resize(size_t(image.width) * image.height);
    for (size_t i = 0; i < level.texels.size(); ++i) level.texels[i] = decodeTexel(image, i, srgb);
    // Level 0 of a data texture is the file's bytes exactly; a colour texture's is their exact
    // linear value in 16 bits (an 8-bit alpha a is a · 257 / 65535, exact too). Further levels
    // are averaged in linear light.
    const size_t bytesPerTexel = srgb ? 8 : 4;
    if (!srgb) entry.bytes.assign(image.rgba.begin(), image.rgba.end());
    else for (const vec4& c : level.texels) appendUnorm(entry.bytes, c, true);
    entry.levels = 1;
    if (desc.sampler.mipFilter != MipFilter::None) {
        while (level.width > 1 || level.height > 1) {
            level = halve(level);
            for (const vec4& c : level.texels) appendUnorm(entry.bytes, c, srgb);
            ++entry.levels;
        }
    }
    mTexelCount += entry.bytes.size() / bytesPerTexel;
    if (mTexelCount >= (uint64_t(1) << 30))
        throwError(data.sourcePath, ": the scene's textures need ", mTexelCount, " texels with their mip levels; expected fewer than 2^30");
    const uint32_t index = uint32_t(mTextures.size());
    mTextures.push_back(std::move(entry));
    mIndex[key] = index;
    return index;
}

vec3 averageOverTriangle(const SceneData& data, const TextureSlot& slot, const vec2 uvIn[3], bool srgb, bool& anyNonZero,
                         uint32_t maxSamples) {
    anyNonZero = false;
    if (!slot.present() || size_t(slot.texture) >= data.textures.size()) return vec3(1.0f);
    const TextureDesc& desc = data.textures[slot.texture];
    const Image& image = data.images.at(desc.image);
    const vec2 size(float(image.width), float(image.height));
    vec2 uv[3];
    for (int k = 0; k < 3; ++k) uv[k] = slot.uvTransform * vec3(uvIn[k], 1.0f);
    auto texelAt = [&](int x, int y) {
        const int wx = wrapTexel(x, int(image.width), desc.sampler.wrapS);
        const int wy = wrapTexel(y, int(image.height), desc.sampler.wrapT);
        return decodeTexel(image, size_t(wy) * image.width + size_t(wx), srgb);
    };
    // Bounding box in texels, widened by one for bilinear neighbours; huge boxes (a repeat of a
    // tiny texture over a large triangle) are capped: past one full period every texel is in it.
    const vec2 lo = glm::min(uv[0], glm::min(uv[1], uv[2])) * size, hi = glm::max(uv[0], glm::max(uv[1], uv[2])) * size;
    const double boxX = std::min(double(hi.x) - lo.x + 3.0, double(image.width) + 2.0);
    const double boxY = std::min(double(hi.y) - lo.y + 3.0, double(image.height) + 2.0);
    const int x0 = int(std::floor(std::max(lo.x, -1e8f))) - 1, y0 = int(std::floor(std::max(lo.y, -1e8f))) - 1;
    for (int y = 0; y < int(boxY) && !anyNonZero; ++y)
        for (int x = 0; x < int(boxX) && !anyNonZero; ++x)
            if (glm::any(glm::greaterThan(vec3(texelAt(x0 + x, y0 + y)), vec3(0.0f)))) anyNonZero = true;

    // Texels covered ≈ the triangle's area in texel units; two grid points per texel, per axis.
    const vec2 e1 = (uv[1] - uv[0]) * size, e2 = (uv[2] - uv[0]) * size;
    const double texelArea = 0.5 * std::abs(double(e1.x) * e2.y - double(e1.y) * e2.x);
    const uint32_t n = uint32_t(std::clamp(std::ceil(std::sqrt(std::max(texelArea, 1.0) * 8.0)), 32.0, std::sqrt(double(maxSamples))));
    vec3 sum(0.0f);
    uint32_t count = 0;
    // Points of a regular grid on the unit square, folded into the triangle (u + v <= 1).
    for (uint32_t i = 0; i < n; ++i)
        for (uint32_t j = 0; j < n; ++j) {
            float a = (float(i) + 0.5f) / float(n), b = (float(j) + 0.5f) / float(n);
            if (a + b > 1.0f) a = 1.0f - a, b = 1.0f - b;
            const vec2 p = (uv[0] + a * (uv[1] - uv[0]) + b * (uv[2] - uv[0])) * size;
            sum += vec3(texelAt(int(std::floor(p.x)), int(std::floor(p.y))));
            ++count;
        }
    return sum / float(std::max(count, 1u));
}

} // namespace viscache
