#!/usr/bin/python3
"""Markdown for the hard-scene suite (scripts/bench/run.py --suite hard): every configuration
against unbiased Full on Canopy, NightCity, Gratings and Fans, with intervals from the
independent round-robin repeats, relMSE without the reference's own noise and bias verdicts
corrected for the number of tests (Holm).

    /usr/bin/python3 scripts/bench/report_hard.py [--results results/bench-hard]   # prints the section

As a module: markdown_section(data) -> str (report.py puts it into docs/RESULTS.md). Every
number is computed here from run.json's rows; the rules:

- a repeat is one seed: all configurations of a scene render round-robin in it, so a ratio of
  two configurations pairs their values of the same repeat;
- ms/frame: a repeat's mean frameMs over its measured frames from frame 2 on; mean ± the
  Student-t 95 % half-width over repeats; ms ratio: geometric mean of the paired ratios with
  its interval (stats.ratio_interval);
- relMSE after n frames: ErrorMeasure's, minus the reference's noise floor (estimated from its
  two independent halves, stats.reference_noise_floor), which is the two-half estimator
  stats.cross_relative_mse; the section says on which scenes the floor is under 10 % of every
  relMSE it reports (elsewhere the denominator's bias is not small);
- equal time as in docs/RESULTS.md's headline (Results.equal_time_ratio), per repeat, then the
  geometric mean and its interval;
- bias: a repeat's signed error of the accumulated image's mean (the mean of its measured
  frames, images.csv) over the reference's image mean; mean ± 95 % interval over repeats, the reference's own image-mean variance added
  to the squared standard error; two-sided t tests, Holm-corrected over every test of the
  section; "detectable" is the bias this test finds with 90 % power.
"""
import argparse
import gzip
import json
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, HERE)
import stats  # noqa: E402
from summary import Results  # noqa: E402

HARD_COMMAND = "PYTHONPATH=build/release/bin /usr/bin/python3 scripts/bench/run.py --suite hard"
TITLES = {"hard": "Hard scenes against unbiased Full", "hard_power": "Unbiasedness at full power",
          "pmin": "pMin, the quality dial, against unbiased Full", "target": "µ in the RIS target, tuned"}
POWER_COMMAND = "PYTHONPATH=build/release/bin /usr/bin/python3 scripts/bench/run.py --suite hard_power"
BASE = "Full"
STAGES = ["candidates", "temporal", "spatial", "final"]
ALPHA = 0.05
TARGET_DETECTABLE = 0.005  # the aim: 0.5 % of the image mean at 90 % power


def fmt(value, digits=3):
    return "n/a" if value is None or not math.isfinite(value) else f"{value:.{digits}f}"


def interval_text(mean, half, digits=3, scale=1.0, unit=""):
    if not (math.isfinite(mean) and math.isfinite(half)):
        return "n/a"
    return f"{scale * mean:.{digits}f} ± {scale * half:.{digits}f}{unit}"


def ratio_text(ratio, low, high, digits=3):
    if not all(math.isfinite(v) for v in (ratio, low, high)):
        return "n/a"
    return f"{ratio:.{digits}f} [{low:.{digits}f}, {high:.{digits}f}]"


def log_interval(values):
    """Geometric mean and 95 % interval of positive per-repeat ratios (nan if any is not)."""
    if len(values) < 2 or not all(math.isfinite(v) and v > 0.0 for v in values):
        return float("nan"), float("nan"), float("nan")
    mean, half, _, _ = stats.mean_interval([math.log(v) for v in values])
    return math.exp(mean), math.exp(mean - half), math.exp(mean + half)


def detectable_bias(se, dof):
    """The bias a two-sided 5 % t test detects with 90 % power (normal-shift approximation)."""
    return (stats.t_quantile(0.975, dof) + stats.t_quantile(0.9, dof)) * se


