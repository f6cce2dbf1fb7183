#!/usr/bin/python3
"""Markdown for the VisCache pass's fallback checked on scenes it was not tuned on: per scene
what the rule decides (fall back to tracing every final ray, or keep the cache), and what each
choice measured, so that a wrong decision shows with its cost.

    PYTHONPATH=build/release/bin /usr/bin/python3 scripts/bench/run.py --suite fallback
    /usr/bin/python3 scripts/bench/report_fallback.py [--results results/bench-fallback]

The run is run.py's hard-suite machinery on the scenes of its "fallback" suite with four
configurations: unbiased Full (the base of run.py's other ratios), the cache's pipeline with
the cache (VisCache.target, fallback off), the same pipeline without it (Full.unshadowed: what
the pass falls back to) and the graph as shipped (Shipped, whose rule decides). Every number is
computed from run.json's rows with report_hard's rules (paired repeats, geometric means, 95 %
intervals); the rule's decision is read from the run itself: Shipped traced exactly the final
rays Full.unshadowed traced (it fell back) or fewer (it kept the cache).
"""
import argparse
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, HERE)
import report_hard  # noqa: E402
import stats  # noqa: E402
from summary import Results  # noqa: E402

FALLBACK_COMMAND = "PYTHONPATH=build/release/bin /usr/bin/python3 scripts/bench/run.py --suite fallback"
CACHE, TRACE, SHIPPED = "VisCache.target", "Full.unshadowed", "Shipped"


def scene_label(scene):
    """A generated variant is named by its folder (City.detail0.4), a committed scene by its name."""
    if scene.endswith(".gltf"):
        return os.path.basename(os.path.dirname(scene))
    return scene


def fell_back(res, scene):
    """Whether the shipped graph fell back: then it is Full.unshadowed exactly, final rays and all."""
    shipped, traced = res.rays(scene, SHIPPED, "final"), res.rays(scene, TRACE, "final")
    return abs(shipped - traced) <= 1e-9 * max(1.0, traced)


def cache_against_tracing(res, data, scene):
    """The cache's pipeline against the same pipeline tracing every final ray, paired per repeat:
    (ms ratio, equal-time relMSE ratio, equal-frame relMSE ratio), each (value, low, high)."""
    floor = data["references"][scene].get("relMSEFloor", 0.0)
    seeds = res.seeds(scene, CACHE)
    ms = stats.ratio_interval([res.ms(scene, CACHE, s) for s in seeds], [res.ms(scene, TRACE, s) for s in seeds])
    equal_time = report_hard.log_interval([res.equal_time_ratio(scene, CACHE, TRACE, s, floor) for s in seeds])
    frames = res.frames
    equal_frame = report_hard.log_interval([res.rel_curve(scene, CACHE, s, floor)[frames] /
                                            res.rel_curve(scene, TRACE, s, floor)[frames] for s in seeds])
    return ms, equal_time, equal_frame


def verdict(falls_back, equal_time):
    """Right when the choice it made is not measured worse than the other: the interval of the
    cache's equal-time ratio against tracing lies on the chosen side of 1 or contains 1."""
    _, low, high = equal_time
    if not (math.isfinite(low) and math.isfinite(high)):
        return "n/a"
    if low <= 1.0 <= high:
        return "no difference resolved"
    cache_better = high < 1.0
    return "right" if cache_better != falls_back else "wrong"


def markdown_section(data):
    res = Results(data)
    s = data["settings"]
    git = data.get("git", {})
    out = ["## The fallback on scenes it was not tuned on", "",
           f"`{FALLBACK_COMMAND}` ({len(s['scenes'])} scenes at {s['width']}×{s['height']}, {s['frames']} frames, "
           f"{len(res.seeds(s['scenes'][0], CACHE))} repeats; commit `{git.get('commit', 'unknown')[:12]}`, "
           f"run time {data['seconds']:.0f} s). The pass falls back to tracing every final ray below "
           "`fallbackTriangles` triangles unless a random line crosses `fallbackBoxCrossings` or more triangle "
           "bounding boxes; falling back leaves the cache's pipeline without the cache (Full.unshadowed). Ratios are "
           "the cache's pipeline with the cache over the same pipeline tracing every final ray (< 1: the cache pays), "
           "geometric means over paired repeats [95 %]; \"right\" when the interval lies on the side the rule chose, "
           "\"no difference resolved\" when it contains 1 (either choice is as good), \"wrong\" otherwise.", "",
           "| scene | triangles | box crossings | rule | ms ratio | equal-frame relMSE ratio | equal-time relMSE ratio | decision |",
           "|---|---:|---:|---|---:|---:|---:|---|"]
    for scene in s["scenes"]:
        ref = data["references"][scene]
        crossings = ref.get("boxCrossings")
        ms, equal_time, equal_frame = cache_against_tracing(res, data, scene)
        falls_back = fell_back(res, scene)
        out.append(f"| {scene_label(scene)} | {ref.get('triangles', 0):,} | "
                   f"{'n/a' if crossings is None else f'{crossings:.1f}'} | {'falls back' if falls_back else 'cache'} | "
                   f"{report_hard.ratio_text(*ms)} | {report_hard.ratio_text(*equal_frame)} | "
                   f"{report_hard.ratio_text(*equal_time)} | {verdict(falls_back, equal_time)} |")
    return "\n".join(out) + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--results", default=os.path.join(ROOT, "results", "bench-fallback"))
    args = parser.parse_args()
    try:
        data = report_hard.load_run(args.results)
    except (OSError, ValueError) as e:
        sys.exit(f"error: {args.results}: {e} (run `{FALLBACK_COMMAND}` first)")
    print(markdown_section(data), end="")


if __name__ == "__main__":
    main()
