// ImageIO: what a capture file must guarantee. EXR is lossless for float RGBA, reads any RGB(A)
// file, and both writers replace the destination atomically and name the path in every error.
#include "Core/Error.h"
#include "Core/ImageIO.h"
#include "Support/ScratchDirectory.h"

#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_STATIC
#define STBI_ONLY_PNG
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#include <stb/stb_image.h>
#pragma GCC diagnostic pop

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace viscache {
namespace {

namespace fs = std::filesystem;

class ImageIOTest : public ::testing::Test {
protected:
    std::string file(const std::string& name) const { return scratch.file(name); }
    std::vector<std::string> directoryEntries() const {
        std::vector<std::string> names;
        for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename().string());
        std::sort(names.begin(), names.end());
        return names;
    }
    test::ScratchDirectory scratch;
    const fs::path& dir = scratch.path();
};

ImageRGBA makeImage(uint32_t width, uint32_t height) {
    ImageRGBA image;
    image.width = width;
    image.height = height;
    image.pixels.resize(size_t(width) * height * 4);
    for (size_t i = 0; i < image.pixels.size(); ++i) image.pixels[i] = float(i) * 0.37f - 3.0f;
    return image;
}

std::string messageOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const Exception& e) {
        return e.what();
    }
    return "(no exception)";
}

/// A minimal uncompressed scanline EXR with three HALF channels B, G, R (no alpha), written
/// byte by byte from the OpenEXR file layout spec, so the reader is checked against a file our
/// own writer did not produce.
void writeRgbHalfExr(const std::string& path, uint32_t width, uint32_t height, const std::vector<uint16_t>& rgbHalf) {
    std::vector<uint8_t> out;
    auto u8 = [&](uint8_t v) { out.push_back(v); };
    auto i32 = [&](int32_t v) { for (int b = 0; b < 4; ++b) out.push_back(uint8_t(uint32_t(v) >> (8 * b))); };
    auto u64 = [&](uint64_t v) { for (int b = 0; b < 8; ++b) out.push_back(uint8_t(v >> (8 * b))); };
    auto f32 = [&](float v) { int32_t bits; std::memcpy(&bits, &v, 4); i32(bits); };
    auto str = [&](const char* s) { while (*s) out.push_back(uint8_t(*s++)); out.push_back(0); };
    auto attribute = [&](const char* name, const char* type, int32_t size) { str(name); str(type); i32(size); };

    i32(20000630); // magic
    i32(2);        // version 2, single-part scanline
    attribute("channels", "chlist", 3 * (2 + 16) + 1);
    for (const char* name : {"B", "G", "R"}) { // channel list is sorted by name
        str(name);
        i32(1); // HALF
        u8(0); u8(0); u8(0); u8(0); // pLinear + reserved
        i32(1); i32(1); // sampling
    }
    u8(0);
    attribute("compression", "compression", 1); u8(0); // NO_COMPRESSION
    attribute("dataWindow", "box2i", 16); i32(0); i32(0); i32(int32_t(width) - 1); i32(int32_t(height) - 1);
    attribute("displayWindow", "box2i", 16); i32(0); i32(0); i32(int32_t(width) - 1); i32(int32_t(height) - 1);
    attribute("lineOrder", "lineOrder", 1); u8(0);
    attribute("pixelAspectRatio", "float", 4); f32(1.0f);
    attribute("screenWindowCenter", "v2f", 8); f32(0.0f); f32(0.0f);
    attribute("screenWindowWidth", "float", 4); f32(1.0f);
    u8(0); // end of header

    const uint64_t lineBytes = 3ull * width * 2;
    const uint64_t firstLine = out.size() + 8ull * height;
    for (uint32_t y = 0; y < height; ++y) u64(firstLine + y * (8 + lineBytes));
    for (uint32_t y = 0; y < height; ++y) {
        i32(int32_t(y));
        i32(int32_t(lineBytes));
        for (int channel : {2, 1, 0}) // B, G, R planes of the line
            for (uint32_t x = 0; x < width; ++x) {
                const uint16_t h = rgbHalf[(size_t(y) * width + x) * 3 + channel];
                u8(uint8_t(h)); u8(uint8_t(h >> 8));
            }
    }
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(out.data()), std::streamsize(out.size()));
}

