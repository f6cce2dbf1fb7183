# RTXDIPass and VBufferRT with Falcor's options the way Falcor's UI saves them: every option
# spelled out, enums as Python enums, RTXDIOptions(...) for the options struct. Three are set to
# something other than Falcor's default and must each be warned about once (rayEpsilon,
# boilingFilterStrength, samplePattern Halton); the rest are Falcor's defaults and stay silent.
from falcor import *


def render_graph_RTXDIOptions():
    g = RenderGraph("RTXDIOptions")
    g.addPass(createPass("VBufferRT", {'outputSize': IOSize.Default, 'samplePattern': SamplePattern.Halton,
                                       'sampleCount': 16, 'useAlphaTest': True, 'adjustShadingNormals': True,
                                       'forceCullMode': False, 'cull': CullMode.CullBack, 'useTraceRayInline': False,
                                       'useDOF': True, 'texLOD': TexLODMode.Mip0}), "VBufferRT")
    options = RTXDIOptions(mode=RTXDIMode.SpatiotemporalResampling, presampledTileCount=128, presampledTileSize=1024,
                           storeCompactLightInfo=True, localLightCandidateCount=24, infiniteLightCandidateCount=8,
                           envLightCandidateCount=8, brdfCandidateCount=1, brdfCutoff=0.0,
                           testCandidateVisibility=True, biasCorrection=RTXDIBiasCorrection.RayTraced,
                           depthThreshold=0.10000000149011612, normalThreshold=0.5, samplingRadius=30.0,
                           spatialSampleCount=1, spatialIterations=5, maxHistoryLength=20,
                           boilingFilterStrength=0.25, rayEpsilon=0.01, useEmissiveTextures=False,
                           enableVisibilityShortcut=False, enablePermutationSampling=False)
    g.addPass(createPass("RTXDIPass", {'options': options}), "RTXDIPass")
    g.addPass(createPass("AccumulatePass", {'enabled': True, 'precisionMode': AccumulatePrecision.Single}), "AccumulatePass")
    g.addEdge("VBufferRT.vbuffer", "RTXDIPass.vbuffer")
    g.addEdge("VBufferRT.mvec", "RTXDIPass.mvec")
    g.addEdge("RTXDIPass.color", "AccumulatePass.input")
    g.markOutput("AccumulatePass.output")
    g.markOutput("RTXDIPass.emission")
    return g


RTXDIOptions_ = render_graph_RTXDIOptions()
try: m.addGraph(RTXDIOptions_)
except NameError: None
