# ReSTIR DI (Bitterli et al. 2020): reservoir resampling of light and BRDF candidates with
# temporal and spatial reuse, one shadow ray for shading, accumulated and tone mapped.
# AccumulatePass.output is the converged estimate; ToneMapper.dst is the image to look at.
#
#   build/release/bin/mogwai --headless -S Scenes/CornellBox.gltf -s scripts/graphs/ReSTIRDI.py \
#       --frames 16 --output-dir results/restir
from falcor import *


def render_graph_ReSTIRDI():
    g = RenderGraph("ReSTIRDI")
    g.create_pass("GBufferRT", "GBufferRT", {})
    g.create_pass("ReSTIRDI", "ReSTIRDI", {"mode": "Spatiotemporal", "biasCorrection": "Basic"})
    g.create_pass("AccumulatePass", "AccumulatePass", {"enabled": True})
    g.create_pass("ToneMapper", "ToneMapper", {"exposure": 0.0, "autoExposure": False})
    for channel in ["posW", "normW", "faceNormalW", "albedo", "viewW", "mtlParams", "emissive", "mvec"]:
        g.add_edge("GBufferRT." + channel, "ReSTIRDI." + channel)
    g.add_edge("ReSTIRDI.color", "AccumulatePass.input")
    g.add_edge("AccumulatePass.output", "ToneMapper.src")
    g.mark_output("ToneMapper.dst")
    g.mark_output("AccumulatePass.output")
    return g


ReSTIRDI = render_graph_ReSTIRDI()
try: m.addGraph(ReSTIRDI)
except NameError: None
