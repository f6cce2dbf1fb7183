"""The measurements committed under docs/data/: every folder holds a benchmark run's data
(run.json.gz, what scripts/bench/run.py wrote) and the report the docs cite (report.md), which
must be exactly what scripts/bench/report_hard.py makes of that data today, so no number in it
was edited by hand and a change to the report's arithmetic shows here."""
import os
import sys
import unittest

SOURCE_DIR = os.environ.get("VISCACHE_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
DATA = os.path.join(SOURCE_DIR, "docs", "data")
sys.path.insert(0, os.path.join(SOURCE_DIR, "scripts", "bench"))
import report_hard  # noqa: E402


class CommittedResults(unittest.TestCase):
    def folders(self):
        return sorted(os.path.join(DATA, d) for d in os.listdir(DATA) if os.path.isdir(os.path.join(DATA, d)))

    def test_there_is_committed_data(self):
        self.assertTrue(self.folders(), f"{DATA}: no committed run")

    def test_every_report_is_regenerated_byte_for_byte(self):
        for folder in self.folders():
            with self.subTest(folder=os.path.relpath(folder, SOURCE_DIR)):
                with open(os.path.join(folder, "report.md"), encoding="utf-8") as f:
                    committed = f.read()
                regenerated = report_hard.markdown_section(report_hard.load_run(folder))
                self.assertEqual(committed, regenerated,
                                 f"{folder}/report.md is not what report_hard.py makes of run.json.gz: regenerate it with "
                                 f"`/usr/bin/python3 scripts/bench/report_hard.py --results {os.path.relpath(folder, SOURCE_DIR)} "
                                 f"> {os.path.relpath(folder, SOURCE_DIR)}/report.md`")


if __name__ == "__main__":
    unittest.main()
