"""A benchmark run split into shards (`scripts/bench/run.py --shard i/n`) and joined by
scripts/bench/merge.py is the run the unsharded command writes: the same tables with the same
rows in the same order and the same keys, the same settings and references; only what a clock
measured (frame times, run times), the cache's counters (which hang on the order concurrent
inserts ran in) and the output folder's name may differ. Three repeats in two
shards: the merge must interleave them (shard 1 holds seeds 0 and 2)."""
import csv
import json
import os
import subprocess
import sys
import tempfile
import unittest

from mogwai_test_support import SOURCE_DIR

RUN = os.path.join(SOURCE_DIR, "scripts", "bench", "run.py")
MERGE = os.path.join(SOURCE_DIR, "scripts", "bench", "merge.py")
TINY = ["--suite", "quick", "--configs", "Full", "VisCache", "--no-scaling", "--grid-frames", "0", "--frames", "2",
        "--warmup", "1", "--seeds", "3", "--size", "16", "--ref-spp", "8"]
# What a clock measured, or what names the run's own folder or command. The cache's counters
# too: concurrent inserts race for a table's slots, so how many inserts landed and how many slots
# a lookup probed vary from run to run (two unsharded runs differ there and in nothing else).
VARYING_ROW_KEYS = ("frameMs",)
VARYING_ROW_PREFIXES = ("gpuMs.", "vc.")
RUN_ONLY_KEYS = ("command", "started", "seconds", "phaseSeconds", "loadAverage", "csv", "shards")


def run(*args):
    return subprocess.run([sys.executable, *args], capture_output=True, text=True, timeout=900)


def row_keys(row):
    """A row's columns but the GPU timers (a frame lacks the timer of a pass it skipped)."""
    return sorted(key for key in row if not key.startswith("gpuMs."))


def untimed(row, folder):
    """The row without what varies from run to run, its capture paths relative to its run's folder."""
    out = {}
    for key, value in row.items():
        if key in VARYING_ROW_KEYS or key.startswith(VARYING_ROW_PREFIXES):
            continue
        out[key] = value.replace(folder, "<run>") if isinstance(value, str) else value
    return out


class ShardedRun(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix="viscache-shards-")
        refs = ["--references-dir", os.path.join(cls.tmp.name, "refs")]
        cls.folders = {name: os.path.join(cls.tmp.name, name) for name in ("whole", "shard1", "shard2", "merged")}
        cls.runs = [run(RUN, *TINY, *refs, "--output-dir", cls.folders["whole"])]
        for i in (1, 2):
            cls.runs.append(run(RUN, *TINY, *refs, "--shard", f"{i}/2", "--output-dir", cls.folders[f"shard{i}"]))
        cls.runs.append(run(MERGE, "--output-dir", cls.folders["merged"], cls.folders["shard1"], cls.folders["shard2"]))

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def setUp(self):
        for result in self.runs:
            self.assertEqual(result.returncode, 0, f"{result.args}:\n{result.stdout}\n{result.stderr}")

    def load(self, name):
        with open(os.path.join(self.folders[name], "run.json")) as f:
            return json.load(f)

    def relative(self, name):
        return os.path.relpath(self.folders[name], SOURCE_DIR)

    def test_shards_split_the_repeats(self):
        seeds = [sorted({r["seed"] for r in self.load(f"shard{i}")["frames"]}) for i in (1, 2)]
        self.assertEqual(seeds, [[0, 2], [1]])

    def test_merged_rows_are_the_unsharded_rows(self):
        whole, merged = self.load("whole"), self.load("merged")
        for table in ("frames", "tiles", "images", "grid", "scaling"):
            with self.subTest(table=table):
                self.assertEqual([row_keys(r) for r in whole[table]], [row_keys(r) for r in merged[table]])
                self.assertEqual([untimed(r, self.relative("whole")) for r in whole[table]],
                                 [untimed(r, self.relative("merged")) for r in merged[table]])

    def test_merged_run_json_is_the_unsharded_one(self):
        whole, merged = self.load("whole"), self.load("merged")
        self.assertEqual(set(whole) - set(RUN_ONLY_KEYS), set(merged) - set(RUN_ONLY_KEYS))
        for key in ("machine", "git", "settings"):
            self.assertEqual(whole[key], merged[key], key)
        for scene, reference in whole["references"].items():
            self.assertEqual({k: v for k, v in reference.items() if k != "secondsThisRun"},
                             {k: v for k, v in merged["references"][scene].items() if k != "secondsThisRun"}, scene)
        self.assertEqual(merged["command"], whole["command"].replace(self.folders["whole"], self.folders["shard1"]))
        self.assertEqual([s["index"] for s in merged["shards"]], [1, 2])

    def test_merged_csv_files_have_the_unsharded_columns_and_rows(self):
        for table in self.load("whole")["csv"]:
            files = [os.path.join(self.folders[name], table + ".csv") for name in ("whole", "merged")]
            rows = []
            for path in files:
                with open(path, newline="") as f:
                    rows.append(list(csv.DictReader(f)))
            # A timer a frame did not report is a column some rows lack: compare what no clock measured.
            columns = [sorted(untimed(rows_[0], "")) for rows_ in rows]
            self.assertEqual(columns[0], columns[1], table)
            self.assertEqual(len(rows[0]), len(rows[1]), table)

    def test_an_incomplete_set_of_shards_is_refused(self):
        result = run(MERGE, "--output-dir", os.path.join(self.tmp.name, "half"), self.folders["shard1"])
        self.assertNotEqual(result.returncode, 0)
        self.assertIn("expected shards 1..2", result.stderr)


if __name__ == "__main__":
    unittest.main()
