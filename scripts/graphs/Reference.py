# The converged reference: direct lighting by next-event estimation with many light samples per
# pixel per frame, accumulated over frames (no tone mapping: the radiance is what error metrics
# compare against). scripts/make_references.py renders it to a stated sample count and caches it.
#
#   build/release/bin/mogwai --headless -S Scenes/Pillars.gltf -s scripts/graphs/Reference.py \
#       --frames 64 --output-dir results/reference          # 64 frames x 64 samples = 4096 spp
from falcor import *

GBUFFER_CHANNELS = ["posW", "normW", "faceNormalW", "albedo", "viewW", "mtlParams", "emissive"]


def render_graph_Reference(samples_per_frame=64, seed=0):
    g = RenderGraph("Reference")
    g.create_pass("GBufferRT", "GBufferRT", {})
    g.create_pass("DirectLighting", "DirectLighting", {"samplesPerPixel": samples_per_frame, "seed": seed})
    g.create_pass("AccumulatePass", "AccumulatePass", {"enabled": True})
    for channel in GBUFFER_CHANNELS:
        g.add_edge("GBufferRT." + channel, "DirectLighting." + channel)
    g.add_edge("DirectLighting.color", "AccumulatePass.input")
    g.mark_output("AccumulatePass.output")
    return g


Reference = render_graph_Reference()
try: m.addGraph(Reference)
except NameError: None