TEST_F(ImageIOTest, ExrRoundTripIsBitExact) {
    ImageRGBA image = makeImage(7, 5); // not square: a transposed stride would show
    // Extremes of float: largest finite, smallest normal, a denormal, signed zero, infinity.
    image.pixels[0] = std::numeric_limits<float>::max();
    image.pixels[1] = std::numeric_limits<float>::min();
    image.pixels[2] = std::numeric_limits<float>::denorm_min();
    image.pixels[3] = -0.0f;
    image.pixels[4] = 1.0e30f;
    image.pixels[5] = -1.0e-30f;
    image.pixels[6] = std::numeric_limits<float>::infinity();
    image.pixels[7] = 0.1f; // not representable as half: catches a half-precision writer
    image.pixels[8] = 65536.5f;

    const std::string path = file("roundtrip.exr");
    writeExr(path, image);
    const ImageRGBA back = readExr(path);
    ASSERT_EQ(back.width, image.width);
    ASSERT_EQ(back.height, image.height);
    ASSERT_EQ(back.pixels.size(), image.pixels.size());
    for (size_t i = 0; i < image.pixels.size(); ++i) {
        uint32_t a, b;
        std::memcpy(&a, &image.pixels[i], 4);
        std::memcpy(&b, &back.pixels[i], 4);
        ASSERT_EQ(a, b) << "float " << i << ": wrote " << image.pixels[i] << ", read " << back.pixels[i];
    }
}

TEST_F(ImageIOTest, ExrWithoutAlphaReadsAsOpaque) {
    const uint32_t width = 3, height = 2;
    // Half bit patterns of exactly representable values.
    const uint16_t kHalf[] = {0x0000 /*0*/, 0x3400 /*0.25*/, 0x3800 /*0.5*/, 0x3C00 /*1*/,
                              0x4000 /*2*/, 0xBC00 /*-1*/, 0x7BFF /*65504*/};
    const float kValue[] = {0.0f, 0.25f, 0.5f, 1.0f, 2.0f, -1.0f, 65504.0f};
    std::vector<uint16_t> rgb(width * height * 3);
    std::vector<float> expected(width * height * 3);
    for (size_t i = 0; i < rgb.size(); ++i) {
        rgb[i] = kHalf[(i * 3 + 1) % 7];
        expected[i] = kValue[(i * 3 + 1) % 7];
    }
    const std::string path = file("rgb.exr");
    writeRgbHalfExr(path, width, height, rgb);

    const ImageRGBA image = readExr(path);
    ASSERT_EQ(image.width, width);
    ASSERT_EQ(image.height, height);
    for (size_t p = 0; p < width * height; ++p) {
        for (int c = 0; c < 3; ++c) EXPECT_EQ(image.pixels[p * 4 + c], expected[p * 3 + c]) << "pixel " << p << " channel " << c;
        EXPECT_EQ(image.pixels[p * 4 + 3], 1.0f) << "pixel " << p;
    }
}

TEST_F(ImageIOTest, WriteIntoMissingDirectoryNamesPathAndDirectory) {
    const std::string missingDir = file("no-such-dir");
    const std::string path = missingDir + "/frame.exr";
    const std::string exrMessage = messageOf([&] { writeExr(path, makeImage(2, 2)); });
    EXPECT_NE(exrMessage.find(path), std::string::npos) << exrMessage;
    EXPECT_NE(exrMessage.find("'" + missingDir + "' does not exist"), std::string::npos) << exrMessage;
    const std::string pngMessage = messageOf([&] { writePng(missingDir + "/frame.png", makeImage(2, 2)); });
    EXPECT_NE(pngMessage.find(missingDir + "/frame.png"), std::string::npos) << pngMessage;
    EXPECT_FALSE(fs::exists(missingDir));
}

