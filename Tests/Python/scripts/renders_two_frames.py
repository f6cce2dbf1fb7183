# Renders two frames itself; with --frames 3 the runner must add exactly one.
import os
import runpy
from falcor import *

runpy.run_path(os.path.join(os.environ["VISCACHE_SOURCE_DIR"], "scripts", "graphs", "DirectLighting.py"),
               init_globals={"m": m})
m.renderFrame()
m.renderFrame()
print("script rendered", m.frames_rendered, "frames")
