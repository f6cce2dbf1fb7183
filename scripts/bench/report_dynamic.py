#!/usr/bin/python3
"""Markdown for the debug views and the Orbit recovery measurement, from the JSON that
scripts/bench/debug_views.py and scripts/bench/orbit_recovery.py write:

    /usr/bin/python3 scripts/bench/report_dynamic.py            # prints the sections
    /usr/bin/python3 scripts/bench/report_dynamic.py --root DIR # another checkout or results tree

As a module: markdown_sections(root) -> str, the "## Debug views" and "## Dynamic scene: Orbit
recovery" sections (it writes no file; docs/RESULTS.md's generator includes the text). A result
that is missing gives a section that names the command producing it.
"""
import argparse
import json
import os

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
DEBUG_JSON = os.path.join("results", "debug_views.json")
ORBIT_JSON = os.path.join("results", "orbit_recovery.json")
DEBUG_COMMAND = "PYTHONPATH=build/release/bin /usr/bin/python3 scripts/bench/debug_views.py"
ORBIT_COMMAND = "PYTHONPATH=build/release/bin /usr/bin/python3 scripts/bench/orbit_recovery.py"

# View -> caption (what a reader sees in it); the order is the order of the figure grid.
DEBUG_CAPTIONS = {
    "frame": "the rendered frame (tone mapped, accumulated)",
    "shadow_tests": "final shadow tests per pixel per frame (traced channel, mean over the frames). Pixels "
                    "answered by one entry share its trace rate, so cells show as patches where few lights "
                    "matter (Blinds' walls); under Pillars' 384 lights every pixel mixes many entries and the "
                    "map shows where visibility is uncertain (penumbrae between the pillars)",
    "expected_shadow_tests": "the same in expectation: the trace probability p averaged over the frames",
    "shadow_rays_total": "all shadow rays per pixel per frame (candidate visibility, reuse and final)",
    "miss": "fraction of the frames in which the pixel found no trusted entry (a miss traces)",
    "level": "the level of detail that answered the final visibility query (last frame; red: miss)",
    "mu": "the cached visibility µ of that entry (last frame)",
    "p": "the trace probability p = clamp(µ(1−µ)/varThreshold, pFloor, 1) (last frame)",
}


def load(root, relative):
    path = os.path.join(root, relative)
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)


def fmt(value, digits=3):
    return "–" if value is None else f"{value:.{digits}f}"


def frames(value):
    return "not within the hold" if value is None else str(value)


def image_link(root, relative, alt):
    """Markdown image relative to docs/ (where RESULTS.md lives), or a note that it is missing;
    `relative` is relative to `root`, the folder holding results/ (the scripts write it so)."""
    path = os.path.join(root, relative)
    if not os.path.exists(path):
        return f"({alt}: `{relative}` is missing)"
    return f"![{alt}]({os.path.relpath(path, os.path.join(root, 'docs'))})"


def debug_section(data, root):
    out = ["## Debug views", ""]
    if data is None:
        return out + [f"Not measured yet: `{DEBUG_COMMAND}` writes `{DEBUG_JSON}` and the images under "
                      "`docs/images/debug/`.", ""]
    scenes = data["scenes"]
    first = next(iter(scenes.values()))
    out += [f"The default graph (`{data['graph']}`, preset `{data['preset']}`) with ReSTIRDI's `visCacheDebug` and "
            f"`shadowRays` outputs, {first['width']}×{first['height']}, {first['warmup']} warm-up frames, then "
            f"{first['frames']} captured frames. Grey: no final visibility evaluation (sky, or no light sample "
            "with a contribution). The traced channel summed over the image equals ReSTIRDI's `shadowRays.final` "
            "in every captured frame (the script checks it).", "",
            f"Reproduce: `{data['command']}` (commit `{data['git']['commit'][:12]}`, {data['seconds']} s on "
            f"{data['machine']['cpu']}).", ""]
    levels = max(s["levels"] for s in scenes.values())
    level_names = ["miss"] + [f"level{i}" for i in range(levels)]
    out += ["| scene | final rays/px/frame | all shadow rays/px/frame | traced per final evaluation | mean p | "
            "miss fraction | " + " | ".join("miss" if n == "miss" else "L" + n[5:] for n in level_names) + " |",
            "|---|---:|---:|---:|---:|---:|" + "---:|" * len(level_names)]
    for scene, s in scenes.items():
        hist = " | ".join(f"{100 * s['levelHistogram'].get(n, 0.0):.1f} %" for n in level_names)
        out.append(f"| {scene} | {s['meanTracedFinalPerPixel']:.4f} | {s['meanShadowRaysPerPixel']:.4f} | "
                   f"{fmt(s['tracedPerEvaluation'], 4)} | {fmt(s['meanP'], 4)} | "
                   f"{100 * (s['missFraction'] or 0.0):.2f} % | {hist} |")
    out += ["", "Level columns: share of the final evaluations answered at each level of detail (L0 coarsest).", ""]
    for scene, s in scenes.items():
        views = [v for v in DEBUG_CAPTIONS if v in s["images"]]
        out += [f"### {scene}", ""]
        # Four images a row: a grid a reader can compare side by side with the rendered frame.
        for row in range(0, len(views), 4):
            chunk = views[row:row + 4]
            out.append("| " + " | ".join(image_link(root, s["images"][v], f"{scene} {v}") for v in chunk) + " |")
            if row == 0:
                out.append("|" + "---|" * len(chunk))
        out += [""] + [f"- `{os.path.basename(s['images'][v])}`: {DEBUG_CAPTIONS[v]}" for v in views] + [""]
    return out


