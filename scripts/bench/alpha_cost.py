#!/usr/bin/python3
"""What alpha testing costs the shadow rays, and what the cache saves on foliage: the Foliage
hard scene (36,864 alpha-masked leaf cards) in three variants that differ only in its leaf
material, each rendered by ReSTIR DI with full final visibility (Full), none (None) and the
cache (VisCache.cache: the cache on, no fallback), all nine runners round-robin in one process
at 128x128:

    PYTHONPATH=build/release/bin /usr/bin/python3 scripts/bench/alpha_cost.py

  mask      alphaMode MASK, cutoff 0.5: the scene as generated (real leaf shapes);
  all-pass  alphaMode MASK, cutoff 0: every texel passes, so visibility is that of opaque cards,
            but every card a ray meets still runs the candidate loop and its texel fetch;
  opaque    alphaMode OPAQUE: the cards are opaque triangles (the opaque fast path).

all-pass / opaque, at equal visibility, is the price of the alpha test itself; mask / opaque
adds what the holes change (rays travel further through the crowns). F, the final-stage share
(cost.py), is the cache's final visibility cost as a fraction of tracing every final ray, per
variant. Prints every ratio with a 95 % interval over --repeats paired repeats (run.rotated
order) and writes results/bench-alpha/alpha.json.
"""
import argparse
import json
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cost  # noqa: E402
import run  # noqa: E402
import stats  # noqa: E402

ALPHA_COMMAND = "PYTHONPATH=build/release/bin /usr/bin/python3 scripts/bench/alpha_cost.py"
VARIANTS = {"mask": ("MASK", 0.5), "all-pass": ("MASK", 0.0), "opaque": ("OPAQUE", None)}
CONFIGS = ["Full", "None", "VisCache.cache"]


def write_variants(directory):
    """Foliage.<variant>.gltf beside the generated Foliage.gltf (sharing its .bin)."""
    source = os.path.join(run.HARD_SCENE_DIR, "Foliage.gltf")
    with open(source) as f:
        gltf = json.load(f)
    paths = {}
    for name, (mode, cutoff) in VARIANTS.items():
        variant = json.loads(json.dumps(gltf))
        leaf = next(m for m in variant["materials"] if m["name"] == "Leaf")
        leaf["alphaMode"] = mode
        leaf.pop("alphaCutoff", None)
        if cutoff is not None:
            leaf["alphaCutoff"] = cutoff
        paths[name] = os.path.join(directory, f"Foliage.{name}.gltf")
        with open(paths[name], "w") as f:
            json.dump(variant, f)
    return paths


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--size", type=int, default=128)
    parser.add_argument("--warmup", type=int, default=2)
    parser.add_argument("--frames", type=int, default=8)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--output-dir", default=os.path.join(run.RESULTS, "bench-alpha"))
    args = parser.parse_args(argv)
    run.generate_hard_scenes(["Foliage"])
    paths = write_variants(run.HARD_SCENE_DIR)
    import falcor
    graphs = run.load_graph_script()
    git = run.git_info()
    start = time.monotonic()
    runners = [(variant, cost.make_runner(falcor, graphs, path, config, args))
               for variant, path in paths.items() for config in CONFIGS]
    rows = {(v, r.name): [] for v, r in runners}
    for repeat in range(args.repeats):
        for _, r in runners:
            r.restart()
        for _ in range(args.warmup):
            for _, r in runners:
                r.m.render_frame()
        sums = {(v, r.name): {t: 0.0 for t in cost.TIMERS} for v, r in runners}
        for frame in range(args.frames):
            for v, r in run.rotated(runners, frame):
                r.m.render_frame()
                s = sums[(v, r.name)]
                s["frame"] += r.m.stats["frameMs"]
                for t in cost.TIMERS[1:]:
                    s[t] += r.m.stats["timings"].get(t, 0.0)
        for key, s in sums.items():
            rows[key].append({f"ms.{t}": s[t] / args.frames for t in cost.TIMERS})
        print(f"[{run.fmt_s(time.monotonic() - start)}] repeat {repeat + 1}/{args.repeats}", file=sys.stderr, flush=True)

    def final(variant, config):
        return [cost.final_ms(row) for row in rows[(variant, config)]]

    def traced(variant):  # what tracing every final ray adds to the final stage
        return [f - n for f, n in zip(final(variant, "Full"), final(variant, "None"))]

    summary = {"frameMs": {f"{v}.{c}": sum(r["ms.frame"] for r in rows[(v, c)]) / args.repeats for v in VARIANTS for c in CONFIGS},
               "finalTraceMs": {v: sum(traced(v)) / args.repeats for v in VARIANTS},
               "traceRatio": {"all-pass/opaque": stats.ratio_interval(traced("all-pass"), traced("opaque")),
                              "mask/opaque": stats.ratio_interval(traced("mask"), traced("opaque"))},
               "frameRatioFull": {"all-pass/opaque": stats.ratio_interval([r["ms.frame"] for r in rows[("all-pass", "Full")]],
                                                                          [r["ms.frame"] for r in rows[("opaque", "Full")]]),
                                  "mask/opaque": stats.ratio_interval([r["ms.frame"] for r in rows[("mask", "Full")]],
                                                                      [r["ms.frame"] for r in rows[("opaque", "Full")]])},
               "cacheFrameRatio": {v: stats.ratio_interval([r["ms.frame"] for r in rows[(v, "VisCache.cache")]],
                                                           [r["ms.frame"] for r in rows[(v, "Full")]]) for v in VARIANTS},
               "finalShare": {}}
    for v in VARIANTS:
        shares = [(c - n) / (f - n) for c, f, n in zip(final(v, "VisCache.cache"), final(v, "Full"), final(v, "None"))]
        mean, half, _, _ = stats.mean_interval(shares)
        summary["finalShare"][v] = (mean, mean - half, mean + half)
    print(f"\nFoliage at {args.size}x{args.size}, {args.frames} frames x {args.repeats} repeats")
    for v in VARIANTS:
        print(f"  {v:<9} ms/frame Full {summary['frameMs'][v + '.Full']:.1f}, None {summary['frameMs'][v + '.None']:.1f}, "
              f"VisCache {summary['frameMs'][v + '.VisCache.cache']:.1f}; tracing every final ray {summary['finalTraceMs'][v]:.1f} ms; "
              f"VisCache/Full frame {cost.fmt_interval(summary['cacheFrameRatio'][v])}; F {cost.fmt_interval(summary['finalShare'][v])}")
    for k, value in summary["traceRatio"].items():
        print(f"  final-ray tracing time {k}: {cost.fmt_interval(value)}; Full frame {cost.fmt_interval(summary['frameRatioFull'][k])}")
    os.makedirs(args.output_dir, exist_ok=True)
    meta = {"command": (ALPHA_COMMAND + " " + " ".join(argv)).strip(), "suite": "alpha",
            "git": git, "machine": run.machine_info(falcor.device().name), "settings": vars(args),
            "seconds": round(time.monotonic() - start, 1), "summary": summary, "rows": {f"{v}.{c}": r for (v, c), r in rows.items()}}
    with open(os.path.join(args.output_dir, "alpha.json"), "w") as f:
        json.dump(meta, f, indent=1)
        f.write("\n")


