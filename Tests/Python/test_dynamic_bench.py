"""The debug-view and Orbit-recovery scripts (scripts/bench/debug_views.py, orbit_recovery.py)
at toy sizes, and report_dynamic.py over what they wrote: every result file and image, numbers
that agree with each other, and Markdown that names them. It judges no speed or quality (a
toy run on a shared machine); the recovery rule itself is checked on made-up series."""
import csv
import importlib.util
import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

from mogwai_test_support import SOURCE_DIR

BENCH = os.path.join(SOURCE_DIR, "scripts", "bench")


def run(*args, timeout=600):
    return subprocess.run([sys.executable, *args], capture_output=True, text=True, timeout=timeout)


def load(name):
    sys.path.insert(0, BENCH)  # the scripts import their siblings
    spec = importlib.util.spec_from_file_location(name, os.path.join(BENCH, name + ".py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


class RecoveryRule(unittest.TestCase):
    def setUp(self):
        self.rule = load("orbit_recovery").frames_to_recover

    def test_first_frame_of_the_first_run_inside_the_band(self):
        self.assertEqual(self.rule([3.0, 2.0, 1.05, 0.95, 1.0, 1.0], 1.0, 0.1, 3), 2)

    def test_a_lone_outlier_is_no_relapse_but_a_run_outside_is(self):
        self.assertEqual(self.rule([2.0, 1.0, 1.0, 1.0, 1.5, 1.0, 1.0, 1.0], 1.0, 0.1, 3), 1)
        self.assertEqual(self.rule([2.0, 1.0, 1.0, 1.0, 1.5, 1.5, 1.5, 1.0, 1.0, 1.0], 1.0, 0.1, 3), 7)

    def test_a_series_that_never_settles_has_no_recovery_frame(self):
        self.assertIsNone(self.rule([2.0, 1.0, 1.0, 2.0, 2.0, 2.0], 1.0, 0.1, 3))


class ToyRuns(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix="viscache-dynamic-")
        root = cls.tmp.name
        cls.results = os.path.join(root, "results")
        cls.images = os.path.join(root, "docs", "images", "debug")
        cls.debug = run(os.path.join(BENCH, "debug_views.py"), "--scenes", "Blinds", "--size", "24", "--warmup", "2",
                        "--frames", "2", "--image-dir", cls.images,
                        "--output", os.path.join(cls.results, "debug_views.json"))
        cls.orbit = run(os.path.join(BENCH, "orbit_recovery.py"), "--size", "16", "--fill", "4", "--hold", "6",
                        "--window", "3", "--bias-frames", "2", "--ref-spp", "16", "--ref-spp-per-frame", "8",
                        "--output-dir", cls.results, "--references-dir", os.path.join(root, "refs"),
                        "--figure", os.path.join(cls.images, "orbit_recovery.png"))

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def json(self, name):
        with open(os.path.join(self.results, name)) as f:
            return json.load(f)

    def test_debug_views_write_every_image_and_consistent_numbers(self):
        self.assertEqual(self.debug.returncode, 0, self.debug.stdout + self.debug.stderr)
        blinds = self.json("debug_views.json")["scenes"]["Blinds"]
        for view in load("debug_views").VIEWS:
            path = os.path.join(self.images, f"blinds_{view}.png")
            self.assertTrue(os.path.getsize(path) > 0, path)
        self.assertAlmostEqual(sum(blinds["levelHistogram"].values()), 1.0, places=6)
        self.assertAlmostEqual(blinds["levelHistogram"]["miss"], blinds["missFraction"], places=9)
        # Final rays are part of all shadow rays, and the debug channel counts what ReSTIRDI counted.
        self.assertLessEqual(blinds["meanTracedFinalPerPixel"], blinds["meanShadowRaysPerPixel"])
        self.assertAlmostEqual(blinds["meanTracedFinalPerPixel"], blinds["restirPerPixel"]["shadowRays.final"],
                               places=9)

    def test_orbit_recovery_writes_a_row_per_frame_and_a_summary_per_configuration(self):
        self.assertEqual(self.orbit.returncode, 0, self.orbit.stdout + self.orbit.stderr)
        data = self.json("orbit_recovery.json")
        configs = [c["name"] for c in data["configs"]]
        with open(os.path.join(self.results, "orbit_recovery.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(len(rows), len(configs) * len(data["trials"]) * (4 + 6))
        for name in configs:
            for metric in ("tracedRate", "relMSE"):
                e = data["summary"][name][metric]
                self.assertEqual(len(e["curve"]), 6)
                self.assertTrue(all(math.isfinite(v) for v in e["curve"]), (name, metric))
                self.assertTrue(e["framesToRecover"] is None or 0 <= e["framesToRecover"] < 6)
        self.assertEqual(data["summary"]["NoResampling.Full"]["tracedRate"]["curve"], [1.0] * 6)
        self.assertEqual(sorted(data["bias"]), ["NoResampling.Full", "NoResampling.VisCache",
                                                "NoResampling.VisCache+decay"])
        self.assertEqual(data["bias"]["NoResampling.VisCache"]["frames"], 2 * len(data["trials"]))
        self.assertTrue(os.path.getsize(os.path.join(self.images, "orbit_recovery.png")) > 0)

    def test_report_names_the_results_and_says_what_is_missing(self):
        self.assertEqual((self.debug.returncode, self.orbit.returncode), (0, 0))
        report = load("report_dynamic")
        text = report.markdown_sections(self.tmp.name)
        self.assertIn("## Debug views", text)
        self.assertIn("## Dynamic scene: Orbit recovery", text)
        self.assertIn("(images/debug/blinds_shadow_tests.png)", text)
        self.assertIn("(images/debug/orbit_recovery.png)", text)
        self.assertIn("| NoResampling.VisCache | tracedRate |", text)
        with tempfile.TemporaryDirectory() as empty:
            missing = report.markdown_sections(empty)
        self.assertIn("scripts/bench/debug_views.py", missing)
        self.assertIn("scripts/bench/orbit_recovery.py", missing)


if __name__ == "__main__":
    unittest.main()
