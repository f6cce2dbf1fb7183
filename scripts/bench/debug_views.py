#!/usr/bin/python3
"""VisCache debug views (not a test): where the cache spends shadow rays, which level of detail
answers, what it predicts, how often it is missing, as labelled images a person can look at.

    PYTHONPATH=build/release/bin /usr/bin/python3 scripts/bench/debug_views.py                # Pillars + Blinds, 256x256
    PYTHONPATH=build/release/bin /usr/bin/python3 scripts/bench/debug_views.py --scenes Blinds --size 128

Method. Each scene renders the default graph (scripts/graphs/ReSTIRDI_VisCache.py: Spatiotemporal
ReSTIR DI, VisCache final visibility, cacheSelection) with ReSTIRDI's optional debug outputs
marked: visCacheDebug (per pixel, the final visibility evaluation: cache level used + 1, 0 for a
miss; µ; p; traced 1/0) and shadowRays (rays the pixel traced this frame, all stages). After
--warmup frames (lavapipe compiles pipelines at its first dispatch, and the cache fills) the
next --frames frames are captured and averaged:

- shadow tests: the traced channel averaged over the frames, final-visibility rays per pixel per
  frame; expected shadow tests: the p channel averaged the same way (its expectation, with far
  less noise). The trace probability is one function of a cache entry, so cells show as patches;
- all shadow rays: the shadowRays channel averaged (candidate visibility + reuse + final);
- cache misses: the fraction of the frames in which the pixel's final evaluation found no
  trusted entry (and so traced);
- level, µ and p: the last captured frame (a mean over frames would blend the entries of
  different lights); the rendered frame: ToneMapper.dst of the accumulated frames.

Pixels without a final evaluation (background, or no light sample with a contribution; in the
averaged views: in none of the frames) are grey.
The sum of the traced channel must equal ReSTIRDI's shadowRays.final statistic in every frame,
or the script stops: the pictures show what was counted.

Writes docs/images/debug/<scene>_<view>.png (views: frame, shadow_tests, expected_shadow_tests,
shadow_rays_total, miss, level, mu, p) and results/debug_views.json (per scene: mean final and total rays per pixel, the
level histogram of the final evaluations, miss fraction, mean p, the VisCache statistics).
scripts/bench/report_dynamic.py turns the JSON into Markdown.
"""
import argparse
import json
import os
import sys
import tempfile
import time

import numpy

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "scripts", "bench"))
from run import git_info, load_graph_script, machine_info  # noqa: E402

DEBUG_OUTPUTS = ["ReSTIRDI.visCacheDebug", "ReSTIRDI.shadowRays"]
FRAME_OUTPUT = "ToneMapper.dst"
VIEWS = ["frame", "shadow_tests", "expected_shadow_tests", "shadow_rays_total", "miss", "level", "mu", "p"]
VISCACHE_STATS = ["lookups", "traced", "skipped", "misses", "inserts", "evictions"]


def default_graph(preset):
    """The default render graph (scripts/graphs/ReSTIRDI_VisCache.py) with the debug outputs marked."""
    g = load_graph_script().render_graph_ReSTIRDI_VisCache(preset, cache={"statistics": True, "fallback": False})
    for output in DEBUG_OUTPUTS:
        g.mark_output(output)
    return g


def read_rgba(falcor, path):
    width, height, texels = falcor.read_exr(path)
    return numpy.frombuffer(texels, dtype=numpy.float32).reshape(height, width, 4).copy()


def capture_outputs(falcor, m, directory, wanted):
    """Captures the last frame; returns {output: RGBA array} for `wanted` and removes the files."""
    images = {}
    for path in m.frame_capture.capture():
        output = next((o for o in wanted if f".{o}." in os.path.basename(path)), None)
        if output and path.endswith(".exr"):
            images[output] = read_rgba(falcor, path)
        os.remove(path)
    missing = [o for o in wanted if o not in images]
    if missing:
        raise RuntimeError(f"capture in {directory} wrote no EXR for {', '.join(missing)}")
    return images


