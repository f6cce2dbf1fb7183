# The G-buffer's channels, some also as their alpha channel alone (a mask as Falcor's
# graphs give it). Imported by test_GBufferRT.py as `from graphs.GBufferRT import GBufferRT`.
from falcor import *


def render_graph_GBufferRT():
    g = RenderGraph("GBufferRT")
    g.addPass(createPass("GBufferRT"), "GBufferRT")
    g.markOutput("GBufferRT.posW")
    g.markOutput("GBufferRT.posW", TextureChannelFlags.Alpha)
    g.markOutput("GBufferRT.normW")
    g.markOutput("GBufferRT.faceNormalW")
    g.markOutput("GBufferRT.albedo", TextureChannelFlags.RGBA)
    g.markOutput("GBufferRT.linearZ", TextureChannelFlags.Red)
    g.markOutput("GBufferRT.mvec")
    g.markOutput("GBufferRT.emissive")
    g.markOutput("GBufferRT.viewW")
    return g


GBufferRT = render_graph_GBufferRT()
try: m.addGraph(GBufferRT)
except NameError: None