def orbit_section(data, root):
    out = ["## Dynamic scene: Orbit recovery", ""]
    if data is None:
        return out + [f"Not measured yet: `{ORBIT_COMMAND}` writes `{ORBIT_JSON}`, `results/orbit_recovery.csv` "
                      "and `docs/images/debug/orbit_recovery.png`.", ""]
    st = data["settings"]
    out += [f"Protocol: `{data['sceneSource']}` without its `{data['removedAnimation']}` animation (so only the "
            f"occluders move), {st['size']}×{st['size']}. Two poses, t0 = {st['t0']:g} s and t1 = {st['t1']:g} s "
            "(the plate a quarter turn further, the block on its next spot). Two trials per configuration, t0 → t1 "
            f"and t1 → t0, each from a fresh scene load: the clock is paused on the first pose for {st['fill']} "
            f"frames, then jumps to the other and is held there for {st['hold']} frames. References: "
            f"`scripts/make_references.py --time` ({st['ref_spp']} spp per pose). Configurations:", ""]
    for c in data["configs"]:
        setup = data["setups"][c["setup"]]
        extra = f", VisCache preset `{c['preset']}` {c['visCacheProperties']}" if c["visibility"] == "VisCache" else ""
        out.append(f"- `{c['name']}`: ReSTIR DI {setup['mode']}, candidateVisibility "
                   f"{str(setup['candidateVisibility']).lower()}, final visibility {c['visibility']}"
                   f"{', cacheSelection' if c['visibility'] == 'VisCache' else ''}{extra}")
    out += ["", f"Definitions. Steady state of a metric on a pose: its mean over the last {st['window']} fill frames "
            "of the trial that fills that pose (static scene, cache settled). Recovery curve: the metric at frame k "
            "after the move (k = 0: the first frame of the new pose) over the steady state of that pose, mean of "
            f"the two trials; relMSE (single frame, against the reference of the pose on screen) as the trailing "
            f"mean of {st['smooth']} frames, since single frames of the cache estimator are heavy-tailed. "
            f"Recovered at the first k from which {st['consecutive']} frames in a row lie within 1 ± "
            f"{st['tolerance']:.0%} (widened to {st['noise_sigmas']:g} standard deviations of a curve point in "
            "steady state where that is noisier: the band column), with no later run of that many outside. "
            "Settled: the same rule around the curve's mean over the last "
            f"{st['window']} frames of the hold, where the metric levels off above or below the static steady "
            "state.", "",
            "| configuration | metric | steady t0 | steady t1 | frame 0 | peak (frame) | end of hold | band ± | "
            "frames to recover | frames to settle |",
            "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for name, entry in data["summary"].items():
        for metric in ["tracedRate", "relMSE"]:
            e = entry[metric]
            if metric == "tracedRate" and "VisCache" not in name:
                continue  # Full: 1 by definition
            out.append(f"| {name} | {metric} | {e['steady']['t0']:.4f} | {e['steady']['t1']:.4f} | "
                       f"{e['firstFrame']:.2f}× | {e['peak']:.2f}× ({e['peakFrame']}) | {e['endOfHold']:.2f}× | "
                       f"{e['band']:.2f} | {frames(e['framesToRecover'])} | {frames(e['framesToSettle'])} |")
    out += ["", "Final-visibility rays per pixel (mean over the hold after the move, ReSTIRDI `shadowRays.final`):",
            ""]
    for name, entry in data["summary"].items():
        e = entry["finalRaysPerPixel"]
        out.append(f"- `{name}`: {e['holdMean']:.4f} (static: {e['steady']['t0']:.4f} at t0, "
                   f"{e['steady']['t1']:.4f} at t1)")
    if data.get("figure"):
        out += ["", image_link(root, data["figure"], "Orbit recovery curves")]
    out += ["", f"Unbiasedness right after the move: the first {st['bias_frames']} frames after the move of both "
            "trials (NoResampling: frames independent given the cache) against the reference of their pose; the "
            "standard error is the frame-to-frame spread of the image mean (the reference's own noise is not in "
            "it; the difference to Full cancels it).", "",
            "| configuration | frames | image-mean bias | ± SE | z | relative | minus Full (z) | pixels within "
            f"{st['bias_sigma']:g} SE |",
            "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for name, b in data["bias"].items():
        minus = b.get("minusFull")
        minus_text = f"{minus['imageBias']:+.6f} ({minus['imageZ']:+.2f})" if minus else "–"
        out.append(f"| {name} | {b['frames']} | {b['imageBias']:+.6f} | {b['imageStdErr']:.6f} | {b['imageZ']:+.2f} | "
                   f"{100 * b['relativeBias']:+.3f} % | {minus_text} | {100 * b['pixelsWithinSigma']:.2f} % |")
    out += ["", f"Reproduce: `{data['command']}` (commit `{data['git']['commit'][:12]}`, {data['seconds']} s on "
            f"{data['machine']['cpu']}); per-frame rows in `{data['csv']}`.", ""]
    return out


def markdown_sections(root: str) -> str:
    """The two sections as Markdown, from <root>/results/*.json; image links are relative to docs/."""
    lines = debug_section(load(root, DEBUG_JSON), root) + orbit_section(load(root, ORBIT_JSON), root)
    return "\n".join(lines).rstrip() + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--root", default=ROOT, help="the checkout whose results/ is read (default: this one)")
    args = parser.parse_args()
    print(markdown_sections(args.root), end="")


if __name__ == "__main__":
    main()
