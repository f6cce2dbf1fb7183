#include "Scene/ImageDecoder.h"
#include "Core/Error.h"

#include <climits>
#include <cstring>
#include <memory>

// Debian's stb_image (libstb-dev), restricted to the two containers glTF allows so that no
// other decoder is reachable from a scene file. Static: libtinygltf.so carries its own copy.
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_STATIC
#define STBI_ONLY_PNG
#define STBI_ONLY_JPEG
#define STBI_NO_STDIO
#define STBI_NO_LINEAR
#define STBI_NO_HDR
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wimplicit-fallthrough"
#endif
#include <stb/stb_image.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

namespace viscache {

const char* imageContainer(const uint8_t* bytes, size_t size) {
    static const uint8_t kPng[8] = {0x89, 'P', 'N', 'G', 0x0d, 0x0a, 0x1a, 0x0a};
    if (size >= 8 && std::memcmp(bytes, kPng, 8) == 0) return "png";
    if (size >= 3 && bytes[0] == 0xff && bytes[1] == 0xd8 && bytes[2] == 0xff) return "jpeg";
    return "";
}

namespace {

/// Whether an FF D9 marker follows the last start-of-scan marker (FF DA). Inside entropy-coded
/// data an FF byte is always followed by 00 or a restart marker, so FF D9 there is the end.
bool jpegHasEndOfImage(const uint8_t* bytes, size_t size) {
    size_t lastScan = 0;
    for (size_t i = 0; i + 1 < size; ++i)
        if (bytes[i] == 0xff && bytes[i + 1] == 0xda) lastScan = i;
    for (size_t i = lastScan; i + 1 < size; ++i)
        if (bytes[i] == 0xff && bytes[i + 1] == 0xd9) return lastScan > 0;
    return false;
}

} // namespace

Image decodeImage(const uint8_t* bytes, size_t size, const std::string& what, const ImageLimits& limits) {
    if (!bytes || size == 0) throwError(what, ": no image data; expected PNG or JPEG bytes");
    const std::string container = imageContainer(bytes, size);
    if (container.empty())
        throwError(what, ": the data starts with neither the PNG nor the JPEG signature; expected image/png or image/jpeg (§3.8.4)");
    if (size > size_t(INT_MAX)) throwError(what, ": ", size, " bytes of image data; expected less than 2 GiB");
    const int length = static_cast<int>(size);
    int width = 0, height = 0, channels = 0;
    if (!stbi_info_from_memory(bytes, length, &width, &height, &channels))
        throwError(what, ": unreadable ", container, " header (", stbi_failure_reason(), "); expected a valid ", container, " file");
    if (width <= 0 || height <= 0 || uint32_t(width) > limits.maxDimension || uint32_t(height) > limits.maxDimension ||
        uint64_t(width) * uint64_t(height) > limits.maxTexels)
        throwError(what, ": ", container, " of ", width, " × ", height, " texels; expected each side at most ", limits.maxDimension,
                   " and at most ", limits.maxTexels, " texels in all");
    // stb_image fills a JPEG whose entropy-coded data stops early with grey rather than fail;
    // a complete JPEG ends its last scan with the end-of-image marker FF D9 (ITU T.81 B.2.1).
    if (container == "jpeg" && !jpegHasEndOfImage(bytes, size))
        throwError(what, ": jpeg data of ", width, " × ", height, " texels has no end-of-image marker after its last scan",
                   "; expected a complete, untruncated jpeg stream");
    int decodedWidth = 0, decodedHeight = 0, fileChannels = 0;
    std::unique_ptr<stbi_uc, void (*)(void*)> pixels(
        stbi_load_from_memory(bytes, length, &decodedWidth, &decodedHeight, &fileChannels, 4), stbi_image_free);
    if (!pixels)
        throwError(what, ": ", container, " data of ", width, " × ", height, " texels could not be decoded (", stbi_failure_reason(),
                   "); expected a complete, uncorrupted ", container, " stream");
    if (decodedWidth != width || decodedHeight != height)
        throwError(what, ": the ", container, " header says ", width, " × ", height, " but the data decodes to ", decodedWidth,
                   " × ", decodedHeight, "; expected the two to agree");
    Image image;
    image.width = uint32_t(width);
    image.height = uint32_t(height);
    image.rgba.assign(pixels.get(), pixels.get() + size_t(width) * size_t(height) * 4);
    return image;
}

} // namespace viscache
