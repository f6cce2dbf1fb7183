#!/usr/bin/python3
"""Orbit recovery (not a test): how many frames the visibility cache needs, after the occluders
move, until its traced-ray rate and the image error are back at their steady state; and whether
the image right after the move stays unbiased.

    PYTHONPATH=build/release/bin /usr/bin/python3 scripts/bench/orbit_recovery.py            # 128x128
    PYTHONPATH=build/release/bin /usr/bin/python3 scripts/bench/orbit_recovery.py --size 64 --fill 24 --hold 32

Protocol. Scenes/Orbit.gltf with its camera flight removed (a copy written next to the results,
so only the occluders move and the cache keys of the view stay the same; the plate and the
hopping block keep their animations). Two poses: the scene at --t0 and at --t1 (defaults 0.5 s
and 1.5 s: the plate a quarter turn further round its pivot, the block on its next spot). Two
trials per configuration, t0 -> t1 and t1 -> t0, each from a fresh scene load (empty cache, no
ReSTIR history): the clock is paused on the first pose for --fill frames, so the cache fills and
settles, then jumps to the other pose and is held there for --hold frames: every occluder moves
within one frame, the worst case for stale predictions. Per frame we record the final-visibility
rays (ReSTIRDI shadowRays.final), VisCache's traced-ray rate traced / (traced + skipped) and the
single-frame relMSE of ReSTIRDI.color against a converged reference of the pose on screen
(scripts/make_references.py with the clock held), for VisCache and for Full visibility at the
same frames. Two ReSTIR DI setups: NoResampling without candidate visibility (the final
visibility is the only one, so the cache carries all of it) and the default graph's
Spatiotemporal with candidate visibility and cacheSelection; and NoResampling with the
ReSTIRDI_VisCache.py "decay" preset (a periodic aging sweep besides the one after motion).

Steady state of a metric on a pose: its mean over the last --window fill frames of the trial
that fills that pose (a static scene, the cache settled from empty). The recovery curve is the
metric at frame k after the move (k = 0: the first frame of the new pose) divided by the steady
state of that pose, averaged over the two trials; 1 means back at steady state. The band around
1 is +- --tolerance, widened to --noise-sigmas standard deviations of such a curve point in the
steady state where that is noisier. Single frames of a cache estimator are heavy-tailed (a µ
traced with p = pMin is a 1/p firefly), so the relMSE curve at k is the trailing mean of frames
k - --smooth + 1 .. k (a recovery is dated late rather than early). Frames to recover is the first k from which
--consecutive frames in a row lie in the band, with no later run of that many frames outside
it: a lone noisy frame is no relapse, a drift is. Frames to settle applies the same rule around
the curve's mean over the last --window frames of the hold instead of 1: where the metric
settles on a level other than the static steady state, that level is the end of the hold.

Unbiasedness right after the move: the first --bias-frames frames after the move of both trials
of NoResampling (independent frames given the cache, so their spread gives an honest standard
error), per pixel and as an image mean, against the reference of their pose, and the cache's
image-mean bias minus Full's (the reference's own noise, not in the standard errors, cancels).

Writes results/orbit_recovery.json (settings, references, steady states, curves, frames to
recover, the bias check, the command), results/orbit_recovery.csv (one row per configuration,
trial and frame) and the curves as docs/images/debug/orbit_recovery.png.
scripts/bench/report_dynamic.py turns the JSON into Markdown.
"""
import argparse
import csv
import json
import os
import sys
import tempfile
import time

import numpy

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
sys.path.insert(0, os.path.join(ROOT, "scripts", "bench"))
import make_references  # noqa: E402  (reference graph, held-time references, caching by scene hash)
from run import git_info, load_graph_script, machine_info, read_rgb  # noqa: E402

SCENE = os.path.join(ROOT, "Scenes", "Orbit.gltf")
CAMERA_ANIMATION = "CameraFlight"
# name -> ReSTIRDI properties (biasCorrection Basic as in the default suite of the benchmark: the
# recovery of the cache is the measure here, not the pipeline's bias).
# NoResampling without candidate visibility: with it, the final ray repeats the candidate ray
# and always sees the light, so the cache would only ever learn µ = 1.
GBUFFER_CHANNELS = ["posW", "normW", "faceNormalW", "albedo", "viewW", "mtlParams", "emissive", "mvec"]
SETUPS = {"NoResampling": {"mode": "NoResampling", "candidateVisibility": False, "biasCorrection": "Basic"},
          "Spatiotemporal": {"mode": "Spatiotemporal", "candidateVisibility": True, "biasCorrection": "Basic"}}