def scene_measures(res, data, scene):
    """Per configuration: the numbers of the scene's table (dicts), base first."""
    reference = data["references"][scene]
    floor = reference.get("relMSEFloor", 0.0)
    frames = res.frames
    seeds = res.seeds(scene, BASE)
    base_ms = [res.ms(scene, BASE, s) for s in seeds]
    base_rel = [res.rel_curve(scene, BASE, s, floor)[frames] for s in seeds]
    images = {(r["config"], r["seed"]): float(r["biasRel"]) for r in data["images"] if r["scene"] == scene}
    base_last = {s: images[(BASE, s)] for s in seeds}
    box_floor = reference.get("relMSEBoxFloor", 0.0)
    box = {(r["config"], r["seed"]): float(r["relMSEBox"]) - box_floor
           for r in data["images"] if r["scene"] == scene and "relMSEBox" in r}
    base_box = [box.get((BASE, s), float("nan")) for s in seeds]
    out = []
    for config in res.config_names:
        if not res.has(scene, config):
            continue
        if res.seeds(scene, config) != seeds:
            raise ValueError(f"{scene} {config}: repeats {res.seeds(scene, config)} differ from {BASE}'s {seeds}")
        ms = [res.ms(scene, config, s) for s in seeds]
        rel = [res.rel_curve(scene, config, s, floor)[frames] for s in seeds]
        last = {s: images[(config, s)] for s in seeds}
        rel_box = [box.get((config, s), float("nan")) for s in seeds]
        bias = stats.mean_interval([last[s] for s in seeds], extra_variance=reference.get("meanVarianceRel", 0.0))
        # Paired with Full in the same repeat: the reference's error and the shared noise cancel.
        added = stats.mean_interval([last[s] - base_last[s] for s in seeds]) if config != BASE else None
        out.append({
            "config": config,
            "rays": {stage: res.rays(scene, config, stage) for stage in STAGES},
            "shadowRays": res.rays(scene, config),
            # Every ray: shadow rays and the BRDF candidates' closest-hit rays.
            "allRays": res.rays(scene, config) + res.mean(scene, config, "brdfRaysPerPixel"),
            "ms": stats.mean_interval(ms)[:2],
            "msRatio": stats.ratio_interval(ms, base_ms) if config != BASE else None,
            "relMSE": stats.mean_interval(rel)[:2],
            "equalFrame": log_interval([a / b if b > 0 else float("nan") for a, b in zip(rel, base_rel)])
            if config != BASE else None,
            "equalTime": log_interval([res.equal_time_ratio(scene, config, BASE, s, floor) for s in seeds])
            if config != BASE else None,
            # Runs written before images.csv had the column: n/a.
            "relMSEBox": stats.mean_interval(rel_box)[:2] if all(map(math.isfinite, rel_box)) else (math.nan, math.nan),
            "equalFrameBox": log_interval([a / b if b > 0 else float("nan") for a, b in zip(rel_box, base_box)])
            if config != BASE else None,
            "bias": bias, "detectable": detectable_bias(bias[2], len(seeds) - 1), "repeats": len(seeds),
            # The two parts of the bias test's variance: the repeats' (shrinks with more of them)
            # and the reference's image mean (shrinks only with a longer reference).
            "repeatVariance": bias[2] ** 2 - reference.get("meanVarianceRel", 0.0),
            "referenceVariance": reference.get("meanVarianceRel", 0.0),
            "added": added,
        })
    return out


FLOOR_SHARE = 0.1  # a floor below a tenth of every relMSE reported leaves the denominator's bias small


def floor_shares(scenes, measures, data):
    """Per scene the largest floor / relMSE over the relMSEs its table reports (per pixel and,
    where measured, after the box filter, each against its own floor)."""
    shares = {}
    for scene in scenes:
        ref = data["references"][scene]
        pairs = [(ref.get("relMSEFloor", 0.0), m["relMSE"][0]) for m in measures[scene]]
        if "relMSEBoxFloor" in ref:
            pairs += [(ref["relMSEBoxFloor"], m["relMSEBox"][0]) for m in measures[scene]]
        ratios = [floor / rel if rel > 0 else math.inf for floor, rel in pairs if math.isfinite(rel)]
        shares[scene] = max(ratios, default=math.nan)
    return shares


