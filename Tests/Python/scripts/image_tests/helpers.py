# The helper of the Falcor-style image tests beside it: it makes the calls Falcor's image-test
# helper makes (frame size, m.ui, a paused clock, the capture's base name, one capture per
# listed frame), so the tests exercise what Falcor's own tests need of the runner.
import falcor


def render_frames(m, name, frames=[1], framerate=60, resolution=[64, 48]):
    m.resizeFrameBuffer(*resolution)
    m.ui = False
    m.clock.framerate = framerate
    m.clock.time = 0
    m.clock.pause()
    m.frameCapture.baseFilename = name

    rendered = 0
    for capture_at in frames:
        # A paused clock: each frame is set explicitly, then rendered.
        while rendered < capture_at:
            rendered += 1
            m.clock.frame = rendered
            m.renderFrame()
        # The harness's "run only" mode renders without writing images.
        if "IMAGE_TEST_RUN_ONLY" in falcor.__dict__:
            continue
        m.frameCapture.capture()