# (name, setup, visibility, VisCache preset of scripts/graphs/ReSTIRDI_VisCache.py)
CONFIGS = [(f"{setup}.{vis}", setup, vis, "default") for setup in SETUPS for vis in ["Full", "VisCache"]] + \
    [("NoResampling.VisCache+decay", "NoResampling", "VisCache", "decay")]
TRIALS = [("t0", "t1"), ("t1", "t0")]  # (pose filled, pose moved to)
BIAS_SETUP = "NoResampling"
METRICS = ["tracedRate", "relMSE", "finalRaysPerPixel", "shadowRaysPerPixel"]
RECOVERY_METRICS = ["tracedRate", "relMSE"]
SMOOTHED_METRICS = ["relMSE"]


def fixed_camera_scene(output_dir):
    """Orbit without its camera flight: the same file with that one animation removed (the
    buffer is embedded, so the copy stands alone)."""
    with open(SCENE) as f:
        gltf = json.load(f)
    animations = gltf.get("animations", [])
    kept = [a for a in animations if a.get("name") != CAMERA_ANIMATION]
    if len(kept) != len(animations) - 1:
        raise RuntimeError(f"{SCENE}: expected one animation named '{CAMERA_ANIMATION}' in 'animations'")
    if any(not b.get("uri", "data:").startswith("data:") for b in gltf.get("buffers", [])):
        raise RuntimeError(f"{SCENE}: expected embedded buffers (data: URIs) so a copy can live elsewhere")
    gltf["animations"] = kept
    path = os.path.join(output_dir, "OrbitFixedCamera.gltf")
    text = json.dumps(gltf, separators=(",", ":"))
    # Rewritten only when different, so the reference cache (keyed by the file's hash) holds.
    if not os.path.exists(path) or open(path).read() != text:
        with open(path + ".tmp", "w") as f:
            f.write(text)
        os.replace(path + ".tmp", path)
    return path


def build_graph(falcor, name, setup, visibility, viscache_properties, references, epsilon):
    g = falcor.RenderGraph(name)
    g.create_pass("GBufferRT", "GBufferRT", {})
    restir = dict(SETUPS[setup], visibility=visibility, cacheSelection=visibility == "VisCache")
    if visibility == "VisCache":
        g.create_pass("VisCache", "VisCache", {**viscache_properties, "statistics": True, "fallback": False})
    g.create_pass("ReSTIRDI", "ReSTIRDI", restir)
    for channel in GBUFFER_CHANNELS:
        g.add_edge("GBufferRT." + channel, "ReSTIRDI." + channel)
    if visibility == "VisCache":
        g.add_edge("VisCache", "ReSTIRDI")
    g.mark_output("ReSTIRDI.color")
    for pose, reference in references.items():
        # One error measure per pose: the one of the pose on screen is the frame's relMSE.
        g.create_pass("Error_" + pose, "ErrorMeasure", {"referenceImagePath": reference, "epsilon": epsilon})
        g.add_edge("ReSTIRDI.color", f"Error_{pose}.source")
        g.mark_output(f"Error_{pose}.error")  # marked so the pass is not culled
    return g


def frame_row(stats, pixels, pose):
    passes = stats["passes"]
    restir = passes["ReSTIRDI"]
    row = {"frameMs": round(stats["frameMs"], 3),
           "shadowRaysPerPixel": restir["shadowRays"] / pixels,
           "finalRaysPerPixel": restir["shadowRays.final"] / pixels,
           "relMSE.t0": passes["Error_t0"]["relMSE"], "relMSE.t1": passes["Error_t1"]["relMSE"]}
    row["relMSE"] = row["relMSE." + pose]
    vc = passes.get("VisCache")
    if vc:
        evaluations = vc["traced"] + vc["skipped"]
        row["tracedRate"] = vc["traced"] / evaluations if evaluations else float("nan")
        for key in ["traced", "skipped", "misses", "lookups", "inserts", "evictions", "decayed"]:
            row["vc." + key] = vc[key]
    else:
        row["tracedRate"] = 1.0  # Full: every final evaluation traces
    return row


