#!/usr/bin/python3
"""Writes the measured results' Markdown; nothing in it is typed by hand.

    /usr/bin/python3 scripts/bench/report.py     # docs/RESULTS.md and README.md's table, from docs/data/ alone

With no option it writes docs/RESULTS.md and README.md's headline table from the runs committed
under docs/data/ (scripts/bench/results_data.py; the test test_committed_results checks that this
regenerates both byte for byte). With --results (or --section) it writes the sections of
uncommitted runs under results/ and their plots (docs/images/*.png), by default into
docs/RESULTS-ARCHIVE.md, which holds the sections measured before runs were committed:

    /usr/bin/python3 scripts/bench/report.py --results results/bench [--modes-results results/bench-modes256]
                                             [-o docs/RESULTS-ARCHIVE.md] [--images docs/images]

Every number is a value or a stated mean of rows of the run's CSV files (summary.py holds the
rules); the section "ReSTIR modes at 256×256" comes from the run.py --suite modes256 results when
they exist, and the sections of scripts/bench/report_dynamic.py (debug views, Orbit recovery)
follow when that file exists.
"""
import argparse
import gzip
import importlib.util
import json
import math
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, HERE)
from summary import Results, fit_exponent, run_modes, sweep, sweep_ratio  # noqa: E402
import report_hard  # noqa: E402
import alpha_cost  # noqa: E402
import cost  # noqa: E402

# docs/RESULTS.md holds the hard-scene section, the full-power unbiasedness test and the cache's
# cost between these markers, so that each can be regenerated alone (--section NAME) from its own
# run: (begin, end, title, command, the file of the run, the suites it may hold, its renderer).
SECTIONS = {"hard": ("<!-- hard-scenes: begin -->", "<!-- hard-scenes: end -->", "Hard scenes against unbiased Full",
                     report_hard.HARD_COMMAND, "run.json", ("hard", "hard_quick"), report_hard.markdown_section),
            "power": ("<!-- hard-power: begin -->", "<!-- hard-power: end -->", "Unbiasedness at full power",
                      report_hard.POWER_COMMAND, "run.json", ("hard_power",), report_hard.markdown_section),
            "cost-tracing": ("<!-- cost-tracing: begin -->", "<!-- cost-tracing: end -->",
                             "What the cache costs: tracing suite", cost.COST_COMMAND + " --suite tracing", "cost.json",
                             ("tracing", "quick"), cost.markdown_section),
            "cost-shipped": ("<!-- cost-shipped: begin -->", "<!-- cost-shipped: end -->",
                             "What the cache costs: shipped suite", cost.COST_COMMAND + " --suite shipped", "cost.json",
                             ("shipped", "quick"), cost.markdown_section),
            "cost-capacity": ("<!-- cost-capacity: begin -->", "<!-- cost-capacity: end -->",
                              "What the cache costs: capacity suite", cost.COST_COMMAND + " --suite capacity", "cost.json",
                              ("capacity",), cost.markdown_section),
            # The hard suite's configurations on Foliage alone (a run of its own, so the four-scene
            # section above stays the run it names; no plot, which would replace that run's).
            "hard-foliage": ("<!-- hard-foliage: begin -->", "<!-- hard-foliage: end -->",
                             "Foliage (alpha-tested leaves) against unbiased Full",
                             report_hard.HARD_COMMAND + " --scenes Foliage --output-dir results/bench-hard-foliage", "run.json",
                             ("hard",), lambda data, images: report_hard.markdown_section(data, None).replace(
                                 "## Hard scenes against unbiased Full", "## Foliage (alpha-tested leaves) against unbiased Full", 1)),
            "alpha-cost": ("<!-- alpha-cost: begin -->", "<!-- alpha-cost: end -->",
                           "What alpha testing costs, and the cache on foliage", alpha_cost.ALPHA_COMMAND, "alpha.json",
                           ("alpha",), alpha_cost.markdown_section)}

MODES_COMMAND = "PYTHONPATH=build/release/bin /usr/bin/python3 scripts/bench/run.py --suite modes256"
REPORT_COMMAND = "/usr/bin/python3 scripts/bench/report.py"
# The targets of the ReSTIR-modes benchmark: final-visibility ray savings, equal-frame relMSE
# ratio and equal-time relMSE ratio against Full.
TARGET_SAVINGS, TARGET_EQUAL_FRAME = 80.0, 1.10


def pct(a, b):
    """Savings of a relative to b, in percent."""
    return 100.0 * (1.0 - a / b) if b else float("nan")


def f(value, digits=2):
    return "–" if value == "" or value is None or (isinstance(value, float) and not math.isfinite(value)) \
        else f"{value:.{digits}f}"


def signed_pct(mean, ci):
    if not math.isfinite(ci):
        return "–"
    digits = 2 if 100 * ci >= 0.01 else 4  # paired differences can be far below 0.01 %
    return f"{100 * mean:+.{digits}f} ± {100 * ci:.{digits}f} %"


def ray_cells(res, scene, config, stage=""):
    """Full's and the cache's rays/px of a stage ("" = all) and the savings, as three cells."""
    full, cache = res.rays(scene, "Full", stage), res.rays(scene, config, stage)
    return f"{f(full, 3)} | {f(cache, 3)} | {f(pct(cache, full), 1)} %"


def case_name(scene, mode, config):
    return f"{scene} {mode} {config}"


