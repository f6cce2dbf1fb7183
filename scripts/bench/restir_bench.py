#!/usr/bin/python3
"""ReSTIR DI benchmark (not a test): ms/frame, shadow rays per pixel, relMSE of the accumulated
image against a converged reference, and VisCache statistics, for every ReSTIR DI mode (NoResampling, Temporal, Spatial, Spatiotemporal) x final visibility Full / VisCache / VisCache + cacheSelection /
None, per scene.

    PYTHONPATH=build/release/bin /usr/bin/python3 scripts/bench/restir_bench.py            # Pillars + City, 256x256
    PYTHONPATH=build/release/bin /usr/bin/python3 scripts/bench/restir_bench.py --size 128 --scenes Pillars
    PYTHONPATH=build/release/bin /usr/bin/python3 scripts/bench/restir_bench.py --quick    # 64x64 smoke run, < 60 s

Writes results/bench/restir_bench.csv (one row per scene x configuration x measured frame) and
results/bench/restir_bench.json (the same rows plus machine, commit, settings, reference
sidecars and the exact command); scripts/bench/report.py turns the JSON into docs/RESULTS.md.

Method. All configurations of a scene are separate render graphs in one process and render
round-robin, one frame each in turn, so a change in machine load hits every configuration
alike and ratios stay fair. Each graph first renders --warmup frames (lavapipe JIT-compiles a
pipeline at its first dispatch, so the first frames are not representative); the scene is
then loaded again, which restarts every graph's ReSTIR history, VisCache table, accumulation
and error measurement, and --frames measured frames follow. relMSE is the ErrorMeasure pass
on AccumulatePass.output (the mean of all measured frames so far) against the reference:
mean over pixels and RGB of (a - b)^2 / (b^2 + eps), eps = --epsilon.
"""
import argparse
import csv
import json
import os
import platform
import subprocess
import sys
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import make_references  # noqa: E402  (reused: reference graph, caching by scene hash)

GBUFFER_CHANNELS = ["posW", "normW", "faceNormalW", "albedo", "viewW", "mtlParams", "emissive", "mvec"]
# (name, ReSTIR mode, final visibility, cacheSelection). cacheSelection only means something with
# the cache; the graph default (ReSTIRDI_VisCache.py) turns it on, so both variants are measured.
MODES = ["NoResampling", "Temporal", "Spatial", "Spatiotemporal"]
CONFIGS = [
    (f"{mode}.{vis_name}", mode, visibility, selection)
    for mode in MODES
    for vis_name, visibility, selection in [("Full", "Full", False), ("VisCache", "VisCache", False),
                                            ("VisCache+sel", "VisCache", True), ("None", "None", False)]
]
VISCACHE_LEVELS = 8
TIMERS = ["GBufferRT", "VisCache", "ReSTIRDI", "ReSTIRDI.candidates", "ReSTIRDI.temporal", "ReSTIRDI.spatial",
          "ReSTIRDI.final", "AccumulatePass", "ErrorMeasure"]
RESTIR_STATS = ["shadowRays", "shadowRays.candidates", "shadowRays.temporal", "shadowRays.spatial",
                "shadowRays.final", "brdfRays"]
VISCACHE_STATS = ["lookups", "traced", "skipped", "misses", "inserts", "evictions"] + \
    [f"hitsLevel{i}" for i in range(VISCACHE_LEVELS)]


def build_graph(falcor, name, mode, visibility, selection, reference, epsilon):
    g = falcor.RenderGraph(name)
    g.create_pass("GBufferRT", "GBufferRT", {})
    if visibility == "VisCache":
        g.create_pass("VisCache", "VisCache", {})
    g.create_pass("ReSTIRDI", "ReSTIRDI", {"mode": mode, "biasCorrection": "Basic", "visibility": visibility,
                                           "cacheSelection": selection})
    g.create_pass("AccumulatePass", "AccumulatePass", {"enabled": True})
    g.create_pass("ErrorMeasure", "ErrorMeasure", {"referenceImagePath": reference, "epsilon": epsilon})
    for channel in GBUFFER_CHANNELS:
        g.add_edge("GBufferRT." + channel, "ReSTIRDI." + channel)
    if visibility == "VisCache":
        # Execution edge: the cache pass publishes its table before ReSTIRDI looks it up.
        g.add_edge("VisCache", "ReSTIRDI")
    g.add_edge("ReSTIRDI.color", "AccumulatePass.input")
    g.add_edge("AccumulatePass.output", "ErrorMeasure.source")
    g.mark_output("AccumulatePass.output")
    # Marked so the pass is never culled; its statistics are what we read.
    g.mark_output("ErrorMeasure.error")
    return g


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


