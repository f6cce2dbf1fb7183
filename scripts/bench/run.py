#!/usr/bin/python3
"""Speed against error: ReSTIR DI with Full visibility, no visibility, a fixed-probability control
variate, VisCache, VisCache + cacheSelection and every ablation preset of
scripts/graphs/ReSTIRDI_VisCache.py, per scene, against converged references; then a scaling
study (resolution, light count, triangle count, table size).

    PYTHONPATH=build/release/bin /usr/bin/python3 scripts/bench/run.py --suite default   # docs/RESULTS.md's run
    PYTHONPATH=build/release/bin /usr/bin/python3 scripts/bench/run.py --suite modes256  # ReSTIR modes at 256x256
    PYTHONPATH=build/release/bin /usr/bin/python3 scripts/bench/run.py --quick           # smoke run, about a minute
    PYTHONPATH=build/release/bin /usr/bin/python3 scripts/bench/run.py --scenes Pillars --size 64 --no-scaling
    PYTHONPATH=build/release/bin /usr/bin/python3 scripts/bench/run.py --suite hard --shard 2/4 --output-dir S2
    /usr/bin/python3 scripts/bench/merge.py --output-dir results/bench-hard S1 S2 S3 S4  # the shards, joined
    /usr/bin/python3 scripts/bench/report.py                                             # -> docs/RESULTS.md + plots

Writes into --output-dir (default results/bench/, for --suite modes256 results/bench-modes256/; not
committed):
  frames.csv   one row per scene x ReSTIR mode x configuration x seed x measured frame: ms, GPU ms per timer,
               shadow rays per pixel per stage, relMSE, bias, VisCache statistics
  images.csv   the signed relative error of the accumulated image's mean, per scene x mode x configuration x
               seed (the hard suite's bias test: one independent sample per repeat)
  tiles.csv    the signed relative error of the accumulated image per tile, per scene x mode x
               configuration x seed (the bias test's samples)
  grid.csv     equal-time renders (reference / Full / VisCache / None) and their relMSE
  scaling.csv  one row per scaling point: ms/frame, rays/px, cache bytes, occupancy, probe length
  run.json     machine, commit, settings, command, run time, references, and every row above
  captures/    the EXR captures those rows name

Method. Each configuration is its own runner (falcor.Mogwai: own scene, clock and render
context) and all configurations of a scene and seed render round-robin, one frame each in
turn (each measured frame's turn starting one configuration later: the position in a round
costs time of its own), so a change in machine load hits them alike and ratios stay fair (every ReSTIR mode of
--modes is such a round of its own: ratios pair configurations of the same scene and mode); an animated scene
(Orbit) advances in each runner exactly as in a run of its own. Each runner renders --warmup
frames first (lavapipe JIT-compiles a pipeline at its first dispatch), then loads the scene
again and rewinds its clock (history, cache, accumulation and error measurement restart) and
renders --frames measured frames. relMSE: the ErrorMeasure pass on AccumulatePass.output (the
mean of the measured frames so far) against the reference. For an animated scene the reference
is DirectLighting accumulated over the same --frames clock frames, so only the last frame's
relMSE compares like with like.
"""
import argparse
import csv
import importlib.util
import json
import math
import os
import platform
import subprocess
import sys
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import make_references  # noqa: E402  (reused: the reference graph and its cache by scene hash)
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import stats  # noqa: E402

RESULTS = os.path.join(ROOT, "results")
ANIMATED_SCENES = {"Orbit", "Fans"}
REFERENCE_SEED = make_references.DEFAULT_SEED
# The hard scenes (Scenes/generate_scenes.py --hard): generated here, never committed.
HARD_SCENES = ["Canopy", "NightCity", "Gratings", "Fans", "Foliage"]
HARD_SCENE_DIR = os.path.join(RESULTS, "scenes", "hard")
# The fallback's check (scripts/bench/report_fallback.py): generated variants of other sizes
# (City's facade detail: 7.7k to 62k triangles) and light counts, each in a folder of its own
# under results/ (folder, scene, generate_scenes.py option, value), and committed scenes the
# rule was not tuned on.
FALLBACK_SCENE_DIR = os.path.join(RESULTS, "scenes", "fallback")
FALLBACK_VARIANTS = [("City.detail0.1", "City", "--city-detail", "0.1"), ("City.detail0.2", "City", "--city-detail", "0.2"),
                     ("City.detail0.4", "City", "--city-detail", "0.4"), ("City.detail0.7", "City", "--city-detail", "0.7"),
                     ("Pillars.lights1024", "Pillars", "--pillars-lights", "1024")]
FALLBACK_SCENES = [os.path.relpath(os.path.join(FALLBACK_SCENE_DIR, folder, scene + ".gltf"), ROOT)
                   for folder, scene, _, _ in FALLBACK_VARIANTS] + ["Sun", "CornellLights", "CornellBox"]
VISCACHE_LEVELS = 8
RESTIR_STATS = ["shadowRays", "shadowRays.candidates", "shadowRays.temporal", "shadowRays.spatial",
                "shadowRays.final", "brdfRays", "sameFrameSkips", "reusedVisibility"]
VISCACHE_STATS = ["lookups", "traced", "skipped", "misses", "inserts", "claims", "evictions", "probeSlots",
                  "droppedUpdates", "tableBytes", "tableEntries", "total.claims", "total.decayCleared"] + \
    [f"hitsLevel{i}" for i in range(VISCACHE_LEVELS)]
