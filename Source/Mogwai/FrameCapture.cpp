#include "Mogwai/FrameCapture.h"
#include "Core/ImageIO.h"
#include "Core/Log.h"
#include "Core/Texture.h"
#include "RenderGraph/RenderGraph.h"
#include <unistd.h>
#include <cerrno>
#include <cstring>
#include <algorithm>
#include <filesystem>

namespace viscache {

void FrameCapture::setBaseFilename(const std::string& name) {
    if (name.empty() || name.find('/') != std::string::npos)
        throwError("frameCapture.baseFilename: expected a file-name prefix without '/', got '", name, "'");
    mBaseFilename = name;
}

void FrameCapture::addFrames(const std::string& graphName, const std::vector<uint64_t>& frames) {
    auto& scheduled = mScheduled[graphName];
    scheduled.insert(frames.begin(), frames.end());
}

std::vector<uint64_t> FrameCapture::pendingFrames(const std::string& graphName) const {
    auto it = mScheduled.find(graphName);
    if (it == mScheduled.end()) return {};
    return {it->second.begin(), it->second.end()};
}

bool FrameCapture::takeScheduled(const std::string& graphName, uint64_t frame) {
    auto it = mScheduled.find(graphName);
    if (it == mScheduled.end()) return false;
    return it->second.erase(frame) != 0;
}

std::string FrameCapture::path(const std::string& outputName, uint64_t frame, const std::string& extension,
                               const std::string& channelSuffix) const {
    std::filesystem::path dir(mOutputDir.empty() ? "." : mOutputDir);
    return (dir / concat(mBaseFilename, ".", outputName, ".", frame, channelSuffix, ".", extension)).string();
}

void FrameCapture::prepareOutputDirectory(const std::string& dir) {
    namespace fs = std::filesystem;
    const fs::path path(dir.empty() ? "." : dir);
    std::error_code ec;
    if (fs::exists(path, ec) && !fs::is_directory(path, ec))
        throwError("frameCapture: output directory '", dir, "' exists and is not a directory");
    fs::create_directories(path, ec);
    if (ec) throwError("frameCapture: cannot create output directory '", dir, "': ", ec.message());
    // Permission bits do not say whether a file can be created (root ignores them, a read-only
    // mount or a full quota overrides them): creating one does.
    std::string probe = (path / ".viscache-write-test-XXXXXX").string();
    const int fd = ::mkstemp(probe.data());
    if (fd < 0) throwError("frameCapture: cannot write to output directory '", dir, "': ", std::strerror(errno));
    ::close(fd);
    ::unlink(probe.c_str());
}

namespace {

/// Falcor's file-name suffix of a mask, and the channel a one-channel mask selects (-1: all).
std::pair<std::string, int> maskSuffixAndChannel(TextureChannelFlags mask) {
    switch (mask) {
    case TextureChannelFlags::Red: return {".R", 0};
    case TextureChannelFlags::Green: return {".G", 1};
    case TextureChannelFlags::Blue: return {".B", 2};
    case TextureChannelFlags::Alpha: return {".A", 3};
    case TextureChannelFlags::RGBA: return {".RGBA", -1};
    default: return {"", -1}; // RGB, Falcor's default mask, has no suffix
    }
}

/// One channel as a grey image, so that any viewer shows it and readExr reads it back.
void keepOneChannel(ImageRGBA& image, int channel) {
    for (size_t i = 0; i < image.pixels.size(); i += 4) {
        const float value = image.pixels[i + size_t(channel)];
        image.pixels[i] = image.pixels[i + 1] = image.pixels[i + 2] = value;
        image.pixels[i + 3] = 1.0f;
    }
}

ImageRGBA readOutput(const RenderGraph& graph, const std::string& name) {
    std::shared_ptr<Texture> texture = graph.getOutput(name);
    if (!texture)
        throwError("frameCapture: output '", name, "' of graph '", graph.getName(),
                   "' has no texture (render a frame before capturing)");
    ImageRGBA image;
    image.width = texture->width();
    image.height = texture->height();
    image.pixels = texture->readRGBA();
    if (image.pixels.size() != size_t(image.width) * image.height * 4)
        throwError("frameCapture: read-back of '", name, "' returned ", image.pixels.size(), " floats, expected ",
                   size_t(image.width) * image.height * 4);
    return image;
}

} // namespace

void FrameCapture::captureOutput(const RenderGraph& graph, const std::string& name, TextureChannelFlags mask,
                                 uint64_t frame, std::vector<std::string>& written) const {
    ImageRGBA image = readOutput(graph, name);
    const auto [suffix, channel] = maskSuffixAndChannel(mask);
    if (channel >= 0) keepOneChannel(image, channel);

    std::string exrPath = path(name, frame, "exr", suffix);
    writeExr(exrPath, image);
    written.push_back(exrPath);
    logInfo("captured ", exrPath);

    // A PNG only makes sense for values already mapped to [0,1]; for radiance it would clip.
    std::string passName = name.substr(0, name.find('.'));
    std::shared_ptr<RenderPass> pass = graph.getPass(passName);
    bool displayReferred =
        graph.getOutput(name)->format() == ResourceFormat::RGBA8Unorm || (pass && pass->getType() == "ToneMapper");
    if (displayReferred) {
        std::string pngPath = path(name, frame, "png", suffix);
        writePng(pngPath, image);
        written.push_back(pngPath);
        logInfo("captured ", pngPath);
    }
}

std::vector<std::string> FrameCapture::capture(const RenderGraph& graph, uint64_t frame) const {
    std::vector<std::string> outputs = graph.getOutputs();
    if (outputs.empty()) throwError("frameCapture: graph '", graph.getName(), "' has no marked output to capture");

    prepareOutputDirectory(mOutputDir);

    std::vector<std::string> written;
    for (const std::string& name : outputs)
        for (TextureChannelFlags mask : graph.getOutputMasks(name)) captureOutput(graph, name, mask, frame, written);
    if (mCaptureAllOutputs)
        for (const std::string& name : graph.getAvailableOutputs())
            if (std::find(outputs.begin(), outputs.end(), name) == outputs.end())
                captureOutput(graph, name, TextureChannelFlags::RGB, frame, written);
    return written;
}

} // namespace viscache
