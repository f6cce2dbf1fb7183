# ReSTIR DI with the visibility cache: the VisCache pass owns the table and runs first (an
# execution edge orders it before ReSTIRDI, which finds the table in the graph dictionary);
# ReSTIRDI's final visibility is the cache's unbiased control-variate estimate. Accumulated and
# tone mapped.
#
# The shipped graph (this script as mogwai runs it, scripts/render.sh's default) is SHIPPED
# below, preset cached_target: the cache's µ in every RIS target instead of the candidate test,
# Pairwise's ray-free MIS weights (exact once no target holds a traced visibility), and the
# cache's estimate as final visibility; its only shadow rays are the final estimator's, and the
# whole pipeline is unbiased (docs/DESIGN.md, "µ in the RIS target"). On small, uncluttered
# scenes the VisCache pass falls back to tracing, which leaves Full.unshadowed: the same
# pipeline without µ, every final ray traced. Measured against unbiased Full (candidate test,
# RayTraced) and the cache-free Full.unshadowed in docs/DESIGN.md.
#
#   build/release/bin/mogwai --headless -S Scenes/Pillars.gltf -s scripts/graphs/ReSTIRDI_VisCache.py \
#       --frames 16 --output-dir results/viscache
#
# Ablations: VISCACHE_PRESET=<name> in the environment, or render_graph_ReSTIRDI_VisCache(preset)
# from a script; the presets are the PRESETS table below (each overrides VisCache properties).
# render_graph_ReSTIRDI_VisCache(visibility="Full" | "Reuse" | "None") is the same pipeline
# without the cache (Full: the baseline scripts/bench/run.py measures the presets against; Reuse:
# RTXDI's final-visibility reuse, a competitor); visibility="NEE++" keeps NEE++'s voxel-pair
# counts in the VisCache pass's table (NEE_PLUS_PLUS_TABLE, its published constants) and decides
# final rays by NEE++'s rule, the other competitor; mode="NoResampling" (or
# Temporal, Spatial; default Spatiotemporal) picks ReSTIRDI's resampling mode;
# bias_correction="Basic" (or Pairwise, Off; default the preset's, else RayTraced) ReSTIRDI's
# bias correction. With the candidate test, Basic and Pairwise are biased where visibility
# differs between reused surfaces (measured: 3.2 % dark on Orbit in motion, 10 % on the hard
# Canopy scene; docs/DESIGN.md) and RayTraced is unbiased; without it (preset cached_target, or
# restir=UNSHADOWED) Pairwise is exact. The "default" preset keeps cacheSelection on with the
# candidate test; "no_cache_selection" is the cache on final visibility alone.
import os

from falcor import *

PRESETS = {
    "default": {},
    "no_distance_lod": {"distanceLod": False},
    "no_variance_gate": {"varianceGatedWrites": False},
    "no_subgroup_combining": {"subgroupCombining": False},
    "no_eviction": {"eviction": False},
    "monotonicity": {"distanceMonotonicity": True},
    "fixed_probability": {"fixedProbability": True, "pMin": 0.25},
    "max_savings": {"pMin": 0.05},
    "jitter": {"jitter": True},
    "decay": {"decayPeriod": 16},
    "pospos": {"keyMode": "PosPos"},
}
# ReSTIRDI presets. "cached_target" is the cache in the RIS target instead of the candidate
# test: every target is p̂·max(µ, µmin) with no traced visibility in any, so Pairwise's ray-free
# MIS weights are exact and the cache's estimate decides final visibility (docs/DESIGN.md,
# "µ in the RIS target"); it sets its own bias correction (UNSHADOWED holds what the pipeline
# needs; the cache-free Full.unshadowed of the benchmark is UNSHADOWED alone).
UNSHADOWED = {"candidateVisibility": False, "biasCorrection": "Pairwise"}
RESTIR_PRESETS = {
    "no_cache_selection": {"cacheSelection": False},
    "cached_target": {"cacheSelection": True, **UNSHADOWED},
}
# NEE++ (Guo et al. 2020) on the cache's table: one level of position x position keys over a
# fixed voxel grid (ReSTIRDI builds the voxel coordinates: 16 per axis over the scene's bounds),
# no jitter, every count used from the first sample, counts capped near 255 as NEE++'s 8-bit
# counters are, and 2^20 entries (8 MiB), so that the voxel pairs a frame touches (every surface
# voxel with every light's) are not evicted: NEE++ keeps a dense matrix of all pairs. Frozen: the
# competitor is measured as published.
NEE_PLUS_PLUS_TABLE = {"keyMode": "PosPos", "levels": 1, "jitter": False, "distanceLod": False, "trustThreshold": 1,
                       "maxHistory": 255, "capacity": 1 << 20}
