"""The speed-against-error harness itself: `scripts/bench/run.py --quick` (with a second ReSTIR
mode) then `scripts/bench/report.py` into a temporary folder must produce every result file,
finite values, every plot and a RESULTS.md that names them, with the ReSTIR-modes section made
from the same run. It judges no speed (a shared machine)."""
import csv
import json
import math
import os
import re
import subprocess
import sys
import tempfile
import unittest

from mogwai_test_support import SOURCE_DIR

RUN = os.path.join(SOURCE_DIR, "scripts", "bench", "run.py")
REPORT = os.path.join(SOURCE_DIR, "scripts", "bench", "report.py")
COST = os.path.join(SOURCE_DIR, "scripts", "bench", "cost.py")
# The first mode is the one the headline, the grid and the scaling study measure.
MODES = ["Spatiotemporal", "NoResampling"]
PLOTS = ["relmse_vs_time", "relmse_vs_rays", "ray_savings", "ablations", "image_grid", "scaling", "capacity"]


def run(*args, timeout=900):
    return subprocess.run([sys.executable, *args], capture_output=True, text=True, timeout=timeout)


class QuickBenchmark(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix="viscache-bench-")
        cls.results = os.path.join(cls.tmp.name, "results")
        cls.bench = run(RUN, "--quick", "--modes", *MODES, "--output-dir", cls.results,
                        "--references-dir", os.path.join(cls.tmp.name, "refs"))
        cls.report = None
        if cls.bench.returncode == 0:
            cls.report = run(REPORT, "--results", cls.results, "--modes-results", cls.results,
                             "-o", os.path.join(cls.tmp.name, "RESULTS.md"), "--no-dynamic",
                             "--hard-results", os.path.join(cls.tmp.name, "no-hard-run"),
                             "--power-results", os.path.join(cls.tmp.name, "no-power-run"),
                             "--cost-results", os.path.join(cls.tmp.name, "no-cost-run"))

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def setUp(self):
        self.assertEqual(self.bench.returncode, 0, f"run.py --quick failed:\n{self.bench.stdout}\n{self.bench.stderr}")

    def rows(self, table):
        with open(os.path.join(self.results, table + ".csv"), newline="") as f:
            return list(csv.DictReader(f))

    def test_result_files_have_rows_with_finite_values(self):
        with open(os.path.join(self.results, "run.json")) as f:
            data = json.load(f)
        configs = [c["name"] for c in data["settings"]["configs"]]
        self.assertIn("Full", configs)
        self.assertIn("fixed_probability", configs)
        frames = self.rows("frames")
        self.assertEqual(data["settings"]["modes"], MODES)
        self.assertEqual(len(frames), len(MODES) * len(configs) * data["settings"]["frames"] * data["settings"]["seeds"])
        self.assertEqual(len(data["frames"]), len(frames))
        for mode in MODES:
            self.assertEqual(sum(r["mode"] == mode for r in frames), len(frames) // len(MODES), mode)
        self.assertEqual({r["mode"] for r in self.rows("tiles")}, set(MODES))
        self.assertEqual({r["mode"] for r in self.rows("grid")}, {MODES[0]})
        # The properties in effect come from the plugins the run loaded, per configuration and mode.
        by_name = {c["name"]: c["effectiveProperties"] for c in data["settings"]["configs"]}
        for mode in MODES:
            self.assertEqual(by_name["VisCache"][mode]["ReSTIRDI"]["mode"], mode)
            self.assertEqual(by_name["fixed_probability"][mode]["VisCache"]["pMin"], 0.25)
            self.assertNotIn("VisCache", by_name["Full"][mode])
        for table in ("frames", "tiles", "grid", "scaling"):
            rows = self.rows(table)
            self.assertTrue(rows, f"{table}.csv has no rows")
            for row in rows:
                for key, value in row.items():
                    try:
                        number = float(value)
                    except ValueError:
                        continue  # names, paths and the empty cells of cache-less configurations
                    self.assertTrue(math.isfinite(number), f"{table}.csv: {key} = {value} in {row}")
        for row in frames:
            self.assertGreater(float(row["frameMs"]), 0.0)
            self.assertGreater(float(row["relMSE"]), 0.0)
            if row["config"] == "None":
                self.assertEqual(float(row["shadowRays.finalPerPixel"]), 0.0)
            if row["visibility"] == "VisCache":
                # Every final evaluation looks the cache up unless the same-frame skip answered it
                # (right after a restart, without history, it may answer all of a tiny frame's).
                self.assertGreater(float(row["vc.lookups"]) + float(row["sameFrameSkipsPerPixel"]), 0.0, row)
        for config in {r["config"] for r in frames if r["visibility"] == "VisCache"}:
            self.assertGreater(sum(float(r["vc.lookups"]) for r in frames if r["config"] == config), 0.0, config)
        self.assertEqual({r["sweep"] for r in self.rows("scaling")}, {"pixels", "lights", "capacity"})

    def test_report_writes_every_plot_and_names_it(self):
        self.assertIsNotNone(self.report)
        self.assertEqual(self.report.returncode, 0, f"report.py failed:\n{self.report.stdout}\n{self.report.stderr}")
        with open(os.path.join(self.tmp.name, "RESULTS.md")) as f:
            text = f.read()
        self.assertIn("## Headline: Full vs VisCache", text)
        self.assertIn("Not measured yet: `PYTHONPATH=build/release/bin /usr/bin/python3 scripts/bench/run.py --suite hard`",
                      text, "without a hard-suite run the section names the command")
        self.assertIn("Not measured yet: `PYTHONPATH=build/release/bin /usr/bin/python3 scripts/bench/run.py --suite "
                      "hard_power`", text, "so does the full-power test's")
        self.assertIn("| Pillars | VisCache |", text)
        self.assertIn("final-ray savings", text)
        self.assertIn("## ReSTIR modes at 48×48", text)
        for mode in MODES:
            self.assertIn(f"| Pillars | {mode} | VisCache |", text)
        for target in ("fewer final-visibility rays than Full: met in", "of Full at equal frames (ratio ≤ 1.10): met in",
                       "lower relMSE than Full at equal time (ratio < 1): met in"):
            self.assertIn(target, text)
        self.assertIsNone(re.search(r"\bnan\b", text, re.I), "a NaN reached RESULTS.md")
        for name in PLOTS:
            path = os.path.join(self.tmp.name, "images", name + ".png")
            with open(path, "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n", path)
            self.assertGreater(os.path.getsize(path), 10_000, f"{path}: suspiciously small plot")
            self.assertIn(f"(images/{name}.png)", text)


class HardQuickBenchmark(unittest.TestCase):
    """run.py --suite hard_quick (three hard scenes, tiny) and its report section: half
    references with a measured noise floor, every configuration against unbiased Full, Holm
    verdicts; then report.py --section hard splices it into an existing RESULTS.md."""

    CONFIGS = ["Full", "Full.skip", "Full.Basic", "Full.Pairwise", "None", "Reuse", "Reuse+discard", "NEE++", "VisCache",
               "VisCache+cand", "VisCache+sel", "VisCache.Basic+sel", "Full.unshadowed", "VisCache.unshadowed", "Full.target",
               "VisCache.target", "Shipped"]

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix="viscache-bench-hard-")
        cls.results = os.path.join(cls.tmp.name, "results")
        # Seeds 3 and 4, not 0 and 1: --first-seed must reach every runner and the report.
        cls.bench = run(RUN, "--suite", "hard_quick", "--first-seed", "3", "--output-dir", cls.results,
                        "--references-dir", os.path.join(cls.tmp.name, "refs"))

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def setUp(self):
        self.assertEqual(self.bench.returncode, 0, f"run.py --suite hard_quick failed:\n{self.bench.stdout}\n"
                                                   f"{self.bench.stderr}")

    def test_configurations_references_and_floors(self):
        with open(os.path.join(self.results, "run.json")) as f:
            data = json.load(f)
        self.assertEqual([c["name"] for c in data["settings"]["configs"]], self.CONFIGS)
        by_name = {c["name"]: c for c in data["settings"]["configs"]}
        self.assertEqual(by_name["Full"]["biasCorrection"], "RayTraced")
        self.assertEqual(by_name["VisCache.Basic+sel"]["biasCorrection"], "Basic")
        # Unbiased Full traces every final ray; every other configuration has the same-frame skip.
        restir = {name: c["effectiveProperties"]["Spatiotemporal"]["ReSTIRDI"] for name, c in by_name.items()}
        self.assertFalse(restir["Full"]["sameFrameSkip"])
        self.assertTrue(all(r["sameFrameSkip"] for name, r in restir.items() if name != "Full"))
        self.assertEqual((restir["Reuse"]["visibility"], restir["Reuse"]["discardInvisibleSamples"]), ("Reuse", False))
        # No traced visibility in any target: no candidate test, Pairwise; µ in the targets only where named.
        for name in ("Full.unshadowed", "VisCache.unshadowed", "Full.target", "VisCache.target"):
            self.assertEqual((restir[name]["candidateVisibility"], restir[name]["biasCorrection"]), (False, "Pairwise"), name)
            self.assertEqual(restir[name]["cacheSelection"], name.endswith(".target"), name)
        # The shipped graph as shipped: its fallback on and the cache's counters off, unlike every other cache row.
        cache = {name: c["effectiveProperties"]["Spatiotemporal"].get("VisCache") for name, c in by_name.items()}
        self.assertEqual((cache["Shipped"]["fallback"], cache["Shipped"]["statistics"]), (True, False))
        self.assertEqual((cache["VisCache.target"]["fallback"], cache["VisCache.target"]["statistics"]), (False, True))
        self.assertEqual(restir["Shipped"], restir["VisCache.target"])
        self.assertEqual((restir["Reuse+discard"]["visibility"], restir["Reuse+discard"]["discardInvisibleSamples"]),
                         ("Reuse", True))
        self.assertEqual(restir["NEE++"]["visibility"], "NEE++")
        nee_table = by_name["NEE++"]["effectiveProperties"]["Spatiotemporal"]["VisCache"]
        self.assertEqual((nee_table["keyMode"], nee_table["levels"], nee_table["fallback"]), ("PosPos", 1, False))
        self.assertEqual((restir["VisCache+cand"]["visibility"], restir["VisCache+cand"]["cachedCandidateVisibility"]),
                         ("VisCache", True))
        self.assertFalse(restir["VisCache"]["cachedCandidateVisibility"])
        # The cache configuration of the shipped graph (scripts/render.sh) is among those measured.
        vc = by_name["VisCache"]["effectiveProperties"]["Spatiotemporal"]["ReSTIRDI"]
        self.assertEqual((vc["biasCorrection"], vc["cacheSelection"]), ("RayTraced", False))
        for name, config in by_name.items():
            effective = config["effectiveProperties"]["Spatiotemporal"]["ReSTIRDI"]
            self.assertEqual(effective["biasCorrection"], config["biasCorrection"], name)
        for scene, reference in data["references"].items():
            self.assertEqual(len(reference["halves"]), 2, scene)
            self.assertGreater(reference["relMSEFloor"], 0.0, scene)
            # The box-filtered floor (not necessarily the smaller: a few bright, noisy pixels
            # averaged into a dark block weigh more against the block's smaller value).
            self.assertTrue(math.isfinite(reference["relMSEBoxFloor"]) and reference["relMSEBoxFloor"] > 0.0, scene)
            self.assertGreater(reference["meanVarianceRel"], 0.0, scene)
            self.assertTrue(os.path.exists(os.path.join(SOURCE_DIR, reference["path"])), reference["path"])
        self.assertEqual(sorted({r["seed"] for r in data["frames"]}), [3, 4])
        self.assertEqual(sorted({r["seed"] for r in data["images"]}), [3, 4])
        # relMSE after the box filter, recomputed here from the capture and the reference.
        import numpy as np
        sys.path.insert(0, os.path.join(SOURCE_DIR, "scripts", "bench"))
        import falcor
        import stats

        def rgb(path):
            width, height, texels = falcor.read_exr(os.path.join(SOURCE_DIR, path))
            return np.frombuffer(texels, dtype=np.float32).reshape(height, width, 4)[..., :3]

        for row in data["images"]:
            reference = rgb(data["references"][row["scene"]]["path"])
            expected = stats.relative_mse(stats.box_filter(rgb(row["exr"]), 4), stats.box_filter(reference, 4),
                                          data["settings"]["epsilon"])
            self.assertAlmostEqual(row["relMSEBox"], expected, delta=1e-6 * max(1.0, expected), msg=row)

    def test_section_and_splice(self):
        report_path = os.path.join(self.tmp.name, "RESULTS.md")
        with open(report_path, "w") as f:
            f.write("# Results\n\nintro\n\n## Settings\n\nold settings\n")
        for _ in range(2):  # a second splice replaces the first
            r = run(REPORT, "--section", "hard", "--hard-results", self.results, "-o", report_path)
            self.assertEqual(r.returncode, 0, r.stderr)
        with open(report_path) as f:
            text = f.read()
        self.assertEqual(text.count("## Hard scenes against unbiased Full"), 1)
        self.assertIn("| relMSE 4×4 | equal-frame ratio 4×4 |", text)
        self.assertLess(text.index("## Hard scenes"), text.index("## Settings"))
        self.assertIn("old settings", text)
        for scene in ("NightCity", "Gratings", "Fans"):
            self.assertIn(f"### {scene}", text)
        for config in self.CONFIGS:
            self.assertIn(f"| {config} |", text)
        self.assertIn("Holm-corrected over all 99 bias tests", text)  # 3 scenes x (17 + 16 paired)
        self.assertIn("`None` (no final ray) has a larger relMSE than unbiased Full", text)
        self.assertIn("repeats (seeds 3…4)", text)
        # The power section holds a hard_power run only, and a missing one is named.
        for results in (self.results, os.path.join(self.tmp.name, "none")):
            r = run(REPORT, "--section", "power", "--power-results", results, "-o", report_path)
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("--suite hard_power", r.stderr)
        with open(report_path) as f:
            self.assertEqual(f.read(), text, "a refused splice leaves the report as it was")

    def test_sections_keep_their_own_markers(self):
        sys.path.insert(0, os.path.join(SOURCE_DIR, "scripts", "bench"))
        import report
        text = "# Results\n\nintro\n\n## Settings\n\nold\n"
        for _ in range(2):
            for name in report.SECTIONS:
                begin, end = report.SECTIONS[name][:2]
                text = report.splice_section(text, name, f"{begin}\n## {name} body\n{end}\n")
        for name in report.SECTIONS:
            self.assertEqual(text.count(f"## {name} body"), 1, name)
            self.assertLess(text.index(f"## {name} body"), text.index("## Settings"))
        self.assertIn("old", text)