def floor_statement(scenes, measures, data):
    """Which scenes' relMSEs the reference is long enough for (floor under FLOOR_SHARE of each)."""
    shares = floor_shares(scenes, measures, data)
    good = [scene for scene in scenes if shares[scene] < FLOOR_SHARE]
    short = [f"{scene} (up to {shares[scene]:.2f})" for scene in scenes if not shares[scene] < FLOOR_SHARE]
    text = (f"The floor is below {100 * FLOOR_SHARE:.0f} % of every relMSE reported on "
            f"{', '.join(good) if good else 'no scene'}")
    if short:
        text += (f"; it is not on {', '.join(short)}: there the relMSEs and their ratios carry that bias, and a "
                 "longer reference (`--ref-spp`) is what removes it")
    return text + "."


def bias_verdicts(scenes, measures):
    """{(scene, config): (rejected, p_Holm)} against the reference and {(scene, config, BASE):
    ...} paired with unbiased Full: two families in one, Holm over all of them."""
    tests, p_values = [], []
    for scene in scenes:
        for m in measures[scene]:
            tests.append((scene, m["config"]))
            p_values.append(m["bias"][3])
            if m["added"]:
                tests.append((scene, m["config"], BASE))
                p_values.append(m["added"][3])
    rejected, adjusted = stats.holm(p_values, ALPHA)
    return {key: (rej, adj) for key, rej, adj in zip(tests, rejected, adjusted)}


def config_line(c, settings):
    restir = c.get("properties", {}).get("restir")
    return (f"`{c['name']}` (final visibility {c['visibility']}, biasCorrection {c['biasCorrection']}, preset `{c['preset']}`"
            + (f", ReSTIRDI {restir}" if restir else "") + ")")