def cache_statistics(res, scene, config):
    """Where the cache's final rays come from, per frame over the image: the share of final
    evaluations traced, the share that were misses (no trusted entry: traced unconditionally; only
    separable without cacheSelection, whose RIS-target lookups count as misses too), the mean trace
    probability of the trusted ones and the mean level of the lookups that hit."""
    traced, skipped = res.mean(scene, config, "vc.traced"), res.mean(scene, config, "vc.skipped")
    evaluations = traced + skipped
    selection = res.rows(scene, config)[0]["preset"] == "default"
    misses = float("nan") if selection else res.mean(scene, config, "vc.misses")
    hits = [res.mean(scene, config, f"vc.hitsLevel{i}") for i in range(8)]
    hits = [h if math.isfinite(h) else 0.0 for h in hits]
    return {"traced": traced / evaluations if evaluations else float("nan"),
            "misses": misses / evaluations if evaluations else float("nan"),
            "trustedP": (traced - misses) / (evaluations - misses) if evaluations > misses else float("nan"),
            "meanLevel": sum(i * h for i, h in enumerate(hits)) / sum(hits) if sum(hits) else float("nan")}


def effective(data, config, mode, pass_name, key):
    c = next((c for c in data["settings"]["configs"] if c["name"] == config), {})
    return c.get("effectiveProperties", {}).get(mode, {}).get(pass_name, {}).get(key, "")


def modes_section(data, main_res=None):
    """"ReSTIR modes at 256x256": final-visibility ray savings, equal-frame and equal-time relMSE
    ratios per scene and ReSTIR mode, the three targets judged from them and, where one is
    missed, the statistics that say why."""
    size = f"{data['settings']['width']}×{data['settings']['height']}" if data else "256×256"
    out = [f"## ReSTIR modes at {size}", ""]
    w = out.append
    if data is None:
        w(f"Not measured yet: `{MODES_COMMAND}` writes `results/bench-modes256/run.json`, then `{REPORT_COMMAND}`.")
        w("")
        return out
    s = data["settings"]
    modes, last = run_modes(data), s["frames"]
    by_mode = {mode: Results(data, mode) for mode in modes}
    configs = [c for c in ("VisCache", "VisCache+sel") if c in by_mode[modes[0]].config_names]
    refs = "; ".join(f"{scene} {ref['sidecar']['samplesPerPixel']} spp" for scene, ref in data["references"].items())
    w(f"`--suite {s['suite']}`: {', '.join(s['scenes'])} at {size}, ReSTIR modes "
      f"{' and '.join(modes)}, configurations {', '.join(c['name'] for c in s['configs'])}; {s['warmup']} warm-up "
      f"frames, restart, {last} measured frames, {s['seeds']} seed(s). The configurations of one scene and mode "
      f"render round-robin and every ratio pairs them within that scene and mode. References (two halves each, whose "
      f"noise floor is removed from every relMSE): "
      f"{refs}. Final rays: `shadowRays.final` per pixel; all rays: every stage (NoResampling has candidate and "
      f"final rays only). ms/frame ratio = cache / Full; the other columns as in the headline table "
      f"(`{data['csv']['frames']}`, column `mode`).")
    w("")
    w("| scene | mode | cache config | final rays/px Full | final rays/px cache | final-ray savings | "
      "all-ray savings | equal-frame relMSE ratio | ms/frame ratio | equal-time relMSE ratio | bias vs Full | "
      "bias test |")
    w("|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---|")
    cases = []
    for scene in s["scenes"]:
        for mode in modes:
            res = by_mode[mode]
            for config in configs:
                if not res.has(scene, config):
                    continue
                full_final, cache_final = res.rays(scene, "Full", "final"), res.rays(scene, config, "final")
                case = {"name": case_name(scene, mode, config), "scene": scene, "mode": mode, "config": config,
                        "savings": pct(cache_final, full_final),
                        "allSavings": pct(res.rays(scene, config), res.rays(scene, "Full")),
                        "frameRatio": res.equal_frame_ratio(scene, config),
                        "msRatio": res.ms(scene, config) / res.ms(scene, "Full"),
                        "timeRatio": res.equal_time_ratio(scene, config),
                        "noneFrameRatio": res.equal_frame_ratio(scene, "None") if res.has(scene, "None") else
                        float("nan"),
                        "stats": cache_statistics(res, scene, config),
                        "pMin": effective(data, config, mode, "VisCache", "pMin")}
                cases.append(case)
                d, ci, _ = res.bias(scene, config, "Full")
                w(f"| {scene} | {mode} | {config} | {f(full_final, 3)} | {f(cache_final, 3)} | "
                  f"{f(case['savings'], 1)} % | {f(case['allSavings'], 1)} % | {f(case['frameRatio'], 3)} | "
                  f"{f(case['msRatio'], 3)} | {f(case['timeRatio'], 3)} | {signed_pct(d, ci)} | "
                  f"{res.bias_verdict(scene, config)} |")
    w("")
    w("Where the final rays come from (VisCache statistics, per frame over the image): traced = share of final "
      "visibility evaluations that traced a ray; misses = share without a trusted entry (traced unconditionally; "
      "with cacheSelection not separable, its RIS-target lookups count as misses too); p of trusted = the mean trace "
      "probability of the others, (traced − misses) / (evaluations − misses); mean level = mean LOD level of the "
      "lookups that hit (0 = coarsest).")
    w("")
    w("| scene | mode | cache config | traced | misses | p of trusted | pMin | mean level | None's equal-frame ratio |")
    w("|---|---|---|---:|---:|---:|---:|---:|---:|")
    for c in cases:
        st = c["stats"]
        w(f"| {c['scene']} | {c['mode']} | {c['config']} | {pct_cell(st['traced'])} | "
          f"{pct_cell(st['misses'])} | {f(st['trustedP'], 3)} | {f(c['pMin'], 2)} | {f(st['meanLevel'], 2)} | "
          f"{f(c['noneFrameRatio'], 3)} |")
    w("")
    w("Targets (judged for every row above):")
    w("")
    for line in target_lines(cases, main_res):
        w(f"- {line}")
    w("")
    for mode in modes:
        same = [c for c in cases if c["mode"] == mode]
        if same and all(abs(c["frameRatio"] - 1.0) < 1e-6 for c in same) and \
                all(effective(data, c["config"], mode, "ReSTIRDI", "candidateVisibility") is True for c in same):
            w(f"In {mode} every cache configuration's relMSE after {last} frames equals Full's (ratio 1 to within "
              f"10⁻⁶): with `candidateVisibility` the candidate stage has already traced the selected sample's "
              f"shadow ray and zeroed it when occluded, so every final-visibility ray finds V = 1, the cache "
              f"learns µ = 1 and its estimate µ + (V − µ)/p is exactly 1 whether it traces or not: the final ray "
              f"it saves was redundant, and only its ms/frame and miss rate differ from Full's.")
            w("")
    return out


