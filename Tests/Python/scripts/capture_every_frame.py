# A long run that captures every frame, for interrupting: the DirectLighting graph with a
# capture scheduled at each of 100,000 frames. With CAPTURE_LOOP=script the script renders the
# frames itself (an interrupt lands in Python), otherwise it leaves them to the runner's
# --frames loop. The first capture's path is printed once it is on disk.
import os
import runpy
from falcor import *

runpy.run_path(os.path.join(os.environ["VISCACHE_SOURCE_DIR"], "scripts", "graphs", "DirectLighting.py"),
               init_globals={"m": m})
m.frameCapture.addFrames(m.activeGraph, list(range(100000)))
if os.environ.get("CAPTURE_LOOP") == "script":
    for _ in range(100000):
        m.renderFrame()
