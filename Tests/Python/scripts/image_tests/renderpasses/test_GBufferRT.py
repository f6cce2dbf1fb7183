IMAGE_TEST = {
    "device_types": ["vulkan"]
}

# A Falcor-style image test of the G-buffer: the default camera, then with Falcor's thin lens,
# then the scene loaded again with a SceneBuilder flag.
import sys
sys.path.append('..')
from helpers import render_frames
from graphs.GBufferRT import GBufferRT as g
from falcor import *

m.addGraph(g)
m.loadScene('../../../../../Scenes/CornellBox.gltf')

render_frames(m, 'default', frames=[1, 4])

m.scene.camera.focalDistance = 3.0
m.scene.camera.apertureRadius = 0.1
render_frames(m, 'dof', frames=[1, 4])

m.loadScene('../../../../../Scenes/CornellBox.gltf', buildFlags=SceneBuilderFlags.NonIndexedVertices)
render_frames(m, 'non-indexed', frames=[1, 4])

exit()
