#!/usr/bin/python3
"""What the cache costs and what it saves, in GPU milliseconds: ReSTIR DI with full final
visibility, with none, and with the cache, rendering round-robin in one process at 256x256,
timed per ReSTIR stage (the GPU timer regions of m.stats["timings"]).

    PYTHONPATH=build/release/bin /usr/bin/python3 scripts/bench/cost.py --suite tracing   # Pillars, City: every configuration
    PYTHONPATH=build/release/bin /usr/bin/python3 scripts/bench/cost.py --suite shipped   # every benchmark scene
    PYTHONPATH=build/release/bin /usr/bin/python3 scripts/bench/cost.py --suite capacity  # table size, combining
    /usr/bin/python3 scripts/bench/report.py --section cost-tracing    # (and cost-shipped) -> docs/RESULTS.md

For every scene it prints, with 95 % intervals over --repeats paired repeats (each repeat: every
runner restarts its scene, renders --warmup frames, then --frames measured frames, one frame per
configuration in turn, each frame's turn starting one configuration later: run.rotated):
  - ms per frame and per stage, and each configuration's frame-time ratio to Full;
  - the final-stage share  F = (T_final(config) - T_final(None)) / (T_final(Full) - T_final(None)):
    what the final visibility of a configuration costs as a fraction of what tracing every final
    ray costs (0: free, 1: no saving, > 1: the cache costs more than the rays it skips);
  - ReSTIRDI(Full+sel) / ReSTIRDI(Full): what cacheSelection adds to the resampling stages.
Every configuration runs the unbiased pipeline (biasCorrection RayTraced), so Full is the Full
the cache is compared with. Writes --output-dir (default results/bench-cost-<suite>/) cost.csv
(one row per scene x config x repeat) and cost.json (settings, machine, commit and the summary),
which report.py --section cost-<suite> reads.
"""
import argparse
import csv
import json
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import run  # noqa: E402  (the runner, scene paths and machine facts of the main benchmark)
import stats  # noqa: E402

ROOT = run.ROOT
COST_COMMAND = "PYTHONPATH=build/release/bin /usr/bin/python3 scripts/bench/cost.py"
# name -> (visibility, VisCache preset of the graph script, ReSTIRDI overrides, VisCache overrides).
# "VisCache" is the shipped graph as scripts/render.sh renders it (on a scene smaller than
# fallbackTriangles it falls back to tracing every ray); the others keep the cache on every
# scene (fallback off), which is what the final-stage and selection measurements need.
CACHE = {"fallback": False}
CONFIGS = {
    "Full": ("Full", "default", {}, {}),
    # A second, identical Full runner: the A/A control, what the benchmark resolves between two
    # runs of the same graph in one process.
    "Full.again": ("Full", "default", {}, {}),
    "None": ("None", "default", {}, {}),
    "VisCache": ("VisCache", "no_cache_selection", {}, {}),
    "VisCache.cache": ("VisCache", "no_cache_selection", {}, CACHE),
    "VisCache.Subgroup": ("VisCache", "no_cache_selection", {"cacheTracing": "Subgroup"}, CACHE),
    "VisCache.PerLane": ("VisCache", "no_cache_selection", {"cacheTracing": "PerLane"}, CACHE),
    "VisCache+sel": ("VisCache", "default", {}, CACHE),
    "Full+sel": ("Full", "default", {"cacheSelection": True}, CACHE),
    # The table's size and subgroup combining (the capacity suite): "entriesPerPixelLevel" sets the
    # capacity to width x height x levels x that many entries (the default is 1: VisCacheConfig.cpp).
    "VisCache.cap4": ("VisCache", "no_cache_selection", {}, {**CACHE, "entriesPerPixelLevel": 4}),
    "VisCache.cap1": ("VisCache", "no_cache_selection", {}, {**CACHE, "entriesPerPixelLevel": 1}),
    "VisCache.cap0.25": ("VisCache", "no_cache_selection", {}, {**CACHE, "entriesPerPixelLevel": 1 / 4}),
    "VisCache.nocombine": ("VisCache", "no_cache_selection", {}, {**CACHE, "subgroupCombining": False}),
}
DEFAULT_LEVELS = 4      # VisCacheConfig.h: the levels a query walks by default
BUCKET_ENTRIES = 8      # Params.glsl kBucketSize
SUITES = {
    # How the kept rays are traced, and what cacheSelection costs: the committed scenes where the
    # cache's work and the rays it skips are both large (Pillars: 770 triangles, cheap rays;
    # City: 110k triangles).
    "tracing": {"scenes": ["Pillars", "City"],
                "configs": ["Full", "None", "VisCache", "VisCache.cache", "VisCache.Subgroup", "VisCache.PerLane",
                            "VisCache+sel", "Full+sel"]},
    # The shipped graph on every benchmark scene, beside the cache without its fallback.
    "shipped": {"scenes": ["Pillars", "Blinds", "City", "Orbit", *run.HARD_SCENES],
                "configs": ["Full", "None", "VisCache"]},
    "quick": {"scenes": ["Pillars"], "configs": ["Full", "None", "VisCache", "VisCache.cache", "Full+sel"]},
    # The table's capacity (4, 1 and 1/4 entries per pixel and level) and subgroup combining where
    # the cache pays, with each capacity's occupancy.
    "capacity": {"scenes": ["City", "NightCity", "Canopy"],
                 "configs": ["Full", "None", "VisCache.cap4", "VisCache.cap1", "VisCache.cap0.25", "VisCache.nocombine"],
                 "occupancy": True},
}
STAGES = ["candidates", "temporal", "spatial", "final", "finalTrace"]
TIMERS = ["frame", "VisCache", "ReSTIRDI"] + [f"ReSTIRDI.{s}" for s in STAGES]