def render_scene(falcor, m, scene, args, capture_dir):
    """Renders warm-up and measured frames; returns the per-pixel views and the summary."""
    m.load_scene(os.path.join(ROOT, "Scenes", scene + ".gltf"))
    m.add_graph(default_graph(args.preset))
    for _ in range(args.warmup):
        m.render_frame()
    m.frame_capture.output_dir = capture_dir
    m.frame_capture.base_filename = scene
    levels = int(m.active_graph.get_pass("VisCache").properties["levels"])
    height = width = args.size
    traced_sum = numpy.zeros((height, width))
    p_map_sum = numpy.zeros((height, width))
    rays_sum = numpy.zeros((height, width))
    miss_sum = numpy.zeros((height, width))
    evaluated_sum = numpy.zeros((height, width))
    histogram = numpy.zeros(levels + 1)  # [miss, level 0, level 1, ...] over final evaluations
    p_sum, stats_sum = 0.0, {k: 0.0 for k in VISCACHE_STATS}
    restir_sum = {k: 0.0 for k in ["shadowRays", "shadowRays.candidates", "shadowRays.temporal",
                                   "shadowRays.spatial", "shadowRays.final"]}
    wanted = DEBUG_OUTPUTS + [FRAME_OUTPUT]
    for frame in range(args.frames):
        m.render_frame()
        images = capture_outputs(falcor, m, capture_dir, wanted)
        debug = images["ReSTIRDI.visCacheDebug"]
        level_plus_one, mu, p, traced = (debug[..., c] for c in range(4))
        restir = m.stats["passes"]["ReSTIRDI"]
        if int(traced.sum()) != int(restir["shadowRays.final"]):
            raise RuntimeError(f"{scene}: the visCacheDebug traced channel sums to {int(traced.sum())} rays but "
                               f"ReSTIRDI counted shadowRays.final = {int(restir['shadowRays.final'])}")
        # p > 0 for every final evaluation (p >= pMin); the channel is 0 where there was none.
        evaluated = p > 0
        miss = evaluated & (level_plus_one == 0)
        traced_sum += traced
        p_map_sum += numpy.where(evaluated, p, 0.0)
        rays_sum += images["ReSTIRDI.shadowRays"][..., 0]
        miss_sum += miss
        evaluated_sum += evaluated
        histogram += numpy.bincount(level_plus_one[evaluated].astype(int), minlength=levels + 1)[:levels + 1]
        p_sum += float(p[evaluated].sum())
        vc = m.stats["passes"]["VisCache"]
        for k in stats_sum:
            stats_sum[k] += vc[k]
        for k in restir_sum:
            restir_sum[k] += restir[k]
    n = args.frames
    pixels = width * height
    evaluations = float(evaluated_sum.sum())
    never_evaluated = evaluated_sum == 0
    views = {
        "frame": images[FRAME_OUTPUT][..., :3],
        "shadow_tests": numpy.where(never_evaluated, numpy.nan, traced_sum / n),
        "expected_shadow_tests": numpy.where(never_evaluated, numpy.nan, p_map_sum / n),
        # Candidate and reuse rays also leave surfaces without a final evaluation; only pixels
        # without either (the sky) are grey.
        "shadow_rays_total": numpy.where(never_evaluated & (rays_sum == 0), numpy.nan, rays_sum / n),
        "miss": numpy.where(evaluated_sum > 0, miss_sum / numpy.maximum(evaluated_sum, 1), numpy.nan),
        "level": numpy.where(evaluated, level_plus_one - 1, numpy.nan),  # -1 = miss
        "mu": numpy.where(evaluated, mu, numpy.nan),
        "p": numpy.where(evaluated, p, numpy.nan),
    }
    summary = {
        "frames": n, "warmup": args.warmup, "width": width, "height": height, "levels": levels,
        "meanTracedFinalPerPixel": float(traced_sum.sum()) / (n * pixels),
        "meanShadowRaysPerPixel": float(rays_sum.sum()) / (n * pixels),
        "evaluatedPixelFraction": evaluations / (n * pixels),
        "tracedPerEvaluation": float(traced_sum.sum()) / evaluations if evaluations else None,
        "missFraction": float(histogram[0]) / evaluations if evaluations else None,
        "meanP": p_sum / evaluations if evaluations else None,
        "levelHistogram": {("miss" if i == 0 else f"level{i - 1}"): float(c) / evaluations if evaluations else 0.0
                           for i, c in enumerate(histogram)},
        "restirPerPixel": {k: v / (n * pixels) for k, v in restir_sum.items()},
        "visCachePerFrame": {k: v / n for k, v in stats_sum.items()},
        "tableBytes": m.stats["passes"]["VisCache"]["tableBytes"],
    }
    m.remove_graph(m.active_graph.name)
    return views, summary


