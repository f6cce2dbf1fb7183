#include "Mogwai/Clock.h"
#include "Core/Error.h"
#include <cmath>

namespace viscache {

void Clock::setTime(double seconds) {
    if (!(seconds >= 0.0) || !std::isfinite(seconds)) throwError("clock.time: expected a finite time >= 0, got ", seconds);
    // The small epsilon keeps t = k / framerate on frame k despite rounding in the division.
    mFrame = static_cast<uint64_t>(std::floor(seconds * mFramerate + 1e-9));
}

void Clock::setFramerate(double framesPerSecond) {
    if (!(framesPerSecond > 0.0) || !std::isfinite(framesPerSecond))
        throwError("clock.framerate: expected a positive number of frames per second, got ", framesPerSecond);
    mFramerate = framesPerSecond;
}

} // namespace viscache