def final_ms(row):
    """Every dispatch final visibility uses: the shading stage and, with compacted tracing, the trace."""
    return row["ms.ReSTIRDI.final"] + row["ms.ReSTIRDI.finalTrace"]


def cache_properties(name, size, extra=None):
    """The VisCache properties of a configuration, its entriesPerPixelLevel made a capacity in entries."""
    cache = dict(CONFIGS[name][3])
    scale = cache.pop("entriesPerPixelLevel", None)
    if scale is not None:
        entries = int(size * size * DEFAULT_LEVELS * scale)
        cache["capacity"] = max(BUCKET_ENTRIES, entries // BUCKET_ENTRIES * BUCKET_ENTRIES)
    return {**cache, **(extra or {})}


def make_runner(falcor, graphs, scene, name, args, extra_cache=None):
    visibility, preset, restir, _ = CONFIGS[name]
    config = (name, visibility, preset, "RayTraced", cache_properties(name, args.size, extra_cache))
    # cache_study False: the VisCache properties are the configuration's own (no statistics,
    # the fallback as shipped unless the configuration turns it off).
    r = run.Runner(falcor, graphs, run.scene_path(scene), args.size, config, args.seed, "Spatiotemporal", restir=restir,
                   cache_study=False)
    if "entriesPerPixelLevel" in CONFIGS[name][3] and r.properties()["VisCache"]["levels"] != DEFAULT_LEVELS:
        raise RuntimeError(f"{name}: entriesPerPixelLevel assumes {DEFAULT_LEVELS} levels, the graph has "
                           f"{r.properties()['VisCache']['levels']}")
    return r


def measure_occupancy(falcor, graphs, scene, configs, args):
    """Per cache configuration: the table after warm-up + measured frames, counted by a second
    runner with statistics on (counting costs time, so the timed runners count nothing)."""
    out = {}
    for name in configs:
        if CONFIGS[name][0] != "VisCache":
            continue
        r = make_runner(falcor, graphs, scene, name, args, {"statistics": True})
        for _ in range(args.warmup + args.frames):
            r.m.render_frame()
        vc = r.m.stats["passes"]["VisCache"]
        if vc.get("fallback") == 1.0:
            continue
        frames = args.warmup + args.frames
        out[name] = {"entries": int(vc["tableEntries"]),
                     "occupancy": (vc["total.claims"] - vc["total.decayCleared"] - vc.get("total.duplicatesMerged", 0))
                     / vc["tableEntries"],
                     "evictionsPerFrame": vc.get("total.evictions", 0.0) / frames,
                     "droppedPerFrame": vc.get("total.droppedUpdates", 0.0) / frames}
        del r
    return out


def measure_scene(falcor, graphs, scene, configs, args, log):
    runners = [make_runner(falcor, graphs, scene, name, args) for name in configs]
    pixels = args.size * args.size
    rows = []
    for repeat in range(args.repeats):
        for r in runners:
            r.restart()
        for _ in range(args.warmup):
            for r in runners:
                r.m.render_frame()
        sums = {r.name: {t: 0.0 for t in TIMERS} for r in runners}
        rays = {r.name: 0.0 for r in runners}
        for frame in range(args.frames):
            for r in run.rotated(runners, frame):
                r.m.render_frame()
                timings = r.m.stats["timings"]
                s = sums[r.name]
                s["frame"] += r.m.stats["frameMs"]
                for t in TIMERS[1:]:
                    s[t] += timings.get(t, 0.0)
                rays[r.name] += r.m.stats["passes"]["ReSTIRDI"]["shadowRays.final"] / pixels
        for r in runners:
            row = {"scene": scene, "config": r.name, "repeat": repeat, "frames": args.frames}
            row.update({f"ms.{t}": sums[r.name][t] / args.frames for t in TIMERS})
            row["finalRaysPerPixel"] = rays[r.name] / args.frames
            vc = r.m.stats["passes"].get("VisCache")
            row["vc.fallback"] = vc.get("fallback", "") if vc else ""
            rows.append(row)
        log(f"{scene}: repeat {repeat + 1}/{args.repeats} done")
    return rows


def summarize(rows):
    """Per scene: means, ratios to Full and the final-stage share, each with its interval."""
    summary = {}
    for scene in dict.fromkeys(r["scene"] for r in rows):
        by = {}
        for r in rows:
            if r["scene"] == scene:
                by.setdefault(r["config"], []).append(r)
        for v in by.values():
            v.sort(key=lambda r: r["repeat"])
        out = {}
        full, none = by.get("Full"), by.get("None")
        for name, reps in by.items():
            entry = {"ms": {t: sum(r[f"ms.{t}"] for r in reps) / len(reps) for t in TIMERS},
                     "finalRaysPerPixel": sum(r["finalRaysPerPixel"] for r in reps) / len(reps),
                     "fallback": any(r["vc.fallback"] == 1.0 for r in reps)}
            if full and name != "Full" and len(reps) >= 2:
                entry["frameRatio"] = stats.ratio_interval([r["ms.frame"] for r in reps], [r["ms.frame"] for r in full])
                entry["restirRatio"] = stats.ratio_interval([r["ms.ReSTIRDI"] for r in reps],
                                                            [r["ms.ReSTIRDI"] for r in full])
            if full and none and CONFIGS[name][0] == "VisCache" and len(reps) >= 2:
                shares = [(final_ms(r) - final_ms(n)) / (final_ms(f) - final_ms(n)) for r, f, n in zip(reps, full, none)]
                mean, half, _, _ = stats.mean_interval(shares)
                entry["finalShare"] = (mean, mean - half, mean + half)
            out[name] = entry
        summary[scene] = out
    return summary


def print_summary(summary):
    for scene, configs in summary.items():
        print(f"\n{scene}")
        print(f"  {'config (* fallback)':<18}{'frame':>6}{'cand':>8}{'temp':>8}{'spat':>8}{'final':>8}{'trace':>8}  "
              f"{'frame/Full [95 %]':<24}{'final share F [95 %]':<24}rays/px")
        for name, e in configs.items():
            ms = e["ms"]

            def ci(key):
                if key not in e:
                    return ""
                m, lo, hi = e[key]
                return f"{m:.3f} [{lo:.3f}, {hi:.3f}]"
            print(f"  {name + (' *' if e.get('fallback') else ''):<18}{ms['frame']:>6.1f}" + "".join(f"{ms['ReSTIRDI.' + s]:>8.1f}" for s in STAGES) +
                  f"  {ci('frameRatio'):<24}{ci('finalShare'):<24}{e['finalRaysPerPixel']:.3f}" +
                  (f"  {e['table']['entries']:,} entries, occupancy {100 * e['table']['occupancy']:.1f} %, "
                   f"{e['table']['evictionsPerFrame']:.0f} evictions/frame" if "table" in e else ""))


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--suite", choices=sorted(SUITES), default="tracing",
                        help="scenes and configurations (tracing: Pillars and City, every configuration; "
                             "shipped: every benchmark scene, the shipped graph; capacity: the table's size and subgroup combining, with occupancy; quick: a smoke run)")
    parser.add_argument("--scenes", nargs="+", help="override the suite's scenes")
    parser.add_argument("--configs", nargs="+", choices=sorted(CONFIGS), help="override the suite's configurations")
    parser.add_argument("--size", type=int, default=256)
    parser.add_argument("--frames", type=int, default=32)
    parser.add_argument("--warmup", type=int, default=4)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--output-dir", help="default results/bench-cost-<suite>")
    args = parser.parse_args(argv)
    args.scenes = args.scenes or SUITES[args.suite]["scenes"]
    args.configs = args.configs or SUITES[args.suite]["configs"]
    args.output_dir = args.output_dir or os.path.join(run.RESULTS, f"bench-cost-{args.suite}")
    for key in ("size", "frames"):
        if getattr(args, key) < 1:
            parser.error(f"--{key} must be at least 1")
    if args.repeats < 2:
        parser.error("--repeats must be at least 2 (every ratio carries an interval over the repeats)")
    if args.warmup < 1:
        parser.error("--warmup must be at least 1 (lavapipe compiles a pipeline at its first dispatch)")
    if "Full" not in args.configs:
        parser.error("--configs: every ratio is against Full, which must be measured")
    unknown = [s for s in args.scenes if s not in run.HARD_SCENES and not os.path.exists(run.scene_path(s))]
    if unknown:
        parser.error(f"--scenes: no scene '{unknown[0]}'")
    run.generate_hard_scenes(args.scenes)
    import falcor
    graphs = run.load_graph_script()
    start = time.monotonic()
    load_before = run.load_average()
    git = run.git_info()  # recorded before rendering: the tree may move on while a long run goes
    rows, triangles, occupancy = [], {}, {}

    def log(text):
        print(f"[{run.fmt_s(time.monotonic() - start)}] {text}", file=sys.stderr, flush=True)
    for scene in args.scenes:
        m = falcor.Mogwai(width=8, height=8)
        m.load_scene(run.scene_path(scene))
        triangles[scene] = m.scene_triangle_count
        del m
        rows += measure_scene(falcor, graphs, scene, args.configs, args, log)
        if SUITES[args.suite].get("occupancy"):
            occupancy[scene] = measure_occupancy(falcor, graphs, scene, args.configs, args)
            log(f"{scene}: occupancy counted")
    summary = summarize(rows)
    for scene, per_config in occupancy.items():
        for name, o in per_config.items():
            summary[scene][name]["table"] = o
    print_summary(summary)
    os.makedirs(args.output_dir, exist_ok=True)
    with open(os.path.join(args.output_dir, "cost.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    meta = {"command": " ".join([COST_COMMAND, *argv]), "suite": args.suite, "git": git,
            "machine": run.machine_info(falcor.device().name),
            "loadAverage": {"before": load_before, "after": run.load_average()},
            "settings": {k: v for k, v in vars(args).items() if k != "output_dir"},
            "configs": {n: CONFIGS[n] for n in args.configs}, "triangles": triangles,
            "seconds": round(time.monotonic() - start, 1), "summary": summary}
    with open(os.path.join(args.output_dir, "cost.json"), "w") as f:
        json.dump(meta, f, indent=1)
        f.write("\n")
    print(f"\n{len(rows)} rows -> {os.path.relpath(args.output_dir, ROOT)}/cost.csv, cost.json "
          f"({time.monotonic() - start:.0f} s)")


def fmt_interval(value):
    m, lo, hi = value
    return f"{m:.3f} [{lo:.3f}, {hi:.3f}]"


def markdown_section(data, images=None):
    """The RESULTS.md section of one cost.py run (report.py --section cost-<suite>)."""
    s = data["settings"]
    tables = any("table" in e for configs in data["summary"].values() for e in configs.values())
    lines = [f"## What the cache costs: {data['suite']} suite", "",
             f"`{data['command']}` — {s['size']}×{s['size']}, the configurations round-robin in one process, "
             f"{s['warmup']} warm-up frames then {s['frames']} measured, {s['repeats']} paired repeats "
             f"(95 % intervals over them); GPU ms per ReSTIR stage from the timer regions, every configuration "
             f"in the unbiased pipeline (biasCorrection RayTraced). {data['machine']['cpu']}, Mesa "
             f"{data['machine']['mesa']}; {data['seconds'] / 60:.0f} min; commit `{data['git']['commit'][:12]}`"
             + (" (with uncommitted changes)" if data["git"].get("dirtyFiles") else "") + ".", "",
             "F = (T_final − T_final(None)) / (T_final(Full) − T_final(None)): what a configuration's final visibility "
             "costs as a share of what tracing every final ray costs (T_final counts every dispatch final visibility "
             "uses: with compacted tracing, the shading stage and `finalTrace`). `VisCache` is the shipped graph "
             "(it falls back to tracing on small, uncluttered scenes: below `fallbackTriangles` and `fallbackBoxCrossings`); `.cache` and the other cache rows keep the cache "
             "on every scene." + (f" ({data['relabelled']}.)" if data.get("relabelled") else "") + (" Table entries, occupancy (live entries / capacity) and evictions per frame: the "
             "same configuration rendered once more, its warm-up and measured frames, with statistics on." if tables else ""), "",
             "| scene (triangles) | config | ms/frame | candidates | temporal | spatial | final | finalTrace | "
             "frame / Full | ReSTIRDI / Full | F | final rays/px |" + (" table entries | occupancy | evictions/frame |" if tables else ""),
             "|---|---|---:|---:|---:|---:|---:|---:|---|---|---|---:|" + ("---:|---:|---:|" if tables else "")]
    for scene, configs in data["summary"].items():
        tri = data.get("triangles", {}).get(scene)
        label = f"{scene} ({tri:,})" if tri else scene
        for name, e in configs.items():
            ms = e["ms"]
            shown = f"`{name}`" + (" (falls back)" if e.get("fallback") else "")
            cells = [label, shown, f"{ms['frame']:.1f}"] + [f"{ms['ReSTIRDI.' + st]:.1f}" for st in STAGES]
            cells += [fmt_interval(e["frameRatio"]) if "frameRatio" in e else "—",
                      fmt_interval(e["restirRatio"]) if "restirRatio" in e else "—",
                      fmt_interval(e["finalShare"]) if "finalShare" in e else "—", f"{e['finalRaysPerPixel']:.3f}"]
            if tables:
                t = e.get("table")
                cells += [f"{t['entries']:,}", f"{100 * t['occupancy']:.1f} %", f"{t['evictionsPerFrame']:.0f}"] if t else ["—"] * 3
            lines.append("| " + " | ".join(cells) + " |")
            label = ""
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    run.run_main(main)
