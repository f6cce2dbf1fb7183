"""The measurements committed under docs/data/ (scripts/bench/results_data.py): every folder holds
a benchmark run's data (*.json.gz, what its script wrote) and the report the docs cite
(report.md), which must be exactly what the report script makes of that data today, and
docs/data/README.md must be the index the data gives, and README.md's headline table what
results_data.headline_table() makes of its runs; so no number in them was edited by hand
and a change to a report's arithmetic shows here. Whether each run's code is still the current
code is printed as information (it changes with every commit to the measured folders); with
VISCACHE_REQUIRE_CURRENT=run1,run2 those runs must be current."""
import gzip
import os
import shutil
import sys
import tempfile
import unittest

SOURCE_DIR = os.environ.get("VISCACHE_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
sys.path.insert(0, os.path.join(SOURCE_DIR, "scripts", "bench"))
import results_data  # noqa: E402

DATA = os.path.join(SOURCE_DIR, "docs", "data")
REGENERATE = f"`{results_data.COMMAND} regenerate`"


class CommittedResults(unittest.TestCase):
    def test_there_is_committed_data(self):
        self.assertTrue(results_data.folders(DATA), f"{DATA}: no committed run")

    def test_every_report_is_regenerated_byte_for_byte(self):
        for folder in results_data.folders(DATA):
            with self.subTest(folder=os.path.relpath(folder, SOURCE_DIR)):
                with open(os.path.join(folder, results_data.REPORT), encoding="utf-8") as f:
                    committed = f.read()
                self.assertEqual(committed, results_data.report_text(folder),
                                 f"{folder}/{results_data.REPORT} is not what its data gives: run {REGENERATE}")

    def test_the_index_is_regenerated_byte_for_byte(self):
        with open(os.path.join(DATA, results_data.INDEX), encoding="utf-8") as f:
            committed = f.read()
        self.assertEqual(committed, results_data.index_text(DATA), f"docs/data/README.md is stale: run {REGENERATE}")

    def test_the_index_names_every_run_with_its_commit_and_trees(self):
        index = results_data.index_text(DATA)
        for folder in results_data.folders(DATA):
            git = results_data.load(folder)["git"]
            row = next(line for line in index.splitlines() if line.startswith(f"| [{os.path.basename(folder)}]"))
            self.assertIn(git["commit"][:12], row)
            for tree in results_data.MEASURED_TREES:
                self.assertIn(git["trees"][tree][:12], row, f"{folder}: {tree}")

    def test_one_edited_number_is_seen(self):
        """The check compares the regenerated text, so a report with one figure changed fails."""
        folder = results_data.folders(DATA)[0]
        with tempfile.TemporaryDirectory(prefix="viscache-data-") as tmp:
            copy = os.path.join(tmp, os.path.basename(folder))
            shutil.copytree(folder, copy)
            report = os.path.join(copy, results_data.REPORT)
            self.assertNotIn(report, results_data.differences(tmp))
            data = results_data.load(copy)
            data["frames"][-1]["relMSE"] = float(data["frames"][-1]["relMSE"]) * 1.5
            results_data.write_gzip_json(os.path.join(copy, results_data.data_file(copy)), data)
            self.assertIn(report, results_data.differences(tmp))

    def test_the_readme_headline_is_regenerated_byte_for_byte(self):
        with open(os.path.join(SOURCE_DIR, "README.md"), encoding="utf-8") as f:
            block = results_data.readme_block(f.read())
        self.assertIsNotNone(block, f"README.md: no {results_data.HEADLINE_BEGIN} ... {results_data.HEADLINE_END}")
        self.assertEqual(block, results_data.headline_table(DATA),
                         f"README.md's headline table is not what docs/data/ gives: run `{results_data.COMMAND} readme`")

    def test_one_edited_number_in_the_readme_headline_is_seen(self):
        """A README whose table has one figure changed by hand differs from the regenerated one."""
        with tempfile.TemporaryDirectory(prefix="viscache-readme-") as tmp:
            readme = os.path.join(tmp, "README.md")
            shutil.copy(os.path.join(SOURCE_DIR, "README.md"), readme)
            self.assertFalse(results_data.readme_differs(readme, DATA))
            with open(readme, encoding="utf-8") as f:
                text = f.read()
            block = results_data.readme_block(text)
            row = next(line for line in block.splitlines() if line.startswith("| Canopy"))
            edited = row.replace("0.", "0.9", 1)
            self.assertNotEqual(edited, row)
            with open(readme, "w", encoding="utf-8") as f:
                f.write(text.replace(row, edited, 1))
            self.assertTrue(results_data.readme_differs(readme, DATA))

    def test_results_md_is_regenerated_byte_for_byte_from_the_committed_runs(self):
        """docs/RESULTS.md is what report.py makes of docs/data/ alone (results/ plays no part),
        and one figure edited by hand is seen."""
        path = os.path.join(SOURCE_DIR, "docs", "RESULTS.md")
        self.assertFalse(results_data.results_differ(path, DATA),
                         f"docs/RESULTS.md is not what docs/data/ gives: run `/usr/bin/python3 scripts/bench/report.py`")
        with open(path, encoding="utf-8") as f:
            text = f.read()
        for folder in results_data.folders(DATA):
            self.assertIn(f"data: [docs/data/{os.path.basename(folder)}]", text, "every committed run has its section")
        with tempfile.TemporaryDirectory(prefix="viscache-results-") as tmp:
            edited = os.path.join(tmp, "RESULTS.md")
            row = next(line for line in text.splitlines() if line.startswith("| Canopy"))
            with open(edited, "w", encoding="utf-8") as f:
                f.write(text.replace(row, row.replace("0.", "0.9", 1), 1))
            self.assertTrue(results_data.results_differ(edited, DATA))

    def test_adding_a_run_gives_its_committed_folder(self):
        """`add` of a committed run's JSON writes the same data bytes and the same report."""
        folder = results_data.folders(DATA)[0]
        name = results_data.data_file(folder)
        with tempfile.TemporaryDirectory(prefix="viscache-data-") as tmp:
            results = os.path.join(tmp, "results")
            os.makedirs(results)
            with gzip.open(os.path.join(folder, name), "rb") as f, open(os.path.join(results, name[:-3]), "wb") as out:
                out.write(f.read())
            data_dir = os.path.join(tmp, "data")
            results_data.add("again", results, data_dir)
            for file in (name, results_data.REPORT):
                with open(os.path.join(folder, file), "rb") as a, open(os.path.join(data_dir, "again", file), "rb") as b:
                    self.assertEqual(a.read(), b.read(), file)

    def test_how_current_each_run_is(self):
        lines = results_data.status_lines(DATA, SOURCE_DIR)
        print("\n" + "\n".join(lines), file=sys.stderr)
        self.assertEqual(len(lines), len(results_data.folders(DATA)))
        for line in lines:
            self.assertRegex(line, r"(code unchanged since|changed since) `[0-9a-f]{12}`$")
        required = [name for name in os.environ.get("VISCACHE_REQUIRE_CURRENT", "").split(",") if name]
        for name in required:
            line = next((line for line in lines if line.startswith(name + ":")), None)
            self.assertIsNotNone(line, f"VISCACHE_REQUIRE_CURRENT names {name}, which docs/data/ does not hold")
            self.assertIn("code unchanged since", line, "a run required to be current measured other code")


if __name__ == "__main__":
    unittest.main()
