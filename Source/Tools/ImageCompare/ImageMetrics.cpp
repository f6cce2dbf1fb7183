#include "Tools/ImageCompare/ImageMetrics.h"
#include "Core/Error.h"
#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>

namespace viscache {
namespace {

bool finiteRGB(const float* texel) {
    return std::isfinite(texel[0]) && std::isfinite(texel[1]) && std::isfinite(texel[2]);
}

void checkSameSize(const ImageRGBA& a, const ImageRGBA& b) {
    if (a.width != b.width || a.height != b.height)
        throwError("the images differ in size: ", a.width, "x", a.height, " and ", b.width, "x", b.height);
}

} // namespace

const char* toString(ImageMetric metric) {
    switch (metric) {
    case ImageMetric::Mse: return "mse";
    case ImageMetric::Rmse: return "rmse";
    case ImageMetric::RelMse: return "relmse";
    case ImageMetric::Mae: return "mae";
    }
    return "?";
}

ImageMetric parseImageMetric(const std::string& name) {
    std::string lower = name;
    std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    for (ImageMetric m : {ImageMetric::Mse, ImageMetric::Rmse, ImageMetric::RelMse, ImageMetric::Mae})
        if (lower == toString(m)) return m;
    throwError("unknown metric '", name, "' (choose mse, rmse, relmse or mae)");
}

double pixelError(ImageMetric metric, double a, double b) {
    const double d = a - b;
    switch (metric) {
    case ImageMetric::Mse:
    case ImageMetric::Rmse: return d * d;
    case ImageMetric::RelMse: return d * d / (b * b + kRelMseEpsilon);
    case ImageMetric::Mae: return std::abs(d);
    }
    return 0.0;
}

ImageComparison compareImages(const ImageRGBA& a, const ImageRGBA& b, ImageMetric metric) {
    checkSameSize(a, b);
    ImageComparison result;
    // Double accumulation: a 16k x 16k image sums 2^28 terms, far past float's 2^24.
    double sum = 0.0;
    const size_t pixels = size_t(a.width) * a.height;
    for (size_t i = 0; i < pixels; ++i) {
        const float* ta = &a.pixels[4 * i];
        const float* tb = &b.pixels[4 * i];
        const bool finiteA = finiteRGB(ta), finiteB = finiteRGB(tb);
        result.nonFiniteA += !finiteA;
        result.nonFiniteB += !finiteB;
        if (!finiteA || !finiteB) continue;
        double pixel = 0.0;
        for (int c = 0; c < 3; ++c) pixel += pixelError(metric, ta[c], tb[c]);
        sum += pixel / 3.0;
        ++result.comparedPixels;
    }
    result.value = result.comparedPixels ? sum / double(result.comparedPixels) : std::numeric_limits<double>::quiet_NaN();
    if (metric == ImageMetric::Rmse) result.value = std::sqrt(result.value);
    return result;
}

ImageRGBA errorImage(const ImageRGBA& a, const ImageRGBA& b, ImageMetric metric) {
    checkSameSize(a, b);
    ImageRGBA error{a.width, a.height, std::vector<float>(a.pixels.size())};
    for (size_t i = 0; i < a.pixels.size(); i += 4) {
        for (int c = 0; c < 3; ++c) error.pixels[i + c] = float(pixelError(metric, a.pixels[i + c], b.pixels[i + c]));
        error.pixels[i + 3] = 1.0f;
    }
    return error;
}

ImageRGBA heatMapColors(const ImageRGBA& error) {
    const size_t pixels = size_t(error.width) * error.height;
    std::vector<double> mean(pixels);
    double maximum = 0.0;
    for (size_t i = 0; i < pixels; ++i) {
        const float* t = &error.pixels[4 * i];
        mean[i] = (double(t[0]) + t[1] + t[2]) / 3.0;
        if (std::isfinite(mean[i])) maximum = std::max(maximum, mean[i]);
    }
    ImageRGBA colors{error.width, error.height, std::vector<float>(error.pixels.size())};
    for (size_t i = 0; i < pixels; ++i) {
        float* out = &colors.pixels[4 * i];
        out[3] = 1.0f;
        if (!std::isfinite(mean[i])) {
            out[0] = 1.0f, out[1] = 0.0f, out[2] = 1.0f;
            continue;
        }
        // Black -> red -> yellow -> white in thirds: monotone in brightness, so the ramp reads
        // correctly in greyscale too.
        const float t = maximum > 0.0 ? float(mean[i] / maximum) : 0.0f;
        out[0] = std::clamp(3.0f * t, 0.0f, 1.0f);
        out[1] = std::clamp(3.0f * t - 1.0f, 0.0f, 1.0f);
        out[2] = std::clamp(3.0f * t - 2.0f, 0.0f, 1.0f);
    }
    return colors;
}

} // namespace viscache