def frames_to_recover(values, steady, half_width, consecutive):
    """First index k with `consecutive` in-band values from k on and no later run of
    `consecutive` out-of-band values; None if the series never settles."""
    inside = [abs(v - steady) <= half_width for v in values]
    after_last_relapse = 0  # index after the last run of `consecutive` frames outside the band
    run = 0
    for i, ok in enumerate(inside):
        run = 0 if ok else run + 1
        if run >= consecutive:
            after_last_relapse = i + 1
    for k in range(after_last_relapse, len(values) - consecutive + 1):
        if all(inside[k:k + consecutive]):
            return k
    return None


class BiasCheck:
    """Running per-pixel moments of (frame - reference of its pose), and the per-frame image
    means of the same difference."""

    def __init__(self, sigma):
        self.sigma, self.n, self.sum, self.sum_sq, self.image_means, self.reference_means = sigma, 0, 0.0, 0.0, [], []

    def add(self, frame, reference):
        d = frame.astype(numpy.float64) - reference
        self.n += 1
        self.sum = self.sum + d
        self.sum_sq = self.sum_sq + d * d
        self.image_means.append(float(d.mean()))
        self.reference_means.append(float(reference.mean()))

    def result(self):
        n = self.n
        mean = self.sum / n
        se = numpy.sqrt(numpy.maximum(self.sum_sq / n - mean * mean, 0.0) * n / (n - 1) / n)
        # A pixel without spread (background, always shadowed) must match its reference to rounding.
        within = numpy.where(se > 0, numpy.abs(mean) <= self.sigma * se, numpy.abs(mean) <= 1e-6)
        image = numpy.array(self.image_means)
        image_bias, image_se = float(image.mean()), float(image.std(ddof=1) / numpy.sqrt(n))
        reference_mean = float(numpy.mean(self.reference_means))
        return {"frames": n, "referenceMean": reference_mean, "imageBias": image_bias, "imageStdErr": image_se,
                "imageZ": image_bias / image_se if image_se > 0 else 0.0, "relativeBias": image_bias / reference_mean,
                "pixelsWithinSigma": float(within.all(axis=-1).mean()), "sigma": self.sigma}


def compare_bias_with_full(bias):
    """Each cache configuration's image-mean bias minus Full's (independent runs): the reference's
    own noise, common to both, cancels."""
    full = bias.get(f"{BIAS_SETUP}.Full")
    for name, b in bias.items():
        if full and b is not full:
            difference = b["imageBias"] - full["imageBias"]
            se = float(numpy.hypot(b["imageStdErr"], full["imageStdErr"]))
            b["minusFull"] = {"imageBias": difference, "imageStdErr": se, "imageZ": difference / se if se else 0.0}


def run_config(falcor, m, scene, config, presets, references, args, capture_dir):
    name, setup, visibility, preset = config
    pixels = args.size * args.size
    graph_name = name.replace(".", "_").replace("+", "_")
    reference_images = {pose: read_rgb(falcor, path).astype(numpy.float64) for pose, path in references.items()}
    times = {"t0": args.t0, "t1": args.t1}
    rows = []
    bias = BiasCheck(args.bias_sigma) if setup == BIAS_SETUP else None
    for trial, (first, second) in enumerate(TRIALS, 1):
        m.load_scene(scene)  # fresh: empty cache, no ReSTIR history
        m.add_graph(build_graph(falcor, graph_name, setup, visibility, presets[preset], references, args.epsilon))
        m.clock.pause()
        for phase, pose, count in [("fill", first, args.fill), ("after", second, args.hold)]:
            m.clock.time = times[pose]
            for k in range(count):
                m.render_frame()
                row = {"config": name, "setup": setup, "visibility": visibility, "preset": preset,
                       "trial": trial, "phase": phase, "frame": k, "pose": pose, "time": times[pose]}
                row.update(frame_row(m.stats, pixels, pose))
                rows.append(row)
                if bias and phase == "after" and k < args.bias_frames:
                    m.frame_capture.output_dir = capture_dir
                    m.frame_capture.base_filename = graph_name
                    for path in m.frame_capture.capture():
                        if os.path.basename(path).startswith(graph_name + ".ReSTIRDI.color.") and path.endswith(".exr"):
                            bias.add(read_rgb(falcor, path), reference_images[pose])
                        os.remove(path)
        m.remove_graph(graph_name)
    return rows, bias.result() if bias else None


