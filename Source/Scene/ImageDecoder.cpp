#include "Scene/ImageDecoder.h"
#include "Core/Error.h"

#include <algorithm>
#include <cctype>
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

/// The first problem with the JPEG's Huffman tables that stb_image does not catch itself, or
/// empty. Debian's stb_image (2022-09) builds a table from its 16 code counts without checking
/// that they sum to at most 256 (ITU T.81 B.2.4.2), and writes past its 257-entry array when
/// they do: a hostile file could corrupt memory. Every DHT segment of the stream (header and
/// between scans, which stb_image also reads) is walked first.
std::string jpegHuffmanTableProblem(const uint8_t* bytes, size_t size) {
    size_t i = 2; // after SOI
    while (i + 1 < size) {
        if (bytes[i] != 0xff) { // entropy-coded data after a scan: skip to the next marker
            ++i;
            continue;
        }
        const uint8_t marker = bytes[i + 1];
        if (marker == 0xff || marker == 0x00 || (marker >= 0xd0 && marker <= 0xd7) || marker == 0x01) {
            i += marker == 0xff ? 1 : 2; // fill byte, stuffed zero, restart marker, TEM: no length
            continue;
        }
        if (marker == 0xd9) return {};
        if (i + 3 >= size) return {};
        const size_t length = (size_t(bytes[i + 2]) << 8) | bytes[i + 3];
        if (length < 2) return {}; // stb_image refuses the segment itself
        const size_t end = i + 2 + length;
        if (marker == 0xc4) {
            // As stb_image reads it: tables while the segment's length lasts, and zeros past the
            // end of the data.
            auto at = [&](size_t k) { return k < size ? bytes[k] : uint8_t(0); };
            for (size_t table = i + 4; table < end;) {
                unsigned codes = 0;
                for (size_t k = 1; k <= 16; ++k) codes += at(table + k);
                if (codes > 256)
                    return concat("a Huffman table (DHT at byte ", i, ") of ", codes, " codes; expected at most 256 (ITU T.81 B.2.4.2)");
                table += 17 + codes;
            }
        }
        i = end;
    }
    return {};
}

/// The first problem with the PNG's chunk layout that Debian's stb_image mishandles, or empty:
/// a chunk whose length runs past the end of the data (stb_image allocates the declared length,
/// up to 2 GiB, before it finds the data missing), and a first IDAT chunk of length 0 (stb_image
/// then copies zero bytes to a null pointer, undefined behaviour a compiler may exploit).
std::string pngChunkProblem(const uint8_t* bytes, size_t size) {
    bool sawImageData = false;
    for (size_t i = 8; i + 8 <= size;) {
        const uint32_t length = (uint32_t(bytes[i]) << 24) | (uint32_t(bytes[i + 1]) << 16) | (uint32_t(bytes[i + 2]) << 8) | bytes[i + 3];
        const std::string type(reinterpret_cast<const char*>(bytes + i + 4), 4);
        const bool printable = std::all_of(type.begin(), type.end(), [](char c) { return std::isalpha(static_cast<unsigned char>(c)); });
        const std::string name = printable ? "'" + type + "'" : std::string("of unknown type");
        if (uint64_t(length) + 12 > size - i)
            return concat("a chunk ", name, " at byte ", i, " of ", length, " bytes, but only ", size - i - 8,
                          " follow its header; expected the chunk to fit in the data (truncated file?)");
        if (type == "IDAT") {
            if (length == 0 && !sawImageData) return concat("a first IDAT chunk (at byte ", i, ") of 0 bytes; expected image data");
            sawImageData = true;
        }
        if (type == "IEND") break;
        i += 12 + size_t(length);
    }
    return {};
}

} // namespace

Image decodeImage(const uint8_t* bytes, size_t size, const std::string& what, const ImageLimits& limits) {
    if (!bytes || size == 0) throwError(what, ": no image data; expected PNG or JPEG bytes");
    const std::string container = imageContainer(bytes, size);
    if (container.empty())
        throwError(what, ": the data starts with neither the PNG nor the JPEG signature; expected image/png or image/jpeg (§3.8.4)");
    if (size > size_t(INT_MAX)) throwError(what, ": ", size, " bytes of image data; expected less than 2 GiB");
    const int length = static_cast<int>(size);
    const std::string problem = container == "jpeg" ? jpegHuffmanTableProblem(bytes, size) : pngChunkProblem(bytes, size);
    if (!problem.empty()) throwError(what, ": ", container, " with ", problem);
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
