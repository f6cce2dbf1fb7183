#pragma once
// PNG and JPEG decoding for glTF images (§3.8.4 allows exactly these two), with limits that
// hostile files cannot get past: the header is read and checked before a byte is allocated.
#include "Scene/SceneData.h"
#include <cstddef>
#include <cstdint>
#include <string>

namespace viscache {

/// What an image may cost. The defaults admit every real asset (16k textures) and refuse a
/// header that asks for gigabytes.
struct ImageLimits {
    uint32_t maxDimension = 16384;
    uint64_t maxTexels = uint64_t(1) << 28; ///< 1 GiB of RGBA8
};

/// The container a byte string holds, from its signature: "png", "jpeg" or "" (neither).
const char* imageContainer(const uint8_t* bytes, size_t size);

/// Decodes PNG or JPEG bytes to 8-bit RGBA (grey, grey + alpha and RGB gain alpha 1; 16-bit PNG
/// is rounded to 8 bits). Throws an Error that starts with `what` (the JSON path of the image)
/// and says what was wrong and what was expected: another container, a truncated or corrupt
/// stream, dimensions past `limits`.
Image decodeImage(const uint8_t* bytes, size_t size, const std::string& what, const ImageLimits& limits = {});

} // namespace viscache
