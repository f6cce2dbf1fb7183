# RTXDIPass on VBufferRT's visibility buffer, tone mapped: the graph shape of Falcor's RTXDI
# image test. Imported by test_RTXDI.py.
from falcor import *


def render_graph_RTXDI():
    g = RenderGraph("RTXDI")
    g.addPass(createPass("ToneMapper", {'autoExposure': False, 'exposureCompensation': 0.0}), "ToneMappingPass")
    g.addPass(createPass("RTXDIPass", {'useVBuffer': False}), "RTXDIPass")
    g.addPass(createPass("VBufferRT"), "VBuffer")
    g.addEdge("VBuffer.vbuffer", "RTXDIPass.vbuffer")
    g.addEdge("VBuffer.mvec", "RTXDIPass.mvec")
    g.addEdge("RTXDIPass.color", "ToneMappingPass.src")
    g.markOutput("ToneMappingPass.dst")
    return g


RTXDI = render_graph_RTXDI()
try: m.addGraph(RTXDI)
except NameError: None
