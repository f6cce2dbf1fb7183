#pragma once
#include <cstdint>

namespace viscache {

/// The runner's clock (Falcor's Clock with a fixed framerate): time is derived from the frame
/// number, time = frame / framerate, so a run is deterministic and a capture at frame N shows
/// the same animation state on every machine, however long each frame took to render.
class Clock {
public:
    /// The frame the next renderFrame() renders.
    uint64_t frame() const { return mFrame; }
    void setFrame(uint64_t frame) { mFrame = frame; }
    /// Seconds of scene time at the current frame.
    double time() const { return static_cast<double>(mFrame) / mFramerate; }
    /// Moves to the frame whose time is closest to (not after) `seconds`.
    void setTime(double seconds);

    /// Frames per second of scene time; throws unless positive.
    double framerate() const { return mFramerate; }
    void setFramerate(double framesPerSecond);

    /// A paused clock keeps rendering the same frame (Falcor's image tests pause it and render
    /// several times to accumulate one still frame).
    void pause() { mPaused = true; }
    void play() { mPaused = false; }
    bool isPaused() const { return mPaused; }

    /// Called by the runner after each rendered frame.
    void tick() {
        if (!mPaused) ++mFrame;
    }

private:
    uint64_t mFrame = 0;
    double mFramerate = 60.0;
    bool mPaused = false;
};

} // namespace viscache