def pct_cell(share):
    return f"{100 * share:.1f} %" if math.isfinite(share) else "–"


def target_lines(cases, main_res):
    """One computed sentence per target: met in how many cases, which fall short and, from the
    statistics, why."""
    def verdict(title, ok, why, reason=None):
        met = [c for c in cases if ok(c)]
        missed = [c for c in cases if not ok(c)]
        text = f"{title}: met in {len(met)} of {len(cases)} cases"
        if met and missed:
            text += f" ({', '.join(c['name'] for c in met)})"
        if missed:
            text += ". Short: " + "; ".join(f"{c['name']} {why(c)}" for c in missed)
            if reason:
                text += ". " + reason(missed)
        return text + "."

    def savings_why(c):
        st = c["stats"]
        parts = [f"traced {pct_cell(st['traced'])}"]
        if math.isfinite(st["misses"]):
            parts.append(f"misses {pct_cell(st['misses'])}, mean p of trusted {f(st['trustedP'], 3)}")
        return f"{f(c['savings'], 1)} % ({', '.join(parts)})"

    def savings_reason(missed):
        floors = sorted({c["pMin"] for c in missed if isinstance(c["pMin"], float)})
        text = ""
        if floors:
            text = (f"Why: a trusted entry traces with p ≥ pMin ({', '.join(f'{p:.2f}' for p in floors)}), so the "
                    f"final-ray savings cannot exceed {100 * (1 - floors[0]):.0f} % even without misses; misses "
                    f"(traced unconditionally) take more")
        high = [c for c in missed if math.isfinite(c["stats"]["trustedP"]) and
                isinstance(c["pMin"], float) and c["stats"]["trustedP"] > c["pMin"] + 0.05]
        if high:
            text += (f"; where the mean p of trusted entries is well above pMin ({', '.join(c['name'] for c in high)}), "
                     f"µ(1 − µ) / varThreshold exceeds pMin for many entries (partly visible cells), so the variance "
                     f"rule traces them more often")
        return text + max_savings_note(main_res)

    def frame_why(c):
        return f"{f(c['frameRatio'], 3)}"

    def time_why(c):
        return f"{f(c['timeRatio'], 3)} (ms/frame ratio {f(c['msRatio'], 3)})"

    def time_reason(missed):
        slower = [c for c in missed if c["msRatio"] >= 1.0]
        if len(slower) == len(missed):
            return ("Why: in each of them a frame costs more than Full's: the cache's lookups and updates cost more "
                    "on this device than the final rays they save")
        return (f"Why: {len(slower)} of them cost more per frame than Full; the others are faster per frame by less "
                f"than their equal-frame relMSE ratio loses")

    return [verdict(f"≥ {TARGET_SAVINGS:.0f} % fewer final-visibility rays than Full",
                    lambda c: c["savings"] >= TARGET_SAVINGS, savings_why, savings_reason),
            verdict(f"relMSE within {100 * (TARGET_EQUAL_FRAME - 1):.0f} % of Full at equal frames (ratio ≤ "
                    f"{TARGET_EQUAL_FRAME:.2f})", lambda c: c["frameRatio"] <= TARGET_EQUAL_FRAME, frame_why),
            verdict("lower relMSE than Full at equal time (ratio < 1)", lambda c: c["timeRatio"] < 1.0, time_why,
                    time_reason)]


def max_savings_note(res):
    """The default suite's max_savings preset (a lower pMin) as the measured other side of the
    savings bound, when that run has it."""
    if res is None or "max_savings" not in res.config_names:
        return ""
    scenes = [sc for sc in res.settings["scenes"] if res.has(sc, "max_savings")]
    savings = [pct(res.rays(sc, "max_savings", "final"), res.rays(sc, "Full", "final")) for sc in scenes]
    ratios = [res.equal_frame_ratio(sc, "max_savings") for sc in scenes]
    if not scenes:
        return ""
    p_min = effective(res.data, "max_savings", res.mode, "VisCache", "pMin")
    return (f". The default suite's `max_savings` preset (pMin {f(p_min, 2)}, {res.mode}, "
            f"{res.settings['width']}×{res.settings['height']}) saves {f(min(savings), 1)}–{f(max(savings), 1)} % of "
            f"the final rays on {', '.join(scenes)} at equal-frame relMSE ratios {f(min(ratios), 3)}–"
            f"{f(max(ratios), 3)}")


