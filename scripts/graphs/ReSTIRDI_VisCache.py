# ReSTIR DI with the visibility cache: the VisCache pass owns the table and runs first (an
# execution edge orders it before ReSTIRDI, which finds the table in the graph dictionary);
# ReSTIRDI's final visibility is the cache's unbiased control-variate estimate, and its RIS
# target is weighted by max(µ, µmin) (cacheSelection). Accumulated and tone mapped.
#
#   build/release/bin/mogwai --headless -S Scenes/Pillars.gltf -s scripts/graphs/ReSTIRDI_VisCache.py \
#       --frames 16 --output-dir results/viscache
#
# Ablations: VISCACHE_PRESET=<name> in the environment, or render_graph_ReSTIRDI_VisCache(preset)
# from a script; the presets are the PRESETS table below (each overrides VisCache properties).
import os

from falcor import *

PRESETS = {
    "default": {},
    "no_distance_lod": {"distanceLod": False},
    "no_variance_gate": {"varianceGatedWrites": False},
    "no_subgroup_combining": {"subgroupCombining": False},
    "no_eviction": {"eviction": False},
    "no_monotonicity": {"distanceMonotonicity": False},
    "fixed_probability": {"fixedProbability": True, "pMin": 0.25},
    "jitter": {"jitter": True},
    "decay": {"decayPeriod": 16},
    "pospos": {"keyMode": "PosPos"},
}
RESTIR_PRESETS = {
    "no_cache_selection": {"cacheSelection": False},
}


def render_graph_ReSTIRDI_VisCache(preset=None):
    preset = preset or os.environ.get("VISCACHE_PRESET", "default")
    if preset not in PRESETS and preset not in RESTIR_PRESETS:
        raise ValueError(f"unknown VisCache preset '{preset}'; known: {', '.join(sorted([*PRESETS, *RESTIR_PRESETS]))}")
    g = RenderGraph("ReSTIRDI_VisCache")
    g.create_pass("GBufferRT", "GBufferRT", {})
    g.create_pass("VisCache", "VisCache", PRESETS.get(preset, {}))
    restir = {"mode": "Spatiotemporal", "biasCorrection": "Basic", "visibility": "VisCache", "cacheSelection": True}
    restir.update(RESTIR_PRESETS.get(preset, {}))
    g.create_pass("ReSTIRDI", "ReSTIRDI", restir)
    g.create_pass("AccumulatePass", "AccumulatePass", {"enabled": True})
    g.create_pass("ToneMapper", "ToneMapper", {"exposure": 0.0, "autoExposure": False})
    for channel in ["posW", "normW", "faceNormalW", "albedo", "viewW", "mtlParams", "emissive", "mvec"]:
        g.add_edge("GBufferRT." + channel, "ReSTIRDI." + channel)
    g.add_edge("VisCache", "ReSTIRDI")
    g.add_edge("ReSTIRDI.color", "AccumulatePass.input")
    g.add_edge("AccumulatePass.output", "ToneMapper.src")
    g.mark_output("ToneMapper.dst")
    g.mark_output("AccumulatePass.output")
    return g


ReSTIRDI_VisCache = render_graph_ReSTIRDI_VisCache()
try: m.addGraph(ReSTIRDI_VisCache)
except NameError: None
