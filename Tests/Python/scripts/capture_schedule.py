# Drives the runner API the way Falcor's image tests do: a graph script run from another
# script, scheduled captures, the clock, a paused clock, an immediate capture and m.stats.
# Every mismatch is an AssertionError, which makes the runner exit 1 with its traceback.
import os
import runpy
from falcor import *

runpy.run_path(os.path.join(os.environ["VISCACHE_SOURCE_DIR"], "scripts", "graphs", "DirectLighting.py"),
               init_globals={"m": m})
assert m.activeGraph is not None and m.activeGraph.name == "DirectLighting", m.activeGraph
assert m.activeGraph.outputs == ["ToneMapper.dst", "AccumulatePass.output"], m.activeGraph.outputs

m.resizeFrameBuffer(40, 30)
assert (m.width, m.height) == (40, 30)
m.frameCapture.baseFilename = "Scheduled"
m.frameCapture.addFrames(m.activeGraph, [1, 3])

assert m.clock.frame == 0 and m.clock.time == 0.0 and m.clock.framerate == 60
for _ in range(4):
    m.renderFrame()
assert m.clock.frame == 4, m.clock.frame
assert abs(m.clock.time - 4 / 60) < 1e-12, m.clock.time
assert m.frameCapture.pending_frames(m.activeGraph) == []

stats = m.stats
assert stats["frame"] == 3 and stats["framesRendered"] == 4, stats
assert {"GBufferRT", "DirectLighting", "AccumulatePass", "ToneMapper"} <= set(stats["passes"]), stats
assert stats["frameMs"] > 0, stats

# A paused clock renders the same frame again (accumulating a still image).
m.clock.pause()
m.renderFrame()
assert m.clock.frame == 4 and m.clock.paused
m.frameCapture.baseFilename = "Paused"
paths = m.frameCapture.capture()
assert any(p.endswith("Paused.ToneMapper.dst.4.exr") for p in paths), paths