def dynamic_sections():
    path = os.path.join(HERE, "report_dynamic.py")
    if not os.path.exists(path):
        print(f"note: {os.path.relpath(path, ROOT)} does not exist yet; its sections (debug views, Orbit recovery) "
              f"are left out")
        return None
    spec = importlib.util.spec_from_file_location("report_dynamic", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.markdown_sections(ROOT)


def load_run(json_path):
    """run.py's run.json, or exit naming what is wrong with it."""
    try:
        with open(json_path) as fh:
            data = json.load(fh)
    except (OSError, ValueError) as e:
        sys.exit(f"error: {json_path}: {e} (run scripts/bench/run.py first)")
    for key in ("settings", "frames", "tiles", "grid", "scaling", "csv", "machine", "git"):
        if key not in data:
            sys.exit(f"error: {json_path}: no '{key}' (not a scripts/bench/run.py result)")
    return data


def main():
    start = time.monotonic()
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--results", default=None,
                        help="run.py's --output-dir: write the sections of its run (and the runs below) to -o "
                             "(default results/bench); without --results or --section, docs/RESULTS.md and "
                             "README.md's headline table are written from the committed runs of docs/data/")
    parser.add_argument("--modes-results", default=os.path.join(ROOT, "results", "bench-modes256"),
                        help="run.py --suite modes256's --output-dir (default results/bench-modes256; "
                             "without a run.json there the section names the command that makes it)")
    parser.add_argument("-o", "--output", default=os.path.join(ROOT, "docs", "RESULTS-ARCHIVE.md"),
                        help="the file --results and --section write (default docs/RESULTS-ARCHIVE.md, the sections "
                             "measured before runs were committed)")
    parser.add_argument("--images", default=None, help="plot folder (default: images/ beside the output)")
    parser.add_argument("--no-dynamic", action="store_true", help="leave out report_dynamic.py's sections")
    parser.add_argument("--hard-results", default=os.path.join(ROOT, "results", "bench-hard"),
                        help="run.py --suite hard's --output-dir (default results/bench-hard)")
    parser.add_argument("--power-results", default=os.path.join(ROOT, "results", "bench-hard-power"),
                        help="run.py --suite hard_power's --output-dir (default results/bench-hard-power)")
    parser.add_argument("--cost-results", default=os.path.join(ROOT, "results"),
                        help="the folder holding cost.py's bench-cost-<suite> folders (default results)")
    parser.add_argument("--section", choices=sorted(SECTIONS),
                        help="regenerate only this section of the existing output from its run (the others "
                             "stay as they were generated, each naming its own run)")
    args = parser.parse_args()
    if args.results is None and args.section is None:
        # The committed runs alone: what a clone regenerates with results/ deleted (CI checks it).
        import results_data
        results_data.write_results()
        results_data.write_readme()
        return
    args.results = args.results or os.path.join(ROOT, "results", "bench")
    section_results = {"hard": args.hard_results, "power": args.power_results,
                       "hard-foliage": os.path.join(args.cost_results, "bench-hard-foliage"),
                       "alpha-cost": os.path.join(args.cost_results, "bench-alpha"),
                       **{name: os.path.join(args.cost_results, "bench-" + name) for name in SECTIONS if name.startswith("cost-")}}
    if args.section:
        run_json = os.path.join(section_results[args.section], SECTIONS[args.section][4])
        if not (os.path.exists(run_json) or os.path.exists(run_json + ".gz")):
            sys.exit(f"error: {run_json} does not exist (run `{SECTIONS[args.section][3]}` first)")
        try:
            with open(args.output) as fh:
                text = fh.read()
        except OSError as e:
            sys.exit(f"error: {args.output}: {e} (a full report.py run writes it first)")
        images = os.path.abspath(args.images or os.path.join(os.path.dirname(os.path.abspath(args.output)), "images"))
        text = splice_section(text, args.section, section_block(args.section, section_results[args.section], images))
        with open(args.output + ".tmp", "w") as fh:
            fh.write(text)
        os.replace(args.output + ".tmp", args.output)
        print(f"wrote the section '{SECTIONS[args.section][2]}' of {os.path.relpath(args.output, ROOT)}")
        return
    data = load_run(os.path.join(args.results, "run.json"))
    modes_json = os.path.join(args.modes_results, "run.json")
    modes_data = load_run(modes_json) if os.path.exists(modes_json) else None
    images = os.path.abspath(args.images or os.path.join(os.path.dirname(os.path.abspath(args.output)), "images"))

    import numpy as np
    import plots
    res = Results(data)
    pngs = plots.plot_all(res, images, np.load, ROOT)
    # The plots are nearly all of this script's time: measured up to here, it is what RESULTS.md states.
    text = render(res, data, modes_data, pngs, os.path.dirname(os.path.abspath(args.output)),
                  time.monotonic() - start)
    dynamic = None if args.no_dynamic else dynamic_sections()
    if dynamic:
        text += "\n" + dynamic.rstrip("\n") + "\n"
    for name in SECTIONS:
        text = splice_section(text, name, section_block(name, section_results[name], images))
    os.makedirs(os.path.dirname(os.path.abspath(args.output)), exist_ok=True)
    with open(args.output + ".tmp", "w") as fh:
        fh.write(text)
    os.replace(args.output + ".tmp", args.output)
    print(f"wrote {os.path.relpath(args.output, ROOT)} and {len(pngs)} plots in {os.path.relpath(images, ROOT)}")


def bias_corrections(settings):
    """The biasCorrection the run's configurations used ("Basic", or a list when they differ;
    a run from before the field existed used Basic)."""
    names = list(dict.fromkeys(c.get("biasCorrection", "Basic") for c in settings["configs"]))
    return names[0] if len(names) == 1 else "/".join(names)