def git_info():
    def git(*a):
        return subprocess.run(["git", "-C", ROOT, *a], capture_output=True, text=True).stdout
    # Porcelain lines are "XY path"; the leading status column may be a space, so no strip() first.
    dirty = [line[3:] for line in git("status", "--porcelain", "--untracked-files=no").splitlines() if line]
    return {"commit": git("rev-parse", "HEAD").strip(), "dirtyFiles": dirty}


def row_from_stats(stats, pixels):
    passes = stats["passes"]
    restir = passes["ReSTIRDI"]
    row = {"frameMs": stats["frameMs"]}
    timings = stats.get("timings", {})
    for t in TIMERS:
        row["gpuMs." + t] = timings.get(t, 0.0)
    # GPU time of the lighting work alone (cache + ReSTIR), without the measurement passes.
    row["gpuMs.lighting"] = timings.get("VisCache", 0.0) + timings.get("ReSTIRDI", 0.0)
    for s in RESTIR_STATS:
        row[s + "PerPixel"] = restir.get(s, 0.0) / pixels
    vc = passes.get("VisCache", {})
    for s in VISCACHE_STATS:
        row["vc." + s] = vc.get(s, "")
    err = passes["ErrorMeasure"]
    row.update({"relMSE": err["relMSE"], "mse": err["mse"], "mae": err["mae"], "nonFinite": err["nonFinite"],
                "accumulatedFrames": passes["AccumulatePass"]["accumulatedFrames"]})
    return row