ERROR_STATS = ["relMSE", "mse", "mae", "nonFinite", "biasMean", "biasWithinSigma"]
# Suites: what --suite selects (command-line options override single settings).
# grid_frames 0: no equal-time image grid.
SUITES = {
    "default": {"scenes": ["Pillars", "Blinds", "City", "Orbit"], "modes": ["Spatiotemporal"], "size": 128,
                "frames": 32, "warmup": 2, "seeds": 2, "ref_spp": 1024, "configs": None, "grid_frames": 16,
                "scaling": "default", "output_dir": os.path.join(RESULTS, "bench")},
    "quick": {"scenes": ["Pillars"], "modes": ["Spatiotemporal"], "size": 48, "frames": 6, "warmup": 2, "seeds": 1,
              "ref_spp": 128, "configs": ["Full", "None", "VisCache", "VisCache+sel", "fixed_probability"],
              "grid_frames": 4, "scaling": "quick", "output_dir": os.path.join(RESULTS, "bench")},
    # The ray-savings target at 256x256 with and without resampling: the cache is what decides
    # the final shadow rays in both, but Spatiotemporal reuse also changes which lights reach it.
    "modes256": {"scenes": ["Pillars", "Blinds", "City"], "modes": ["NoResampling", "Spatiotemporal"], "size": 256,
                 "frames": 32, "warmup": 2, "seeds": 1, "ref_spp": 1024,
                 "configs": ["Full", "None", "VisCache", "VisCache+sel"], "grid_frames": 0, "scaling": None,
                 "output_dir": os.path.join(RESULTS, "bench-modes256")},
    # The hard scenes against unbiased Full: five round-robin repeats (independent seeds) give
    # every ratio and bias its interval. (Every suite's reference is two independent halves
    # whose difference measures the noise it adds to relMSE, removed from every relMSE reported.)
    "hard": {"scenes": HARD_SCENES, "modes": ["Spatiotemporal"], "size": 128, "frames": 32, "warmup": 2, "seeds": 5,
             "ref_spp": 1024, "configs": None, "grid_frames": 0, "scaling": None,
             "output_dir": os.path.join(RESULTS, "bench-hard")},
    # The unbiasedness test at full power (0.5 % of the image mean at 90 % power): unbiased
    # Full, the shipped graph and None (whose bias the test must find) on a static and an
    # animated hard scene, with the repeats and the reference length that power needs.
    "hard_power": {"scenes": ["Gratings", "Fans"], "modes": ["Spatiotemporal"], "size": 128, "frames": 32,
                   "warmup": 2, "seeds": 64, "ref_spp": 16384, "configs": ["Full", "None", "VisCache", "VisCache.target"],
                   "grid_frames": 0, "scaling": None, "output_dir": os.path.join(RESULTS, "bench-hard-power")},
    # µ in the RIS target tuned (docs/DESIGN.md, "µ in the RIS target"): the hard scenes, three
    # repeats of 16 frames.
    "target": {"scenes": HARD_SCENES, "modes": ["Spatiotemporal"], "size": 128, "frames": 16, "warmup": 2, "seeds": 3,
               "ref_spp": 1024, "configs": None, "grid_frames": 0, "scaling": None,
               "output_dir": os.path.join(RESULTS, "bench-target")},
    # pMin, the quality dial (docs/DESIGN.md): the shipped graph at five pMin against unbiased
    # Full on the committed scenes where the cache's trade shows (a traced ray weighs up to 1/pMin).
    "pmin": {"scenes": ["Pillars", "Blinds", "City"], "modes": ["Spatiotemporal"], "size": 128, "frames": 32,
             "warmup": 2, "seeds": 3, "ref_spp": 1024, "configs": None, "grid_frames": 0, "scaling": None,
             "output_dir": os.path.join(RESULTS, "bench-pmin")},
    # The README's headline and the first section of docs/RESULTS.md (committed as docs/data/headline): the
    # shipped graph against unbiased Full (all_configs says which rows), on the hard scenes and
    # the default scene; short enough (about 15 minutes on the 2-core machine) to be rerun at the
    # end of every change to the renderer.
    "headline": {"scenes": HARD_SCENES + ["CornellBox"], "modes": ["Spatiotemporal"], "size": 128, "frames": 16,
                 "warmup": 2, "seeds": 5, "ref_spp": 1024,
                 "configs": None, "grid_frames": 0, "scaling": None,
                 "output_dir": os.path.join(RESULTS, "bench-headline")},
    # The fallback rule on scenes it was not tuned on: the cache's pipeline with and without the
    # cache, and the shipped graph, whose rule picks one (scripts/bench/report_fallback.py).
    "fallback": {"scenes": FALLBACK_SCENES, "modes": ["Spatiotemporal"], "size": 128, "frames": 16, "warmup": 2,
                 "seeds": 3, "ref_spp": 1024, "configs": ["Full", "Full.unshadowed", "VisCache.target", "Shipped"],
                 "grid_frames": 0, "scaling": None, "output_dir": os.path.join(RESULTS, "bench-fallback")},
    # The hard suite's harness test: every scene but Canopy (a million triangles), tiny.
    "hard_quick": {"scenes": ["NightCity", "Gratings", "Fans"], "modes": ["Spatiotemporal"], "size": 32, "frames": 4,
                   "warmup": 1, "seeds": 2, "ref_spp": 32, "configs": None, "grid_frames": 0, "scaling": None,
                   "output_dir": os.path.join(RESULTS, "bench-hard")},
}
# The pmin suite's values of VisCache's pMin (0.2 is the default).
PMIN_SWEEP = (0.05, 0.1, 0.2, 0.35, 0.5)
# The side of the box filter before the second relMSE of images.csv (stats.box_filter): the error
# a denoiser leaves, which a bias dominates where per-pixel relMSE is mostly noise.
DENOISED_BLOCK = 4
# Scaling sweeps per suite: resolution on Pillars, light count on Pillars variants, City facade
# detail (triangle count), table capacity (entries) on Pillars at the suite's size.
SCALING = {
    "default": {"sizes": [64, 128, 256, 512], "lights": [16, 64, 256, 1024, 4096],
                "city_detail": [0.25, 0.5, 1.0, 2.0, 3.0], "capacities": [1 << 12, 1 << 14, 1 << 16, 1 << 18, 1 << 20],
                "frames": 6, "warmup": 2, "repeats": 5},
    "quick": {"sizes": [32, 48], "lights": [16, 64], "city_detail": [], "capacities": [1 << 10, 1 << 14],
              "frames": 3, "warmup": 1, "repeats": 2},
}
SCALING_CONFIGS = ["Full", "VisCache"]