TEST_F(ImageIOTest, WriteBelowAFileNamesItAsNotADirectory) {
    const std::string notADir = file("plain-file");
    std::ofstream(notADir) << "x";
    const std::string message = messageOf([&] { writeExr(notADir + "/frame.exr", makeImage(2, 2)); });
    EXPECT_NE(message.find(notADir + "/frame.exr"), std::string::npos) << message;
    EXPECT_NE(message.find("is not a directory"), std::string::npos) << message;
}

TEST_F(ImageIOTest, WriteIntoReadOnlyDirectoryNamesPath) {
    if (::geteuid() == 0) GTEST_SKIP() << "permission bits do not bind root";
    const std::string readOnly = file("read-only");
    fs::create_directory(readOnly);
    fs::permissions(readOnly, fs::perms::owner_read | fs::perms::owner_exec);
    const std::string path = readOnly + "/frame.exr";
    const std::string message = messageOf([&] { writeExr(path, makeImage(2, 2)); });
    fs::permissions(readOnly, fs::perms::owner_all);
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find("not writable"), std::string::npos) << message;
}

TEST_F(ImageIOTest, ReadErrorsNameThePath) {
    const std::string missing = file("missing.exr");
    const std::string missingMessage = messageOf([&] { readExr(missing); });
    EXPECT_NE(missingMessage.find("'" + missing + "'"), std::string::npos) << missingMessage;

    const std::string garbage = file("garbage.exr");
    std::ofstream(garbage) << "this is not an OpenEXR file";
    const std::string garbageMessage = messageOf([&] { readExr(garbage); });
    EXPECT_NE(garbageMessage.find("'" + garbage + "'"), std::string::npos) << garbageMessage;
}

TEST_F(ImageIOTest, ImageWithWrongPixelCountIsRejected) {
    ImageRGBA image = makeImage(4, 4);
    image.pixels.pop_back();
    const std::string path = file("short.exr");
    const std::string message = messageOf([&] { writeExr(path, image); });
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_TRUE(directoryEntries().empty());
}

TEST_F(ImageIOTest, PngHasSizeAndValuesAsGivenTimes255) {
    ImageRGBA image;
    image.width = 5;
    image.height = 3;
    image.pixels.assign(5 * 3 * 4, 0.0f);
    // Values are stored as given (no sRGB encoding), rounded, clamped, NaN as 0.
    const float in[8] = {0.0f, 0.5f, 1.0f, 1.5f, -0.2f, std::nanf(""), 0.2f, 1.0f / 255.0f};
    const uint8_t expected[8] = {0, 128, 255, 255, 0, 0, 51, 1};
    for (int i = 0; i < 8; ++i) image.pixels[i] = in[i];
    image.pixels.back() = 0.75f;

    const std::string path = file("preview.png");
    writePng(path, image);

    int width = 0, height = 0, components = 0;
    stbi_uc* decoded = stbi_load(path.c_str(), &width, &height, &components, 4);
    ASSERT_NE(decoded, nullptr) << stbi_failure_reason();
    EXPECT_EQ(width, 5);
    EXPECT_EQ(height, 3);
    EXPECT_EQ(components, 4);
    for (int i = 0; i < 8; ++i) EXPECT_EQ(decoded[i], expected[i]) << "value " << i << " = " << in[i];
    EXPECT_EQ(decoded[5 * 3 * 4 - 1], 191); // last byte: bottom-right alpha, so rows are not flipped
    stbi_image_free(decoded);
}

TEST_F(ImageIOTest, WritersLeaveNoTemporaryFileAndReplaceExisting) {
    const std::string exr = file("frame.exr");
    const std::string png = file("frame.png");
    ImageRGBA first = makeImage(3, 3);
    writeExr(exr, first);
    writePng(png, first);
    ImageRGBA second = makeImage(3, 3);
    for (float& v : second.pixels) v += 100.0f;
    writeExr(exr, second); // overwrite through rename
    writePng(png, second);
    EXPECT_EQ(directoryEntries(), (std::vector<std::string>{"frame.exr", "frame.png"}));
    EXPECT_EQ(readExr(exr).pixels, second.pixels);
}

} // namespace
} // namespace viscache
