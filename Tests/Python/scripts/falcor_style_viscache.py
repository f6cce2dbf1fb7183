# The shipped default graph, scripts/graphs/ReSTIRDI_VisCache.py, written as Falcor 5-7 scripts
# are: module-level createPass and addPass, an execution edge ordering the VisCache pass before
# ReSTIRDI, Falcor's enums for options, and a capture scheduled with m.frameCapture.addFrames.
from falcor import *


def render_graph_ReSTIRDI_VisCache():
    g = RenderGraph("ReSTIRDI_VisCache")
    g.addPass(createPass("GBufferRT", {'samplePattern': SamplePattern.Center}), "GBufferRT")
    g.addPass(createPass("VisCache", {'seed': 0}), "VisCache")
    g.addPass(createPass("ReSTIRDI", {'mode': 'Spatiotemporal', 'biasCorrection': RTXDIBiasCorrection.Pairwise,
                                      'candidateVisibility': False, 'visibility': 'VisCache', 'cacheSelection': True,
                                      'seed': 0}), "ReSTIRDI")
    g.addPass(createPass("AccumulatePass", {'enabled': True, 'precisionMode': AccumulatePrecision.Single}), "AccumulatePass")
    g.addPass(createPass("ToneMapper", {'exposureCompensation': 0.0, 'autoExposure': False}), "ToneMapper")
    for channel in ["posW", "normW", "faceNormalW", "albedo", "viewW", "mtlParams", "emissive", "mvec"]:
        g.addEdge("GBufferRT." + channel, "ReSTIRDI." + channel)
    g.addEdge("VisCache", "ReSTIRDI")
    g.addEdge("ReSTIRDI.color", "AccumulatePass.input")
    g.addEdge("AccumulatePass.output", "ToneMapper.src")
    g.markOutput("ToneMapper.dst")
    g.markOutput("AccumulatePass.output")
    return g


ReSTIRDI_VisCache = render_graph_ReSTIRDI_VisCache()
try:
    m.addGraph(ReSTIRDI_VisCache)
    m.frameCapture.addFrames(ReSTIRDI_VisCache, [7])
except NameError:
    None