def section_block(name, results_dir, images_dir=None):
    """A section (`name` of SECTIONS) between its markers, or a note naming the command that
    makes it; a section's plots go to `images_dir` (beside the report)."""
    begin, end, title, command, filename, suites, renderer = SECTIONS[name]
    path = os.path.join(results_dir, filename)
    # A committed run (docs/data/NAME, scripts/bench/results_data.py) keeps its data gzipped.
    if not os.path.exists(path) and os.path.exists(path + ".gz"):
        path += ".gz"
    if os.path.exists(path):
        with (gzip.open(path, "rt", encoding="utf-8") if path.endswith(".gz") else open(path)) as fh:
            data = json.load(fh)
        suite = data.get("settings", {}).get("suite", data.get("suite"))
        if suite not in suites:
            sys.exit(f"error: {path}: a run of --suite {suite}; the section '{title}' holds a run of "
                     f"--suite {' or '.join(suites)}")
        body = renderer(data, images_dir)
    else:
        body = f"## {title}\n\nNot measured yet: `{command}`, then `{REPORT_COMMAND} --section {name}`.\n"
    return f"{begin}\n{body.rstrip()}\n{end}\n"


def splice_section(text, name, block):
    """Replaces the marked section, or puts it before "## Settings" (the hard scenes and their
    power test are the experiment every later section's ratios are a smaller view of)."""
    begin, end = SECTIONS[name][:2]
    if begin in text and end in text:
        head, rest = text.split(begin, 1)
        return head + block + rest.split(end, 1)[1].lstrip("\n")
    marker = "\n## Settings\n"
    if marker not in text:
        raise ValueError(f"the report has neither the markers of '{SECTIONS[name][2]}' nor a '## Settings' "
                         "section to put them before")
    head, rest = text.split(marker, 1)
    return head + "\n" + block + marker + rest


def run_time_line(label, data):
    """How long a run took, per phase, under which load; and the reference render time it did
    not pay because the references were cached (a fresh clone pays it)."""
    load = data.get("loadAverage", {})
    load_text = ""
    if load.get("before") and load.get("after"):
        load_text = (f"; load average (1/5/15 min) {'/'.join(f'{x:.2f}' for x in load['before'])} at the start, "
                     f"{'/'.join(f'{x:.2f}' for x in load['after'])} at the end")
    phases = ", ".join(f"{k} {v:.0f} s" for k, v in data.get("phaseSeconds", {}).items())
    cached = [ref for ref in data["references"].values() if reference_was_cached(ref)]
    cached_text = (f"; {len(cached)} of its {len(data['references'])} references came from the cache (rendering "
                   f"them from scratch takes {cached_reference_seconds(data):.0f} s more)" if cached else "")
    return (f"- {label}: {data['seconds']:.0f} s ({data['seconds'] / 60:.1f} min: {phases}){load_text}"
            f"{cached_text}; commit `{data['git']['commit'][:12]}`.")


def reference_was_cached(ref):
    return ref["secondsThisRun"] < 0.5 * ref["sidecar"]["seconds"]


def cached_reference_seconds(data):
    """Render seconds of the references this run found in the cache instead of rendering."""
    return sum(ref["sidecar"]["seconds"] for ref in data["references"].values() if reference_was_cached(ref))