class CostBenchmark(unittest.TestCase):
    """scripts/bench/cost.py --suite quick, tiny: every configuration's per-stage times, the
    ratios and the final-stage share with their intervals, and its RESULTS.md section."""

    def test_quick_run_and_its_section(self):
        with tempfile.TemporaryDirectory(prefix="viscache-cost-") as tmp:
            out = os.path.join(tmp, "bench-cost-tracing")
            r = run(COST, "--suite", "quick", "--size", "24", "--frames", "2", "--warmup", "1", "--repeats", "2",
                    "--output-dir", out)
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(os.path.join(out, "cost.json")) as f:
                data = json.load(f)
            self.assertEqual(data["suite"], "quick")
            self.assertEqual(data["triangles"], {"Pillars": 770})
            pillars = data["summary"]["Pillars"]
            self.assertEqual(sorted(pillars), sorted(["Full", "None", "VisCache", "VisCache.cache", "Full+sel"]))
            # The shipped graph falls back to tracing on Pillars (770 triangles); .cache does not.
            self.assertTrue(pillars["VisCache"]["fallback"])
            self.assertFalse(pillars["VisCache.cache"]["fallback"])
            self.assertEqual(pillars["VisCache"]["ms"]["ReSTIRDI.finalTrace"], 0.0)
            for name, entry in pillars.items():
                for timer, ms in entry["ms"].items():
                    self.assertTrue(math.isfinite(ms) and ms >= 0.0, (name, timer, ms))
            self.assertGreater(pillars["VisCache.cache"]["ms"]["ReSTIRDI.finalTrace"], 0.0, "compacted tracing ran")
            self.assertEqual(pillars["Full"]["ms"]["ReSTIRDI.finalTrace"], 0.0)
            low, high = pillars["VisCache.cache"]["finalShare"][1:]
            self.assertLessEqual(low, high)
            self.assertNotIn("finalShare", pillars["Full+sel"], "F is a share of the cache's final visibility only")
            with open(os.path.join(out, "cost.csv")) as f:
                self.assertEqual(len(list(csv.DictReader(f))), 5 * 2)  # configurations x repeats
            report_path = os.path.join(tmp, "RESULTS.md")
            with open(report_path, "w") as f:
                f.write("# Results\n\n## Settings\n\nold\n")
            r = run(REPORT, "--section", "cost-tracing", "--cost-results", tmp, "-o", report_path)
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(report_path) as f:
                text = f.read()
            self.assertIn("## What the cache costs: quick suite", text)
            self.assertIn("| Pillars (770) | `Full` |", text)
            self.assertIn("`VisCache.cache`", text)

    def test_bad_arguments_are_named(self):
        r = run(COST, "--repeats", "1")
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("--repeats must be at least 2", r.stderr)
        r = run(COST, "--scenes", "NoSuchScene")
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("NoSuchScene", r.stderr)
        r = run(COST, "--configs", "None")
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("must be measured", r.stderr)


class BadInput(unittest.TestCase):
    def test_unknown_scene_and_configuration_are_named(self):
        r = run(RUN, "--scenes", "NoSuchScene")
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("NoSuchScene", r.stderr)
        r = run(RUN, "--configs", "Full", "NoSuchConfig")
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("NoSuchConfig", r.stderr)
        r = run(RUN, "--modes", "Spatiotemporal", "NoSuchMode")
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("NoSuchMode", r.stderr)
        self.assertIn("NoResampling", r.stderr)

    def test_report_without_results_names_the_file(self):
        with tempfile.TemporaryDirectory() as tmp:
            r = run(REPORT, "--results", tmp, "-o", os.path.join(tmp, "RESULTS.md"))
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("run.json", r.stderr)


if __name__ == "__main__":
    unittest.main()
