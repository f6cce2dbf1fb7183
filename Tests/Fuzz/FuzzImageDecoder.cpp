// libFuzzer target for the glTF image decoder (Source/Scene/ImageDecoder.cpp: Debian's stb_image,
// PNG and JPEG only, behind a header check): arbitrary bytes as an embedded image. A
// viscache::Exception is the decoder refusing the input, the expected outcome for most inputs;
// a crash, a hang, a leak, a sanitizer report, an image larger than the limits allow or one
// whose texel array does not match its size is a finding.
#include "Core/Error.h"
#include "Scene/ImageDecoder.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    // Limits far below the defaults: the fuzzer explores headers, not gigabyte allocations.
    viscache::ImageLimits limits;
    limits.maxDimension = 1024;
    limits.maxTexels = uint64_t(1) << 18;
    try {
        const viscache::Image image = viscache::decodeImage(data, size, "fuzz input", limits);
        const bool consistent = image.width > 0 && image.height > 0 && image.width <= limits.maxDimension &&
                                image.height <= limits.maxDimension &&
                                uint64_t(image.width) * image.height <= limits.maxTexels &&
                                image.rgba.size() == size_t(image.width) * image.height * 4;
        if (!consistent) {
            std::fprintf(stderr, "FuzzImageDecoder: decoded image breaks an invariant (%u x %u, %zu bytes)\n", image.width,
                         image.height, image.rgba.size());
            std::abort();
        }
    } catch (const viscache::Exception&) {
    }
    return 0;
}
