# Reference direct lighting: every light sampled with a shadow ray, accumulated over frames
# and tone mapped. The converged AccumulatePass.output is what error measurements compare
# against; ToneMapper.dst is the image to look at.
#
#   build/release/bin/mogwai --headless -S Scenes/CornellBox.gltf -s scripts/graphs/DirectLighting.py \
#       --frames 16 --output-dir results/direct
from falcor import *


def render_graph_DirectLighting():
    g = RenderGraph("DirectLighting")
    g.create_pass("GBufferRT", "GBufferRT", {})
    g.create_pass("DirectLighting", "DirectLighting", {"samplesPerPixel": 1})
    g.create_pass("AccumulatePass", "AccumulatePass", {"enabled": True})
    g.create_pass("ToneMapper", "ToneMapper", {"exposure": 0.0, "autoExposure": False})
    for channel in ["posW", "normW", "faceNormalW", "albedo", "viewW", "mtlParams", "emissive"]:
        g.add_edge("GBufferRT." + channel, "DirectLighting." + channel)
    g.add_edge("DirectLighting.color", "AccumulatePass.input")
    g.add_edge("AccumulatePass.output", "ToneMapper.src")
    g.mark_output("ToneMapper.dst")
    g.mark_output("AccumulatePass.output")
    return g


DirectLighting = render_graph_DirectLighting()
try: m.addGraph(DirectLighting)
except NameError: None