def summarize(rows, args):
    """Per configuration and metric: the steady state of each pose, the recovery curve (the
    metric after the move over the steady state of its pose, mean over trials), its band, the
    first frame, the peak, frames to recover (back at the static steady state), where the hold ends and frames to settle
    (within the same relative band of the end of the hold)."""
    summary = {}
    for name, *_ in CONFIGS:
        mine = [r for r in rows if r["config"] == name]
        entry = {}
        for metric in METRICS:
            steady, spread = {}, {}
            for _, pose in TRIALS:
                tail = [r[metric] for r in mine if r["phase"] == "fill" and r["pose"] == pose][-args.window:]
                steady[pose] = float(numpy.mean(tail))
                spread[pose] = float(numpy.std(tail, ddof=1)) / steady[pose] if len(tail) > 1 else 0.0
            after = [r for r in mine if r["phase"] == "after"]
            per_frame = [float(numpy.mean([r[metric] / steady[r["pose"]] for r in after if r["frame"] == k]))
                         for k in range(args.hold)]
            # relMSE is heavy-tailed frame to frame: its curve point k is the mean of frames
            # k - smooth + 1 .. k (trailing, so a recovery is never dated before it happened).
            smooth = args.smooth if metric in SMOOTHED_METRICS else 1
            curve = [float(numpy.mean(per_frame[max(0, k - smooth + 1):k + 1])) for k in range(args.hold)]
            # A curve point averages trials x smooth frames; its noise is one frame's over the root of that.
            noise = float(numpy.sqrt(numpy.mean([v * v for v in spread.values()]) / (len(TRIALS) * smooth)))
            band = max(args.tolerance, args.noise_sigmas * noise)
            end_of_hold = float(numpy.mean(per_frame[-args.window:]))
            entry[metric] = {"steady": steady, "holdMean": float(numpy.mean([r[metric] for r in after])),
                             "perFrame": per_frame, "smooth": smooth, "curve": curve, "band": band,
                             "firstFrame": per_frame[0],
                             "peak": float(max(per_frame)), "peakFrame": int(numpy.argmax(per_frame)),
                             "endOfHold": end_of_hold,
                             "framesToRecover": frames_to_recover(curve, 1.0, band, args.consecutive),
                             "framesToSettle": frames_to_recover(curve, end_of_hold, band * end_of_hold,
                                                                 args.consecutive)}
        summary[name] = entry
    return summary


def print_summary(summary, bias, args):
    print(f"\nafter the move, relative to the steady state of the pose (mean of the last {args.window} of {args.fill} "
          f"fill frames), mean of {len(TRIALS)} trials; recovered = {args.consecutive} frames in a row within the band "
          f"(+-{args.tolerance:.0%}, or {args.noise_sigmas:g} sd of the steady state if wider), no later run outside")
    print(f"{'config':<28} {'metric':<11} {'steady t0':>9} {'steady t1':>9} {'frame 0':>8} {'peak':>8} {'at':>4} "
          f"{'end':>6} {'band':>6} {'recover':>8} {'settle':>7}")
    for name, entry in summary.items():
        for metric in RECOVERY_METRICS:
            e = entry[metric]
            k, settle = (">hold" if v is None else str(v) for v in (e["framesToRecover"], e["framesToSettle"]))
            print(f"{name:<28} {metric:<11} {e['steady']['t0']:9.4f} {e['steady']['t1']:9.4f} {e['firstFrame']:8.3f} "
                  f"{e['peak']:8.3f} {e['peakFrame']:4d} {e['endOfHold']:6.3f} {e['band']:6.3f} {k:>8} {settle:>7}")
    print(f"\nbias of the first {args.bias_frames} frames after the move against the reference of the pose:")
    for name, b in bias.items():
        print(f"{name:<28} image mean {b['imageBias']:+.6f} +- {b['imageStdErr']:.6f} (z = {b['imageZ']:+.2f}, "
              f"{b['relativeBias']:+.3%} of {b['referenceMean']:.4f}); pixels within {b['sigma']:g} SE: "
              f"{b['pixelsWithinSigma']:.2%} ({b['frames']} frames)")
        if "minusFull" in b:
            d = b["minusFull"]
            print(f"{'':<28} minus Full's: {d['imageBias']:+.6f} +- {d['imageStdErr']:.6f} (z = {d['imageZ']:+.2f})")


