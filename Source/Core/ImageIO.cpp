// Image files for frame capture: float RGBA OpenEXR (lossless, so a capture can be compared
// bit for bit against a reference) and 8-bit PNG previews.
//
// Both writers write "<path>.tmp-<pid>" and rename it over <path>. rename(2) is atomic within a
// file system, so a reader (a test comparing captures, a benchmark collecting them) sees either
// the old file or the complete new one, and a run killed mid-write leaves at most a temp file
// that no reader looks for. The pid keeps concurrent runs writing the same path from sharing a
// temp file.
//
// PNG values are written as they are: round(clamp(v, 0, 1) * 255). No transfer function is
// applied here because the ToneMapper's output is already sRGB-encoded; encoding again would
// double the gamma.
#include "Core/ImageIO.h"
#include "Core/Error.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfPixelType.h>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#define STB_IMAGE_WRITE_IMPLEMENTATION
// Static: the framework is a shared library and must not export stb symbols to plugins.
#define STB_IMAGE_WRITE_STATIC
// Only the callback writer is used (see writePng), so stb's own file functions are left out.
#define STBI_WRITE_NO_STDIO
#include <stb/stb_image_write.h>
#pragma GCC diagnostic pop

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <vector>

namespace viscache {
namespace {

namespace fs = std::filesystem;

void checkImage(const char* function, const std::string& path, const ImageRGBA& image) {
    if (image.width == 0 || image.height == 0)
        throwError(function, ": cannot write '", path, "': image is empty (", image.width, "x", image.height, ")");
    const size_t expected = size_t(image.width) * image.height * 4;
    if (image.pixels.size() != expected)
        throwError(function, ": cannot write '", path, "': ", image.width, "x", image.height, " RGBA needs ", expected,
                   " floats, the image holds ", image.pixels.size());
}

/// The directory a file will be created in must exist and be writable; we do not create it,
/// because a missing capture directory is almost always a typo in a script, and silently
/// creating it would hide where the frames went.
void checkParentDirectory(const char* function, const std::string& path) {
    fs::path parent = fs::path(path).parent_path();
    if (parent.empty()) parent = ".";
    std::error_code ec;
    if (!fs::exists(parent, ec))
        throwError(function, ": cannot write '", path, "': directory '", parent.string(), "' does not exist");
    if (!fs::is_directory(parent, ec))
        throwError(function, ": cannot write '", path, "': '", parent.string(), "' is not a directory");
    if (::access(parent.c_str(), W_OK | X_OK) != 0)
        throwError(function, ": cannot write '", path, "': directory '", parent.string(),
                   "' is not writable (", std::strerror(errno), ")");
}

std::string temporaryPathFor(const std::string& path) { return concat(path, ".tmp-", ::getpid()); }

/// Moves the finished temp file over the destination; on failure removes the temp file so an
/// error never leaves debris behind.
void commitTemporary(const char* function, const std::string& temporary, const std::string& path) {
    if (std::rename(temporary.c_str(), path.c_str()) != 0) {
        const int error = errno;
        std::remove(temporary.c_str());
        throwError(function, ": cannot write '", path, "': renaming '", temporary, "' failed (",
                   std::strerror(error), ")");
    }
}

void stbWriteToFile(void* context, void* data, int size) {
    auto* file = static_cast<std::FILE*>(context);
    // A short write sets the stream's error flag, which the caller checks once at the end.
    std::fwrite(data, 1, size_t(size), file);
}

uint8_t toUnorm8(float value) {
    // NaN compares false everywhere, so it is mapped to 0 explicitly rather than by clamping.
    if (!(value >= 0.0f)) return 0;
    if (value >= 1.0f) return 255;
    return uint8_t(std::lround(value * 255.0f));
}

} // namespace

void writeExr(const std::string& path, const ImageRGBA& image) {
    checkImage("writeExr", path, image);
    checkParentDirectory("writeExr", path);
    const std::string temporary = temporaryPathFor(path);
    try {
        Imf::Header header(int(image.width), int(image.height));
        // ZIP is lossless and the common choice for float captures; PIZ compresses noisy
        // renders better but is slower, and captures are read far more often than written.
        header.compression() = Imf::ZIP_COMPRESSION;
        static const char* const kChannels[4] = {"R", "G", "B", "A"};
        for (const char* name : kChannels) header.channels().insert(name, Imf::Channel(Imf::FLOAT));

        Imf::FrameBuffer frameBuffer;
        const size_t xStride = 4 * sizeof(float);
        const size_t yStride = xStride * image.width;
        // The library only reads through the slices of an output file; the const_cast is the
        // price of Slice having one (mutable) base pointer for both directions.
        char* base = reinterpret_cast<char*>(const_cast<float*>(image.pixels.data()));
        for (int c = 0; c < 4; ++c)
            frameBuffer.insert(kChannels[c], Imf::Slice(Imf::FLOAT, base + c * sizeof(float), xStride, yStride));

        Imf::OutputFile file(temporary.c_str(), header);
        file.setFrameBuffer(frameBuffer);
        file.writePixels(int(image.height));
    } catch (const std::exception& e) {
        std::remove(temporary.c_str());
        throwError("writeExr: cannot write '", path, "': ", e.what());
    }
    // The OutputFile is closed (and flushed) when it leaves the try block above.
    commitTemporary("writeExr", temporary, path);
}

ImageRGBA readExr(const std::string& path) {
    try {
        Imf::InputFile file(path.c_str());
        const Imf::Header& header = file.header();
        const Imath::Box2i dataWindow = header.dataWindow();
        const int64_t width = int64_t(dataWindow.max.x) - dataWindow.min.x + 1;
        const int64_t height = int64_t(dataWindow.max.y) - dataWindow.min.y + 1;
        if (width <= 0 || height <= 0) throwError("empty data window");

        const Imf::ChannelList& channels = header.channels();
        std::string missing;
        for (const char* name : {"R", "G", "B"})
            if (!channels.findChannel(name)) missing += concat(missing.empty() ? "" : ", ", name);
        if (!missing.empty()) {
            std::string present;
            for (auto it = channels.begin(); it != channels.end(); ++it)
                present += concat(present.empty() ? "" : ", ", it.name());
            throwError("no channel ", missing, " (channels: ", present.empty() ? "none" : present, ")");
        }

        ImageRGBA image;
        image.width = uint32_t(width);
        image.height = uint32_t(height);
        image.pixels.assign(size_t(width) * size_t(height) * 4, 0.0f);

        Imf::FrameBuffer frameBuffer;
        const size_t xStride = 4 * sizeof(float);
        const size_t yStride = xStride * size_t(width);
        static const char* const kChannels[4] = {"R", "G", "B", "A"};
        for (int c = 0; c < 4; ++c) {
            // The library converts HALF/UINT channels to FLOAT and fills a channel the file
            // lacks with the fill value: alpha defaults to opaque.
            const double fill = c == 3 ? 1.0 : 0.0;
            frameBuffer.insert(kChannels[c], Imf::Slice::Make(Imf::FLOAT, image.pixels.data() + c, dataWindow,
                                                              xStride, yStride, 1, 1, fill));
        }
        file.setFrameBuffer(frameBuffer);
        file.readPixels(dataWindow.min.y, dataWindow.max.y);
        return image;
    } catch (const std::exception& e) {
        throwError("readExr: cannot read '", path, "': ", e.what());
    }
}

void writePng(const std::string& path, const ImageRGBA& image) {
    checkImage("writePng", path, image);
    checkParentDirectory("writePng", path);

    std::vector<uint8_t> bytes(image.pixels.size());
    std::transform(image.pixels.begin(), image.pixels.end(), bytes.begin(), toUnorm8);

    // stbi_write_png() does not report a failed fwrite (a full disk would leave a truncated
    // file that looks written), so we own the FILE and check its error flag ourselves.
    const std::string temporary = temporaryPathFor(path);
    std::FILE* file = std::fopen(temporary.c_str(), "wb");
    if (!file) throwError("writePng: cannot write '", path, "': opening '", temporary, "' failed (", std::strerror(errno), ")");
    const int ok = stbi_write_png_to_func(stbWriteToFile, file, int(image.width), int(image.height), 4, bytes.data(),
                                          int(image.width * 4));
    const bool writeFailed = std::ferror(file) != 0;
    const bool closeFailed = std::fclose(file) != 0;
    if (!ok || writeFailed || closeFailed) {
        std::remove(temporary.c_str());
        throwError("writePng: cannot write '", path, "': ", !ok ? "PNG encoding failed" : "writing the file failed");
    }
    commitTemporary("writePng", temporary, path);
}

} // namespace viscache
