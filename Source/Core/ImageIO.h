#pragma once
#include <string>
#include <vector>

namespace viscache {

/// A float RGBA image in host memory, row-major, top row first.
struct ImageRGBA {
    uint32_t width = 0;
    uint32_t height = 0;
    std::vector<float> pixels; ///< width * height * 4
};

/// Writes a float RGBA OpenEXR file. The file is written under a temporary name and renamed,
/// so a reader (or an interrupted run) never sees a truncated file. Throws naming the path.
void writeExr(const std::string& path, const ImageRGBA& image);
/// Reads any RGB(A) OpenEXR file as float RGBA. Throws naming the path.
ImageRGBA readExr(const std::string& path);
/// Writes an 8-bit sRGB PNG from values already tone mapped to [0,1] (clamped), same temp+rename.
void writePng(const std::string& path, const ImageRGBA& image);

} // namespace viscache
