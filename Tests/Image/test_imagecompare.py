"""imagecompare: the metric values against numpy, the exit codes (0 within tolerance, 1 above
it or NaN/Inf, 2 usage or file error) and what it says."""
import os
import subprocess
import unittest

import numpy

import falcor
from exr_file import write_exr
from image_test_support import scratch_directory

IMAGECOMPARE = os.environ.get("IMAGECOMPARE")
EPSILON = 1e-2  # relmse's guard, as documented in docs/USAGE.md


def run(*args):
    return subprocess.run([IMAGECOMPARE, *args], capture_output=True, text=True)


def read_exr(path):
    width, height, texels = falcor.read_exr(path)
    return numpy.frombuffer(texels, dtype=numpy.float32).reshape(height, width, 4)


def numpy_metric(metric, a, b):
    a, b = a[..., :3].astype(numpy.float64), b[..., :3].astype(numpy.float64)
    d = a - b
    per_channel = {"mse": d * d, "rmse": d * d, "relmse": d * d / (b * b + EPSILON), "mae": numpy.abs(d)}[metric]
    value = per_channel.mean(axis=2).mean()
    return numpy.sqrt(value) if metric == "rmse" else value


@unittest.skipUnless(IMAGECOMPARE, "IMAGECOMPARE is not set: run through ctest")
class ImageCompareTest(unittest.TestCase):
    def setUp(self):
        self.dir = scratch_directory()
        rng = numpy.random.default_rng(7)
        self.a = rng.uniform(0.0, 2.0, (12, 17, 4)).astype(numpy.float32)
        self.b = rng.uniform(0.0, 2.0, (12, 17, 4)).astype(numpy.float32)
        self.b[0, 0, :3] = 0.0  # a black reference pixel: relmse must not divide by zero

    def tearDown(self):
        self.dir.cleanup()

    def path(self, name, image=None):
        path = os.path.join(self.dir.name, name)
        if image is not None:
            write_exr(path, image)
        return path

    def test_each_metric_matches_numpy(self):
        a, b = self.path("a.exr", self.a), self.path("b.exr", self.b)
        for metric in ("mse", "rmse", "relmse", "mae"):
            with self.subTest(metric=metric):
                result = run("-m", metric, "-t", "1e9", a, b)
                self.assertEqual(result.returncode, 0, result.stderr)
                self.assertAlmostEqual(float(result.stdout), numpy_metric(metric, self.a, self.b), delta=1e-7)

    def test_default_metric_is_mse_and_default_tolerance_zero(self):
        a, b = self.path("a.exr", self.a), self.path("b.exr", self.b)
        result = run(a, b)
        self.assertEqual(result.returncode, 1, "a nonzero mse exceeds the default tolerance 0")
        self.assertAlmostEqual(float(result.stdout), numpy_metric("mse", self.a, self.b), delta=1e-7)
        self.assertIn("exceeds the tolerance", result.stderr)
        same = run(a, a)
        self.assertEqual((same.returncode, float(same.stdout)), (0, 0.0))

    def test_tolerance_decides_the_exit_code(self):
        a, b = self.path("a.exr", self.a), self.path("b.exr", self.b)
        value = numpy_metric("mae", self.a, self.b)
        self.assertEqual(run("-m", "mae", "-t", repr(value * 1.001), a, b).returncode, 0)
        above = run("-m", "mae", "-t", repr(value * 0.999), a, b)
        self.assertEqual(above.returncode, 1)
        self.assertIn("mae", above.stderr)

    def test_alpha_is_not_compared(self):
        other_alpha = self.a.copy()
        other_alpha[..., 3] = -5.0
        result = run(self.path("a.exr", self.a), self.path("b.exr", other_alpha))
        self.assertEqual((result.returncode, float(result.stdout)), (0, 0.0))

    def test_non_finite_pixels_always_fail_and_are_counted(self):
        broken = self.a.copy()
        broken[3, 4, 0] = numpy.nan
        broken[5, 6, 2] = numpy.inf
        broken[5, 6, 1] = numpy.nan  # same pixel: counted once
        a, b = self.path("broken.exr", broken), self.path("a.exr", self.a)
        result = run("-t", "1e30", a, b)
        self.assertEqual(result.returncode, 1, "NaN/Inf must fail whatever the tolerance")
        self.assertIn(f"'{a}' has 2 non-finite", result.stderr)
        reversed_order = run("-t", "1e30", b, a)
        self.assertEqual(reversed_order.returncode, 1)
        self.assertIn(f"'{a}' has 2 non-finite", reversed_order.stderr)
        self.assertNotIn(f"'{b}' has", reversed_order.stderr)

    def test_different_sizes_are_an_error_naming_both(self):
        a, small = self.path("a.exr", self.a), self.path("small.exr", self.a[:5, :6])
        result = run(a, small)
        self.assertEqual(result.returncode, 2)
        self.assertIn(f"'{a}' is 17x12 but '{small}' is 6x5", result.stderr)

    def test_missing_or_unreadable_files_are_errors_naming_the_file(self):
        a = self.path("a.exr", self.a)
        missing = self.path("missing.exr")
        result = run(a, missing)
        self.assertEqual(result.returncode, 2)
        self.assertIn(missing, result.stderr)
        garbage = self.path("garbage.exr")
        with open(garbage, "wb") as f:
            f.write(b"not an image")
        result = run(garbage, a)
        self.assertEqual(result.returncode, 2)
        self.assertIn(garbage, result.stderr)

    def test_usage_errors_exit_2_with_the_usage(self):
        a = self.path("a.exr", self.a)
        cases = {"one image": [a], "no images": [], "unknown metric": ["-m", "psnr", a, a],
                 "bad tolerance": ["-t", "-1", a, a], "tolerance not a number": ["-t", "small", a, a],
                 "heat map type": ["-e", "x.jpg", a, a], "unknown option": ["--fast", a, a],
                 "missing value": [a, a, "-m"]}
        for case, args in cases.items():
            with self.subTest(case=case):
                result = run(*args)
                self.assertEqual(result.returncode, 2, result.stderr)
                self.assertIn("usage: imagecompare", result.stderr)
        self.assertIn("psnr", run("-m", "psnr", a, a).stderr)
        self.assertEqual(run("--help").returncode, 0)

    def test_exr_heat_map_holds_the_per_channel_error(self):
        a, b = self.path("a.exr", self.a), self.path("b.exr", self.b)
        heat = self.path("heat.exr")
        self.assertEqual(run("-m", "relmse", "-t", "1e9", "-e", heat, a, b).returncode, 0)
        expected = (self.a[..., :3] - self.b[..., :3]) ** 2 / (self.b[..., :3].astype(numpy.float64) ** 2 + EPSILON)
        image = read_exr(heat)
        numpy.testing.assert_allclose(image[..., :3], expected, rtol=1e-5, atol=1e-7)
        numpy.testing.assert_array_equal(image[..., 3], 1.0)

    def test_png_heat_map_is_written_even_when_the_comparison_fails(self):
        a, b = self.path("a.exr", self.a), self.path("b.exr", self.b)
        heat = self.path("heat.png")
        self.assertEqual(run("-e", heat, a, b).returncode, 1)
        with open(heat, "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")


if __name__ == "__main__":
    unittest.main()
