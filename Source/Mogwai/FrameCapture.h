#pragma once
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace viscache {

class RenderGraph;
enum class TextureChannelFlags : uint32_t;

/// Writes the marked outputs of a graph to disk (Falcor's m.frameCapture): either now
/// (capture()) or at frames scheduled per graph (addFrames()). Every output becomes, per mask
/// it was marked with, `<outputDir>/<baseFilename>.<Pass.field>.<frame><suffix>.exr` with
/// Falcor's suffixes: none for RGB (the texture's four channels are written), `.RGBA`, or `.R`,
/// `.G`, `.B`, `.A` for one channel (written as grey: the channel in R, G and B, alpha 1).
/// Outputs that are already display-referred (an 8-bit format, or produced by a ToneMapper
/// pass) also get a PNG with the same name, so a capture can be looked at without an EXR viewer.
class FrameCapture {
public:
    const std::string& outputDir() const { return mOutputDir; }
    void setOutputDir(const std::string& dir) { mOutputDir = dir; }
    const std::string& baseFilename() const { return mBaseFilename; }
    /// Throws on an empty name or one containing '/' (it is a file-name prefix, not a path).
    void setBaseFilename(const std::string& name);

    /// Schedules captures of `graphName`'s outputs after the given frames are rendered.
    void addFrames(const std::string& graphName, const std::vector<uint64_t>& frames);
    /// Scheduled frames of a graph that were not captured yet, ascending.
    std::vector<uint64_t> pendingFrames(const std::string& graphName) const;
    /// True (and the entry is consumed) if `frame` of `graphName` was scheduled.
    bool takeScheduled(const std::string& graphName, uint64_t frame);

    /// Falcor's captureAllOutputs: capture() also writes every unmarked output of the passes
    /// the graph executed (as RGB), not only the marked ones.
    bool captureAllOutputs() const { return mCaptureAllOutputs; }
    void setCaptureAllOutputs(bool all) { mCaptureAllOutputs = all; }

    /// Writes every marked output of `graph` (which must have executed) labelled `frame`;
    /// returns the written paths (EXR and PNG). Throws naming the output or path at fault.
    std::vector<std::string> capture(const RenderGraph& graph, uint64_t frame) const;

    /// Creates `dir` if needed and checks that a file can be created in it; throws naming the
    /// directory and the reason. capture() calls it; the runner calls it at start-up, so a
    /// capture directory that cannot be written fails before any frame is rendered.
    static void prepareOutputDirectory(const std::string& dir);

    /// `<outputDir>/<baseFilename>.<outputName>.<frame><channelSuffix>.<extension>`.
    std::string path(const std::string& outputName, uint64_t frame, const std::string& extension,
                     const std::string& channelSuffix = "") const;

private:
    /// Writes one output with one mask; appends the paths to `written`.
    void captureOutput(const RenderGraph& graph, const std::string& name, TextureChannelFlags mask, uint64_t frame,
                       std::vector<std::string>& written) const;

    bool mCaptureAllOutputs = false;
    std::string mOutputDir = ".";
    std::string mBaseFilename = "Mogwai"; // Falcor's default, so scripts ported from it find their files
    std::map<std::string, std::set<uint64_t>> mScheduled;
};

} // namespace viscache