def render(res, data, modes_data, pngs, doc_dir, report_seconds):
    s, m, g = data["settings"], data["machine"], data["git"]
    csv = data["csv"]
    scenes, last = s["scenes"], s["frames"]
    out = []
    w = out.append
    w("# Speed against error: measured results")
    w("")
    w("Generated by `scripts/bench/report.py` from the files `scripts/bench/run.py` writes under "
      "`results/bench-hard/`, `results/bench-hard-power/`, `results/bench/` and `results/bench-modes256/`; do "
      "not edit by hand, rerun these "
      "instead (`report.py --section hard` and `--section power` regenerate those sections alone):")
    w("")
    w("```")
    w(report_hard.HARD_COMMAND)
    w(report_hard.POWER_COMMAND)
    w(data["command"])
    w(modes_data["command"] if modes_data else MODES_COMMAND)
    w(REPORT_COMMAND)
    w("```")
    w("")
    w(run_time_line(f"Run time of `--suite {s['suite']}`", data))
    if modes_data:
        w(run_time_line(f"Run time of `--suite {modes_data['settings']['suite']}`", modes_data))
        total = data["seconds"] + modes_data["seconds"] + report_seconds
        fresh = total + cached_reference_seconds(data) + cached_reference_seconds(modes_data)
        w(f"- `report.py`: {report_seconds:.0f} s (plots and text). All three: {total:.0f} s ({total / 60:.1f} min); "
          f"with every reference rendered from scratch {fresh:.0f} s ({fresh / 60:.1f} min).")
    else:
        w(f"- The section \"ReSTIR modes at 256×256\" needs `{MODES_COMMAND}` (not run yet).")
    w(f"- Machine: {m['cpu']}, Vulkan device {m['device']}, Mesa {m['mesa']}, Linux {m['kernel']}, "
      f"Python {m['python']}. The machine is shared: absolute ms move with its load, ratios much less "
      f"(configurations render round-robin).")
    dirty = f" (working tree with local changes to: {', '.join(g['dirtyFiles'])})" if g["dirtyFiles"] else ""
    w(f"- Commit: `{g['commit']}`{dirty}; started {data['started']}.")
    w("")
    w("## Settings")
    w("")
    w(f"- Suite `{s['suite']}`: {', '.join(scenes)} at {s['width']}×{s['height']} pixels; per configuration and "
      f"seed {s['warmup']} warm-up frames (lavapipe compiles pipelines at their first dispatch), then a restart "
      f"(scene loaded again, clock rewound: ReSTIR history, cache, accumulation and error measurement start over) "
      f"and {last} measured frames; seeds: {s['seeds']} (ReSTIRDI and VisCache `seed` {s.get('firstSeed', 0)}…"
      f"{s.get('firstSeed', 0) + s['seeds'] - 1}).")
    w("- Each configuration is its own runner (`falcor.Mogwai`: scene, clock, render context); all configurations "
      "of a scene and seed render round-robin, one frame each in turn, so load changes hit them alike. "
      "The pipeline is `scripts/graphs/ReSTIRDI_VisCache.py` (ReSTIR DI "
      f"{', '.join(run_modes(data))}, biasCorrection {bias_corrections(s)}, candidate visibility on) with an "
      "ErrorMeasure pass on `AccumulatePass.output`.")
    w("- Configurations (final-shading visibility; preset = the graph script's `PRESETS` / `RESTIR_PRESETS`):")
    for c in s["configs"]:
        props = ", ".join(f"`{k}: {json.dumps(v)}`" for k, v in c["properties"].items())
        what = {"Full": "a shadow ray every time (the baseline)", "None": "no ray (biased reference point)"}.get(
            c["name"], f"VisCache, preset `{c['preset']}`" + (f" ({props})" if props else ""))
        w(f"  - `{c['name']}`: {what}")
    w(f"- References (`scripts/make_references.py`, DirectLighting, seed {s['referenceSeed']}):")
    for scene, ref in data["references"].items():
        sc = ref["sidecar"]
        extra = (f"; animated: the same {sc['frames']} clock frames as the measurement, so only relMSE after "
                 f"{last} frames compares like with like") if ref.get("animated") else ""
        halves = (f"; the mean of two independent halves (seeds {s['referenceSeed']} and {s['referenceSeed'] + 1}), "
                  f"relMSE floor {ref['relMSEFloor']:.5f} ± {1.96 * ref['relMSEFloorSE']:.5f}"
                  if "relMSEFloor" in ref else "")
        w(f"  - {scene}: `{ref['path']}`, {sc['frames']} frames × {sc['samplesPerFrame']} samples per pixel, "
          f"{sc['seconds']} s to render{halves}{extra}")
    floor_text = ("minus the relMSE floor, the noise the reference itself adds (estimated from its halves, "
                  "`scripts/bench/stats.py`; per pixel the two-half estimator mean((x − A)(x − B) / (R² + ε)), whose "
                  "numerator has none of the reference's noise while its denominator R² does: valid while the floor "
                  "is small against the relMSE)"
                  if s.get("halfReferences") else "it includes the reference's own noise (a floor)")
    w(f"- relMSE: mean over pixels and RGB of (a − b)² / (b² + ε), ε = {s['epsilon']}, of the mean of the first n "
      f"measured frames against the reference; {floor_text}.")
    w(f"- ms/frame: host wall clock of a frame (`frameMs`: scene update, record, submit, wait, read-backs; the "
      f"ErrorMeasure and ToneMapper passes are in it for every configuration alike), mean over measured frames "
      f"{res.time_from}–{last} of every seed (frame 1 follows the restart's scene load). GPU ms: the `VisCache` + "
      f"`ReSTIRDI` timer regions (`gpuMs.lighting`). rays/px: `shadowRays` of the ReSTIRDI pass (every stage) per "
      f"pixel, mean over all measured frames.")
    w(f"- Bias: the signed error of the accumulated image (the mean of the measured frames minus the reference, after "
      f"{last} frames), averaged over tiles of {data['tiles'][0]['tilePixels'] if data['tiles'] else '–'}² pixels "
      f"and divided by the reference's image mean; mean ± 95 % interval (1.96 standard errors) over tiles × seeds. "
      f"\"vs Full\" is the paired difference (same seed and tile), in which the reference's own error cancels; "
      f"\"no added bias detected\" means the two-sided t test of the difference does not reject it after Holm's "
      f"correction over every bias test of the report's mode (5 % family-wise), so with many tests a difference "
      f"whose own interval excludes 0 may stay undetected. Tiles are the samples because spatial reuse "
      f"correlates nearby pixels; neighbouring tiles still share some reuse, so the intervals are if anything "
      f"too narrow.")
    w(f"- Equal-time relMSE ratio: after the time the faster configuration needs for {last} frames, the slower "
      f"one's relMSE read at the fraction of its frames that fit (log-log interpolation between frames). "
      + (f"For the animated {', '.join(sorted(res.animated))} (one reference, for all {last} frames) the slower one's "
         f"relMSE is extrapolated as 1/frames instead: ratio = relMSE ratio × ms ratio. " if res.animated else ""))
    w("")
    w(f"Traceability: `{csv['frames']}` has one row per scene × config × seed × frame: ms/frame = mean `frameMs` "
      f"over rows with `frame` ≥ {res.time_from}, GPU ms = mean `gpuMs.lighting` (same rows), rays/px = mean "
      f"`shadowRaysPerPixel` (stages: `shadowRays.<stage>PerPixel`), relMSE@n = mean `relMSE` of the rows with "
      f"`frame` = n, VisCache columns = mean `vc.*` (per frame there also `biasRel`: ErrorMeasure's mean signed error "
      f"over the reference's image mean). Bias: `{csv.get('tiles', '–')}` column `biasRel`. "
      f"Equal-time images: `{csv.get('grid', '–')}`. Scaling: `{csv.get('scaling', '–')}`, one row per point.")
    w("")

    def img(name, alt):
        if name in pngs:
            w(f"![{alt}]({os.path.relpath(pngs[name], doc_dir)})")
            w("")

    # Headline.
    w("## Headline: Full vs VisCache")
    w("")
    w(f"Per scene, the cache configurations against `Full`. Final rays: the final-visibility shadow rays (the ones "
      f"the cache decides; `shadowRays.final`); all rays: every stage, candidates included (those the cache "
      f"leaves alone, so they dilute the savings). Savings = 1 − cache / Full; equal-frame ratio = relMSE(cache) / relMSE(Full) after {last} frames; equal-time ratio as defined above "
      f"(< 1: the cache wins at equal time). Bias vs Full: the paired difference of the relative image-mean error.")
    w("")
    w("| scene | cache config | final rays/px Full | final rays/px cache | final-ray savings | all rays/px Full | "
      "all rays/px cache | all-ray savings | ms/frame Full | ms/frame cache | equal-frame relMSE ratio | "
      "equal-time relMSE ratio | bias vs Full | bias test |")
    w("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|")
    for scene in scenes:
        for config in ("VisCache", "VisCache+sel"):
            if not res.has(scene, config):
                continue
            d, ci, _ = res.bias(scene, config, "Full")
            w(f"| {scene} | {config} | {ray_cells(res, scene, config, 'final')} | {ray_cells(res, scene, config)} | "
              f"{f(res.ms(scene, 'Full'), 1)} | {f(res.ms(scene, config), 1)} | "
              f"{f(res.equal_frame_ratio(scene, config), 3)} | {f(res.equal_time_ratio(scene, config), 3)} | "
              f"{signed_pct(d, ci)} | {res.bias_verdict(scene, config)} |")
    w("")
    img("relmse_vs_time", "relMSE against accumulated render time per scene and configuration")
    img("relmse_vs_rays", "relMSE against accumulated shadow rays per pixel")
    img("ray_savings", "shadow-ray savings against Full per scene")

    img("ablations", "equal-time relMSE ratio and shadow rays of every configuration relative to Full")

    out.extend(modes_section(modes_data, res))

    # Per configuration.
    checkpoints = [n for n in (1, 4, 16, 64, 256) if n < last] + [last]
    w("## Every configuration")
    w("")
    w("relMSE@n: after n measured frames. Bias: relative image-mean error ± 95 % (absolute, against the reference; "
      f"its own error included; `Full`'s is ReSTIR DI's own with biasCorrection {bias_corrections(s)} and candidate "
      "visibility, docs/USAGE.md) and the test of the paired difference to Full. VisCache columns: per frame over the "
      "whole image — traced / skipped: cache-path visibility evaluations that did / did not trace a ray; misses: "
      "lookups without a trusted entry (for final visibility: traced unconditionally; with cacheSelection its "
      "level-0 lookups in the RIS target count too, hence the larger numbers); occupancy: live entries / capacity after the last frame.")
    w("")
    for scene in scenes:
        w(f"### {scene}")
        w("")
        rel_heads = " | ".join(f"relMSE@{n}" for n in checkpoints)
        w(f"| config | ms/frame | GPU ms | rays/px | cand. | temp. | spat. | final | {rel_heads} | equal-time ratio | "
          f"bias | bias test | traced | skipped | misses | occupancy |")
        w("|---|" + "---:|" * (7 + len(checkpoints) + 1) + "---:|---|---:|---:|---:|---:|")
        for config in res.config_names:
            if not res.has(scene, config):
                continue
            curve = res.rel_curve(scene, config)
            rels = " | ".join(f(curve.get(n, float("nan")), 4) for n in checkpoints)
            stages = " | ".join(f(res.rays(scene, config, st), 3) for st in ("candidates", "temporal", "spatial", "final"))
            b, bci, _ = res.bias(scene, config)
            cached = res.rows(scene, config)[0]["vc.lookups"] != ""
            vc = " | ".join(f(res.mean(scene, config, "vc." + k), 0) for k in ("traced", "skipped", "misses")) + \
                f" | {f(100 * float(res.rows(scene, config)[-1]['vc.occupancy']), 1)} %" if cached else "– | – | – | –"
            base = config == "Full"
            w(f"| {config} | {f(res.ms(scene, config), 1)} | {f(res.mean(scene, config, 'gpuMs.lighting', True), 1)} | "
              f"{f(res.rays(scene, config), 3)} | {stages} | {rels} | "
              f"{'1' if base else f(res.equal_time_ratio(scene, config), 3)} | {signed_pct(b, bci)} | "
              f"{'–' if base else res.bias_verdict(scene, config)} | {vc} |")
        w("")

    # Equal-time images.
    if data["grid"]:
        w("## Equal-time images")
        w("")
        animated = (f" {', '.join(sorted(res.animated))} is animated and its reference covers exactly {last} clock "
                    f"frames, so there every configuration renders {last} frames (equal frames, not equal time)."
                    if res.animated else "")
        w(f"Each configuration accumulated for the time `Full` needs for {s['gridFrames']} frames, at each "
          f"configuration's measured ms/frame (seed {s.get('firstSeed', 0)}); centre crops, clamped radiance with "
          f"gamma 2.2.{animated} "
          f"Rows of `{csv['grid']}`:")
        w("")
        w("| scene | config | budget (ms) | ms/frame | frames | relMSE |")
        w("|---|---|---:|---:|---:|---:|")
        for r in data["grid"]:
            w(f"| {r['scene']} | {r['config']} | {r['budgetMs']:.0f} | {r['msPerFrame']:.1f} | {r['frames']} | "
              f"{r['relMSE'] - res.floors.get(r['scene'], 0.0):.4f} |")
        w("")
        img("image_grid", "reference, Full, VisCache and None after equal render time")

    # Scaling.
    if data["scaling"]:
        sw = s["scaling"]
        w("## Scaling")
        w("")
        repeats = sw.get("repeats", 1)
        w(f"The configurations' runners render round-robin at every point, {repeats} repeat(s) of a restart, "
          f"{sw['warmup']} warm-up and {sw['frames']} measured frames (a repeat's value is the mean over its measured "
          f"frames; the tables show the mean over repeats, and the ms ratio the geometric mean of the paired repeats' "
          f"ratios with its 95 % interval); resolution on Pillars, light count on Pillars variants "
          f"(`Scenes/generate_scenes.py --pillars-lights N`, same total power), triangle count on City variants "
          f"(`--city-detail D`: the same buildings, lamps and camera, finer facades), written under "
          f"`results/bench/scenes/`. Growth exponents: least-squares slope of log ms against log x over the "
          f"points shown.")
        w("")
        for name, label, unit in [("pixels", "pixels", "px"), ("lights", "lights", ""), ("triangles", "triangles", "")]:
            rows = [r for r in data["scaling"] if r["sweep"] == name]
            if not rows:
                continue
            configs = list(dict.fromkeys(r["config"] for r in rows))
            fits = ", ".join(f"{c}: ms ∝ {label}^{fit_exponent(*zip(*sweep(data, name, c, 'frameMs'))):.2f}"
                             for c in configs)
            w(f"### Against {label}")
            w("")
            w(f"Fitted: {fits}.")
            w("")
            heads = " | ".join(f"{c} ms/frame | {c} rays/px" for c in configs)
            base, other = configs[0], configs[-1]
            ratios = sweep_ratio(data, name, other, base) if len(configs) > 1 else {}
            ratio_head = f" {other} / {base} ms [95 % CI] |" if ratios else ""
            means = {c: {k: dict(sweep(data, name, c, k)) for k in ("frameMs", "shadowRaysPerPixel")} for c in configs}
            # The swept quantity first, then the two that stay (nearly) fixed.
            others = [k for k in ("size", "triangles", "lights") if k != name]
            w(f"| {label} | {' | '.join(others)} | {heads} |{ratio_head} cache MiB |")
            w("|---:|" + "---:|" * len(others) + "---:|" * (2 * len(configs)) + ("---:|" if ratios else "") + "---:|")
            for x in sorted(dict.fromkeys(r["x"] for r in rows)):
                at = {r["config"]: r for r in rows if r["x"] == x}
                any_row = next(iter(at.values()))
                fixed = {"size": f"{any_row['width']}×{any_row['height']}", "triangles": f"{any_row['triangles']:,}",
                         "lights": f"{any_row['lights']:,}"}
                cells = " | ".join(f"{f(means[c]['frameMs'][x], 1)} | {f(means[c]['shadowRaysPerPixel'][x], 3)}"
                                   if c in at else "– | –" for c in configs)
                ratio_cell = ""
                if ratios:
                    r_mid, r_low, r_high = ratios.get(x, (float("nan"),) * 3)
                    ratio_cell = (f" {f(r_mid, 3)} [{f(r_low, 3)}, {f(r_high, 3)}] |" if math.isfinite(r_low)
                                  else f" {f(r_mid, 3)} |")
                cache = next((r["vc.tableBytes"] for r in at.values() if r["vc.tableBytes"] != ""), "")
                w(f"| {x:,} | {' | '.join(fixed[k] for k in others)} | {cells} |{ratio_cell} "
                  f"{f(cache / 2 ** 20 if cache != '' else '', 2)} |")
            w("")
        img("scaling", "ms per frame against pixels, lights and triangles; cache memory against pixels")
        rows = sorted((r for r in data["scaling"] if r["sweep"] == "capacity"), key=lambda r: r["x"])
        if rows:
            w("### Table size")
            w("")
            w(f"VisCache on Pillars at {s['width']}×{s['height']} with the table's `capacity` set (the default is "
              f"width × height × levels entries: {s['width'] * s['height'] * 4:,} here, with 4 levels). Occupancy: live entries (claimed minus emptied by decay) / "
              f"capacity after the last frame; probe slots per lookup: bucket slots examined by lookups and inserts "
              f"per visibility lookup; misses and evictions per frame.")
            w("")
            w("| capacity (entries) | MiB | occupancy | probe slots / lookup | misses / frame | evictions / frame | "
              "rays/px | ms/frame |")
            w("|---:|---:|---:|---:|---:|---:|---:|---:|")
            keys = ("vc.tableBytes", "vc.occupancy", "vc.probeSlotsPerLookup", "vc.misses", "vc.evictions",
                    "shadowRaysPerPixel", "frameMs")
            at = {k: dict(sweep(data, "capacity", rows[0]["config"], k)) for k in keys}  # means over repeats
            for x in sorted(dict.fromkeys(r["x"] for r in rows)):
                w(f"| {x:,} | {f(at['vc.tableBytes'][x] / 2 ** 20, 2)} | {f(100 * at['vc.occupancy'][x], 1)} % | "
                  f"{f(at['vc.probeSlotsPerLookup'][x], 2)} | {f(at['vc.misses'][x], 0)} | "
                  f"{f(at['vc.evictions'][x], 0)} | {f(at['shadowRaysPerPixel'][x], 3)} | {f(at['frameMs'][x], 1)} |")
            w("")
            img("capacity", "occupancy, probe length and rays against table capacity")
    return "\n".join(out) + "\n"


if __name__ == "__main__":
    main()
