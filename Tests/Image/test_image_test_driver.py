"""The image-test driver fails when it should: a render that differs from its reference fails
with the metric value and a heat map, and a test without a reference says how to make one."""
import os
import re
import subprocess
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
DRIVER = os.path.join(HERE, "run_image_test.py")
sys.path.insert(0, HERE)
import image_test_support as support  # noqa: E402


def run_driver(test_path, output_dir):
    return subprocess.run([sys.executable, DRIVER, test_path, "--output-dir", output_dir],
                          capture_output=True, text=True, timeout=900)


@unittest.skipUnless(os.environ.get("MOGWAI") and os.environ.get("IMAGECOMPARE"), "run through ctest")
class ImageTestDriver(unittest.TestCase):
    def setUp(self):
        self.dir = support.scratch_directory()

    def tearDown(self):
        self.dir.cleanup()

    def write_test(self, name, **changes):
        test = support.load_test("DirectLighting")
        del test["name"]
        test.update(changes)
        path = os.path.join(self.dir.name, name + ".py")
        with open(path, "w") as f:
            f.write(f"IMAGE_TEST = {test!r}\n")
        return path

    def test_a_different_image_fails_with_the_metric_and_a_heat_map(self):
        # Same name, so the committed DirectLighting references apply; one frame less.
        result = run_driver(self.write_test("DirectLighting", frames=15), os.path.join(self.dir.name, "out"))
        self.assertEqual(result.returncode, 1, result.stdout + result.stderr)
        failure = re.search(r"FAIL DirectLighting AccumulatePass\.output: relmse = ([0-9.e+-]+)", result.stdout)
        self.assertIsNotNone(failure, result.stdout)
        self.assertGreater(float(failure.group(1)), 1e-4)
        heat_map = re.search(r"heat map (\S+)", result.stdout).group(1)
        self.assertTrue(os.path.exists(heat_map), heat_map)

    def test_a_missing_reference_fails_and_names_the_update_script(self):
        result = run_driver(self.write_test("NoSuchReference"), os.path.join(self.dir.name, "out"))
        self.assertEqual(result.returncode, 1)
        self.assertIn("update_image_references.py NoSuchReference", result.stdout)

    def test_an_output_the_graph_does_not_mark_is_an_error(self):
        path = self.write_test("Unmarked", outputs={"DirectLighting.color": {"metric": "mse", "tolerance": 0.0}})
        result = run_driver(path, os.path.join(self.dir.name, "out"))
        self.assertNotEqual(result.returncode, 0)
        self.assertIn("DirectLighting.color", result.stderr)


if __name__ == "__main__":
    unittest.main()