def markdown_section(data, images=None):
    """The section's Markdown; with `images` (a folder beside the report) the hard suites also
    draw their speed-against-error plot there and link it."""
    res = Results(data)
    s = data["settings"]
    frames, size = s["frames"], f"{s['width']}×{s['height']}"
    measures = {scene: scene_measures(res, data, scene) for scene in s["scenes"]}
    # Runs written before images.csv had relMSEBox get no 4×4 columns.
    has_box = all("relMSEBox" in r for r in data["images"]) and bool(data["images"])
    box = data["references"][s["scenes"][0]].get("box", "n/a")
    suite = s.get("suite", "hard")
    power = suite == "hard_power"
    verdicts = bias_verdicts(s["scenes"], measures)
    plot = None
    if images and suite in ("hard", "hard_quick"):
        import plots
        os.makedirs(images, exist_ok=True)
        biased = {(scene, m["config"]) for scene in s["scenes"] for m in measures[scene]
                  if verdicts.get((scene, m["config"]), (False,))[0] or verdicts.get((scene, m["config"], BASE), (False,))[0]}
        plot = plots.hard_tradeoff(s["scenes"], measures, biased, os.path.join(images, "hard_tradeoff.png"))

    out = [f"## {TITLES.get(suite, TITLES['hard'])}", ""]
    if suite == "pmin":
        out.append("The shipped graph (the cache in the unbiased pipeline, no cacheSelection) at five values of "
                   "VisCache's `pMin`, the lowest trace probability: where the cache is sure (µ near 0 or 1) a "
                   "query traces with probability pMin and a traced ray weighs up to 1/pMin, so pMin sets both "
                   "the largest saving (1 − pMin of the final rays) and the variance it costs.")
        out.append("")
    if power:
        kinds = ", ".join(f"{scene} ({'animated' if scene in res.animated else 'static'})" for scene in s["scenes"])
        out.append(f"The unbiasedness test of unbiased Full and of the shipped graph (`VisCache`) on {kinds}, sized "
                   f"for the aim of {100 * TARGET_DETECTABLE:.1f} % of the image mean at 90 % power (`None`, no "
                   f"final ray, where measured, is the configuration the test must find biased).")
        out.append("")
    out.append(f"`{data['command']}`: {', '.join(s['scenes'])} at {size}, ReSTIR DI {', '.join(s['modes'])}; per "
               f"configuration and repeat {s['warmup']} warm-up frames, a restart, then {frames} measured frames; "
               f"{s['seeds']} repeats (seeds {s.get('firstSeed', 0)}…{s.get('firstSeed', 0) + s['seeds'] - 1}), in "
               f"each of which every configuration of a scene renders round-robin. Run time {data['seconds']:.0f} s on {data['machine']['cpu']} "
               f"({data['machine']['device']}); commit `{data['git']['commit'][:12]}`"
               + (f" with local changes to {', '.join(data['git']['dirtyFiles'])}" if data['git']['dirtyFiles'] else "")
               + ".")
    out.append("")
    out.append("Configurations (every ratio is against `Full`, unbiased Full):")
    out += [f"- {config_line(c, s)}" for c in s["configs"]]
    out.append("")
    out.append("References: DirectLighting, two independent halves A and B (seeds "
               f"{s['referenceSeed']} and {s['referenceSeed'] + 1}) averaged into R. The relMSE floor is the relMSE the "
               "reference's own noise adds, estimated from the halves and subtracted from every relMSE below: per "
               "pixel the same as the two-half estimator mean((x − A)(x − B) / (R² + ε)) "
               "(`stats.cross_relative_mse`), whose numerator holds none of the reference's noise; its denominator "
               "R² still does, a bias that grows with the floor. " + floor_statement(s["scenes"], measures, data))
    out.append("")
    out.append("| scene | triangles (each mesh once) | lights | reference spp | relMSE floor | "
               + (f"relMSE floor {box}×{box} | " if has_box else "") + "reference image-mean SE |")
    out.append("|---|---:|---:|---:|---:|" + ("---:|" if has_box else "") + "---:|")
    for scene in s["scenes"]:
        ref = data["references"][scene]
        counts = [f"{ref[k]:,}" if k in ref else "n/a" for k in ("triangles", "lights")]
        out.append(f"| {scene} | {counts[0]} | {counts[1]} | {ref['sidecar']['samplesPerPixel']} | "
                   f"{ref['relMSEFloor']:.5f} ± {1.96 * ref['relMSEFloorSE']:.5f} | "
                   + ((f"{ref['relMSEBoxFloor']:.6f} ± {1.96 * ref['relMSEBoxFloorSE']:.6f} | "
                       if "relMSEBoxFloor" in ref else "n/a | ") if has_box else "") +
                   f"{100 * math.sqrt(ref['meanVarianceRel']):.3f} % |")
    out.append("")
    out.append(f"Columns: shadow rays per pixel per frame by stage (candidates / temporal / spatial / final) and "
               f"in all; all rays/px: every ray the frame traced, shadow rays and the BRDF candidates' rays; ms/frame (host wall clock, frames 2–{frames}) mean ± 95 % half-width over repeats; "
               f"ms ratio, equal-frame and equal-time relMSE ratios against `Full`: geometric mean [95 % interval] "
               f"over repeats (< 1: better than Full); relMSE after {frames} frames, floor removed; "
               + (f"relMSE {box}×{box}: the same after a {box}×{box} box filter of image and reference (its own "
                  f"floor removed), the error a denoiser cannot remove: the filter divides independent noise by "
                  f"about {box}² and leaves a bias as it was; " if has_box else "")
               + f"bias: relative "
               f"error of the image mean against the reference ± 95 % interval; detectable: the bias that test "
               f"finds with 90 % power; bias − Full's: the paired difference from unbiased Full in the same repeat "
               f"(the reference's error and much shared noise cancel, so it sees smaller biases); verdicts: "
               f"Holm-corrected over all {len(verdicts)} bias tests of this section at α = {ALPHA}.")
    if plot:
        out += ["", f"![Speed against error on the hard scenes: ms/frame and equal-frame relMSE against unbiased "
                    f"Full per configuration, 95 % intervals; hollow where a bias is detected]"
                    f"(images/{os.path.basename(plot)})"]
    for scene in s["scenes"]:
        out += ["", f"### {scene}", ""]
        if scene in res.animated:
            out.append(f"Animated: the reference is the mean of the same {frames} clock frames, so only the "
                       f"relMSE after {frames} frames compares like with like; the equal-time ratio extrapolates "
                       f"the slower configuration's relMSE as 1/frames.")
            out.append("")
        out.append("| config | rays/px cand / temp / spat / final | shadow rays/px | all rays/px | ms/frame | ms ratio | relMSE | "
                   "equal-frame ratio | equal-time ratio | "
                   + (f"relMSE {box}×{box} | equal-frame ratio {box}×{box} | " if has_box else "")
                   + "bias | detectable | verdict | bias − Full's | verdict |")
        out.append("|---|---|---:|---:|---:|---:|---:|---:|---:|" + ("---:|---:|" if has_box else "")
                   + "---:|---:|---|---:|---|")
        for m in measures[scene]:
            mean, half = m["bias"][0], m["bias"][1]
            verdict = verdict_text(mean, *verdicts[(scene, m["config"])])
            if m["added"]:
                added = interval_text(m["added"][0], m["added"][1], digits=2, scale=100, unit=" %")
                added_verdict = verdict_text(m["added"][0], *verdicts[(scene, m["config"], BASE)])
            else:
                added, added_verdict = "–", "–"
            rays = " / ".join(fmt(m["rays"][stage]) for stage in STAGES)
            out.append(f"| {m['config']} | {rays} | {fmt(m['shadowRays'])} | {fmt(m['allRays'])} | {interval_text(*m['ms'], digits=1)} | "
                       f"{ratio_text(*m['msRatio']) if m['msRatio'] else '1'} | "
                       f"{interval_text(*m['relMSE'], digits=4)} | "
                       f"{ratio_text(*m['equalFrame']) if m['equalFrame'] else '1'} | "
                       f"{ratio_text(*m['equalTime']) if m['equalTime'] else '1'} | "
                       + (f"{interval_text(*m['relMSEBox'], digits=5)} | "
                          f"{ratio_text(*m['equalFrameBox']) if m['equalFrameBox'] else '1'} | " if has_box else "") +
                       f"{interval_text(mean, half, digits=2, scale=100, unit=' %')} | "
                       f"{100 * m['detectable']:.2f} % | {verdict} | {added} | {added_verdict} |")
    out += ["", "### What the hard scenes show" if suite.startswith("hard") and not power else "### What it shows", ""]
    out += findings(s["scenes"], measures, verdicts, has_box)
    return "\n".join(out).rstrip() + "\n"