def plot_recovery(summary, args, path):
    """The recovery curves as a figure: traced-ray rate and relMSE after the move, relative to
    the static steady state of the pose, with the band around 1."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
    frames = numpy.arange(args.hold)
    titles = {"tracedRate": "VisCache traced-ray rate (traced / final evaluations)",
              "relMSE": f"single-frame relMSE (trailing mean of {args.smooth} frames)"}
    colors = {name: plt.get_cmap("tab10")(i) for i, (name, *_) in enumerate(CONFIGS)}  # one per config in both panels
    for ax, metric in zip(axes, RECOVERY_METRICS):
        for name, entry in summary.items():
            if metric == "tracedRate" and "VisCache" not in name:
                continue  # Full traces every evaluation: a flat 1
            style = "--" if name.startswith("Spatiotemporal") else "-"
            ax.plot(frames, entry[metric]["curve"], style, color=colors[name], label=name, linewidth=1.4)
        band = max(entry[metric]["band"] for name, entry in summary.items() if "VisCache" in name)
        ax.axhspan(1 - args.tolerance, 1 + args.tolerance, color="0.85", zorder=0,
                   label=f"1 +- {args.tolerance:.0%}")
        ax.axhline(1.0, color="0.4", linewidth=0.8)
        ax.set_xlabel("frames after the move (k = 0: first frame of the new pose)")
        ax.set_ylabel("value / static steady state of the pose")
        ax.set_title(titles[metric], fontsize=10)
        ax.set_xlim(0, args.hold - 1)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        if metric == "relMSE" and band > args.tolerance:
            ax.text(0.98, 0.5, f"noise band of the cache's relMSE: 1 +- {band:.2f}", transform=ax.transAxes,
                    ha="right", fontsize=8, color="0.3")
    fig.suptitle(f"Orbit (fixed camera), {args.size}x{args.size}: occluders jump between t = {args.t0:g} s and "
                 f"{args.t1:g} s; mean of {len(TRIALS)} trials", fontsize=11)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    fig.savefig(path, dpi=90)
    plt.close(fig)


def write_atomically(path, write):
    with open(path + ".tmp", "w", newline="") as f:
        write(f)
    os.replace(path + ".tmp", path)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--size", type=int, default=128, help="width = height in pixels (default 128)")
    parser.add_argument("--t0", type=float, default=0.5, help="scene time of the first pose, s (default 0.5)")
    parser.add_argument("--t1", type=float, default=1.5, help="scene time of the second pose, s (default 1.5)")
    parser.add_argument("--fill", type=int, default=48, help="frames on the first pose before the move (default 48)")
    parser.add_argument("--hold", type=int, default=64, help="frames held on the second pose (default 64)")
    parser.add_argument("--window", type=int, default=16,
                        help="last fill frames that define the steady state (default 16)")
    parser.add_argument("--tolerance", type=float, default=0.1, help="band around the steady state (default 0.1)")
    parser.add_argument("--noise-sigmas", type=float, default=2.0,
                        help="the band is at least this many standard deviations of the steady state (default 2)")
    parser.add_argument("--smooth", type=int, default=4,
                        help="relMSE curve: trailing mean over this many frames (default 4)")
    parser.add_argument("--consecutive", type=int, default=3, help="frames in a row inside the band (default 3)")
    parser.add_argument("--bias-frames", type=int, default=16,
                        help="frames after the move, per trial, in the bias check (default 16)")
    parser.add_argument("--bias-sigma", type=float, default=3.0, help="standard errors the bias may reach")
    parser.add_argument("--ref-spp", type=int, default=1024, help="reference light samples per pixel (default 1024)")
    parser.add_argument("--ref-spp-per-frame", type=int, default=64)
    parser.add_argument("--epsilon", type=float, default=0.01, help="relMSE epsilon (default 0.01)")
    parser.add_argument("--output-dir", default=os.path.join(ROOT, "results"))
    parser.add_argument("--references-dir", default=make_references.DEFAULT_OUTPUT,
                        help="where the held-time references are cached (default results/references)")
    parser.add_argument("--figure", default=os.path.join(ROOT, "docs", "images", "debug", "orbit_recovery.png"),
                        help="PNG of the recovery curves (default docs/images/debug/orbit_recovery.png)")
    args = parser.parse_args()
    if min(args.size, args.fill, args.hold, args.consecutive, args.smooth) < 1:
        parser.error("--size, --fill, --hold, --consecutive and --smooth must be at least 1")
    if not (2 <= args.window <= args.fill and args.window <= args.hold and args.consecutive <= args.hold):
        parser.error("need 2 <= --window <= --fill, --window <= --hold and --consecutive <= --hold")
    if not 1 <= args.bias_frames <= args.hold:
        parser.error("need 1 <= --bias-frames <= --hold")
    if args.t0 == args.t1:
        parser.error("--t0 and --t1 must differ: a move is the jump between them")

    import falcor
    start = time.monotonic()
    git = git_info()
    work_dir = os.path.join(args.output_dir, "orbit_recovery")
    os.makedirs(work_dir, exist_ok=True)
    scene = fixed_camera_scene(work_dir)
    references, sidecars = {}, {}
    for pose, scene_time in [("t0", args.t0), ("t1", args.t1)]:
        t = time.monotonic()
        exr, sidecar = make_references.make_reference(scene, args.size, args.size, args.ref_spp,
                                                      min(args.ref_spp_per_frame, args.ref_spp), 1000,
                                                      args.references_dir, quiet=True, scene_time=scene_time)
        references[pose], sidecars[pose] = exr, sidecar
        print(f"reference {pose} = {scene_time:g} s: {os.path.relpath(exr, ROOT)} ({time.monotonic() - t:.1f} s)",
              flush=True)

    m = falcor.Mogwai(width=args.size, height=args.size)
    presets = load_graph_script().PRESETS  # one definition of what "decay" means
    rows, bias = [], {}
    with tempfile.TemporaryDirectory(dir=work_dir) as capture_dir:
        for config in CONFIGS:
            t = time.monotonic()
            config_rows, config_bias = run_config(falcor, m, scene, config, presets, references, args,
                                                    capture_dir)
            rows += config_rows
            if config_bias:
                bias[config[0]] = config_bias
            print(f"{config[0]:<28} {len(config_rows)} frames, {time.monotonic() - t:.1f} s", flush=True)
    summary = summarize(rows, args)
    compare_bias_with_full(bias)
    seconds = time.monotonic() - start
    print_summary(summary, bias, args)
    plot_recovery(summary, args, args.figure)

    csv_path = os.path.join(args.output_dir, "orbit_recovery.csv")
    fields = list(dict.fromkeys(k for r in rows for k in r))

    def write_csv(f):
        writer = csv.DictWriter(f, fieldnames=fields)
        writer.writeheader()
        writer.writerows(rows)
    write_atomically(csv_path, write_csv)
    command = "PYTHONPATH=build/release/bin /usr/bin/python3 scripts/bench/" + " ".join(
        [os.path.basename(sys.argv[0])] + sys.argv[1:])
    result = {
        "command": command, "seconds": round(seconds, 1), "machine": machine_info(m.device.name), "git": git,
        "settings": {k: getattr(args, k) for k in ["size", "t0", "t1", "fill", "hold", "window", "tolerance",
                                                   "noise_sigmas", "smooth", "consecutive", "bias_frames", "bias_sigma", "ref_spp", "epsilon"]},
        "scene": os.path.relpath(scene, ROOT), "sceneSource": os.path.relpath(SCENE, ROOT),
        "removedAnimation": CAMERA_ANIMATION, "setups": SETUPS,
        "configs": [{"name": c[0], "setup": c[1], "visibility": c[2], "preset": c[3],
                     "visCacheProperties": presets[c[3]] if c[2] == "VisCache" else None} for c in CONFIGS],
        "trials": TRIALS,
        "references": {pose: {"path": os.path.relpath(p, ROOT), "sidecar": sidecars[pose]}
                       for pose, p in references.items()},
        "summary": summary, "bias": bias, "csv": os.path.relpath(csv_path, ROOT),
        # Relative to the folder holding results/, where report_dynamic.py resolves it.
        "figure": os.path.relpath(os.path.abspath(args.figure), os.path.dirname(os.path.abspath(args.output_dir))),
    }
    json_path = os.path.join(args.output_dir, "orbit_recovery.json")
    write_atomically(json_path, lambda f: (json.dump(result, f, indent=1), f.write("\n")))
    print(f"\n{len(rows)} rows -> {os.path.relpath(csv_path, ROOT)}, {os.path.relpath(json_path, ROOT)}"
          f" ({seconds:.1f} s)")


if __name__ == "__main__":
    try:
        main()
    except (OSError, ValueError, RuntimeError) as e:
        sys.exit(f"error: {e}")
