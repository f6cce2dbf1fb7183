// `imagecompare [-m mse|rmse|relmse|mae] [-t tolerance] [-e heatmap.exr|.png] a.exr b.exr`
// (Falcor's ImageCompare): prints the metric of a against the reference b on stdout and exits
// 0 if it is <= the tolerance, 1 if it is greater or if either image holds a non-finite pixel
// (a NaN never passes, whatever the tolerance), 2 on a usage or file error (naming the file).
#include "Core/Error.h"
#include "Core/ImageIO.h"
#include "Tools/ImageCompare/ImageMetrics.h"
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

namespace viscache {
namespace {

const char* const kUsage =
    "usage: imagecompare [-m mse|rmse|relmse|mae] [-t tolerance] [-e heatmap.exr|.png] a.exr b.exr\n"
    "  -m, --metric M      mse (default), rmse = sqrt(mse), relmse = mean (a-b)^2/(b^2+0.01), mae;\n"
    "                      RGB only, per pixel averaged over the channels; b is the reference\n"
    "  -t, --tolerance T   pass if the metric is <= T (default 0)\n"
    "  -e, --error FILE    write the per-pixel error: .exr raw per channel, .png false colour\n"
    "                      (scaled to the largest error; non-finite pixels magenta)\n"
    "  -h, --help          this text\n"
    "Prints the metric value. Exit 0: within tolerance; 1: above it, or NaN/Inf in an image;\n"
    "2: usage or file error.\n";

constexpr int kPass = 0, kFail = 1, kError = 2;

struct UsageError {
    std::string message;
};

struct Options {
    ImageMetric metric = ImageMetric::Mse;
    double tolerance = 0.0;
    std::string heatMap;
    std::string a, b;
};

bool endsWith(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

double parseTolerance(const std::string& text) {
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !std::isfinite(value) || value < 0.0)
        throw UsageError{concat("-t: expected a finite number >= 0, got '", text, "'")};
    return value;
}

/// Returns false if --help was given.
bool parseArguments(int argc, char** argv, Options& options) {
    std::vector<std::string> files;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) throw UsageError{concat(arg, ": missing value")};
            return argv[++i];
        };
        if (arg == "-h" || arg == "--help") return false;
        if (arg == "-m" || arg == "--metric") {
            try {
                options.metric = parseImageMetric(value());
            } catch (const Exception& e) {
                throw UsageError{concat("-m: ", e.what())};
            }
        } else if (arg == "-t" || arg == "--tolerance") {
            options.tolerance = parseTolerance(value());
        } else if (arg == "-e" || arg == "--error") {
            options.heatMap = value();
            if (!endsWith(options.heatMap, ".exr") && !endsWith(options.heatMap, ".png"))
                throw UsageError{concat("-e: '", options.heatMap, "' must end in .exr or .png")};
        } else if (arg.size() > 1 && arg[0] == '-') {
            throw UsageError{concat("unknown option '", arg, "'")};
        } else {
            files.push_back(arg);
        }
    }
    if (files.size() != 2) throw UsageError{concat("expected two images, got ", files.size())};
    options.a = files[0];
    options.b = files[1];
    return true;
}

int run(const Options& options) {
    // readExr/writeExr/writePng throw with the path in the message.
    const ImageRGBA a = readExr(options.a);
    const ImageRGBA b = readExr(options.b);
    if (a.width != b.width || a.height != b.height) {
        std::fprintf(stderr, "error: '%s' is %ux%u but '%s' is %ux%u\n", options.a.c_str(), a.width, a.height,
                     options.b.c_str(), b.width, b.height);
        return kError;
    }
    const ImageComparison result = compareImages(a, b, options.metric);
    if (!options.heatMap.empty()) {
        const ImageRGBA error = errorImage(a, b, options.metric);
        if (endsWith(options.heatMap, ".png")) writePng(options.heatMap, heatMapColors(error));
        else writeExr(options.heatMap, error);
    }
    std::printf("%.9g\n", result.value);
    std::fflush(stdout);

    int status = kPass;
    for (const auto& [path, count] : {std::pair{options.a, result.nonFiniteA}, std::pair{options.b, result.nonFiniteB}}) {
        if (count == 0) continue;
        std::fprintf(stderr, "error: '%s' has %llu non-finite (NaN/Inf) pixel(s)\n", path.c_str(),
                     (unsigned long long)count);
        status = kFail;
    }
    if (status == kPass && !(result.value <= options.tolerance)) {
        std::fprintf(stderr, "error: %s %.9g exceeds the tolerance %.9g\n", toString(options.metric), result.value,
                     options.tolerance);
        status = kFail;
    }
    return status;
}

} // namespace
} // namespace viscache

int main(int argc, char** argv) {
    using namespace viscache;
    Options options;
    try {
        if (!parseArguments(argc, argv, options)) {
            std::fputs(kUsage, stdout);
            return kPass;
        }
    } catch (const UsageError& e) {
        std::fprintf(stderr, "error: %s\n%s", e.message.c_str(), kUsage);
        return kError;
    }
    try {
        return run(options);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return kError;
    }
}
