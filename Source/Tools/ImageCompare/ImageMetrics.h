#pragma once
#include "Core/ImageIO.h"
#include <cstdint>
#include <string>

namespace viscache {

/// The image-comparison metrics of the image tests (Falcor's ImageCompare). All of them use
/// RGB only (alpha is ignored), average each pixel's per-channel terms over R, G, B, and then
/// average over the pixels whose RGB is finite in both images:
///   Mse      (a - b)^2
///   Rmse     sqrt(Mse)
///   RelMse   (a - b)^2 / (b^2 + eps), eps = kRelMseEpsilon = 1e-2; b is the reference (the
///            second image), and eps keeps black reference pixels from dividing by zero
///   Mae      |a - b|
enum class ImageMetric { Mse, Rmse, RelMse, Mae };

constexpr double kRelMseEpsilon = 1e-2;

const char* toString(ImageMetric metric);
/// "mse", "rmse", "relmse", "mae" (case-insensitive); throws naming the text and the choices.
ImageMetric parseImageMetric(const std::string& name);

struct ImageComparison {
    double value = 0.0;          ///< the metric over the finite pixels (NaN if there are none)
    uint64_t nonFiniteA = 0;     ///< pixels of the first image with a NaN or infinite RGB channel
    uint64_t nonFiniteB = 0;     ///< the same for the second image
    uint64_t comparedPixels = 0; ///< pixels finite in both images
};

/// The per-pixel, per-channel term of `metric` (squared error for Mse and Rmse).
double pixelError(ImageMetric metric, double a, double b);

/// Compares a against the reference b; throws if their sizes differ (naming both).
ImageComparison compareImages(const ImageRGBA& a, const ImageRGBA& b, ImageMetric metric);

/// The per-pixel error image: RGB = pixelError per channel, alpha 1 (non-finite pixels keep
/// their NaN/Inf, so they stay visible).
ImageRGBA errorImage(const ImageRGBA& a, const ImageRGBA& b, ImageMetric metric);

/// A false-colour rendering of an error image for a PNG: the channel mean, divided by the
/// largest finite one, through black-red-yellow-white; non-finite pixels are magenta.
ImageRGBA heatMapColors(const ImageRGBA& error);

} // namespace viscache