def markdown_section(data, images=None):
    """The RESULTS.md section of one alpha_cost.py run (report.py --section alpha-cost)."""
    s, m = data["settings"], data["summary"]
    lines = [f"## What alpha testing costs, and the cache on foliage", "",
             f"`{data['command']}` — the Foliage hard scene (36,864 alpha-masked leaf cards) at {s['size']}×{s['size']} "
             f"in three variants of its leaf material, each with ReSTIR DI Spatiotemporal and full final visibility "
             f"(`Full`), none (`None`) and the cache on (`VisCache.cache`, no fallback): nine runners round-robin in one "
             f"process, {s['warmup']} warm-up and {s['frames']} measured frames, {s['repeats']} paired repeats (95 % "
             f"intervals over them). `mask`: alphaMode MASK at cutoff 0.5, the scene as generated; `all-pass`: MASK at "
             f"cutoff 0, so every texel passes — the visibility of opaque cards, but every card a ray meets runs the "
             f"candidate loop and its texel fetch; `opaque`: alphaMode OPAQUE (the opaque fast path). 'final rays' is "
             f"T_final(Full) − T_final(None), what tracing every final ray costs; F = (T_final − T_final(None)) / "
             f"(T_final(Full) − T_final(None)) is the cache's share of it. {data['machine']['cpu']}, Mesa "
             f"{data['machine']['mesa']}; {data['seconds'] / 60:.0f} min; commit `{data['git']['commit'][:12]}`"
             + (" (with uncommitted changes)" if data["git"].get("dirtyFiles") else "") + ".", "",
             "| variant | ms/frame Full | None | VisCache | final rays (ms) | VisCache / Full frame | F |",
             "|---|---:|---:|---:|---:|---|---|"]
    for v in VARIANTS:
        lines.append(f"| `{v}` | {m['frameMs'][v + '.Full']:.1f} | {m['frameMs'][v + '.None']:.1f} | "
                     f"{m['frameMs'][v + '.VisCache.cache']:.1f} | {m['finalTraceMs'][v]:.1f} | "
                     f"{cost.fmt_interval(m['cacheFrameRatio'][v])} | {cost.fmt_interval(m['finalShare'][v])} |")
    lines += ["", "| ratio | final rays | Full frame |", "|---|---|---|"]
    for k in m["traceRatio"]:
        lines.append(f"| {k} | {cost.fmt_interval(m['traceRatio'][k])} | {cost.fmt_interval(m['frameRatioFull'][k])} |")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    run.run_main(main)
