# Falcor's option names and enums for AccumulatePass and ToneMapper: options this renderer does
# not model are set to other than Falcor's defaults for precisionMode, whiteBalance and
# exposureValue (one warning each), and to Falcor's defaults for whitePoint and filmSpeed
# (silent).
from falcor import *


def render_graph_FalcorOptions():
    g = RenderGraph("FalcorOptions")
    g.addPass(createPass("GBufferRT"), "GBufferRT")
    g.addPass(createPass("DirectLighting"), "DirectLighting")
    AccumulatePass = createPass("AccumulatePass", {"enabled": True, "precisionMode": AccumulatePrecision.Double,
                                                   "maxFrameCount": 4, "overflowMode": AccumulateOverflowMode.EMA})
    g.addPass(AccumulatePass, "AccumulatePass")
    ToneMapper = createPass("ToneMapper", {"operator": ToneMapOp.Reinhard, "exposureCompensation": 0.5,
                                           "whiteBalance": True, "exposureValue": 1.0, "whitePoint": 6500.0,
                                           "filmSpeed": 100})
    g.addPass(ToneMapper, "ToneMapper")
    for channel in ["posW", "normW", "faceNormalW", "albedo", "viewW", "mtlParams", "emissive"]:
        g.addEdge("GBufferRT." + channel, "DirectLighting." + channel)
    g.addEdge("DirectLighting.color", "AccumulatePass.input")
    g.addEdge("AccumulatePass.output", "ToneMapper.src")
    g.markOutput("ToneMapper.dst")
    return g


FalcorOptions = render_graph_FalcorOptions()
try: m.addGraph(FalcorOptions)
except NameError: None