def load_graph_script():
    """scripts/graphs/ReSTIRDI_VisCache.py: the one definition of the pipeline and its presets."""
    path = os.path.join(ROOT, "scripts", "graphs", "ReSTIRDI_VisCache.py")
    spec = importlib.util.spec_from_file_location("viscache_restir_graph", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def all_configs(graphs, suite="default"):
    """(name, visibility, preset, biasCorrection). The default suites: the two cache-less
    baselines, then every preset, all in the unbiased pipeline (biasCorrection RayTraced), so
    `Full` is unbiased Full. The graph's "default" preset is VisCache with cacheSelection;
    no_cache_selection is plain VisCache (the shipped graph's).

    The hard suites: unbiased Full (RayTraced, history rays against the previous frame's
    acceleration structure; every ratio is against it), Full with Basic and with Pairwise
    bias correction, None, the cache without cacheSelection in the unbiased pipeline (the
    graph scripts/render.sh renders: the graph script's SHIPPED, here without its fallback to
    tracing on small scenes, as every configuration of this benchmark), the same with one
    decision number per subgroup, with cacheSelection, and with cacheSelection under Basic (the
    cheapest cache pipeline, biased as Basic is)."""
    if suite == "pmin":
        return [("Full", "Full", "default", "RayTraced")] + [
            (f"pMin{p:g}", "VisCache", graphs.SHIPPED["preset"], graphs.SHIPPED["bias_correction"], {"pMin": p})
            for p in PMIN_SWEEP]
    if suite == "target":
        # µ in the RIS target, tuned: the levels selection walks, µmin, more candidates (cheap once
        # they need no ray), against unbiased Full and the cache-free Full.unshadowed.
        unshadowed = dict(graphs.UNSHADOWED)
        return [("Full", "Full", "default", "RayTraced", {"restir": {"sameFrameSkip": False}}),
                ("Full.unshadowed", "Full", "default", "Pairwise", {"restir": unshadowed}),
                ("Full.unshadowed.c16", "Full", "default", "Pairwise", {"restir": {**unshadowed, "initialLightSamples": 16}}),
                ("VisCache.target", "VisCache", "cached_target", "Pairwise"),
                ("VisCache.target.L8", "VisCache", "cached_target", "Pairwise", {"restir": {"cacheSelectionLevels": 8}}),
                ("VisCache.target.mu0.2", "VisCache", "cached_target", "Pairwise", {"muMin": 0.2}),
                ("VisCache.target.mu0.5", "VisCache", "cached_target", "Pairwise", {"muMin": 0.5}),
                ("VisCache.target.c16", "VisCache", "cached_target", "Pairwise", {"restir": {"initialLightSamples": 16}}),
                # Without the BRDF candidate (one closest-hit ray a pixel, about as many rays as
                # the shipped graph's shadow rays), in both pipelines.
                ("Full.unshadowed.noBrdf", "Full", "default", "Pairwise", {"restir": {**unshadowed, "initialBrdfSamples": 0}}),
                ("VisCache.target.noBrdf", "VisCache", "cached_target", "Pairwise", {"restir": {"initialBrdfSamples": 0}})]
    if suite == "headline":
        # Every row as a user runs it: the cache's counters off (their cost would be in the
        # timings). The shipped graph with its fallback (Shipped) and without it (VisCache.target:
        # the cache kept on every scene); the previous default (the cache on final visibility in
        # the candidate-test pipeline, its fallback off too); the strongest cache-free unbiased
        # pipeline; RTXDI's final-visibility reuse (biased).
        quiet = {"statistics": False}
        return [("Full", "Full", "default", "RayTraced", {"restir": {"sameFrameSkip": False}}),
                ("Full.unshadowed", "Full", "default", "Pairwise", {"restir": dict(graphs.UNSHADOWED)}),
                ("Reuse", "Reuse", "default", "RayTraced"),
                ("VisCache", "VisCache", "no_cache_selection", "RayTraced", quiet),
                ("VisCache.target", "VisCache", "cached_target", "Pairwise", quiet),
                ("Shipped", "VisCache", graphs.SHIPPED["preset"], graphs.SHIPPED["bias_correction"], {"shipped": True})]
    if suite.startswith("hard") or suite == "fallback":
        # Unbiased Full traces every final ray; "Full.skip" is Full with only the exact same-frame
        # skip (ReSTIRDI's default, which every other configuration has too); Reuse is RTXDI's
        # final-visibility reuse with its defaults (max age 4 frames, max distance 16 px), alone
        # and with discardInvisibleSamples, as RTXDI's presets run it; NEE++ is NEE++'s rule with its
        # published constants (the graph script's NEE_PLUS_PLUS_TABLE); VisCache+cand is the cache
        # on candidate visibility as well as on final visibility.
        no_skip = {"restir": {"sameFrameSkip": False}}
        return [("Full", "Full", "default", "RayTraced", no_skip), ("Full.skip", "Full", "default", "RayTraced"),
                ("Full.Basic", "Full", "default", "Basic"), ("Full.Pairwise", "Full", "default", "Pairwise"),
                ("None", "None", "default", "RayTraced"),
                ("Reuse", "Reuse", "default", "RayTraced"),
                ("Reuse+discard", "Reuse", "default", "RayTraced", {"restir": {"discardInvisibleSamples": True}}),
                ("NEE++", "NEE++", "default", "RayTraced"),
                ("VisCache", "VisCache", "no_cache_selection", "RayTraced"),
                ("VisCache+cand", "VisCache", "no_cache_selection", "RayTraced",
                 {"restir": {"cachedCandidateVisibility": True}}),
                ("VisCache+sel", "VisCache", "default", "RayTraced"),
                ("VisCache.Basic+sel", "VisCache", "default", "Basic"),
                # No traced visibility in any RIS target: no candidate test, Pairwise's ray-free
                # weights (exact then). Full.unshadowed traces every final ray (the strongest
                # cache-free unbiased pipeline); VisCache.unshadowed decides its final rays by the
                # cache, targets unshadowed; Full.target adds µ to every target, learned from
                # Full's final rays; VisCache.target is the cache's pipeline (preset cached_target:
                # µ in every target, the cache's estimate as final visibility).
                ("Full.unshadowed", "Full", "default", "Pairwise", {"restir": dict(graphs.UNSHADOWED)}),
                ("VisCache.unshadowed", "VisCache", "no_cache_selection", "Pairwise", {"restir": dict(graphs.UNSHADOWED)}),
                ("Full.target", "Full", "cached_target", "Pairwise"),
                ("VisCache.target", "VisCache", "cached_target", "Pairwise"),
                # The shipped graph as shipped: its fallback to tracing on small, uncluttered scenes
                # included, the cache's counters off (every other cache row has neither).
                ("Shipped", "VisCache", graphs.SHIPPED["preset"], graphs.SHIPPED["bias_correction"], {"shipped": True})]
    configs = [("Full", "Full", "default", "RayTraced"), ("None", "None", "default", "RayTraced"),
               ("VisCache", "VisCache", "no_cache_selection", "RayTraced"),
               ("VisCache+sel", "VisCache", "default", "RayTraced")]
    configs += [(p, "VisCache", p, "RayTraced") for p in [*graphs.PRESETS, *graphs.RESTIR_PRESETS]
                if p not in ("default", "no_cache_selection")]
    return configs


class Progress:
    """One line on stderr with a bar and an ETA from the work done so far; without a terminal,
    a plain line every 10 % (a log stays readable)."""

    def __init__(self, total):
        self.total, self.done, self.start = max(1, total), 0, time.monotonic()
        self.tty = sys.stderr.isatty()
        self.last_decile = -1

    def restart_clock(self):
        """The ETA extrapolates rendered frames; the references before them are another cost."""
        self.start = time.monotonic()

    def step(self, label, n=1):
        self.done = min(self.total, self.done + n)
        elapsed = time.monotonic() - self.start
        eta = elapsed / self.done * (self.total - self.done)
        fraction = self.done / self.total
        if self.tty:
            bar = "#" * int(30 * fraction)
            sys.stderr.write(f"\r[{bar:<30}] {100 * fraction:5.1f} %  {fmt_s(elapsed)} elapsed  ETA {fmt_s(eta)}  "
                             f"{label[:40]:<40}")
            sys.stderr.flush()
        elif int(10 * fraction) > self.last_decile:
            self.last_decile = int(10 * fraction)
            print(f"{100 * fraction:5.1f} % ({self.done}/{self.total} frames), {fmt_s(elapsed)} elapsed, "
                  f"ETA {fmt_s(eta)}: {label}", file=sys.stderr, flush=True)

    def note(self, text):
        if self.tty:
            sys.stderr.write("\r" + " " * 110 + "\r")
        print(text, file=sys.stderr, flush=True)

    def finish(self):
        # The equal-time frame counts are only known while running: the total was an estimate.
        self.step("done", self.total - self.done)
        if self.tty:
            sys.stderr.write("\n")


def fmt_s(s):
    return f"{int(s) // 60}:{int(s) % 60:02d}"


def machine_info(device_name):
    cpu = platform.processor() or "unknown"
    try:
        with open("/proc/cpuinfo") as f:
            names = [line.split(":", 1)[1].strip() for line in f if line.startswith("model name")]
        cpu = f"{names[0]} ({len(names)} logical CPUs)" if names else cpu
    except OSError:
        pass
    mesa = "unknown"
    try:
        mesa = subprocess.run(["dpkg-query", "-W", "-f=${Version}", "mesa-vulkan-drivers"], capture_output=True,
                              text=True, timeout=10).stdout.strip() or mesa
    except (OSError, subprocess.SubprocessError):
        pass
    return {"cpu": cpu, "mesa": mesa, "device": device_name, "kernel": platform.release(),
            "python": platform.python_version()}


def load_average():
    try:
        return list(os.getloadavg())
    except OSError:
        return None


# The folders whose code a measurement measures: a committed result (docs/data/) is current
# while the tree hashes of these at its commit equal the current ones (results_data.py status).
MEASURED_TREES = ("Source", "Shaders", "scripts/graphs")


def git_info():
    def git(*a):
        return subprocess.run(["git", "-C", ROOT, *a], capture_output=True, text=True).stdout
    # Porcelain lines are "XY path"; the leading status column may be a space, so no strip() first.
    dirty = [line[3:] for line in git("status", "--porcelain", "--untracked-files=no").splitlines() if line]
    trees = {tree: git("rev-parse", f"HEAD:{tree}").strip() for tree in MEASURED_TREES}
    return {"commit": git("rev-parse", "HEAD").strip(), "dirtyFiles": dirty, "trees": trees,
            # A local change inside a measured folder means the tree hash does not name the code that ran.
            "dirtyTrees": sorted({t for t in MEASURED_TREES for f in dirty if f.startswith(t + "/")})}


def read_rgb(falcor, path):
    """An EXR as a float32 array (height, width, 3)."""
    import numpy as np
    width, height, texels = falcor.read_exr(path)
    return np.frombuffer(texels, dtype=np.float32).reshape(height, width, 4)[..., :3]


def rotated(runners, frame):
    """The round-robin order of a frame: each frame starts one configuration later, so every
    configuration renders in every position equally often. (In a fixed order the configuration
    rendered last in each round measured 1-2.5 % slower than the same graph rendered first.)"""
    k = frame % len(runners)
    return runners[k:] + runners[:k]


class Runner:
    """One configuration of one scene and seed: its own Mogwai, scene and graph."""

    def __init__(self, falcor, graphs, scene_path, size, config, seed, mode, reference=None, epsilon=0.01,
                 cache=None, restir=None, cache_study=True):
        # A fifth element holds VisCache properties over the preset's (the pmin suite's sweep)
        # and, under "restir", ReSTIRDI properties (the competing final-visibility rules).
        self.name, self.visibility, self.preset, self.bias_correction, *overrides = config
        if overrides:
            extra = dict(overrides[0])
            # "shipped": the graph as scripts/render.sh renders it (fallback and no counters).
            if extra.pop("shipped", False):
                cache_study = False
            restir = {**(restir or {}), **extra.pop("restir", {})}
            if extra:
                cache = {**(cache or {}), **extra}
        steered = {**graphs.RESTIR_PRESETS.get(self.preset, {}), **(restir or {})}.get("cacheSelection", False)
        if (self.visibility in ("VisCache", "NEE++") or steered) and cache_study:
            # The benchmark studies the cache itself: on every scene, small ones included (no
            # fallback to tracing), with its counters (hit levels, occupancy), whose cost is in
            # these timings. scripts/bench/cost.py (cache_study False) times the graph as shipped.
            cache = {"statistics": True, "fallback": False, **(cache or {})}
        self.scene_path, self.mode = scene_path, mode
        self.m = falcor.Mogwai(width=size, height=size)
        self.m.load_scene(scene_path)
        graph_name = f"{self.name}.{mode}.s{seed}".replace("+", "_")
        g = graphs.render_graph_ReSTIRDI_VisCache(self.preset, self.visibility, seed, graph_name, cache, mode,
                                                  self.bias_correction, restir)
        if reference:
            g.create_pass("ErrorMeasure", "ErrorMeasure", {"referenceImagePath": reference, "epsilon": epsilon})
            g.add_edge("AccumulatePass.output", "ErrorMeasure.source")
            # Marked so the pass is never culled: its statistics and the bias image are what we read.
            g.mark_output("ErrorMeasure.bias")
        self.m.add_graph(g)
        self.graph = g

    def properties(self):
        """The ReSTIRDI and VisCache properties in effect, defaults included (what a preset did
        not set comes from the C++ defaults of the plugins this run loaded)."""
        g = self.graph
        return {p: g.get_pass(p).properties for p in ("ReSTIRDI", "VisCache") if p in g.passes}

    def restart(self):
        """History, cache, accumulation and error measurement restart; an animation rewinds."""
        self.m.load_scene(self.scene_path)
        self.m.clock.frame = 0

    def render(self, pixels):
        self.m.render_frame()
        return row_from_stats(self.m.stats, pixels)

    def capture(self, directory, base):
        self.m.frame_capture.output_dir = directory
        self.m.frame_capture.base_filename = base
        return self.m.frame_capture.capture()


def row_from_stats(stats, pixels):
    passes = stats["passes"]
    restir = passes["ReSTIRDI"]
    row = {"frameMs": stats["frameMs"]}
    for name, ms in sorted(stats.get("timings", {}).items()):
        row["gpuMs." + name] = ms
    # GPU time of the lighting work alone (cache + ReSTIR), without the measurement passes.
    row["gpuMs.lighting"] = stats["timings"].get("VisCache", 0.0) + stats["timings"].get("ReSTIRDI", 0.0)
    for s in RESTIR_STATS:
        row[s + "PerPixel"] = restir.get(s, 0.0) / pixels
    # Every ray the frame traced: shadow rays of every stage and the BRDF candidates' rays.
    row["allRaysPerPixel"] = row["shadowRaysPerPixel"] + row["brdfRaysPerPixel"]
    vc = passes.get("VisCache")
    for s in VISCACHE_STATS:
        row["vc." + s] = vc.get(s, "") if vc else ""
    # Live entries: claimed minus those the decay sweep or a merge of a key's second copy emptied
    # (an eviction replaces one).
    # (Without the cache's counters, as the shipped graph runs, there is no occupancy.)
    row["vc.occupancy"] = ((vc["total.claims"] - vc["total.decayCleared"] - vc.get("total.duplicatesMerged", 0))
                           / vc["tableEntries"]
                           if vc and vc.get("tableEntries") and "total.claims" in vc else "")
    row["vc.probeSlotsPerLookup"] = vc["probeSlots"] / vc["lookups"] if vc and vc.get("lookups") else ""
    err = passes.get("ErrorMeasure", {})
    for s in ERROR_STATS:
        row[s] = err.get(s, "")
    row["accumulatedFrames"] = passes["AccumulatePass"]["accumulatedFrames"]
    return row


def tile_bias(bias, reference_mean, tile):
    """Signed error of each tile's mean (bias: the accumulated image minus the reference),
    relative to the reference's image mean, so the mean over tiles is the relative error of the
    image mean. Tiles (not pixels) are the samples: spatial reuse correlates nearby pixels,
    tiles far apart much less."""
    import numpy as np
    h, w, _ = bias.shape
    values = []
    for y in range(0, h - tile + 1, tile):
        for x in range(0, w - tile + 1, tile):
            block = bias[y:y + tile, x:x + tile]
            finite = np.isfinite(block).all(axis=2)
            if finite.any():
                values.append(float(block[finite].mean() / reference_mean))
    return values


def references_dir_for(path, args):
    """Where a scene's references live. A reference is named after its scene's file name, so
    generated variants in folders of their own (City.gltf at several facade details) would share
    one name and overwrite each other's references in a run that measures several: each gets a
    folder of its own, named after its folder and that folder's path. The committed and the hard
    scenes keep the shared folder."""
    import hashlib
    folder = os.path.dirname(os.path.abspath(path))
    if folder in (os.path.join(ROOT, "Scenes"), os.path.abspath(HARD_SCENE_DIR)):
        return args.references_dir
    tag = hashlib.sha256(folder.encode()).hexdigest()[:8]
    return os.path.join(args.references_dir, f"{os.path.basename(folder)}.{tag}")


def reference_for(scene, path, size, args, progress):
    """The reference: two independent DirectLighting halves of ref_spp / 2 samples per pixel
    (seeds REFERENCE_SEED and REFERENCE_SEED + 1) averaged, with the noise they measure
    (combine_halves). Static scenes: up to 64 samples per frame. Animated: the same clock frames
    the measurement renders, an equal share of the samples in each (the reference of the mean
    of those frames)."""
    frames_needed = args.frames if scene in ANIMATED_SCENES else None
    half = args.ref_spp // 2
    per_frame = min(64, half) if frames_needed is None else half // frames_needed
    if per_frame < 1:
        raise ValueError(f"--ref-spp {args.ref_spp}: each half reference needs a sample per pixel in each of "
                         f"{frames_needed or 1} frame(s)")
    half -= half % per_frame
    t = time.monotonic()
    directory = references_dir_for(path, args)

    def render(seed):
        progress.note(f"reference {scene} {size}x{size}, {half} spp ({per_frame} per frame, seed {seed}) ...")
        exr, sidecar = make_references.make_reference(path, size, size, half, per_frame, seed, directory, quiet=True)
        if frames_needed is not None and sidecar["frames"] != frames_needed:
            # The cache is keyed by samples per pixel; an animated reference also needs its frames.
            exr, sidecar = make_references.make_reference(path, size, size, half, per_frame, seed, directory,
                                                          force=True, quiet=True)
        return exr, sidecar

    halves = [render(seed) for seed in (REFERENCE_SEED, REFERENCE_SEED + 1)]
    name = make_references.reference_name(path, size, size, 2 * half)
    return combine_halves(falcor_module(), scene, halves, os.path.join(directory, name + ".halves.exr"),
                          args.epsilon, t)


def falcor_module():
    import falcor
    return falcor


def combine_halves(falcor, scene, halves, path, epsilon, start):
    """The reference R = (A + B) / 2 of two independent halves, written beside them, with the
    noise it adds to relMSE (stats.reference_noise_floor) and the variance of its image mean."""
    import numpy as np
    (a_path, a_side), (b_path, b_side) = halves
    a, b = read_rgb(falcor, a_path), read_rgb(falcor, b_path)
    combined = 0.5 * (a + b)
    rgba = np.concatenate([combined, np.ones(combined.shape[:2] + (1,), np.float32)], axis=2).astype(np.float32)
    falcor.write_exr(path, rgba.shape[1], rgba.shape[0], rgba.tobytes())
    floor, floor_se = stats.reference_noise_floor(a, b, epsilon)
    floor_box, floor_box_se = stats.reference_noise_floor(stats.box_filter(a, DENOISED_BLOCK),
                                                          stats.box_filter(b, DENOISED_BLOCK), epsilon)
    mean = float(combined[np.isfinite(combined).all(axis=2)].mean())
    sidecar = dict(a_side, samplesPerPixel=a_side["samplesPerPixel"] + b_side["samplesPerPixel"],
                   frames=a_side["frames"], seconds=round(a_side["seconds"] + b_side["seconds"], 3),
                   seed=[a_side["seed"], b_side["seed"]])
    return {"path": os.path.relpath(path, ROOT), "sidecar": sidecar, "animated": scene in ANIMATED_SCENES,
            "secondsThisRun": round(time.monotonic() - start, 3),
            "halves": [os.path.relpath(a_path, ROOT), os.path.relpath(b_path, ROOT)],
            "relMSEFloor": floor, "relMSEFloorSE": floor_se, "imageMean": mean,
            "relMSEBoxFloor": floor_box, "relMSEBoxFloorSE": floor_box_se, "box": DENOISED_BLOCK,
            # The variance of R's relative image-mean error: what a bias against R cannot resolve.
            "meanVarianceRel": stats.reference_mean_variance(a, b) / (mean * mean)}


def captures_dir(args, scene):
    """Where a scene's captures go: a scene given as a path captures under its folder's and file's
    names (joining an absolute path would replace the folder; the file name alone would put the
    variants of one scene in one folder)."""
    if not scene.endswith(".gltf"):
        return os.path.join(args.output_dir, "captures", scene)
    folder = os.path.basename(os.path.dirname(os.path.abspath(scene)))
    return os.path.join(args.output_dir, "captures", folder + "." + os.path.splitext(os.path.basename(scene))[0])


def measure_scene(falcor, graphs, scene, configs, reference, args, progress, out, properties, repeats):
    """Warm-up, restart, round-robin measured frames for every configuration, per (mode, seed)
    of `repeats` (this shard's repeats of the scene)."""
    import numpy as np
    path = scene_path(scene)
    pixels = args.size * args.size
    ref_abs = os.path.join(ROOT, reference["path"])
    ref_rgb = read_rgb(falcor, ref_abs)
    reference_mean = float(ref_rgb[np.isfinite(ref_rgb).all(axis=2)].mean())
    captures = captures_dir(args, scene)
    os.makedirs(captures, exist_ok=True)
    tile = max(8, args.size // 4)
    for mode, seed in repeats:
        runners = [Runner(falcor, graphs, path, args.size, c, seed, mode, ref_abs, args.epsilon) for c in configs]
        reference.setdefault("triangles", runners[0].m.scene_triangle_count)
        reference.setdefault("lights", runners[0].m.scene_light_count)
        # The VisCache pass's fallback decides from the triangles and this (scripts/bench/report_fallback.py).
        reference.setdefault("boxCrossings", runners[0].m.scene_box_crossings)
        for r in runners:
            properties.setdefault(r.name, {}).setdefault(mode, r.properties())
        for _ in range(args.warmup):
            for r in runners:
                r.render(pixels)
                progress.step(f"{scene} {mode} s{seed} warm-up {r.name}")
        for r in runners:
            r.restart()
        for frame in range(1, args.frames + 1):
            for r in rotated(runners, frame):
                row = {"scene": scene, "mode": mode, "config": r.name, "visibility": r.visibility,
                       "preset": r.preset, "biasCorrection": r.bias_correction, "seed": seed, "frame": frame}
                row.update(r.render(pixels))
                # ErrorMeasure's mean signed error of the accumulated image, relative to the reference.
                row["biasRel"] = row["biasMean"] / reference_mean
                if row["accumulatedFrames"] != frame:
                    raise RuntimeError(f"{scene} {mode} {r.name}: AccumulatePass holds {row['accumulatedFrames']} frames at "
                                       f"measured frame {frame}; the restart after warm-up did not happen")
                out["frames"].append(row)
                progress.step(f"{scene} {mode} s{seed} frame {frame}/{args.frames}")
        for r in runners:
            files = r.capture(captures, f"{r.name}.{mode}.s{seed}".replace("+", "_"))
            image = [p for p in files if ".AccumulatePass.output." in p and p.endswith(".exr")]
            if len(image) != 1:
                raise RuntimeError(f"{scene} {mode} {r.name}: expected one AccumulatePass.output EXR capture, got {files}")
            # The error of the accumulated image itself (the mean of the measured frames, each
            # weighted alike, as the reference weights them), not ErrorMeasure's bias output:
            # that averages the running means of the accumulated frames, which weights the first
            # frames most and so, in an animated scene, measures another mean than the reference.
            accumulated = read_rgb(falcor, image[0])
            error = accumulated - ref_rgb
            finite = np.isfinite(error).all(axis=2)
            box_rel = stats.relative_mse(stats.box_filter(accumulated, DENOISED_BLOCK),
                                         stats.box_filter(ref_rgb, DENOISED_BLOCK), args.epsilon)
            out["images"].append({"scene": scene, "mode": mode, "config": r.name, "seed": seed,
                                  "frames": args.frames, "exr": os.path.relpath(image[0], ROOT),
                                  "biasRel": float(error[finite].mean() / reference_mean),
                                  # relMSE of the accumulated image after a box filter (floor not removed)
                                  "relMSEBox": box_rel,
                                  "nonFinitePixels": int((~finite).sum())})
            for i, value in enumerate(tile_bias(error, reference_mean, tile)):
                out["tiles"].append({"scene": scene, "mode": mode, "config": r.name, "seed": seed, "tile": i,
                                     "tilePixels": tile, "biasRel": value})
        del runners


def mean_ms(rows, scene, mode, config, seed):
    """Mean frameMs of one seed's measured frames from frame 2 on (frame 1 follows the restart's
    scene load, which rebuilds pipelines) -- report.py's timing rule too."""
    rows = [r for r in rows if r["scene"] == scene and r["mode"] == mode and r["config"] == config and r["seed"] == seed]
    timed = [r["frameMs"] for r in rows if r["frame"] >= 2] or [r["frameMs"] for r in rows]
    return sum(timed) / len(timed)


def equal_time_grid(falcor, graphs, scene, configs, reference, args, progress, out):
    """Full, VisCache and None accumulated for the same time budget: grid_frames frames of Full
    at Full's measured ms/frame; the others get budget / their own ms/frame frames. The first
    ReSTIR mode of --modes only."""
    import numpy as np
    by_name = {c[0]: c for c in configs}
    names = [n for n in ("Full", "VisCache", "None") if n in by_name]
    pixels = args.size * args.size
    mode = args.modes[0]
    ref_abs = os.path.join(ROOT, reference["path"])
    budget = args.grid_frames * mean_ms(out["frames"], scene, mode, "Full", args.first_seed)
    captures = captures_dir(args, scene)
    reference_npy = os.path.join(captures, "grid.reference.npy")
    np.save(reference_npy, read_rgb(falcor, ref_abs))
    for name in names:
        ms = mean_ms(out["frames"], scene, mode, name, args.first_seed)
        # An animated scene's reference is the mean of exactly --frames clock frames: there the
        # grid compares equal frame counts instead.
        frames = args.frames if reference["animated"] else max(1, round(budget / ms))
        r = Runner(falcor, graphs, scene_path(scene), args.size, by_name[name], args.first_seed, mode, ref_abs,
                   args.epsilon)
        for _ in range(args.warmup):
            r.render(pixels)
            progress.step(f"{scene} equal-time {name} warm-up")
        r.restart()
        for i in range(frames):
            row = r.render(pixels)
            progress.step(f"{scene} equal-time {name} {i + 1}/{frames}")
        files = r.capture(captures, f"grid.{name}")
        image = [p for p in files if ".AccumulatePass.output." in p and p.endswith(".exr")]
        if len(image) != 1:
            raise RuntimeError(f"{scene} grid {name}: expected one AccumulatePass.output EXR, got {files}")
        # Plain arrays beside the EXRs, so the plots need numpy only (not the falcor module).
        np.save(os.path.join(captures, f"grid.{name}.npy"), read_rgb(falcor, image[0]))
        out["grid"].append({"scene": scene, "mode": mode, "config": name, "equalTime": not reference["animated"],
                            "budgetMs": budget if not reference["animated"] else frames * ms, "msPerFrame": ms,
                            "frames": frames,
                            "relMSE": row["relMSE"], "exr": os.path.relpath(image[0], ROOT),
                            "image": os.path.relpath(os.path.join(captures, f"grid.{name}.npy"), ROOT),
                            "reference": os.path.relpath(reference_npy, ROOT), "referenceExr": reference["path"]})


SCALING_JOB = "scaling"


def job_list(args, scaling):
    """The units a shard takes, in the order a run of them all renders them: every (scene, mode,
    seed) repeat, then the scaling study. A repeat is not split further: its configurations
    render round-robin, one frame each in turn, so that their ratios pair values measured on one
    machine under one load."""
    seeds = range(args.first_seed, args.first_seed + args.seeds)
    jobs = [(scene, mode, seed) for scene in args.scenes for mode in args.modes for seed in seeds]
    return jobs + ([SCALING_JOB] if scaling else [])


def shard_jobs(jobs, shard):
    """Shard i of n (1-based) takes every n-th job from the i-th: each scene's repeats spread
    over the shards, so shards of a suite with one slow scene take about equally long."""
    index, count = shard
    return jobs[index - 1::count]


def parse_shard(text):
    """"i/n" -> (i, n) with 1 <= i <= n."""
    try:
        index, count = (int(part) for part in text.split("/"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected i/n (e.g. 1/4), got '{text}'")
    if not 1 <= index <= count:
        raise argparse.ArgumentTypeError(f"shard {text}: i must be between 1 and n")
    return index, count


def scene_path(scene):
    """A suite scene name (a hard scene is generated under results/), or a path to a .gltf
    (scaling variants)."""
    if scene.endswith(".gltf"):
        # A path from the working folder, else from the repository (the fallback suite's).
        return scene if os.path.isabs(scene) or os.path.exists(scene) else os.path.join(ROOT, scene)
    if scene in HARD_SCENES:
        return os.path.join(HARD_SCENE_DIR, scene + ".gltf")
    return os.path.join(ROOT, "Scenes", scene + ".gltf")


def generate_hard_scenes(scenes):
    """Writes the hard scenes the run needs unless this generator already wrote them: a stamp
    holds the generator's SHA-256 (the scenes are deterministic, so equal generators give equal
    files, and the references cached by scene hash stay valid)."""
    import hashlib
    wanted = [s for s in scenes if s in HARD_SCENES]
    if not wanted:
        return
    generator = os.path.join(ROOT, "Scenes", "generate_scenes.py")
    with open(generator, "rb") as f:
        digest = hashlib.sha256(f.read()).hexdigest()
    stamp = os.path.join(HARD_SCENE_DIR, "generator.sha256")
    current = os.path.exists(stamp) and open(stamp).read().strip() == digest
    missing = [s for s in wanted if not (current and os.path.exists(scene_path(s)))]
    if missing:
        subprocess.run([sys.executable, generator, *missing, "--output-dir", HARD_SCENE_DIR], check=True,
                       capture_output=True, text=True)
        if not current:
            for s in HARD_SCENES:  # written by another generator: not to be mixed with these
                if s not in missing and os.path.exists(scene_path(s)):
                    os.remove(scene_path(s))
        with open(stamp, "w") as f:
            f.write(digest + "\n")


def generate_fallback_scenes(scenes):
    """Writes the fallback suite's variants the run needs and does not have yet (deterministic:
    an existing file is the file the generator writes)."""
    for folder, scene, option, value in FALLBACK_VARIANTS:
        path = os.path.join(FALLBACK_SCENE_DIR, folder, scene + ".gltf")
        if os.path.relpath(path, ROOT) in scenes and not os.path.exists(path):
            subprocess.run([sys.executable, os.path.join(ROOT, "Scenes", "generate_scenes.py"), scene, option, value,
                            "--output-dir", os.path.dirname(path)], check=True, capture_output=True, text=True)


def generate_variant(kind, value, directory):
    """Scenes/generate_scenes.py's variant, written under the results folder (never Scenes/)."""
    scene, option = {"lights": ("Pillars", "--pillars-lights"), "city_detail": ("City", "--city-detail")}[kind]
    target = os.path.join(directory, f"{scene}.{kind}{value:g}")
    path = os.path.join(target, scene + ".gltf")
    if not os.path.exists(path):
        subprocess.run([sys.executable, os.path.join(ROOT, "Scenes", "generate_scenes.py"), scene, option, f"{value:g}",
                        "--output-dir", target], check=True, capture_output=True, text=True)
    return path


def scaling_study(falcor, graphs, sweeps, args, progress, out):
    """Frame time, rays and cache memory against resolution, lights, triangles; occupancy and
    probe length against table capacity. The configurations of SCALING_CONFIGS are runners
    that exist side by side and render round-robin, one frame each in turn, at every point,
    `repeats` times (restart, warm-up, measured frames): each repeat is one row per
    configuration, so a ratio pairs the configurations of one repeat and carries an interval
    over the repeats. A resize or a scene load keeps a runner's pipelines where it can, so most
    points pay no compile. The capacity sweep has the cache alone (no ratio to pair). The first
    ReSTIR mode of --modes."""
    configs = [c for c in all_configs(graphs) if c[0] in SCALING_CONFIGS]
    variants = os.path.join(args.output_dir, "scenes")

    def measure(runners, sweep, x, size):
        pixels = size * size
        for repeat in range(sweeps["repeats"]):
            for runner in runners:
                runner.restart()
            for _ in range(sweeps["warmup"]):
                for runner in runners:
                    runner.render(pixels)
                    progress.step(f"scaling {sweep} {x:g} {runner.name} warm-up")
            rows = {runner.name: [] for runner in runners}
            for _ in range(sweeps["frames"]):
                for runner in runners:
                    rows[runner.name].append(runner.render(pixels))
                    progress.step(f"scaling {sweep} {x:g} {runner.name} repeat {repeat + 1}")
            for runner in runners:
                out["scaling"].append(scaling_row(runner, sweep, x, size, repeat, rows[runner.name]))

    pillars = scene_path("Pillars")
    runners = [Runner(falcor, graphs, pillars, sweeps["sizes"][0], config, 0, args.modes[0]) for config in configs]
    for size in sweeps["sizes"]:
        for runner in runners:
            runner.m.resize_frame_buffer(size, size)
        measure(runners, "pixels", size * size, size)
    for runner in runners:
        runner.m.resize_frame_buffer(args.size, args.size)
    for kind, values, sweep in (("lights", sweeps["lights"], "lights"), ("city_detail", sweeps["city_detail"], "triangles")):
        for value in values:
            for runner in runners:
                runner.scene_path = generate_variant(kind, value, variants)
            runners[0].restart()  # the swept quantity is known once the scene is loaded
            x = runners[0].m.scene_light_count if sweep == "lights" else runners[0].m.scene_triangle_count
            measure(runners, sweep, x, args.size)
    del runners
    by_name = {c[0]: c for c in all_configs(graphs)}
    for capacity in sweeps["capacities"]:
        runner = Runner(falcor, graphs, pillars, args.size, by_name["VisCache"], 0, args.modes[0],
                        cache={"capacity": capacity})
        measure([runner], "capacity", capacity, args.size)
        del runner


def scaling_row(runner, sweep, x, size, repeat, rows):
    m = runner.m

    def avg(key):
        values = [r[key] for r in rows if r[key] != ""]
        return sum(values) / len(values) if values else ""
    return {"sweep": sweep, "x": x, "repeat": repeat, "mode": runner.mode, "config": runner.name,
            "scene": os.path.relpath(runner.scene_path, ROOT), "width": size, "height": size,
            "triangles": m.scene_triangle_count, "lights": m.scene_light_count, "frames": len(rows),
            "frameMs": avg("frameMs"), "gpuMs.lighting": avg("gpuMs.lighting"),
            "shadowRaysPerPixel": avg("shadowRaysPerPixel"), "vc.tableBytes": rows[-1]["vc.tableBytes"],
            "vc.tableEntries": rows[-1]["vc.tableEntries"], "vc.occupancy": rows[-1]["vc.occupancy"],
            "vc.probeSlotsPerLookup": avg("vc.probeSlotsPerLookup"), "vc.misses": avg("vc.misses"),
            "vc.evictions": avg("vc.evictions"), "vc.lookups": avg("vc.lookups")}


def scaling_frames(sweeps):
    points = (len(sweeps["sizes"]) + len(sweeps["lights"]) + len(sweeps["city_detail"])) * len(SCALING_CONFIGS)
    return (points + len(sweeps["capacities"])) * (sweeps["warmup"] + sweeps["frames"]) * sweeps["repeats"]


def write_csv(path, rows):
    fields = list(dict.fromkeys(k for r in rows for k in r))
    with open(path + ".tmp", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=fields, restval="")
        writer.writeheader()
        writer.writerows(rows)
    os.replace(path + ".tmp", path)


def check_finite(out):
    """A benchmark that measured NaN measured nothing: say where, and fail."""
    for table, rows in out.items():
        for row in rows:
            for key, value in row.items():
                if isinstance(value, float) and not math.isfinite(value):
                    raise RuntimeError(f"{table}: non-finite {key} = {value} in row {row}")


def parse_args(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--suite", choices=sorted(SUITES), default="default",
                        help="settings preset (default: default, the docs/RESULTS.md run)")
    parser.add_argument("--quick", action="store_true", help="same as --suite quick: Pillars, 48x48, 5 configurations, "
                        "6 frames, a tiny scaling study (the harness's own test)")
    parser.add_argument("--scenes", nargs="+", help="scene names in Scenes/")
    parser.add_argument("--modes", nargs="+", help="ReSTIR DI modes, each measured as a round of its own "
                        "(NoResampling, Temporal, Spatial, Spatiotemporal; default Spatiotemporal)")
    parser.add_argument("--configs", nargs="+", help="configuration names (default: all; see --list-configs)")
    parser.add_argument("--list-configs", action="store_true", help="print the configurations and exit")
    parser.add_argument("--size", type=int, help="width = height in pixels")
    parser.add_argument("--frames", type=int, help="measured frames per configuration and seed")
    parser.add_argument("--warmup", type=int, help="frames per configuration before measuring")
    parser.add_argument("--seeds", type=int, help="independent runs (ReSTIRDI and VisCache seeds F..F+S-1)")
    parser.add_argument("--first-seed", type=int, default=0,
                        help="F, the first seed (default 0): a replication with new seeds is independent of a run "
                             "with the old ones")
    parser.add_argument("--ref-spp", type=int, help="reference light samples per pixel")
    parser.add_argument("--grid-frames", type=int, help="Full's frames in the equal-time image grid (0: no grid)")
    parser.add_argument("--epsilon", type=float, default=0.01, help="relMSE epsilon (default 0.01)")
    parser.add_argument("--no-scaling", action="store_true", help="skip the scaling study")
    parser.add_argument("--output-dir", help="default results/bench (--suite modes256: results/bench-modes256)")
    parser.add_argument("--shard", type=parse_shard, metavar="I/N",
                        help="run only shard I of N of the run's (scene, mode, seed) repeats and its scaling "
                             "study (scripts/bench/merge.py joins the shards' output folders into one run)")
    parser.add_argument("--references-dir", default=make_references.DEFAULT_OUTPUT,
                        help="reference cache (default results/references, shared with make_references.py)")
    args = parser.parse_args(argv)
    if args.quick:
        args.suite = "quick"
    for key, value in SUITES[args.suite].items():
        if getattr(args, key, None) is None:
            setattr(args, key, value)
    if args.no_scaling:
        args.scaling = None
    for key in ("size", "frames", "warmup", "seeds", "ref_spp"):
        if getattr(args, key) < 1:
            parser.error(f"--{key.replace('_', '-')} must be at least 1, got {getattr(args, key)}")
    if args.grid_frames < 0:
        parser.error(f"--grid-frames must be at least 0 (0: no image grid), got {args.grid_frames}")
    if args.first_seed < 0:
        parser.error(f"--first-seed must be at least 0, got {args.first_seed}")
    if len(set(args.modes)) != len(args.modes):
        parser.error(f"--modes: a mode named twice in {' '.join(args.modes)}")
    for scene in args.scenes:
        if scene not in HARD_SCENES and scene not in FALLBACK_SCENES and not os.path.exists(scene_path(scene)):
            parser.error(f"--scenes: no scene '{scene}' (expected a name of Scenes/*.gltf or a hard scene: "
                         f"{', '.join(HARD_SCENES)})")
    args.output_dir = os.path.abspath(args.output_dir)
    return parser, args


def main(argv):
    parser, args = parse_args(argv)
    graphs = load_graph_script()
    known = all_configs(graphs, args.suite)
    if args.list_configs:
        for name, visibility, preset, bias_correction, *overrides in known:
            print(f"{name:<24} visibility {visibility:<9} preset {preset:<20} biasCorrection {bias_correction}"
                  + (f" properties {overrides[0]}" if overrides else ""))
        return
    if args.configs:
        unknown = [c for c in args.configs if c not in {k[0] for k in known}]
        if unknown:
            parser.error(f"--configs: unknown configuration '{unknown[0]}'; known: {', '.join(k[0] for k in known)}")
    configs = [c for c in known if args.configs is None or c[0] in args.configs]
    if "Full" not in [c[0] for c in configs]:
        parser.error("--configs must include Full (every ratio is against it)")
    unknown = [m for m in args.modes if m not in graphs.RESTIR_MODES]
    if unknown:
        parser.error(f"--modes: unknown ReSTIR mode '{unknown[0]}'; expected one of {', '.join(graphs.RESTIR_MODES)}")

    import falcor
    start = time.monotonic()
    generate_hard_scenes(args.scenes)
    generate_fallback_scenes(args.scenes)
    started = time.strftime("%Y-%m-%dT%H:%M:%S%z")
    load_before = load_average()
    git = git_info()  # recorded before rendering: the tree may move on while a long run goes
    sweeps = SCALING.get(args.scaling) if args.scaling else None
    jobs = job_list(args, sweeps)
    mine = shard_jobs(jobs, args.shard) if args.shard else jobs
    my_repeats = [job for job in mine if job != SCALING_JOB]
    scenes = [scene for scene in args.scenes if any(job[0] == scene for job in my_repeats)]
    # The grid pairs with the first seed's ms of the first mode: it goes with that repeat.
    grid_scenes = [scene for scene in scenes if args.grid_frames and (scene, args.modes[0], args.first_seed) in mine]
    # The equal-time frame counts come from the measured ms: guess high (the bar ends at 100 % anyway).
    progress = Progress(len(my_repeats) * len(configs) * (args.warmup + args.frames)
                        + len(grid_scenes) * 3 * (args.warmup + 2 * args.grid_frames)
                        + (scaling_frames(sweeps) if SCALING_JOB in mine else 0))
    out = {"frames": [], "tiles": [], "images": [], "grid": [], "scaling": []}
    references, phase_seconds, properties = {}, {}, {}
    for scene in scenes:
        references[scene] = reference_for(scene, scene_path(scene), args.size, args, progress)
    phase_seconds["references"] = round(time.monotonic() - start, 1)
    progress.restart_clock()
    for scene in scenes:
        t = time.monotonic()
        repeats = [(mode, seed) for job_scene, mode, seed in my_repeats if job_scene == scene]
        measure_scene(falcor, graphs, scene, configs, references[scene], args, progress, out, properties, repeats)
        if scene in grid_scenes:
            equal_time_grid(falcor, graphs, scene, configs, references[scene], args, progress, out)
        phase_seconds[scene] = round(time.monotonic() - t, 1)
    if SCALING_JOB in mine:
        t = time.monotonic()
        scaling_study(falcor, graphs, sweeps, args, progress, out)
        phase_seconds["scaling"] = round(time.monotonic() - t, 1)
    progress.finish()
    device = falcor.device()
    if device.validation_enabled and device.validation_message_count:
        raise RuntimeError(f"{device.validation_message_count} Vulkan validation messages, the first: "
                           f"{device.validation_messages[0]}")
    check_finite(out)
    seconds = time.monotonic() - start

    command = "PYTHONPATH=build/release/bin /usr/bin/python3 scripts/bench/run.py " + " ".join(argv)
    meta = {
        "command": command.strip(), "started": started, "seconds": round(seconds, 1), "phaseSeconds": phase_seconds,
        "loadAverage": {"before": load_before, "after": load_average()},
        "machine": machine_info(falcor.device().name), "git": git,
        "settings": {"suite": args.suite, "scenes": args.scenes, "modes": args.modes, "width": args.size, "height": args.size,
                     "frames": args.frames, "warmup": args.warmup, "seeds": args.seeds, "firstSeed": args.first_seed,
                     "epsilon": args.epsilon,
                     "refSpp": args.ref_spp, "gridFrames": args.grid_frames, "referenceSeed": REFERENCE_SEED,
                     "halfReferences": True,
                     "animatedScenes": sorted(ANIMATED_SCENES & set(args.scenes)),
                     "configs": [{"name": n, "visibility": v, "preset": p, "biasCorrection": b,
                                  "properties": {**graphs.PRESETS.get(p, graphs.RESTIR_PRESETS.get(p, {})),
                                                 **(o[0] if o else {})},
                                  "effectiveProperties": properties.get(n, {})}
                                 for n, v, p, b, *o in configs],
                     "scaling": sweeps},
        "references": references,
    }
    if args.shard:
        meta["shard"] = {"index": args.shard[0], "count": args.shard[1], "jobs": [list(j) if j != SCALING_JOB else j
                                                                                   for j in mine]}
    write_run(args.output_dir, meta, out)


def write_run(output_dir, meta, out):
    """The CSV files of `out`'s tables and run.json (meta, the CSV paths and every row) in
    output_dir: what a run writes, and what scripts/bench/merge.py writes for its shards."""
    os.makedirs(output_dir, exist_ok=True)
    csvs = {}
    for table, rows in out.items():
        if rows:
            csvs[table] = os.path.join(output_dir, table + ".csv")
            write_csv(csvs[table], rows)
    meta = {**meta, "csv": {table: os.path.relpath(path, ROOT) for table, path in csvs.items()}, **out}
    json_path = os.path.join(output_dir, "run.json")
    with open(json_path + ".tmp", "w") as f:
        json.dump(meta, f, indent=1)
        f.write("\n")
    os.replace(json_path + ".tmp", json_path)
    print(f"{sum(len(r) for r in out.values())} rows -> {', '.join(os.path.relpath(p, ROOT) for p in csvs.values())}, "
          f"{os.path.relpath(json_path, ROOT)} ({meta['seconds']:.1f} s)")


def run_main(main_function):
    """A benchmark script's entry point: main(argv), with the falcor module's absence and every
    expected failure turned into one `error:` line and a non-zero exit."""
    try:
        from falcor import FalcorError
    except ImportError as e:
        sys.exit(f"error: cannot import the falcor module ({e}); set PYTHONPATH=<build>/bin")
    try:
        main_function(sys.argv[1:])
    except (OSError, ValueError, RuntimeError, subprocess.CalledProcessError, FalcorError) as e:
        print(file=sys.stderr)
        sys.exit(f"error: {e}")


if __name__ == "__main__":
    run_main(main)