def fmt_s(s):
    return f"{int(s) // 60}:{int(s) % 60:02d}"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--scenes", nargs="+", default=None, help="scene names in Scenes/ (default Pillars City)")
    parser.add_argument("--size", type=int, default=256, help="width = height in pixels (default 256)")
    parser.add_argument("--frames", type=int, default=64, help="measured frames per configuration (default 64)")
    parser.add_argument("--warmup", type=int, default=4, help="frames per configuration before measuring (default 4)")
    parser.add_argument("--ref-spp", type=int, default=2048, help="reference light samples per pixel (default 2048)")
    parser.add_argument("--ref-spp-per-frame", type=int, default=64)
    parser.add_argument("--epsilon", type=float, default=0.01, help="relMSE epsilon (default 0.01)")
    parser.add_argument("--output-dir", default=os.path.join(ROOT, "results", "bench"))
    parser.add_argument("--quick", action="store_true",
                        help="smoke run: Pillars only, 64x64, 16 frames, 2 warm-up, 256 spp reference")
    args = parser.parse_args()
    if args.quick:
        args.scenes = args.scenes or ["Pillars"]
        args.size, args.frames, args.warmup, args.ref_spp = 64, 16, 2, 256
    args.scenes = args.scenes or ["Pillars", "City"]
    if args.frames < 1 or args.warmup < 1 or args.size < 1:
        parser.error("--frames, --warmup and --size must be at least 1")
    checkpoints = [n for n in (1, 16, 64) if n <= args.frames]

    import falcor
    start = time.monotonic()
    started = time.strftime("%Y-%m-%dT%H:%M:%S%z")
    # Recorded before rendering: the tree may move on while a long run goes.
    git = git_info()
    references = {}
    for scene in args.scenes:
        path = os.path.join(ROOT, "Scenes", scene + ".gltf")
        t = time.monotonic()
        print(f"reference {scene} {args.size}x{args.size} {args.ref_spp} spp ...", flush=True)
        exr, sidecar = make_references.make_reference(path, args.size, args.size, args.ref_spp,
                                                      min(args.ref_spp_per_frame, args.ref_spp), 1000,
                                                      make_references.DEFAULT_OUTPUT, quiet=True)
        references[scene] = {"path": os.path.relpath(exr, ROOT), "sidecar": sidecar,
                             "secondsThisRun": round(time.monotonic() - t, 3)}
        print(f"  {os.path.relpath(exr, ROOT)} ({references[scene]['secondsThisRun']:.1f} s)", flush=True)

    m = falcor.Mogwai(width=args.size, height=args.size)
    pixels = args.size * args.size
    rows = []
    total_frames = len(args.scenes) * len(CONFIGS) * (args.warmup + args.frames)
    done = 0
    bench_start = time.monotonic()

    def progress(label):
        elapsed = time.monotonic() - bench_start
        eta = elapsed / done * (total_frames - done) if done else 0.0
        print(f"\r{label:<48} {done}/{total_frames} frames  {fmt_s(elapsed)} elapsed  ETA {fmt_s(eta)} ",
              end="", flush=True)

    for scene in args.scenes:
        path = os.path.join(ROOT, "Scenes", scene + ".gltf")
        m.load_scene(path)
        names = []
        for name, mode, visibility, selection in CONFIGS:
            graph_name = f"{scene}.{name}".replace("+", "_")
            m.add_graph(build_graph(falcor, graph_name, mode, visibility, selection,
                                    os.path.join(ROOT, references[scene]["path"]), args.epsilon))
            names.append(graph_name)
        for graph_name in names:
            m.set_active_graph(graph_name)
            for _ in range(args.warmup):
                m.render_frame()
                done += 1
                progress(f"{scene} warm-up {graph_name}")
        # Loading again restarts history, cache, accumulation and error measurement in every graph.
        m.load_scene(path)
        for frame in range(1, args.frames + 1):
            for (name, mode, visibility, selection), graph_name in zip(CONFIGS, names):
                m.set_active_graph(graph_name)
                m.render_frame()
                row = {"scene": scene, "config": name, "mode": mode, "visibility": visibility,
                       "cacheSelection": selection, "frame": frame}
                row.update(row_from_stats(m.stats, pixels))
                if row["accumulatedFrames"] != frame:
                    raise RuntimeError(f"{graph_name}: AccumulatePass holds {row['accumulatedFrames']} frames at "
                                       f"measured frame {frame}; the restart after warm-up did not happen")
                rows.append(row)
                done += 1
                progress(f"{scene} frame {frame}/{args.frames}")
        for graph_name in names:
            m.remove_graph(graph_name)
    print()
    seconds = time.monotonic() - start

    os.makedirs(args.output_dir, exist_ok=True)
    csv_path = os.path.join(args.output_dir, "restir_bench.csv")
    fields = list(rows[0].keys())
    with open(csv_path + ".tmp", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=fields)
        writer.writeheader()
        writer.writerows(rows)
    os.replace(csv_path + ".tmp", csv_path)
    command = "PYTHONPATH=build/release/bin /usr/bin/python3 scripts/bench/" + " ".join(
        [os.path.basename(sys.argv[0])] + sys.argv[1:])
    meta = {
        "command": command, "started": started, "seconds": round(seconds, 1),
        "benchSeconds": round(time.monotonic() - bench_start, 1), "machine": machine_info(m.device.name),
        "git": git,
        "settings": {"scenes": args.scenes, "width": args.size, "height": args.size, "frames": args.frames,
                     "warmup": args.warmup, "checkpoints": checkpoints, "epsilon": args.epsilon,
                     "refSpp": args.ref_spp, "quick": args.quick, "biasCorrection": "Basic",
                     "configs": [{"name": c[0], "mode": c[1], "visibility": c[2], "cacheSelection": c[3]}
                                 for c in CONFIGS]},
        "references": references, "csv": os.path.relpath(csv_path, ROOT), "rows": rows,
    }
    json_path = os.path.join(args.output_dir, "restir_bench.json")
    with open(json_path + ".tmp", "w") as f:
        json.dump(meta, f, indent=1)
        f.write("\n")
    os.replace(json_path + ".tmp", json_path)
    print(f"{len(rows)} rows -> {os.path.relpath(csv_path, ROOT)}, {os.path.relpath(json_path, ROOT)}"
          f" ({seconds:.1f} s)")


if __name__ == "__main__":
    try:
        main()
    except (OSError, ValueError, RuntimeError) as e:
        print()
        sys.exit(f"error: {e}")
