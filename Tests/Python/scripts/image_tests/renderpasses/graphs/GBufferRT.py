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
    g.markOutput("GBufferRT.texC")
    g.markOutput("GBufferRT.tangentW")
    g.markOutput("GBufferRT.tangentW", TextureChannelFlags.Alpha)
    g.markOutput("GBufferRT.depth")
    g.markOutput("GBufferRT.mvecW")
    g.markOutput("GBufferRT.guideNormalW")
    g.markOutput("GBufferRT.diffuseOpacity")
    g.markOutput("GBufferRT.diffuseOpacity", TextureChannelFlags.Alpha)
    g.markOutput("GBufferRT.specRough")
    g.markOutput("GBufferRT.specRough", TextureChannelFlags.Alpha)
    g.markOutput("GBufferRT.disocclusion")
    g.markOutput("GBufferRT.mask")
    g.markOutput("GBufferRT.vbuffer")
    g.markOutput("GBufferRT.texGrads")
    g.markOutput("GBufferRT.mtlData")
    g.markOutput("GBufferRT.normWRoughnessMaterialID")
    return g


GBufferRT = render_graph_GBufferRT()
try: m.addGraph(GBufferRT)
except NameError: None