def repeats_for_target(variance_per_repeat, reference_variance, max_repeats=10000):
    """What detects TARGET_DETECTABLE at 90 % power: the fewest repeats n (Student-t with n - 1
    degrees of freedom) with the reference as it is, or else the shortest reference k times as
    long (its variance / k) for which some n does."""
    for k in (1, 2, 4, 8, 16, 32, 64):
        for n in range(2, max_repeats):
            se = math.sqrt(variance_per_repeat / n + reference_variance / k)
            if detectable_bias(se, n - 1) <= TARGET_DETECTABLE:
                return f"about {n} repeats" + (f" and a reference {k}× as long" if k > 1 else "")
            if detectable_bias(math.sqrt(reference_variance / k), 10000) > TARGET_DETECTABLE:
                break  # no number of repeats gets there with this reference
    return "more than this model covers"


def verdict_text(mean, rejected, p_adjusted):
    if rejected:
        return ("darker" if mean < 0 else "brighter") + f" (p_Holm {p_adjusted:.2g})"
    return f"no bias detected (p_Holm {p_adjusted:.2g})"


def findings(scenes, measures, verdicts, has_box=True):
    """Sentences computed from the tables: does the metric see visibility (None against Full),
    and where do the cache configurations stand at equal time."""
    lines = []
    by = {scene: {m["config"]: m for m in measures[scene]} for scene in scenes}

    def none_worse(key):
        # Worse means the paired ratio's whole interval lies above 1, not just its mean.
        return [scene for scene in scenes if "None" in by[scene] and by[scene]["None"][key]
                and by[scene]["None"][key][1] > 1.0]

    detected = [scene for scene in scenes if verdicts.get((scene, "None"), (False,))[0]
                or verdicts.get((scene, "None", BASE), (False,))[0]]
    worse, worse_box = none_worse("equalFrame"), none_worse("equalFrameBox")
    if any("None" in by[scene] for scene in scenes):
        lines.append(f"- `None` (no final ray) has a larger relMSE than unbiased Full at equal frames (the paired "
                     f"ratio's 95 % interval above 1) on {len(worse)} of {len(scenes)} scenes "
                     f"({', '.join(worse) or 'none'}) per pixel"
                     + (f" and on {len(worse_box)} of {len(scenes)} ({', '.join(worse_box) or 'none'}) after the box "
                        "filter" if has_box else "") + "; its bias is detected (Holm) on "
                     f"{len(detected)} of {len(scenes)} ({', '.join(detected) or 'none'}).")
    full_biased = [scene for scene in scenes if verdicts.get((scene, BASE), (False,))[0]]
    lines.append(f"- Unbiased Full's own bias against the reference is detected on "
                 f"{', '.join(full_biased) if full_biased else 'no scene'}.")
    # Power: the repeats' share of the variance shrinks as 1/repeats, the reference's does not.
    needs = []
    for scene in scenes:
        m = by[scene].get(BASE)
        if m and math.isfinite(m["detectable"]) and m["detectable"] > 0:
            repeats = m["repeats"]
            need = repeats_for_target(m["repeatVariance"] * repeats, m["referenceVariance"])
            needs.append(f"{scene} {100 * m['detectable']:.2f} % (0.5 % needs {need})")
    lines.append(f"- Power: unbiased Full's detectable bias (90 % power) with these repeats: {'; '.join(needs)}.")
    # The rays a visibility rule decides (candidate + final) against unbiased Full's, with the
    # bias-correction rays (temporal + spatial, which no rule here touches) beside.
    def decided(m):
        return m["rays"]["candidates"] + m["rays"]["final"]

    ray_cells = {}
    for config in [c for c in by[scenes[0]] if c != BASE] if scenes else []:
        cells = []
        for scene in scenes:
            m, base = by[scene].get(config), by[scene].get(BASE)
            if m and base and decided(base) > 0:
                cells.append(f"{scene} {100 * (1 - decided(m) / decided(base)):.0f} % "
                             f"({fmt(decided(m))} of {fmt(decided(base))}; bias correction "
                             f"{fmt(m['rays']['temporal'] + m['rays']['spatial'])})")
        ray_cells[config] = cells
    if ray_cells:
        lines.append("- Candidate + final shadow rays per pixel, fewer than unbiased Full's by: " + "; ".join(
            f"`{config}` {', '.join(cells)}" for config, cells in ray_cells.items() if cells) + ".")
    for config in [c for c in by[scenes[0]] if c not in (BASE, "None")] if scenes else []:
        cells = []
        for scene in scenes:
            m = by[scene].get(config)
            if m and m["equalTime"]:
                cells.append(f"{scene} {ratio_text(*m['equalTime'])}")
        biased = [scene for scene in scenes if verdicts.get((scene, config), (False,))[0]
                  or verdicts.get((scene, config, BASE), (False,))[0]]
        lines.append(f"- `{config}`: equal-time relMSE ratio {'; '.join(cells)}; bias detected on "
                     f"{', '.join(biased) if biased else 'no scene'}.")
    return lines


def load_run(results):
    """run.json of a results folder, or the run.json.gz a committed one keeps (docs/data/)."""
    path = os.path.join(results, "run.json")
    if not os.path.exists(path) and os.path.exists(path + ".gz"):
        with gzip.open(path + ".gz", "rt") as f:
            return json.load(f)
    with open(path) as f:
        return json.load(f)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--results", default=os.path.join(ROOT, "results", "bench-hard"))
    args = parser.parse_args()
    try:
        data = load_run(args.results)
    except (OSError, ValueError) as e:
        sys.exit(f"error: {args.results}: {e} (run `{HARD_COMMAND}` first)")
    print(markdown_section(data), end="")


if __name__ == "__main__":
    main()
