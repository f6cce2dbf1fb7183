IMAGE_TEST = {
    "device_types": ["vulkan"]
}

# A Falcor-style image test: run by the harness in this folder, with `m` predefined.
import sys
sys.path.append('..')
from helpers import render_frames
from graphs.RTXDI import RTXDI as g
from falcor import *

m.addGraph(g)
m.loadScene('../../../../../Scenes/CornellBox.gltf')

render_frames(m, 'default', frames=[1, 4])

exit()