VISIBILITIES = ("VisCache", "Full", "Reuse", "NEE++", "None", "RussianRoulette")
RESTIR_MODES = ("NoResampling", "Temporal", "Spatial", "Spatiotemporal")
BIAS_CORRECTIONS = ("Off", "Basic", "Pairwise", "RayTraced")
# What the module-level graph below is (and VISCACHE_PRESET overrides the preset of).
SHIPPED = {"preset": "cached_target", "bias_correction": "Pairwise"}


def render_graph_ReSTIRDI_VisCache(preset=None, visibility="VisCache", seed=0, name="ReSTIRDI_VisCache", cache=None,
                                   mode="Spatiotemporal", bias_correction=None, restir=None):
    """visibility "Full", "Reuse" or "None" builds the same pipeline without the cache (the
    baselines the presets are measured against); seed goes to ReSTIRDI and VisCache (independent runs); cache
    holds further VisCache properties, applied over the preset's (e.g. a table capacity); mode is
    ReSTIRDI's resampling mode; bias_correction ReSTIRDI's biasCorrection (default: the preset's,
    else RayTraced; a preset that sets its own refuses another); restir holds further
    ReSTIRDI properties, applied last (cacheSelection True with visibility "Full" is Full
    visibility with the cache steering selection: the graph then has a VisCache pass)."""
    preset = preset or os.environ.get("VISCACHE_PRESET", "default")
    if preset not in PRESETS and preset not in RESTIR_PRESETS:
        raise ValueError(f"unknown VisCache preset '{preset}'; known: {', '.join(sorted([*PRESETS, *RESTIR_PRESETS]))}")
    if visibility not in VISIBILITIES:
        raise ValueError(f"visibility '{visibility}': expected one of {', '.join(VISIBILITIES)}")
    if mode not in RESTIR_MODES:
        raise ValueError(f"ReSTIR mode '{mode}': expected one of {', '.join(RESTIR_MODES)}")
    preset_bias = RESTIR_PRESETS.get(preset, {}).get("biasCorrection")
    if preset_bias and bias_correction not in (None, preset_bias):
        raise ValueError(f"preset '{preset}' runs bias correction '{preset_bias}', not '{bias_correction}'")
    bias_correction = bias_correction or preset_bias or "RayTraced"
    if bias_correction not in BIAS_CORRECTIONS:
        raise ValueError(f"bias correction '{bias_correction}': expected one of {', '.join(BIAS_CORRECTIONS)}")
    restir_overrides = dict(restir or {})
    nee = visibility == "NEE++"
    cached = visibility == "VisCache" or bool({**RESTIR_PRESETS.get(preset, {}), **restir_overrides}.get("cacheSelection", False))
    if not cached and not nee and (preset != "default" or cache):
        raise ValueError(f"preset '{preset}' and cache properties configure the cache; visibility '{visibility}' has none")
    if nee and preset != "default":
        raise ValueError(f"preset '{preset}' configures the cache; visibility 'NEE++' runs NEE++'s own table")
    g = RenderGraph(name)
    g.create_pass("GBufferRT", "GBufferRT", {})
    if cached or nee:
        table = NEE_PLUS_PLUS_TABLE if nee else PRESETS.get(preset, {})
        g.create_pass("VisCache", "VisCache", {"seed": seed, **table, **(cache or {})})
    restir = {"mode": mode, "biasCorrection": bias_correction, "visibility": visibility, "cacheSelection": cached,
              "seed": seed}
    restir.update(RESTIR_PRESETS.get(preset, {}))
    restir.update(restir_overrides)
    g.create_pass("ReSTIRDI", "ReSTIRDI", restir)
    g.create_pass("AccumulatePass", "AccumulatePass", {"enabled": True})
    g.create_pass("ToneMapper", "ToneMapper", {"exposure": 0.0, "autoExposure": False})
    for channel in ["posW", "normW", "faceNormalW", "albedo", "viewW", "mtlParams", "emissive", "mvec"]:
        g.add_edge("GBufferRT." + channel, "ReSTIRDI." + channel)
    if cached or nee:
        g.add_edge("VisCache", "ReSTIRDI")
    g.add_edge("ReSTIRDI.color", "AccumulatePass.input")
    g.add_edge("AccumulatePass.output", "ToneMapper.src")
    g.mark_output("ToneMapper.dst")
    g.mark_output("AccumulatePass.output")
    return g


_preset = os.environ.get("VISCACHE_PRESET", SHIPPED["preset"])
# Another preset runs with its own bias correction, else RayTraced.
ReSTIRDI_VisCache = render_graph_ReSTIRDI_VisCache(_preset)
try: m.addGraph(ReSTIRDI_VisCache)
except NameError: None
