# scripts/graphs/ReSTIRDI.py written as Falcor 5-7 scripts are: module-level createPass(type,
# dict) and graph.addPass(pass, name), camelCase edges, an updatePass, and a frame capture
# scheduled with m.frameCapture.addFrames.
from falcor import *


def render_graph_ReSTIRDI():
    g = RenderGraph("ReSTIRDI")
    GBufferRT = createPass("GBufferRT")
    g.addPass(GBufferRT, "GBufferRT")
    ReSTIRDI = createPass("ReSTIRDI", {"mode": "Spatiotemporal", "biasCorrection": "Basic"})
    g.addPass(ReSTIRDI, "ReSTIRDI")
    AccumulatePass = createPass("AccumulatePass", {"enabled": True})
    g.addPass(AccumulatePass, "AccumulatePass")
    ToneMapper = createPass("ToneMapper", {"exposure": 2.0, "autoExposure": True})
    g.addPass(ToneMapper, "ToneMapper")
    for channel in ["posW", "normW", "faceNormalW", "albedo", "viewW", "mtlParams", "emissive", "mvec"]:
        g.addEdge("GBufferRT." + channel, "ReSTIRDI." + channel)
    g.addEdge("ReSTIRDI.color", "AccumulatePass.input")
    g.addEdge("AccumulatePass.output", "ToneMapper.src")
    g.markOutput("ToneMapper.dst")
    g.markOutput("AccumulatePass.output")
    # Falcor's updatePass: the same pass type made again from new properties, edges kept.
    g.updatePass("ToneMapper", {"exposure": 0.0, "autoExposure": False})
    return g


ReSTIRDI = render_graph_ReSTIRDI()
try:
    m.addGraph(ReSTIRDI)
    m.frameCapture.addFrames(ReSTIRDI, [7])
except NameError:
    None
