// The image decoder on the committed fuzzing seeds (Tests/Fuzz/corpus/image_decoder, written by
// Tests/Fuzz/make_corpora.py): every PNG colour type and bit depth and a baseline JPEG decode to
// the 8-bit RGBA texels their generator wrote, and broken variants of each are refused with a
// message that names the input.
#include "Core/Error.h"
#include "Scene/ImageDecoder.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace viscache {
namespace {

std::vector<uint8_t> seed(const std::string& name) {
    const std::filesystem::path path = std::filesystem::path(VISCACHE_SOURCE_DIR) / "Tests/Fuzz/corpus/image_decoder" / name;
    std::ifstream file(path, std::ios::binary);
    EXPECT_TRUE(file) << path;
    return std::vector<uint8_t>(std::istreambuf_iterator<char>(file), {});
}

Image decoded(const std::string& name) {
    const std::vector<uint8_t> bytes = seed(name);
    return decodeImage(bytes.data(), bytes.size(), name);
}

std::vector<uint8_t> texel(const Image& image, uint32_t x, uint32_t y) {
    const size_t i = (size_t(y) * image.width + x) * 4;
    return {image.rgba[i], image.rgba[i + 1], image.rgba[i + 2], image.rgba[i + 3]};
}

std::string refusal(std::vector<uint8_t> bytes) {
    try {
        decodeImage(bytes.data(), bytes.size(), "images[7]");
    } catch (const Exception& e) {
        return e.what();
    }
    ADD_FAILURE() << "decodeImage did not throw";
    return {};
}

TEST(ImageDecoder, EveryPngColourTypeBecomesRgba8) {
    const Image rgba = decoded("rgba_4x4.png");
    ASSERT_EQ(rgba.width, 4u);
    EXPECT_EQ(texel(rgba, 1, 2), (std::vector<uint8_t>{153, 213, 17, 77})); // (17 (x + 4y) + 60 c) mod 256
    const Image grey = decoded("grey_3x2.png");
    EXPECT_EQ(texel(grey, 2, 1), (std::vector<uint8_t>{180, 180, 180, 255}));
    const Image greyAlpha = decoded("grey_alpha_2x2.png");
    EXPECT_EQ(texel(greyAlpha, 1, 0), (std::vector<uint8_t>{30, 30, 30, 0}));
    const Image rgb16 = decoded("rgb16_2x1.png");
    EXPECT_EQ(texel(rgb16, 0, 0), (std::vector<uint8_t>{0x12, 0xff, 0x00, 255})); // high bytes of 16 bits
    const Image palette = decoded("palette4_4x2.png");
    EXPECT_EQ(texel(palette, 1, 0), (std::vector<uint8_t>{255, 0, 0, 255}));      // index 1
    EXPECT_EQ(texel(palette, 1, 1), (std::vector<uint8_t>{0, 255, 0, 255}));      // row 1 = 3, 2, 1, 0
    const Image bits = decoded("grey_1bit_8x1.png");
    EXPECT_EQ(texel(bits, 0, 0)[0], 255);
    EXPECT_EQ(texel(bits, 1, 0)[0], 0);
}

TEST(ImageDecoder, BaselineJpegDecodesItsGrey) {
    for (const auto& [name, level] : {std::pair<std::string, int>{"grey_8x8.jpg", 144}, {"dark_8x8.jpg", 100}}) {
        const Image image = decoded(name);
        ASSERT_EQ(image.width, 8u) << name;
        for (uint32_t y = 0; y < 8; ++y)
            for (uint32_t x = 0; x < 8; ++x) EXPECT_NEAR(texel(image, x, y)[0], level, 1) << name;
    }
}

TEST(ImageDecoder, BrokenImagesAreRefusedNamingTheInput) {
    std::vector<uint8_t> jpeg = seed("grey_8x8.jpg");
    std::vector<uint8_t> noEnd(jpeg.begin(), jpeg.end() - 2);
    EXPECT_NE(refusal(noEnd).find("images[7]: jpeg data of 8 × 8 texels has no end-of-image marker"), std::string::npos);
    std::vector<uint8_t> png = seed("rgba_4x4.png");
    std::vector<uint8_t> tall = png;
    tall[21] = 0x01; // height 0x00010004
    EXPECT_NE(refusal(tall).find("images[7]: png of 4 × 65540 texels; expected each side at most 16384"), std::string::npos);
    std::vector<uint8_t> cut(png.begin(), png.begin() + 45);
    EXPECT_NE(refusal(cut).find("images[7]: png with a chunk 'IDAT' at byte 33 of"), std::string::npos);
    // Data that is all there but corrupt reaches the decoder, which refuses it.
    std::vector<uint8_t> corrupt = png;
    for (size_t k = 41; k < 60 && k < corrupt.size() - 12; ++k) corrupt[k] ^= 0x5a;
    EXPECT_NE(refusal(corrupt).find("images[7]: png data of 4 × 4 texels could not be decoded"), std::string::npos);
    // A first IDAT of length 0 (Debian's stb_image would copy to a null pointer).
    std::vector<uint8_t> empty(png.begin(), png.begin() + 33);
    const uint8_t emptyIdat[] = {0, 0, 0, 0, 'I', 'D', 'A', 'T', 0x35, 0xaf, 0x06, 0x1e};
    empty.insert(empty.end(), std::begin(emptyIdat), std::end(emptyIdat));
    empty.insert(empty.end(), png.begin() + 33, png.end());
    EXPECT_NE(refusal(empty).find("images[7]: png with a first IDAT chunk (at byte 33) of 0 bytes"), std::string::npos);
    EXPECT_NE(refusal({}).find("images[7]: no image data"), std::string::npos);
    // Debian's stb_image would write past its Huffman table here (T.81 allows 256 codes).
    EXPECT_NE(refusal(seed("huffman_table_overflow.jpg")).find("images[7]: jpeg with a Huffman table (DHT at byte 84) of 510 codes; expected at most 256"),
              std::string::npos);
    EXPECT_NE(refusal({'B', 'M', 0, 0}).find("neither the PNG nor the JPEG signature"), std::string::npos);
    // Channel layouts PNG does not define: colour type 5, and 16-bit palette indices.
    for (const auto& [byte, value] : {std::pair<int, uint8_t>{25, 5}, {24, 16}}) {
        std::vector<uint8_t> bad = png;
        bad[24] = 8, bad[25] = 6; // 8-bit RGBA as written, then one field made invalid
        if (byte == 24) bad[25] = 3;
        bad[size_t(byte)] = value;
        EXPECT_NE(refusal(bad).find("images[7]: unreadable png header"), std::string::npos) << "IHDR byte " << byte;
    }
}

} // namespace
} // namespace viscache