def plot_views(scene, views, summary, args, image_dir):
    """One PNG per view: the image at its pixel grid, a colour bar with units, a title."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import BoundaryNorm, ListedColormap

    levels = summary["levels"]
    n = summary["frames"]
    grey = "0.55"
    viridis = plt.get_cmap("viridis").copy()
    viridis.set_bad(grey)
    heat = plt.get_cmap("inferno").copy()
    heat.set_bad(grey)
    level_colors = ["#d62728"] + [plt.get_cmap("Blues")(0.35 + 0.6 * i / max(1, levels - 1)) for i in range(levels)]
    level_cmap = ListedColormap(level_colors)
    level_cmap.set_bad(grey)
    # The shadow-test maps share one scale, set by the data (Pillars traces a few percent, Blinds
    # most of the time): the 99.5th percentile rounded up to 0.05, so the cells keep their contrast.
    tests_max = float(numpy.nanpercentile(numpy.concatenate([views["shadow_tests"].ravel(),
                                                              views["expected_shadow_tests"].ravel()]), 99.5))
    tests_max = min(1.0, max(0.05, numpy.ceil(tests_max * 20.0) / 20.0))
    specs = {
        "frame": ("rendered frame (tone mapped, accumulated over all frames)", None, None, None, None),
        "shadow_tests": (f"final shadow tests per pixel per frame (mean of {n} frames)", heat, 0.0,
                         tests_max, "traced final-visibility rays / pixel / frame"),
        "expected_shadow_tests": (f"expected final shadow tests per pixel per frame (mean p of {n} frames)", heat,
                                  0.0, tests_max, "mean trace probability p (0 without an evaluation)"),
        "shadow_rays_total": (f"all shadow rays per pixel per frame (mean of {n} frames)", heat, 0.0,
                              max(1.0, float(numpy.nanmax(views["shadow_rays_total"]))),
                              "shadow rays / pixel / frame (candidate + reuse + final)"),
        "miss": (f"cache misses: fraction of {n} frames", heat, 0.0, 1.0,
                 "final evaluations with no trusted entry (traced)"),
        "level": ("cache level used (last frame)", level_cmap, None, None, "level (0 = coarsest)"),
        "mu": ("cached visibility µ (last frame)", viridis, 0.0, 1.0, "µ = visible / total of the entry"),
        "p": ("trace probability p (last frame)", viridis, 0.0, 1.0, "p = clamp(µ(1-µ)/varThreshold, pFloor, 1)"),
    }
    paths = {}
    for view in VIEWS:
        title, cmap, vmin, vmax, unit = specs[view]
        fig, ax = plt.subplots(figsize=(5.6, 4.6), constrained_layout=True)
        data = views[view]
        if view == "frame":
            ax.imshow(numpy.clip(data, 0.0, 1.0), interpolation="nearest")
        elif view == "level":
            norm = BoundaryNorm(numpy.arange(-1.5, levels), level_cmap.N)
            im = ax.imshow(numpy.ma.masked_invalid(data), cmap=level_cmap, norm=norm, interpolation="nearest")
            bar = fig.colorbar(im, ax=ax, ticks=numpy.arange(-1, levels), shrink=0.9)
            bar.ax.set_yticklabels(["miss"] + [f"L{i}" for i in range(levels)])
            bar.set_label(unit)
        else:
            im = ax.imshow(numpy.ma.masked_invalid(data), cmap=cmap, vmin=vmin, vmax=vmax, interpolation="nearest")
            fig.colorbar(im, ax=ax, shrink=0.9).set_label(unit)
        ax.set_title(f"{scene}: {title}", fontsize=9)
        ax.set_xlabel("x (pixels)" if view == "frame" else "x (pixels); grey: no final evaluation")
        ax.set_ylabel("y (pixels)")
        path = os.path.join(image_dir, f"{scene.lower()}_{view}.png")
        fig.savefig(path, dpi=100)
        plt.close(fig)
        # Relative to the folder that holds results/ (the repository for the committed run), which
        # is where report_dynamic.py resolves them, wherever the checkout or the output lies.
        paths[view] = os.path.relpath(path, results_root(args.output))
    return paths


def results_root(output):
    """The folder that holds results/<output>.json: the root report_dynamic.py reads."""
    return os.path.dirname(os.path.dirname(os.path.abspath(output)))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--scenes", nargs="+", default=["Pillars", "Blinds"], help="scene names in Scenes/")
    parser.add_argument("--size", type=int, default=256, help="width = height in pixels (default 256)")
    parser.add_argument("--warmup", type=int, default=16, help="frames before the captures (default 16)")
    parser.add_argument("--frames", type=int, default=32, help="captured frames averaged (default 32)")
    parser.add_argument("--preset", default="default", help="VisCache preset of ReSTIRDI_VisCache.py (default: none)")
    parser.add_argument("--image-dir", default=os.path.join(ROOT, "docs", "images", "debug"))
    parser.add_argument("--output", default=os.path.join(ROOT, "results", "debug_views.json"))
    args = parser.parse_args()
    if args.size < 1 or args.warmup < 1 or args.frames < 1:
        parser.error("--size, --warmup and --frames must be at least 1")
    for scene in args.scenes:
        if not os.path.exists(os.path.join(ROOT, "Scenes", scene + ".gltf")):
            parser.error(f"--scenes: no Scenes/{scene}.gltf")

    import falcor
    start = time.monotonic()
    git = git_info()
    os.makedirs(args.image_dir, exist_ok=True)
    m = falcor.Mogwai(width=args.size, height=args.size)
    result = {"scenes": {}}
    os.makedirs(os.path.dirname(os.path.abspath(args.output)), exist_ok=True)
    with tempfile.TemporaryDirectory() as capture_dir:
        for scene in args.scenes:
            t = time.monotonic()
            views, summary = render_scene(falcor, m, scene, args, capture_dir)
            summary["images"] = plot_views(scene, views, summary, args, args.image_dir)
            summary["seconds"] = round(time.monotonic() - t, 1)
            result["scenes"][scene] = summary
            hist = ", ".join(f"{k} {v:.1%}" for k, v in summary["levelHistogram"].items())
            print(f"{scene}: final rays/px/frame {summary['meanTracedFinalPerPixel']:.4f}, all shadow rays/px/frame "
                  f"{summary['meanShadowRaysPerPixel']:.4f}, traced per final evaluation "
                  f"{summary['tracedPerEvaluation']:.4f}, miss fraction {summary['missFraction']:.2%}, mean p "
                  f"{summary['meanP']:.4f}; levels: {hist} ({summary['seconds']} s)", flush=True)
    command = "PYTHONPATH=build/release/bin /usr/bin/python3 scripts/bench/" + " ".join(
        [os.path.basename(sys.argv[0])] + sys.argv[1:])
    result.update({"command": command, "seconds": round(time.monotonic() - start, 1), "git": git,
                   "machine": machine_info(m.device.name), "preset": args.preset,
                   "graph": "scripts/graphs/ReSTIRDI_VisCache.py"})
    with open(args.output + ".tmp", "w") as f:
        json.dump(result, f, indent=1)
        f.write("\n")
    os.replace(args.output + ".tmp", args.output)
    print(f"-> {os.path.relpath(args.output, ROOT)}, {len(args.scenes) * len(VIEWS)} images in "
          f"{os.path.relpath(args.image_dir, ROOT)} ({result['seconds']} s)")


if __name__ == "__main__":
    try:
        main()
    except (OSError, ValueError, RuntimeError, KeyError) as e:
        sys.exit(f"error: {e}")
