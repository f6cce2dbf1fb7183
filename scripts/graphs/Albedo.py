# The G-buffer's base colour (textures, sRGB decoded, at the ray cone's mip level) accumulated
# over jittered frames and tone mapped at exposure 0: what a material looks like without light.
# For scenes that bring no light of their own, as most of the Khronos sample models.
#
#   build/release/bin/mogwai --headless -S /usr/share/assimp/models/glTF2/BoxTextured-glTF/BoxTextured.gltf \
#       -s scripts/graphs/Albedo.py --frames 16 --output-dir results/albedo
from falcor import *


def render_graph_Albedo():
    g = RenderGraph("Albedo")
    g.create_pass("GBufferRT", "GBufferRT", {"samplePattern": "Uniform"})
    g.create_pass("AccumulatePass", "AccumulatePass", {"enabled": True})
    g.create_pass("ToneMapper", "ToneMapper", {"exposure": 0.0, "autoExposure": False})
    g.add_edge("GBufferRT.albedo", "AccumulatePass.input")
    g.add_edge("AccumulatePass.output", "ToneMapper.src")
    g.mark_output("ToneMapper.dst")
    return g


Albedo = render_graph_Albedo()
try: m.addGraph(Albedo)
except NameError: None
